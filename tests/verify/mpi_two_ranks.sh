#!/usr/bin/env bash
# 2-rank mpirun run against the 1-process run of the same study: report.json and samples.csv must be
# byte-identical. Exit 77 (ctest SKIP_RETURN_CODE) when mpirun is absent.
# Usage: mpi_two_ranks.sh FTQUAD STUDY WORKDIR
set -euo pipefail
ftquad=$(realpath "$1") study=$(realpath "$2") work=$3
if ! command -v mpirun >/dev/null 2>&1; then
  echo "mpirun not found: skipping"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work"
# CI runs as root; shared-memory single-copy needs ptrace rights containers often lack.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none
# a position-error limit inside the spread of the samples makes some diverge: the gather carries
# every kind of result
args=(montecarlo --study "$study" --set simulation.t_end=3 --set simulation.max_position_error=0.09
      --threads 1 --no-plots)

"$ftquad" "${args[@]}" --out "$work/one" >"$work/one.log"
mpirun --allow-run-as-root --oversubscribe -n 2 "$ftquad" "${args[@]}" --out "$work/two" \
  >"$work/two.log" 2>&1 || { cat "$work/two.log"; exit 1; }

status=0
for f in report.json samples.csv; do
  if cmp "$work/one/$f" "$work/two/$f"; then
    echo "$f: identical ($(wc -c <"$work/one/$f") bytes)"
  else
    echo "$f differs between 1 process and 2 ranks"
    diff "$work/one/$f" "$work/two/$f" | head -20
    status=1
  fi
done
# the run really was spread over two ranks (run.json records it) and is not an empty study
grep -q '"ranks": 2' "$work/two/run.json" || { echo "run.json does not say 2 ranks"; status=1; }
test "$(wc -l <"$work/one/samples.csv")" -eq 38 || { echo "samples.csv is not 37 rows"; status=1; }
# the worst sample's replay line in report.json reproduces its row of samples.csv
replay=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["worst"][0]["replay"]["command"])' \
  "$work/one/report.json")
(cd "$work" && eval "\"$ftquad\" ${replay#ftquad } --threads 1" >"$work/replay.log")
index=${replay##*--replay }
index=${index%% *}
python3 - "$work/one/samples.csv" "$work/replay-$index/summary.json" "$index" <<'PY' || status=1
import csv, json, sys
row = list(csv.DictReader(open(sys.argv[1])))[int(sys.argv[3])]
s = json.load(open(sys.argv[2]))
bad = [k for k, v in s["metrics"].items()
       if k in row and (row[k] != "" if v is None else float(row[k]) != float(v))]
bad += [] if row["status"] == s["status"] else ["status"]
print(("replay of sample %s differs in %s" % (sys.argv[3], bad)) if bad
      else "replay of sample %s reproduces its row" % sys.argv[3])
sys.exit(1 if bad else 0)
PY
exit $status
