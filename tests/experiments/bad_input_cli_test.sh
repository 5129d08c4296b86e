#!/usr/bin/env bash
# usage: bad_input_cli_test.sh FTQUAD WORK_DIR
# Every class of bad input of issue 14 (items 2-4 and 7) is exit 2 within seconds, with file:line
# (or the flag), key, value and reason on stderr, and nothing written.
set -u
ftquad=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
source "$(dirname "$0")/cli_checks.sh"
study="$work/study.yaml"
printf 'samples: 4\nuncertain:\n  mass: {relative: 0.1}\n' > "$study"
tuning="$work/tuning.yaml"
printf 'parameters:\n  rho11: {lower: 1, upper: 100, scale: log}\nalgorithm:\n  stages:\n    - {name: LN_BOBYQA, max_evaluations: 3}\nrefine: {enabled: false}\n' > "$tuning"

# bad NAME EXPECTED-STDERR-SUBSTRING ftquad-args...: exit 2 within 20 s (in 2 GB), message, no output
n=0
bad() {
  local name=$1 expect=$2; shift 2
  n=$((n + 1))
  local out="$work/out$n"
  ( ulimit -v 4000000; timeout 20 "$ftquad" "$@" --out "$out" > /dev/null 2> "$work/err$n" )
  local rc=$?
  check "$name: exit 2 (got $rc)" test $rc -eq 2
  if grep -qF -- "$expect" "$work/err$n"; then check "$name: message" true
  else check "$name: message '$expect' (got '$(head -c 300 "$work/err$n")')" false; fi
  check "$name: no output written" test ! -e "$out/manifest.json"
}

# inputs that are not one regular file
bad "directory as --scenario" "$work: is a directory, not a file" simulate --scenario "$work"
bad "directory as --study" "$work: is a directory, not a file" montecarlo --study "$work"
bad "directory as --tuning" "$work: is a directory, not a file" tune --tuning "$work"
bad "device as --config" "/dev/zero: is not a regular file" verify --config /dev/zero
head -c 17000000 /dev/zero | tr '\0' '#' > "$work/huge.yaml"
bad "17 MB file" "huge.yaml: file size = 17000000 bytes violates size <= 16777216 (the limit on bytes; set FTQ_MAX_INPUT_BYTES to raise it)" simulate --scenario "$work/huge.yaml"

# ambiguous YAML
printf 'gains:\n  mu: 1.2\n  nu: 0.7\n  mu: 1.5\n' > "$work/dup.yaml"
bad "duplicate key" "dup.yaml:4: duplicate key 'gains.mu' (first given at line 2)" simulate --scenario "$work/dup.yaml"
printf 'samples: 4\nsamples: 5\n' > "$work/dupstudy.yaml"
bad "duplicate key in a study" "dupstudy.yaml:2: duplicate key 'samples'" montecarlo --study "$work/dupstudy.yaml"
printf 'refine: {enabled: false}\nrefine: {enabled: true}\n' > "$work/duptuning.yaml"
bad "duplicate key in a tuning file" "duptuning.yaml:2: duplicate key 'refine'" tune --tuning "$work/duptuning.yaml"
printf 'name: a\n---\nname: b\n' > "$work/docs.yaml"
bad "second document" "docs.yaml:2: a second YAML document ('---'" simulate --scenario "$work/docs.yaml"
printf 'samples: 3\n---\nsamples: [\n' > "$work/docs2.yaml"
bad "second document with a syntax error" "docs2.yaml:" verify --config "$work/docs2.yaml"
python3 -c "print('a: ' + '[' * 3000)" > "$work/deep.yaml"
bad "nesting depth" "deep.yaml:2: nesting deeper than" simulate --scenario "$work/deep.yaml"
printf 'name: "caf\xe9"\n' > "$work/latin1.yaml"
bad "non-UTF-8 name in a file" "latin1.yaml:1: byte 0xE9 is not UTF-8" simulate --scenario "$work/latin1.yaml"
bad "non-UTF-8 name by --set" "--set name: byte 0xFF is not UTF-8" montecarlo --study "$study" --set "name=$(printf 'x\xff')"

# integer flags
bad "--seed -1 (montecarlo)" "ftquad montecarlo: --seed: seed = -1 violates seed >= 0" montecarlo --study "$study" --seed -1
bad "--seed -1 (verify)" "ftquad verify: --seed: seed = -1 violates seed >= 0" verify --seed -1
bad "--threads -1 (tune)" "ftquad tune: --threads: threads = -1 violates 0 <= threads <= 1024" tune --tuning "$tuning" --threads -1
bad "--threads -1 (verify)" "--threads: threads = -1 violates 0 <= threads <= 1024" verify --threads -1
bad "--samples 0 blames --samples" "ftquad verify: --samples: samples = 0 violates samples >= 1" verify --samples 0
bad "--samples 1.5" "--samples: samples = '1.5' violates samples is a whole number" verify --samples 1.5
bad "--samples with 30 digits" "(the range of a whole number)" verify --samples 999999999999999999999999999999
bad "--replay -1" "--replay: replay = -1 violates replay >= 0" montecarlo --study "$study" --replay -1
bad "--option samples=0 blames --option" "--option samples: samples = 0 violates samples >= 1" verify --option samples=0

# sizes bounded before anything is allocated or simulated
bad "dt 1e-300" "simulation.dt = 1e-300 violates (t_end - t_start)/dt <= 100000000 (the limit on steps per instance; set FTQ_MAX_STEPS to raise it)" simulate --set simulation.dt=1e-300
bad "t_end 1e12" "simulation.t_end = 1e+12 violates (t_end - t_start)/dt <= 100000000" simulate --set simulation.t_end=1e12
bad "t_start 1e17" "simulation.t_start = 1e+17 violates time resolution" simulate --set simulation.t_start=1e17 --set simulation.t_end=1.0000000000000001e17
bad "recorded rows" "simulation.record_interval = 0.001 violates (t_end - t_start)/record_interval + 1 <= 5000000" simulate --set simulation.t_end=10000 --set simulation.record_interval=0.001
bad "samples 1e12" "--samples: samples = 1000000000000 violates samples <= 100000000 (the limit on samples; set FTQ_MAX_SAMPLES to raise it)" verify --samples 1000000000000
printf 'samples: 1000000000000\n' > "$work/bigstudy.yaml"
bad "study samples 1e12" "bigstudy.yaml:1: samples = 1000000000000 violates samples <= 100000000" montecarlo --study "$work/bigstudy.yaml"
# issue 9: one rule and one wording for a value from the study file and from its flag
printf 'samples: 0\n' > "$work/zerostudy.yaml"
bad "study samples 0" "zerostudy.yaml:1: samples = 0 violates samples >= 1" montecarlo --study "$work/zerostudy.yaml"
bad "--samples 0 (montecarlo) blames --samples" "ftquad montecarlo: --samples: samples = 0 violates samples >= 1" montecarlo --study "$study" --samples 0
printf 'settling: {position: -1}\n' > "$work/tolstudy.yaml"
bad "study settling -1" "tolstudy.yaml:1: settling.position = -1 violates settling.position > 0" montecarlo --study "$work/tolstudy.yaml"
bad "samples x steps" "violates samples x steps <= 1e+13" verify --samples 90000000 --set simulation.t_end=1000
printf 'parameters:\n  rho11: {lower: 1, upper: 100}\nscenario_set:\n  plant: {count: 2000000, mass: 0.1}\n' > "$work/plants.yaml"
bad "plant count" "violates instances <= 100000 (the limit on plants; set FTQ_MAX_PLANTS to raise it)" tune --tuning "$work/plants.yaml"
# one bad tuning value, one message: after FILE:LINE: from the file, after the flag from --tuning-set
printf 'parameters:\n  rho11: {lower: 1, upper: 100}\ncost:\n  divergence_penalty: -1\n' > "$work/penalty.yaml"
bad "tuning value from the file" "penalty.yaml:4: cost.divergence_penalty = -1 violates divergence_penalty > 0 (finite)" tune --tuning "$work/penalty.yaml"
bad "tuning value from --tuning-set" "ftquad tune: --tuning-set cost.divergence_penalty: cost.divergence_penalty = -1 violates divergence_penalty > 0 (finite)" tune --tuning "$tuning" --tuning-set cost.divergence_penalty=-1
bad "statistics.epsilon 1e-300" "--option statistics.epsilon: statistics.epsilon = 1e-300 violates 1e-15 <= epsilon < 1" verify --option statistics.epsilon=1e-300
long=(--set simulation.t_end=200000 --set simulation.record_interval=1)
"$ftquad" bound "${long[@]}" > /dev/null 2> "$work/bound.err"
check "steps limit (bound): exit 2" test $? -eq 2
check "steps limit (bound): message" grep -qF -- "--set simulation.t_end: simulation.t_end = 200000 violates (t_end - t_start)/dt <= 100000000" "$work/bound.err"
check "a raised limit is honoured" env FTQ_MAX_STEPS=1e9 "$ftquad" bound "${long[@]}" > /dev/null

# smaller items
bad "subcommand typo" "ftquad: unknown command 'simulat' (commands: bound, montecarlo, simulate, tune, verify)" simulat
printf 'sampling: {attitude: 1.6}\n' > "$work/att.yaml"
bad "sampling.attitude has a line" "att.yaml:1: sampling.attitude = 1.6" verify --config "$work/att.yaml"
printf 'parameters:\n  rho11: {lower: 1, upper: 100}\nrefine:\n  enabled: true\n  sample_interval_s: 0.0015\n' > "$work/refine.yaml"
bad "refine.sample_interval_s has a line and its own key" "refine.yaml:5: refine.sample_interval_s = 0.0015 violates sample_interval_s is a whole multiple of the scenario's simulation.dt = 0.001" tune --tuning "$work/refine.yaml"
check "no 'simulation.record_interval' blamed for it" test -z "$(grep record_interval "$work/err$n")"

finish
