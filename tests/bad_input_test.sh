#!/usr/bin/env bash
# Bad command-line input and unsafe outputs (issue 16 parts 2-3): every case of the corpus exits 2,
# its message names the option or cause, and nothing is written into its --out. Then: no user text
# reaches a shell, --json stdout stays one document under --plot, a symlink at the old temporary
# path is not followed, --markdown never replaces the config, and a second run into a locked --out
# is refused for every resumable command. Usage: bad_input_test.sh STRIDEMAP_BINARY DATA_DIR
set -u
bin=$(realpath "$1"); data=$(realpath "$2")  # absolute: one case runs in another folder
source "$(dirname "$0")/cli_lib.sh"
cfg="$data/compass_gait.yaml"

# bad CASE_NAME MESSAGE_SUBSTRING ARGS... : runs "$bin" ARGS --out $tmp/CASE_NAME; exit 2, message, no folder
cases=0
bad_case() {
  local name="$1" msg="$2"; shift 2
  cases=$((cases+1))
  expect_code 2 "$name" "$bin" "$@" --out "$tmp/$name"
  expect_err "$msg" "$name"
  [ ! -e "$tmp/$name" ] && ok || bad "$name: wrote $tmp/$name"
}
# the same for commands without --out (model, impact)
bad_case_no_out() {
  local name="$1" msg="$2"; shift 2
  cases=$((cases+1))
  expect_code 2 "$name" "$bin" "$@"
  expect_err "$msg" "$name"
}

sm=(stability-map "$cfg" --y model.hip_mass:9:11:2)
bad_case x_trailing_text "--x" "${sm[@]}" --x ground.slope:0.04xyz:0.05:2
bad_case x_fractional_n "N '2.5'" "${sm[@]}" --x ground.slope:0.04:0.05:2.5
bad_case x_zero_n "N '0'" "${sm[@]}" --x ground.slope:0.04:0.05:0
bad_case x_too_many "N '10001'" "${sm[@]}" --x ground.slope:0.04:0.05:10001
bad_case x_nan "FROM 'nan'" "${sm[@]}" --x ground.slope:nan:0.05:2
bad_case x_inf "TO 'inf'" "${sm[@]}" --x ground.slope:0.04:inf:2
bad_case x_fields "expected KEY:FROM:TO:N" "${sm[@]}" --x ground.slope:0.04:0.05
bad_case y_same_key "also the key of --x" stability-map "$cfg" --x model.hip_mass:8:10:2 --y model.hip_mass:9:11:2
bad_case map_threads_negative "--threads" "${sm[@]}" --x ground.slope:0.04:0.05:2 --threads -1
bad_case map_threads_huge "--threads" "${sm[@]}" --x ground.slope:0.04:0.05:2 --threads 100000
bad_case map_threads_text "--threads" "${sm[@]}" --x ground.slope:0.04:0.05:2 --threads 2x

bad_case steps_negative "--steps" simulate "$cfg" --steps -1
bad_case steps_zero "--steps" simulate "$cfg" --steps 0
bad_case steps_fraction "--steps" simulate "$cfg" --steps 2.5
bad_case steps_huge "--steps" simulate "$cfg" --steps 20000000

bad_case_no_out q_huge "--q" model "$cfg" --q 1e308,0 --qd 0,0
bad_case_no_out qd_inf "--qd" model "$cfg" --q 0.1,0.2 --qd inf,0
bad_case_no_out q_text "--q" model "$cfg" --q 0.1x,0.2 --qd 0,0
bad_case_no_out q_trailing_comma "--q" impact "$cfg" --q 0.1,0.2, --qd 0,0
bad_case_no_out qd_huge "--qd" impact "$cfg" --q 0.1,0.2 --qd 0,1e9

od=(orbit-diagram "$cfg" --param ground.slope --from 0.06 --to 0.07)
bad_case n_zero "--n" "${od[@]}" --n 0
bad_case n_fraction "--n" "${od[@]}" --n 1.5
bad_case transient_negative "--transient" "${od[@]}" --transient -1
bad_case record_zero "--record" "${od[@]}" --record 0
bad_case from_nan "--from" orbit-diagram "$cfg" --param ground.slope --from nan --to 0.07
bad_case to_text "--to" orbit-diagram "$cfg" --param ground.slope --from 0.06 --to 0.07abc
bad_case chains_zero "--chains" "${od[@]}" --chains 0
bad_case chains_above_n "--chains" "${od[@]}" --n 4 --chains 5
bad_case od_threads "--threads" "${od[@]}" --threads -2
bad_case od_range "ground.slope" orbit-diagram "$cfg" --param ground.slope --from 0.06 --to 100

ct=(continue "$cfg" --param ground.slope --to 0.07)
bad_case max_points_zero "--max-points" "${ct[@]}" --max-points 0
bad_case step_zero "--step" "${ct[@]}" --step 0
bad_case step_inf "--step" "${ct[@]}" --step inf
bad_case continue_from_inf "--from" "${ct[@]}" --from inf

rb=(robustness "$cfg" --measure survival --set disturbance.push.magnitude=1 --set robustness.steps=10)
bad_case robustness_threads "--threads" "${rb[@]}" --threads -1
bad_case robustness_along "--along" "${rb[@]}" --along ground.slope=0.05:0.06x:2

# an --out that cannot be created: exit 2 (bad input, not 3), the folder and the OS reason named
# the commands with --out (word-split: $cfg has no spaces in the test tree)
with_out=("simulate $cfg --steps 2" "stability-map $cfg --x ground.slope:0.04:0.05:2 --y model.hip_mass:9:11:2"
          "orbit-diagram $cfg --param ground.slope --from 0.06 --to 0.07 --n 2"
          "continue $cfg --param ground.slope --to 0.07" "robustness $cfg --measure survival --set robustness.steps=2")
touch "$tmp/a_file"
for cmd in "${with_out[@]}"; do
  cases=$((cases+1))
  expect_code 2 "unwritable --out: ${cmd%% *}" "$bin" $cmd --out "$tmp/a_file/sub"
  expect_err "Not a directory" "unwritable --out: ${cmd%% *} names the reason"
  expect_err "a_file" "unwritable --out: ${cmd%% *} names the folder"
done

# --markdown onto the config (by another path too) is refused before the analysis; the config is unchanged
cp "$cfg" "$tmp/in.yaml"; ln -s "$tmp/in.yaml" "$tmp/in_link.yaml"; sum=$(cksum < "$tmp/in.yaml")
for target in "$tmp/in.yaml" "$tmp/in_link.yaml" "$tmp/../$(basename "$tmp")/in.yaml"; do
  cases=$((cases+1))
  expect_code 2 "--markdown onto the config ($target)" "$bin" analyze "$tmp/in.yaml" --markdown "$target"
  expect_err "input config" "--markdown onto the config names the cause"
done
[ "$(cksum < "$tmp/in.yaml")" = "$sum" ] && ok || bad "--markdown changed the config"
echo "corpus: $cases bad-input cases"

# no shell: a quote in --out does not end the plot script's argument
mkdir -p "$tmp/inj" && (cd "$tmp/inj" && "$bin" stability-map "$cfg" --x ground.slope:0.04:0.05:2 \
  --y model.hip_mass:9:11:2 --plot --out "x';touch INJECTED;'" >/dev/null 2>&1)
[ ! -e "$tmp/inj/INJECTED" ] && ok || bad "shell injection through --out created INJECTED"
[ -e "$tmp/inj/x';touch INJECTED;'/stability_map.csv" ] && ok || bad "the quoted --out was not written"
# with --json the plot script's output stays off stdout: stdout is one JSON document
"$bin" stability-map "$cfg" --x ground.slope:0.04:0.05:2 --y model.hip_mass:9:11:2 --plot --json \
  --out "$tmp/plotjson" >"$tmp/plot.json" 2>/dev/null
/usr/bin/python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$tmp/plot.json" && ok || bad "--plot --json: stdout is not one JSON document"

# a symlink planted at the old temporary path (DIR/NAME.tmp) is not followed
mkdir -p "$tmp/sym"; ln -s "$tmp/victim" "$tmp/sym/steps.csv.tmp"; ln -s "$tmp/victim" "$tmp/sym/summary.json.tmp"
expect_code 0 "simulate beside planted symlinks" "$bin" simulate "$cfg" --steps 2 --out "$tmp/sym"
[ ! -e "$tmp/victim" ] && ok || bad "a symlink at a temporary path was followed"
[ -s "$tmp/sym/steps.csv" ] && [ ! -L "$tmp/sym/steps.csv" ] && ok || bad "simulate did not write steps.csv"
ls "$tmp/sym"/.stridemap-* >/dev/null 2>&1 && bad "temporary files left behind" || ok

# a locked --out: every resumable command (and simulate) refuses it, naming the folder, and writes nothing there
mkdir -p "$tmp/locked"; flock "$tmp/locked/.stridemap.lock" sleep 30 & holder=$!
for _ in $(seq 50); do flock -n "$tmp/locked/.stridemap.lock" true 2>/dev/null || break; sleep 0.1; done
for cmd in "${with_out[@]}"; do
  expect_code 2 "locked --out: ${cmd%% *}" "$bin" $cmd --out "$tmp/locked"
  expect_err "another stridemap run is writing $tmp/locked" "locked --out: ${cmd%% *} message"
done
[ -z "$(ls "$tmp/locked")" ] && ok || bad "a refused run wrote into the locked folder: $(ls "$tmp/locked")"
kill "$holder" 2>/dev/null; wait "$holder" 2>/dev/null

# two real stability maps into one folder: the second is refused while the first runs, the first's map is right
smap=(stability-map "$cfg" --x ground.slope:0.03:0.09:5 --y model.hip_mass:6:14:5)
"$bin" "${smap[@]}" --out "$tmp/ref" >/dev/null 2>&1
"$bin" "${smap[@]}" --out "$tmp/two" >/dev/null 2>&1 & first=$!
for _ in $(seq 100); do [ -e "$tmp/two/.stridemap.lock" ] && break; sleep 0.02; done
"$bin" "${smap[@]}" --out "$tmp/two" >/dev/null 2>"$tmp/second_err"; second=$?
if kill -0 "$first" 2>/dev/null || [ "$second" != 0 ]; then
  [ "$second" = 2 ] && grep -q "another stridemap run is writing" "$tmp/second_err" && ok || bad "second concurrent run: exit $second: $(cat "$tmp/second_err")"
else
  echo "note: the first stability map finished before the second started"
fi
wait "$first" && ok || bad "the first of two concurrent runs failed"
same_results "$tmp/ref/stability_map.csv" "$tmp/two/stability_map.csv" && ok || bad "the first run's map differs from a lone run's"
"$bin" "${smap[@]}" --out "$tmp/two" >/dev/null 2>&1 && ok || bad "a run after the lock was released"

finish
