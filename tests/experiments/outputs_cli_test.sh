#!/usr/bin/env bash
# usage: outputs_cli_test.sh FTQUAD WORK_DIR
# Outputs a user can trust (issue 14.1): a manifest written last with sizes and SHA-256, a reused
# --out refused unless --force, a full disk (a real tmpfs) an error with the path and no .tmp, a
# kill -9 mid-write leaving no complete-looking output, and two runs on one --out refused by the
# directory lock (two `tune`s included).
set -u
ftquad=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
source "$(dirname "$0")/cli_checks.sh"
no_tmp() { test -z "$(find "$1" -name '*.tmp' 2>/dev/null)"; }
# every output the manifest lists has the size and SHA-256 it records
manifest_matches() {
  $py - "$1" <<'EOF'
import hashlib, json, os, sys
d = sys.argv[1]
m = json.load(open(os.path.join(d, "manifest.json")))
ok = m["complete"] is True and len(m["outputs"]) > 0
for o in m["outputs"] + m["inputs"]:
    p = o["path"] if os.path.isabs(o["path"]) or o in m["inputs"] else os.path.join(d, o["path"])
    data = open(p, "rb").read()
    ok = ok and len(data) == o["bytes"] and hashlib.sha256(data).hexdigest() == o["sha256"]
sys.exit(0 if ok else 1)
EOF
}
short=(--set simulation.t_end=1)

# 1. a finished run: manifest complete, every output listed with its size and hash
"$ftquad" simulate "${short[@]}" --out "$work/a" > /dev/null 2>&1
check "simulate: exit 0" test $? -eq 0
check "simulate: manifest complete, sizes and hashes match" manifest_matches "$work/a"
check "simulate: manifest lists both outputs" test "$(json "$work/a/manifest.json" "sorted(o['path'] for o in d['outputs'])")" = "['summary.json', 'trajectory.csv']"
check "simulate: no .tmp" no_tmp "$work/a"

# 2. a reused --out is refused; --force removes the earlier run's files (also those a manifest lists)
"$ftquad" simulate "${short[@]}" --out "$work/a" > /dev/null 2> "$work/reuse.err"
check "reuse: exit 1" test $? -eq 1
check "reuse: message names the directory and --force" grep -q "$work/a: holds another run's files (manifest.json, summary.json, trajectory.csv); pass --force" "$work/reuse.err"
mkdir -p "$work/stale"
printf '{"format": 1, "complete": true, "outputs": [{"path": "worst_scenario.yaml"}, {"path": "settling_hist.png"}]}\n' > "$work/stale/manifest.json"
touch "$work/stale/worst_scenario.yaml" "$work/stale/settling_hist.png" "$work/stale/report.json.tmp" "$work/stale/notes.txt"
"$ftquad" simulate "${short[@]}" --out "$work/stale" --force > /dev/null 2>&1
check "force: exit 0" test $? -eq 0
check "force: stale outputs of the earlier run removed" test ! -e "$work/stale/worst_scenario.yaml" -a ! -e "$work/stale/settling_hist.png"
check "force: stale .tmp removed" no_tmp "$work/stale"
check "force: a file no run wrote is kept" test -e "$work/stale/notes.txt"
check "force: new manifest complete" manifest_matches "$work/stale"
"$ftquad" simulate "${short[@]}" --out "$work/a/summary.json" > /dev/null 2> "$work/notdir.err"
check "--out is a file: exit 1" test $? -eq 1
check "--out is a file: message" grep -q "summary.json: exists and is not a directory" "$work/notdir.err"

# 3. full disk: a 32 KiB tmpfs in a private mount namespace (it vanishes with the namespace)
printf 'samples: 3000\nuncertain:\n  mass: {relative: 0.1}\n' > "$work/study.yaml"
cat > "$work/full.sh" <<EOF
mount -t tmpfs -o size=32k tmpfs '$work/full' || exit 77
'$ftquad' simulate --set simulation.t_end=20 --out '$work/full/sim' > '$work/full.out' 2> '$work/full.err'
echo \$? > '$work/full.rc'
ls -A '$work/full/sim' > '$work/full.ls'
cat '$work/full/sim/manifest.json' > '$work/full.manifest'
'$ftquad' montecarlo --study '$work/study.yaml' --no-plots --threads 1 --set simulation.t_end=0.2 \\
  --out '$work/full/mc' > /dev/null 2> '$work/full-mc.err'
echo \$? > '$work/full-mc.rc'
ls -A '$work/full/mc' > '$work/full-mc.ls'
EOF
mkdir -p "$work/full"
unshare -m bash "$work/full.sh" 2> "$work/mount.err"
if [[ -e "$work/full.rc" ]]; then
  check "full disk: simulate exit 1" test "$(cat "$work/full.rc")" = 1
  check "full disk: message with path and reason" grep -q "full/sim/trajectory.csv: write failed (No space left on device)" "$work/full.err"
  check "full disk: nothing on stdout" test ! -s "$work/full.out"
  check "full disk: no .tmp left" test -z "$(grep '[.]tmp$' "$work/full.ls")"
  check "full disk: no trajectory.csv installed" test -z "$(grep '^trajectory.csv$' "$work/full.ls")"
  check "full disk: manifest says incomplete" test "$(json "$work/full.manifest" "d['complete']")" = False
  check "full disk: montecarlo exit 1" test "$(cat "$work/full-mc.rc")" = 1
  check "full disk: montecarlo message" grep -q "No space left on device" "$work/full-mc.err"
  check "full disk: montecarlo no .tmp left" test -z "$(grep '[.]tmp$' "$work/full-mc.ls")"
else
  echo "skip full disk: mounting a tmpfs is not permitted here (needs root with CAP_SYS_ADMIN): $(cat "$work/mount.err")"
fi

# 4. kill -9 while trajectory.csv is being written: the name never appears, the manifest says torn
"$ftquad" simulate --set simulation.t_end=2000 --set simulation.dt=0.002 --out "$work/killed" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 3000); do
  [[ -e "$work/killed/trajectory.csv.tmp" ]] && break
  sleep 0.01
done
kill -9 $pid 2> /dev/null; wait $pid 2> /dev/null
check "kill -9: caught mid-write" test -e "$work/killed/trajectory.csv.tmp"
check "kill -9: no trajectory.csv under its name" test ! -e "$work/killed/trajectory.csv"
check "kill -9: manifest says incomplete" test "$(json "$work/killed/manifest.json" "d['complete']")" = False
"$ftquad" simulate "${short[@]}" --out "$work/killed" > /dev/null 2>&1
check "kill -9: rerun without --force refused" test $? -eq 1
"$ftquad" simulate "${short[@]}" --out "$work/killed" --force > /dev/null 2>&1
check "kill -9: rerun with --force: exit 0, no .tmp" test $? -eq 0 -a -z "$(find "$work/killed" -name '*.tmp')"

# 5. two processes on one --out: the second is refused while the first holds the lock
mkdir -p "$work/busy"
flock -n "$work/busy" sleep 3 &
holder=$!
sleep 0.3
"$ftquad" simulate "${short[@]}" --out "$work/busy" > /dev/null 2> "$work/busy.err"
check "lock: second process exit 1" test $? -eq 1
check "lock: message" grep -q "busy: in use by another ftquad process" "$work/busy.err"
wait $holder
printf 'parameters:\n  rho11: {lower: 1, upper: 100, scale: log}\nalgorithm:\n  stages:\n    - {name: LN_BOBYQA, max_evaluations: 150}\nrefine: {enabled: false}\n' > "$work/t.yaml"
"$ftquad" tune --tuning "$work/t.yaml" --set simulation.t_end=5 --threads 1 --out "$work/tune" > /dev/null 2> "$work/tune1.err" &
first=$!
for _ in $(seq 1 500); do [[ -e "$work/tune/history.csv" ]] && break; sleep 0.01; done
"$ftquad" tune --tuning "$work/t.yaml" --set simulation.t_end=5 --threads 1 --out "$work/tune" --resume > /dev/null 2> "$work/tune2.err"
check "two tunes: second exit 1" test $? -eq 1
check "two tunes: second says the directory is in use" grep -q "in use by another ftquad process" "$work/tune2.err"
wait $first
check "two tunes: first finishes, exit 0" test $? -eq 0
check "two tunes: first's manifest complete" manifest_matches "$work/tune"
"$ftquad" tune --tuning "$work/t.yaml" --set simulation.t_end=5 --threads 1 --out "$work/tune" > /dev/null 2> "$work/tune3.err"
check "tune reuse: refused, names --resume and --force" grep -q "pass --resume to continue that run, --force to replace them" "$work/tune3.err"

finish
