#!/usr/bin/env bash
# `stridemap robustness` as a user meets it: help, JSON keys, bad input (exit 2, key named, nothing
# written), and a run killed with SIGKILL and started again with the same command, which must end
# with the files of an uninterrupted run. Usage: robustness_cli_test.sh STRIDEMAP_BINARY DATA_DIR
set -u
bin="$1"; data="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=0; passes=0
ok() { passes=$((passes+1)); }
bad() { echo "FAIL: $*"; fails=$((fails+1)); }
expect_code() {  # expected_code description command...
  local want="$1" what="$2"; shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"; local got=$?
  if [ "$got" = "$want" ]; then ok; else bad "$what: exit $got, wanted $want; stderr: $(head -c 300 "$tmp/err")"; fi
}
expect_err() { if grep -q -- "$1" "$tmp/err"; then ok; else bad "$2: stderr lacks '$1': $(head -c 300 "$tmp/err")"; fi; }

expect_code 0 "help" "$bin" robustness --help

# JSON of a measure
expect_code 0 "survival --json" "$bin" robustness "$data/compass_gait.yaml" --measure survival --json \
  --set disturbance.push.magnitude=1 --set robustness.steps=10
/usr/bin/python3 - "$tmp/out" <<'PY' && ok || bad "survival JSON keys"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["measure"] == "survival" and d["complete"]
assert {"reference", "survival_fraction", "outcomes"} <= set(d["summary"])
assert d["records"][0]["survived"] is True
PY

# bad input: exit 2, the key named, nothing written
expect_code 2 "unknown measure" "$bin" robustness "$data/compass_gait.yaml" --measure nonsense --out "$tmp/no0"
[ ! -e "$tmp/no0" ] && ok || bad "output written for an unknown measure"
expect_code 2 "lateral push on a planar model" "$bin" robustness "$data/compass_gait.yaml" --measure survival \
  --set disturbance.push.magnitude=1 --set "disturbance.push.direction=[0,1,0]" --out "$tmp/no1"
expect_err "disturbance.push.direction" "lateral push names the key"
[ ! -e "$tmp/no1" ] && ok || bad "output written despite a lateral push on a planar model"
expect_code 2 "unknown basin axis" "$bin" robustness "$data/compass_gait.yaml" --measure basin \
  --set "robustness.basin.axes=[q_stance,q2]" --out "$tmp/no2"
expect_err "robustness.basin.axes" "basin axis names the key"
[ ! -e "$tmp/no2" ] && ok || bad "output written despite a bad basin axis"
expect_code 2 "out of bounds" "$bin" robustness "$data/compass_gait.yaml" --measure survival \
  --set disturbance.terrain.height_sd=-1
expect_err "disturbance.terrain.height_sd" "bounds name the key"
expect_code 2 "controller noise on a passive model" "$bin" robustness "$data/simplest_walker.yaml" --measure survival \
  --set "disturbance.sensor.q_sd=[0.01,0,0]"
expect_err "disturbance.sensor.q_sd" "noise on a passive model names the key"

# SIGKILL in the middle of a run, then the same command again: the files of an uninterrupted run
run=("$bin" robustness "$data/controlled_spline.yaml" --measure survival --threads 2
     --set disturbance.terrain.height_sd=0.002 --set robustness.samples=160 --set robustness.steps=12)
"${run[@]}" --out "$tmp/full" >/dev/null 2>&1 && ok || bad "uninterrupted run"
"${run[@]}" --out "$tmp/killed" >/dev/null 2>&1 &
pid=$!
journal="$tmp/killed/survival.survival.journal"
for _ in $(seq 1 400); do
  [ -f "$journal" ] && [ "$(wc -l < "$journal")" -ge 30 ] && break
  sleep 0.02
done
kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
[ ! -e "$tmp/killed/survival.csv" ] && ok || bad "the killed run wrote its final files (it finished too early to test resume)"
"${run[@]}" --out "$tmp/killed" >/dev/null 2>"$tmp/resume_err" && ok || bad "resumed run"
grep -q "resumed from the journal" "$tmp/resume_err" && ! grep -q " 0 resumed" "$tmp/resume_err" && ok \
  || bad "the rerun did not resume: $(cat "$tmp/resume_err")"
cmp -s "$tmp/full/survival.csv" "$tmp/killed/survival.csv" && ok || bad "CSV after kill and resume differs"
cmp -s "$tmp/full/survival.json" "$tmp/killed/survival.json" && ok || bad "JSON after kill and resume differs"

# figures from the outputs (analysis/plot_robustness.py)
src="$(cd "$data/.." && pwd)"
"$bin" robustness "$data/compass_gait.yaml" --measure push_map --out "$tmp/fig" \
  --set "robustness.push_map.magnitudes=[0,2,4]" --set "robustness.phases=[0.3,0.6]" >/dev/null 2>&1 && ok || bad "push_map"
"$bin" robustness "$data/compass_gait.yaml" --measure basin --out "$tmp/fig" --set robustness.basin.cells=4 \
  --set robustness.steps=8 >/dev/null 2>&1 && ok || bad "basin"
/usr/bin/python3 "$src/analysis/plot_robustness.py" "$tmp/fig" >/dev/null && ok || bad "plot_robustness.py"
for f in push_map.png push_map.svg basin.png; do [ -s "$tmp/fig/$f" ] && ok || bad "missing figure $f"; done

echo "$passes passed, $fails failed"
[ "$fails" = 0 ]
