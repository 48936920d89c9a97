#!/usr/bin/env bash
# The grid commands under MPI (issue 18 part 4): stability-map (with --boundaries), orbit-diagram (one sweep and chains) and
# robustness --along from 2 ranks give the files of one process with 1 and with 2 threads, byte for byte
# but for the provenance (which records ranks x threads), also when a stopped run is resumed.
# Usage: mpi_grids_test.sh MPIRUN STRIDEMAP_BINARY DATA_DIR
set -u
mpirun="$1"; bin="$2"; data="$3"
source "$(dirname "$0")/cli_lib.sh"
mpi=("$mpirun" --allow-run-as-root --oversubscribe -n 2)
cfg="$data/compass_gait.yaml"
computed_by() {  # FILE RANKS THREADS: the JSON's provenance says who computed it
  /usr/bin/python3 -c "import json,sys; p=json.load(open(sys.argv[1]))['provenance']['computed_by']; \
sys.exit(0 if (p['ranks'],p['threads'])==(int(sys.argv[2]),int(sys.argv[3])) else 1)" "$@"
}
# (same_results: CSV lines equal but the leading "# " provenance lines; JSON equal but "provenance")
# NAME ARGS...: the command run as 1 rank x 1 thread, 1 x 2 and 2 x 1 into $tmp/NAME_{1x1,1x2,2x1}
three_ways() {
  local name=$1; shift
  "$bin" "$@" --threads 1 --out "$tmp/${name}_1x1" >/dev/null 2>&1 && ok || bad "$name, 1 x 1"
  "$bin" "$@" --threads 2 --out "$tmp/${name}_1x2" >/dev/null 2>&1 && ok || bad "$name, 1 x 2"
  "${mpi[@]}" "$bin" "$@" --threads 1 --out "$tmp/${name}_2x1" >"$tmp/out" 2>&1 && ok \
    || bad "$name, 2 ranks: $(head -c 400 "$tmp/out")"
}
same_three() {  # NAME FILE...
  local name=$1; shift
  for f in "$@"; do
    for run in 1x2 2x1; do
      same_results "$tmp/${name}_1x1/$f" "$tmp/${name}_$run/$f" && ok || bad "$name: $f differs between 1x1 and $run"
    done
  done
}

sm=(stability-map "$cfg" --x ground.slope:0.06:0.09:4 --y model.hip_mass:9:11:3 --boundaries)
three_ways map "${sm[@]}"
same_three map stability_map.csv stability_map.json boundaries.csv boundaries.json
computed_by "$tmp/map_2x1/stability_map.json" 2 1 && computed_by "$tmp/map_1x2/stability_map.json" 1 2 && ok \
  || bad "stability_map.json does not record ranks x threads"

# the orbit diagram as one sweep (rank 0 computes it) and cut into 3 chains shared by threads and ranks
od=(orbit-diagram "$cfg" --param ground.slope --from 0.06 --to 0.09 --n 6 --transient 100 --record 16)
"$bin" "${od[@]}" --out "$tmp/orbit_1x1" >/dev/null 2>&1 && ok || bad "orbit-diagram, 1 process"
"${mpi[@]}" "$bin" "${od[@]}" --out "$tmp/orbit_2x1" >"$tmp/out" 2>&1 && ok || bad "orbit-diagram, 2 ranks: $(head -c 400 "$tmp/out")"
for f in orbit.csv orbit.json; do
  same_results "$tmp/orbit_1x1/$f" "$tmp/orbit_2x1/$f" && ok || bad "orbit-diagram: $f differs from 2 ranks"
done
computed_by "$tmp/orbit_2x1/orbit.json" 2 1 && ok || bad "orbit.json does not record the ranks"
three_ways chains "${od[@]}" --chains 3
same_three chains orbit.csv orbit.json
computed_by "$tmp/chains_2x1/orbit.json" 2 1 && computed_by "$tmp/chains_1x2/orbit.json" 1 2 && ok \
  || bad "orbit.json with chains does not record ranks x threads"
# stopped by its budget under 2 ranks, each rank keeps the journal of its chains' columns; the rerun
# resumes them and ends with the uninterrupted files. Budget 600 maps a rank: rank 0 (chains 0 and 2)
# journals its first column after 116 and stops in chain 2 (at 623); rank 1 (chain 1: a ramp of 275,
# then 2 x 116) is done by 507, unless rank 0 runs 1.5x faster and ends both first: only rank 0's
# journal is required.
"${mpi[@]}" "$bin" "${od[@]}" --chains 3 --threads 1 --out "$tmp/oc" --set budget.map_evaluations=600 >/dev/null 2>&1 \
  && bad "2-rank orbit diagram with a small budget did not stop" || ok
[ -s "$tmp/oc/.journal-orbit.jsonl.rank0of2" ] && [ ! -e "$tmp/oc/orbit.csv" ] && ok \
  || bad "budget-stopped orbit diagram kept no journal of rank 0"
"${mpi[@]}" "$bin" "${od[@]}" --chains 3 --threads 1 --out "$tmp/oc" >/dev/null 2>"$tmp/err" && grep -q "resumed" "$tmp/err" \
  && ok || bad "2-rank orbit rerun did not resume: $(head -c 300 "$tmp/err")"
same_results "$tmp/chains_1x1/orbit.csv" "$tmp/oc/orbit.csv" && ok || bad "resumed 2-rank orbit diagram differs"
ls -a "$tmp/oc" | grep -q journal && bad "the journals are left after the results were written" || ok

al=(robustness "$cfg" --measure push_limit --set "robustness.phases=[0.4]" --along ground.slope=0.04:0.06:3)
three_ways along "${al[@]}"
same_three along push_limit_along.csv push_limit_along.json
computed_by "$tmp/along_2x1/push_limit_along.json" 2 1 && ok || bad "push_limit_along.json does not record ranks x threads"

# resumed under MPI: a map stopped by its compute budget keeps rank 0's journal of the finished rows;
# the rerun (2 ranks) reads them back and ends with the files of the uninterrupted run
sm5=(stability-map "$cfg" --x ground.slope:0.03:0.09:5 --y model.hip_mass:6:14:5 --threads 1)
"$bin" "${sm5[@]}" --out "$tmp/r1" >/dev/null 2>&1 && ok || bad "5 x 5 map, 1 process"
"${mpi[@]}" "$bin" "${sm5[@]}" --out "$tmp/r2" --set budget.map_evaluations=300 >/dev/null 2>&1 \
  && bad "2 ranks with a tiny budget did not stop" || ok
[ -s "$tmp/r2/.journal-stability-map.jsonl" ] && [ ! -e "$tmp/r2/stability_map.csv" ] && ok \
  || bad "budget-stopped map under MPI kept no journal"
"${mpi[@]}" "$bin" "${sm5[@]}" --out "$tmp/r2" >/dev/null 2>"$tmp/err" && grep -q "resumed" "$tmp/err" && ok \
  || bad "2-rank rerun did not resume: $(head -c 300 "$tmp/err")"
same_results "$tmp/r1/stability_map.csv" "$tmp/r2/stability_map.csv" && ok || bad "resumed 2-rank map differs"
# another run's journal in the folder: rank 0 refuses it and every rank ends (exit 2), none waits
mkdir -p "$tmp/other" && printf '{"fingerprint":"x"}\n' >"$tmp/other/.journal-stability-map.jsonl"
expect_code 2 "2 ranks, another run's journal" timeout 60 "${mpi[@]}" "$bin" "${sm5[@]}" --out "$tmp/other"
finish
