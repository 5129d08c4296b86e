#!/usr/bin/env bash
# usage: montecarlo_cli_test.sh FTQUAD WORK_DIR
# Checks `ftquad montecarlo` on a study in which no sample reaches t_end (Table 1 gains under motor
# saturation diverge within a second): exit 0, the summary printed, null statistics in report.json
# (never 0 or NaN for a metric no sample has).
set -u
ftquad=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
source "$(dirname "$0")/cli_checks.sh"
root="$(cd "$(dirname "$0")/../.." && pwd)"

"$ftquad" montecarlo --scenario "$root/experiments/scenarios/paper.yaml" \
  --study "$root/experiments/robustness/paper_saturation.yaml" --samples 8 --no-plots --threads 1 \
  --set simulation.t_end=3 --out "$work/all-diverged" > "$work/out.txt" 2> "$work/err.txt"
check "all diverged: exit 0" test $? -eq 0
check "all diverged: summary printed" grep -q "no sample reached t_end" "$work/out.txt"
check "all diverged: 8 of 8 diverged" test "$(json "$work/all-diverged/report.json" "d['counts']['diverged']")" = 8
check "all diverged: metric statistics null" test \
  "$(json "$work/all-diverged/report.json" "d['metrics']['max_position_error'] is None or d['metrics']['max_position_error']['p50'] is None")" = True
finish
