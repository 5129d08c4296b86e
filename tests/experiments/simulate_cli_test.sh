#!/usr/bin/env bash
# usage: simulate_cli_test.sh FTQUAD SCENARIO_DIR WORK_DIR
# Checks `ftquad simulate` as a user scripts it: outputs, exit codes, messages, no NaN.
set -u
ftquad=$1 scenarios=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
source "$(dirname "$0")/cli_checks.sh"
no_nan() { ! grep -qiE '(^|[,: \[])-?(nan|inf)' "$@"; }

header='t,x,y,z,vx,vy,vz,phi,theta,psi,p,q,r,xd,yd,zd,phid,thetad,psid,U1,U2,U3,U4'

# 1. built-in paper scenario
"$ftquad" simulate --out "$work/paper" > "$work/paper.out" 2> "$work/paper.err"
check "paper: exit 0" test $? -eq 0
check "paper: status ok" test "$(json "$work/paper/summary.json" "d['status']")" = ok
check "paper: diverged_at null" test "$(json "$work/paper/summary.json" "d['diverged_at']")" = None
check "paper: metrics present" test "$(json "$work/paper/summary.json" "sorted(k for k in ['rms_position_error','max_position_error','ise_position','rms_attitude_error','max_attitude_error','control_effort_thrust','max_thrust','max_tilt'] if k in d['metrics'])" | tr -d "[]' ," | wc -c)" -gt 60
check "paper: resolved scenario" test "$(json "$work/paper/summary.json" "d['scenario']['controller']['safeguard']")" = True
check "paper: csv header" test "$(head -1 "$work/paper/trajectory.csv")" = "$header"
check "paper: first row t=0" test "$(sed -n 2p "$work/paper/trajectory.csv" | cut -d, -f1)" = 0
check "paper: 5001 rows every 10 ms" test "$(wc -l < "$work/paper/trajectory.csv")" -eq 5002
check "paper: no NaN" no_nan "$work/paper/summary.json" "$work/paper/trajectory.csv"

# 2. the literal configuration diverges: still exit 0, a result with time and cause
"$ftquad" simulate --scenario "$scenarios/paper-literal.yaml" --out "$work/literal" > /dev/null 2>&1
check "literal: exit 0" test $? -eq 0
check "literal: status diverged" test "$(json "$work/literal/summary.json" "d['status']")" = diverged
check "literal: near the 20 s corner" test "$(json "$work/literal/summary.json" "20 <= d['diverged_at'] <= 21")" = True
check "literal: cause given" test -n "$(json "$work/literal/summary.json" "d['cause_text'] or ''")"
check "literal: no NaN" no_nan "$work/literal/summary.json" "$work/literal/trajectory.csv"

# 3. --set overrides, and bad input exits 2 with file:line on stderr
"$ftquad" simulate --out "$work/set" --set simulation.t_end=2 --set 'gains.rho11=[20,21,22]' > /dev/null 2>&1
check "set: exit 0" test $? -eq 0
check "set: applied" test "$(json "$work/set/summary.json" "d['scenario']['gains']['rho11'][2]")" = 22.0
printf 'gains:\n  mu: 0.9\n' > "$work/bad.yaml"
"$ftquad" simulate --scenario "$work/bad.yaml" --out "$work/bad" > /dev/null 2> "$work/bad.err"
check "bad file: exit 2" test $? -eq 2
check "bad file: file:line key value reason" grep -q "bad.yaml:2: gains.mu = 0.9 violates mu > 1" "$work/bad.err"
check "bad file: no outputs" test ! -e "$work/bad/summary.json"
"$ftquad" simulate --out "$work/bad2" --set gains.nope=1 > /dev/null 2> "$work/bad2.err"
check "bad --set: exit 2" test $? -eq 2
check "bad --set: message" grep -q "unknown key 'gains.nope'" "$work/bad2.err"
"$ftquad" simulate > /dev/null 2>&1
check "missing --out: exit 2" test $? -eq 2

# 4. every controller type of SPEC 7 flies the paper scenario with its default gains
for law in pid se3; do
  "$ftquad" simulate --out "$work/$law" --set controller.type=$law > /dev/null 2>&1
  check "$law: exit 0" test $? -eq 0
  check "$law: status ok" test "$(json "$work/$law/summary.json" "d['status']")" = ok
  check "$law: type in the resolved scenario" test "$(json "$work/$law/summary.json" "d['scenario']['controller']['type']")" = $law
  check "$law: no NaN" no_nan "$work/$law/summary.json" "$work/$law/trajectory.csv"
done
"$ftquad" simulate --out "$work/badtype" --set controller.type=lqr > /dev/null 2> "$work/badtype.err"
check "bad type: exit 2" test $? -eq 2
check "bad type: names the choices" grep -q "ftbnn, pid, se3" "$work/badtype.err"

finish
