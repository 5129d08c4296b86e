# Sourced by the *_cli_test.sh scripts: check NAME COMMAND..., json FILE EXPR, and the summary.
py=/usr/bin/python3
pass=0 fail=0
check() {  # check NAME CONDITION-COMMAND...
  local name=$1; shift
  if "$@"; then pass=$((pass + 1)); echo "ok   $name"; else fail=$((fail + 1)); echo "FAIL $name"; fi
}
json() { $py -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$1" "$2"; }
finish() {
  echo "$pass passed, $fail failed"
  test $fail -eq 0
}
