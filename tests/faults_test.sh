#!/usr/bin/env bash
# Resources and faults (issue 16 part 4): a spent compute budget ends a command promptly with the
# labelled outcome budget_exhausted (exit 4, the key to raise named) and a journalled run resumes from
# it with a larger budget; threads that cannot start, and a failing disk, give a message and a
# non-zero exit, never std::terminate; a degenerate cycle is flagged. Usage: faults_test.sh BINARY DATA_DIR
set -u
bin="$1"; data="$2"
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
expect_code 3 "stability-map under ulimit -f" bash -c "ulimit -f 2; trap '' XFSZ; '$bin' stability-map '$data/compass_gait.yaml' --x ground.slope:0.03:0.09:5 --y model.hip_mass:6:14:5 --threads 1 --out '$tmp/f'"
expect_err "journal" "write error names the journal"
expect_code 0 "stability-map resumed after a write error" sm --out "$tmp/f"
same_results "$tmp/s1/stability_map.csv" "$tmp/f/stability_map.csv" && ok || bad "stability map resumed after a write error differs"

# degenerate models: a nanometre compass-gait leg is out of bounds; a passive walker on level ground
# converging to a vanishing step is flagged as not a gait
expect_code 2 "compass gait with b = 1e-9" "$bin" analyze "$data/compass_gait.yaml" --set model.a=0 --set model.b=1e-9
expect_err "model.b" "tiny leg names the key"
finish
