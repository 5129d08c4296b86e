#!/usr/bin/env bash
# Runs an ftquad command as 1 process and as 2 MPI ranks and requires the listed output files to
# be byte-identical. Exit 77 (ctest SKIP_RETURN_CODE) when mpirun is absent.
# usage: mpi_same_bytes.sh FTQUAD WORK "FILE ..." COMMAND ARGS...   (ARGS without --out)
set -euo pipefail
ftquad=$(realpath "$1") work=$2 files=$3
shift 3
if ! command -v mpirun >/dev/null 2>&1; then
  echo "mpirun not found: skipping"
  exit 77
fi
rm -rf "$work" && mkdir -p "$work"
# CI runs as root; shared-memory single-copy needs ptrace rights containers often lack.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none
"$ftquad" "$@" --out "$work/one" > "$work/one.log" 2>&1 || { cat "$work/one.log"; exit 1; }
mpirun --allow-run-as-root --oversubscribe -n 2 "$ftquad" "$@" --out "$work/two" > "$work/two.log" 2>&1 ||
  { cat "$work/two.log"; exit 1; }
status=0
for f in $files; do
  if cmp "$work/one/$f" "$work/two/$f"; then
    echo "$f: identical ($(wc -c < "$work/one/$f") bytes)"
  else
    echo "$f differs between 1 process and 2 ranks"; diff "$work/one/$f" "$work/two/$f" | head -20
    status=1
  fi
done
grep -q '"ranks": 2' "$work/two/run.json" || { echo "run.json does not say 2 ranks"; status=1; }
exit $status
