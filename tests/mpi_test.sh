#!/usr/bin/env bash
# `stridemap robustness` under MPI: 2 ranks give the files of one process, bit for bit, also when
# resumed. Usage: mpi_test.sh MPIRUN STRIDEMAP_BINARY DATA_DIR
set -u
mpirun="$1"; bin="$2"; data="$3"
source "$(dirname "$0")/cli_lib.sh"
mpi=("$mpirun" --allow-run-as-root --oversubscribe -n 2)
for m in survival push_limit mfpt; do
  case $m in
    survival) args=(--set disturbance.terrain.height_sd=0.002 --set robustness.samples=9 --set robustness.steps=10) ;;
    push_limit) args=(--set "robustness.phases=[0.3,0.6]") ;;
    mfpt) args=(--set disturbance.terrain.height_sd=0.005 --set robustness.mfpt.spacing=0.7
                --set robustness.mfpt.min_nodes=0 --set robustness.mfpt.refine_rounds=2
                --set robustness.mfpt.terrain_nodes=5 --set robustness.mfpt.samples=20) ;;
  esac
  "$bin" robustness "$data/compass_gait.yaml" --measure $m --threads 1 --out "$tmp/one" "${args[@]}" >/dev/null 2>&1 \
    && ok || bad "$m, one process"
  "${mpi[@]}" "$bin" robustness "$data/compass_gait.yaml" --measure $m --threads 1 --out "$tmp/two" "${args[@]}" \
    >"$tmp/out" 2>&1 && ok || bad "$m, 2 ranks: $(head -c 400 "$tmp/out")"
  for f in $m.csv $m.json; do same_results "$tmp/one/$f" "$tmp/two/$f" && ok || bad "$f differs between 1 process and 2 ranks"; done
done
# along a continued branch and side by side: the same tables from 2 ranks
for mode in along compare; do
  case $mode in
    along) extra=(--measure push_limit --set "robustness.phases=[0.4]" --along ground.slope=0.04:0.06:2) ;;
    compare) extra=(--measure survival --set disturbance.terrain.height_sd=0.002 --set robustness.samples=5
                    --compare "$data/simplest_walker.yaml") ;;
  esac
  "$bin" robustness "$data/compass_gait.yaml" --threads 1 --out "$tmp/one_$mode" "${extra[@]}" >/dev/null 2>&1 \
    && ok || bad "$mode, one process"
  "${mpi[@]}" "$bin" robustness "$data/compass_gait.yaml" --threads 1 --out "$tmp/two_$mode" "${extra[@]}" \
    >"$tmp/out" 2>&1 && ok || bad "$mode, 2 ranks: $(head -c 400 "$tmp/out")"
  m=${extra[1]}
  for f in ${m}_$mode.csv ${m}_$mode.json; do
    same_results "$tmp/one_$mode/$f" "$tmp/two_$mode/$f" && ok || bad "$f differs between 1 process and 2 ranks"
  done
done
# each rank journals to its own file; a rerun resumes from them and computes nothing
ls "$tmp/two"/survival.survival.journal.rank0of2 "$tmp/two"/survival.survival.journal.rank1of2 >/dev/null 2>&1 && ok \
  || bad "no per-rank journals"
"${mpi[@]}" "$bin" robustness "$data/compass_gait.yaml" --measure survival --threads 1 --out "$tmp/two" \
  --set disturbance.terrain.height_sd=0.002 --set robustness.samples=9 --set robustness.steps=10 >/dev/null 2>"$tmp/err" \
  && grep -q " 0 samples computed" "$tmp/err" && ok || bad "rerun under MPI did not resume: $(cat "$tmp/err")"
same_results "$tmp/one/survival.csv" "$tmp/two/survival.csv" && ok || bad "resumed CSV differs"

# a folder another run holds (its lock taken here by flock(1)): every rank ends at once with rank 0's
# message and exit 2, none is left waiting for it
mkdir -p "$tmp/held"; exec 9>"$tmp/held/.stridemap.lock"; flock -n 9 || bad "could not take the test lock"
expect_code 2 "2 ranks into a locked folder" timeout 60 "${mpi[@]}" "$bin" robustness "$data/compass_gait.yaml" \
  --measure survival --threads 1 --out "$tmp/held" --set robustness.samples=9 --set robustness.steps=10
expect_err "another stridemap run is writing" "locked folder under MPI names the cause"
# a failure of one rank mid-run (its own journal is held): the message, and no rank waits for it
exec 9>&-
mkdir -p "$tmp/rank1"; exec 8>"$tmp/rank1/survival.survival.journal.rank1of2"; flock -n 8 || bad "could not lock rank 1's journal"
expect_code 2 "rank 1's journal held" timeout 60 "${mpi[@]}" "$bin" robustness "$data/compass_gait.yaml" \
  --measure survival --threads 1 --out "$tmp/rank1" --set disturbance.terrain.height_sd=0.002 \
  --set robustness.samples=9 --set robustness.steps=10
expect_err "another run is writing" "rank 1's refusal is printed"
exec 8>&-
finish
