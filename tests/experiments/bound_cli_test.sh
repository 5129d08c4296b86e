#!/usr/bin/env bash
# usage: bound_cli_test.sh FTQUAD WORK_DIR
# Checks `ftquad bound` as a user scripts it: the three bounds of SPEC §5a in --json, and gains
# whose bound is not a finite number rejected with exit 2 (never inf/null with exit 0).
set -u
ftquad=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
source "$(dirname "$0")/cli_checks.sh"

"$ftquad" bound --json > "$work/table1.json"
check "table1: exit 0" test $? -eq 0
check "table1: T_star 603.0, T_max_corrected 4389.1 (SPEC 5a)" test \
  "$(json "$work/table1.json" "all(round(d[s]['T_star'], 1) == 603.0 and round(d[s]['T_max_corrected'], 1) == 4389.1 for s in ('attitude', 'position'))")" = True
check "table1: printed T_max unchanged" test "$(json "$work/table1.json" "round(d['attitude']['T_max'], 2)")" = 4388.78
"$ftquad" bound --json --set gains.mu=1.6666666666666667 --set gains.nu=0.6 > "$work/mu53.json"
check "mu53: T_star 20.88, T_max_corrected 54.94 (SPEC 5a)" test \
  "$(json "$work/mu53.json" "all(round(d[s]['T_star'], 2) == 20.88 and round(d[s]['T_max_corrected'], 2) == 54.94 for s in ('attitude', 'position'))")" = True

"$ftquad" bound --json --set gains.beta_att=1e-320 > "$work/under.json" 2> "$work/under.err"
check "beta_att=1e-320: exit 2" test $? -eq 2
check "beta_att=1e-320: nothing on stdout" test ! -s "$work/under.json"
check "beta_att=1e-320: key, value, reason" grep -q "gains.beta_att = .*not a number" "$work/under.err"
printf 'gains:\n  rho12: [3, 1e-320, 3]\n' > "$work/under.yaml"
"$ftquad" bound --scenario "$work/under.yaml" > /dev/null 2> "$work/under2.err"
check "rho12 in a file: exit 2" test $? -eq 2
check "rho12 in a file: file:line" grep -q "under.yaml:2: gains.rho12 = " "$work/under2.err"
"$ftquad" bound --eta 1 > /dev/null 2>&1
check "--eta 1: exit 2" test $? -eq 2

# controllers without a bound (SPEC 7): refused with the reason, exit 2
"$ftquad" bound --set controller.type=pid > "$work/pid.out" 2> "$work/pid.err"
check "pid: exit 2" test $? -eq 2
check "pid: reason" grep -q "controller.type = pid has no fixed-time bound" "$work/pid.err"
"$ftquad" bound --set gains.mu=1 --set gains.nu=1 > /dev/null 2> "$work/linear.err"
check "mu = nu = 1: exit 2" test $? -eq 2
check "mu = nu = 1: reason" grep -q "linear ablation (SPEC §7, simulation only)" "$work/linear.err"

finish
