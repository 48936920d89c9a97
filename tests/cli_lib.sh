# Shared by the command-line tests (sourced): a temporary directory removed on exit, pass/fail
# counters, and checks of exit code and stderr. `finish` prints the tally and sets the exit status.
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=0; passes=0
ok() { passes=$((passes+1)); }
bad() { echo "FAIL: $*"; fails=$((fails+1)); }
expect_code() {  # expected_code description command...
  local want="$1" what="$2"; shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"; local got=$?
  if [ "$got" = "$want" ]; then ok; else bad "$what: exit $got, wanted $want; stderr: $(head -c 300 "$tmp/err")"; fi
}
expect_err() {  # substring description
  if grep -q -- "$1" "$tmp/err"; then ok; else bad "$2: stderr lacks '$1': $(head -c 300 "$tmp/err")"; fi
}
same_results() {  # FILE1 FILE2: the same results, provenance aside (it names the run: date, --set overrides)
  /usr/bin/python3 - "$1" "$2" <<'PY'
import json, sys
def results(path):
    text = open(path).read()
    if path.endswith(".json"):
        j = json.loads(text)
        if isinstance(j, dict):
            j.pop("provenance", None)
        return j
    return [l for l in text.splitlines() if not l.startswith("# ")]
sys.exit(0 if results(sys.argv[1]) == results(sys.argv[2]) else 1)
PY
}
finish() {
  echo "$passes passed, $fails failed"
  [ "$fails" = 0 ]
}
