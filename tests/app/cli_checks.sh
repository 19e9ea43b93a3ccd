# Checks for command-line tests, sourced by them: each counts a pass or prints what failed.
# Needs $work (a scratch folder); `summary` ends the test with its counts.
passed=0
failed=0

check() {  # check <label> <command...>: the command must succeed
  local label=$1; shift
  if "$@" >"$work/out" 2>"$work/err"; then passed=$((passed + 1)); else
    failed=$((failed + 1)); echo "FAIL: $label"; cat "$work/out" "$work/err"; fi
}
fails() {  # fails <label> <expected stderr text> <command...>: must fail and say so
  local label=$1 expected=$2; shift 2
  if "$@" >"$work/out" 2>"$work/err"; then
    failed=$((failed + 1)); echo "FAIL: $label (exit 0)"; return; fi
  if grep -qF -- "$expected" "$work/err"; then passed=$((passed + 1)); else
    failed=$((failed + 1)); echo "FAIL: $label: stderr lacks '$expected'"; cat "$work/err"; fi
}
says() {  # says <label> <text>: the last command's stdout holds the text
  if grep -qF -- "$2" "$work/out"; then passed=$((passed + 1)); else
    failed=$((failed + 1)); echo "FAIL: $1: stdout lacks '$2'"; cat "$work/out"; fi
}

summary() {
  echo "$passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}
