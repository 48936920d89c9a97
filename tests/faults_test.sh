#!/usr/bin/env bash
# Resources and faults (issue 16 part 4): a spent compute budget ends a command promptly with the
# labelled outcome budget_exhausted (exit 4, the key to raise named) and a journalled run resumes from
# it with a larger budget; threads that cannot start, and a failing disk, give a message and a
# non-zero exit, never std::terminate; a degenerate cycle is flagged. Refused threads, memory or disk
# are the outcome `resources`, exit 5. Usage: faults_test.sh BINARY DATA_DIR [sanitized]
# (a sanitized build reserves terabytes of address space: the address-space limit case is skipped there)
set -u
bin="$1"; data="$2"; sanitized="${3:-}"
source "$(dirname "$0")/cli_lib.sh"

# a budget of 5 map evaluations: analyze and continue stop at once and say which key to raise
start=$(date +%s)
expect_code 4 "analyze, tiny evaluation budget" "$bin" analyze "$data/controlled_spline.yaml" --set budget.map_evaluations=5
expect_err "budget_exhausted" "analyze budget outcome"; expect_err "budget.map_evaluations" "analyze budget key"
expect_code 4 "continue, tiny evaluation budget" "$bin" continue "$data/compass_gait.yaml" --param ground.slope --to 0.07 \
  --set budget.map_evaluations=30 --out "$tmp/cb"
expect_err "budget_exhausted" "continue budget outcome"
expect_code 4 "analyze, tiny wall time" "$bin" analyze "$data/controlled_spline.yaml" --set budget.wall_time=0.001
expect_err "budget.wall_time" "wall-time budget key"
[ $(( $(date +%s) - start )) -lt 30 ] && ok || bad "budget not reached promptly"

# a stability map stopped by its budget keeps its journal; the rerun with the default budget resumes
# (the budget is not in the fingerprint) and matches an uninterrupted run
sm() { "$bin" stability-map "$data/compass_gait.yaml" --x ground.slope:0.03:0.09:5 --y model.hip_mass:6:14:5 --threads 1 "$@"; }
sm --out "$tmp/s1" >/dev/null
expect_code 4 "stability-map, budget" sm --out "$tmp/s2" --set budget.map_evaluations=300
[ -s "$tmp/s2/.journal-stability-map.jsonl" ] && [ ! -e "$tmp/s2/stability_map.csv" ] && ok || bad "budget-stopped map kept no journal"
expect_code 0 "stability-map resumed" sm --out "$tmp/s2"
same_results "$tmp/s1/stability_map.csv" "$tmp/s2/stability_map.csv" && ok || bad "resumed stability map differs"

# a write error mid-run (file-size limit): the command says what failed, the journal keeps what was
# done and a rerun without the limit resumes to the uninterrupted result
expect_code 5 "stability-map under ulimit -f" bash -c "ulimit -f 2; trap '' XFSZ; '$bin' stability-map '$data/compass_gait.yaml' --x ground.slope:0.03:0.09:5 --y model.hip_mass:6:14:5 --threads 1 --out '$tmp/f'"
expect_err "resources: cannot write the journal" "write error names the journal"
expect_err "File too large" "write error gives the system's reason"
expect_code 0 "stability-map resumed after a write error" sm --out "$tmp/f"
same_results "$tmp/s1/stability_map.csv" "$tmp/f/stability_map.csv" && ok || bad "stability map resumed after a write error differs"

# a robustness sweep on a disk that fills up (a 12 KiB tmpfs in a private mount namespace): the
# message names the journal, the reason and what is kept; with the disk enlarged a rerun resumes to
# the uninterrupted result
rs=(robustness "$data/compass_gait.yaml" --measure survival --threads 2 --set disturbance.terrain.height_sd=0.002
    --set robustness.samples=300 --set robustness.steps=10)
"$bin" "${rs[@]}" --out "$tmp/r1" >/dev/null 2>&1 && ok || bad "survival sweep, uninterrupted"
cat >"$tmp/diskfull.sh" <<'SH'
bin=$1; d=$2; shift 2
mount -t tmpfs -o size=12k tmpfs "$d" || exit 90
"$bin" "$@" --out "$d/r" >/dev/null 2>"$d.err1"; echo $? >"$d.code1"
grep -c '' "$d/r/survival.survival.journal" >"$d.lines"
mount -o remount,size=16m tmpfs "$d"
"$bin" "$@" --out "$d/r" >/dev/null 2>"$d.err2"; echo $? >"$d.code2"
cp "$d/r/survival.csv" "$d.csv" 2>/dev/null
umount "$d"
SH
mkdir -p "$tmp/tfs"
if unshare -m bash "$tmp/diskfull.sh" "$bin" "$tmp/tfs" "${rs[@]}" 2>/dev/null && [ -s "$tmp/tfs.code1" ]; then
  [ "$(cat "$tmp/tfs.code1")" = 5 ] && ok || bad "disk full: exit $(cat "$tmp/tfs.code1"), wanted 5"
  grep -q "resources: cannot write the journal .*No space left on device; the [0-9]* of 300 items finished are kept" \
    "$tmp/tfs.err1" && ok || bad "disk full message: $(head -c 300 "$tmp/tfs.err1")"
  [ "$(cat "$tmp/tfs.lines")" -gt 10 ] && ok || bad "disk full: the journal kept $(cat "$tmp/tfs.lines") lines"
  [ "$(cat "$tmp/tfs.code2")" = 0 ] && grep -q "resumed from the journal" "$tmp/tfs.err2" && ok \
    || bad "rerun after the disk was enlarged: $(head -c 300 "$tmp/tfs.err2")"
  same_results "$tmp/r1/survival.csv" "$tmp/tfs.csv" && ok || bad "survival resumed after a full disk differs"
else
  echo "note: no private tmpfs here (unshare -m, mount): the full-disk case ran as a file-size limit only"
fi

# threads the system refuses (a 1 GiB stack per thread in a 3 GiB address space): a labelled message
# naming --threads, exit 5, not std::terminate
if [ -z "$sanitized" ]; then
  expect_code 5 "threads refused" bash -c "ulimit -s 1048576; ulimit -v 3145728; '$bin' stability-map \
    '$data/compass_gait.yaml' --x ground.slope:0.03:0.09:40 --y model.hip_mass:6:14:2 --threads 40 --out '$tmp/t'"
  expect_err "resources: cannot start worker thread" "refused thread message"; expect_err "(--threads)" "refused thread names the option"
fi

# a sweep that cannot fit the budget is refused before it starts, promptly and naming the key
start=$(date +%s)
expect_code 4 "basin of 1e8 cells" "$bin" robustness "$data/compass_gait.yaml" --measure basin \
  --set robustness.basin.cells=10000 --out "$tmp/b"
expect_err "100000000 samples" "basin refusal counts the samples"; expect_err "budget.map_evaluations" "basin refusal names the key"
[ $(( $(date +%s) - start )) -lt 20 ] && ok || bad "basin refusal not prompt"
[ ! -e "$tmp/b/basin.csv" ] && ok || bad "refused basin wrote a table"

# a branch stopped by the budget keeps its points (branch.json, ended budget_exhausted); the rerun
# with the default budget resumes and gives the uninterrupted branch
cg=(continue "$data/compass_gait.yaml" --param ground.slope --to 0.09 --switch-pd)
"$bin" "${cg[@]}" --out "$tmp/c1" >/dev/null 2>&1 && ok || bad "continue, uninterrupted"
expect_code 4 "continue, budget spent mid-branch" "$bin" "${cg[@]}" --out "$tmp/c2" --set budget.map_evaluations=200
expect_err "a rerun with a larger budget resumes" "spent branch says it resumes"
cat "$tmp/c2"/branch*.json | grep -q '"end":"budget_exhausted"' && ok || bad "spent branch not kept as budget_exhausted"
expect_code 0 "continue resumed after the budget" "$bin" "${cg[@]}" --out "$tmp/c2"
grep -q "(resumed)" "$tmp/out" && ok || bad "continue did not say it resumed"
for f in branch.csv branch_period2.csv bifurcations.json; do
  same_results "$tmp/c1/$f" "$tmp/c2/$f" && ok || bad "$f after a budget stop and resume differs from the uninterrupted run"
done

# degenerate models: a nanometre compass-gait leg is out of bounds; a passive walker on level ground
# converging to a vanishing step is flagged as not a gait
expect_code 2 "compass gait with b = 1e-9" "$bin" analyze "$data/compass_gait.yaml" --set model.a=0 --set model.b=1e-9
expect_err "model.b" "tiny leg names the key"
finish
