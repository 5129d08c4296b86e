#!/usr/bin/env bash
# A montecarlo or verify study killed mid-run (kill -9, and Ctrl-C) and continued with --resume
# writes the bytes of an uninterrupted run (report.json, samples.csv); progress lines reach a
# non-terminal stderr. Usage: study_resume.sh FTQUAD WORKDIR SAMPLES COMMAND ARGS...
# (the command's arguments without --samples and --out)
set -uo pipefail
ftquad=$(realpath "$1") work=$2 n=$3
shift 3
command=$1
source "$(dirname "$0")/../experiments/cli_checks.sh"
rm -rf "$work"
mkdir -p "$work"
args=("$@" --samples "$n")
"$ftquad" "${args[@]}" --out "$work/whole" >/dev/null 2>&1
check "uninterrupted run" test -s "$work/whole/report.json"
check "no checkpoint left after a complete run" test ! -e "$work/whole/samples.ckpt"

# Waits until DIR/samples.ckpt holds more than BYTES bytes (the header and some records).
wait_for() {
  for _ in $(seq 600); do
    [[ -f "$1/samples.ckpt" && $(stat -c %s "$1/samples.ckpt") -gt $2 ]] && return 0
    sleep 0.05
  done
  return 1
}

# kill -9 halfway: nothing but the checkpoint (with maybe a torn record) is left
"$ftquad" "${args[@]}" --out "$work/killed" >/dev/null 2>&1 &
pid=$!
wait_for "$work/killed" 40000
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
check "killed: no report.json" test ! -e "$work/killed/report.json"
check "killed: a second run without --resume is refused" \
  bash -c "! '$ftquad' ${args[*]} --out '$work/killed' >/dev/null 2>&1"
# a checkpoint of another study is not continued
"$ftquad" "${args[@]}" --seed 99 --resume --out "$work/killed" >/dev/null 2>"$work/other.err"
check "--resume of another study: exit 2" test $? -eq 2
check "--resume of another study: says so" grep -q "another study" "$work/other.err"
FTQ_PROGRESS_INTERVAL=0 "$ftquad" "${args[@]}" --resume --out "$work/killed" >/dev/null 2>"$work/resume.err"
check "killed: resumed" grep -q "resuming after" "$work/resume.err"
check "progress lines on a non-terminal stderr" grep -q "$command[a-z: ]* [0-9]*/$n .*/s .* s left" "$work/resume.err"
for f in report.json samples.csv; do
  check "killed + --resume: $f is the uninterrupted run's" cmp -s "$work/whole/$f" "$work/killed/$f"
done

# Ctrl-C: exit 1, samples.csv holds what was done, --resume finishes the same bytes
"$ftquad" "${args[@]}" --out "$work/int" >/dev/null 2>"$work/int.err" &
pid=$!
wait_for "$work/int" 40000
kill -INT $pid
wait $pid
check "Ctrl-C: exit 1" test $? -eq 1
check "Ctrl-C: says how to continue" grep -q "continue with --resume" "$work/int.err"
rows=$(($(wc -l <"$work/int/samples.csv") - 1))
check "Ctrl-C: samples.csv holds the $rows samples done" test "$rows" -gt 0 -a "$rows" -lt "$n"
check "Ctrl-C: those rows are the uninterrupted run's" \
  cmp -s <(head -n $((rows + 1)) "$work/whole/samples.csv") "$work/int/samples.csv"
"$ftquad" "${args[@]}" --resume --out "$work/int" >/dev/null 2>&1
for f in report.json samples.csv; do
  check "Ctrl-C + --resume: $f is the uninterrupted run's" cmp -s "$work/whole/$f" "$work/int/$f"
done

# a finished run has nothing to continue
"$ftquad" "${args[@]}" --resume --out "$work/int" >/dev/null 2>"$work/done.err"
check "--resume of a finished run: exit 2" test $? -eq 2
check "--resume of a finished run: says so" grep -q "nothing to continue" "$work/done.err"
check "--resume of a finished run: its report is untouched" cmp -s "$work/whole/report.json" "$work/int/report.json"
finish
