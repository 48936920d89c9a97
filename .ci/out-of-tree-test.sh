#!/usr/bin/env bash
# The out-of-tree walker (issue 17 part 4, docs/own_walker.md): install the already-built project into
# a temporary prefix (no rebuild), configure and build examples/own_walker against it with
# find_package(stridemap), and run `analyze` (a stable gait, exact and finite-difference multipliers
# agreeing), `continue` (the branch's period doubling), `simulate`, `model`, `impact` and `report`
# on its config, each output checked against the physics it must show; robustness and stability-map,
# also under mpirun; then the example's walker library in the Python module
# (examples/own_walker/test_load_walker.py).
# Usage: .ci/out-of-tree-test.sh BUILD_DIR SOURCE_DIR (the ctest out_of_tree_walker; ~70 s, mostly the
# example's one file, which includes the stride map's templates).
set -euo pipefail
build=${1:-build}; src=${2:-.}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$src/examples/own_walker" -B "$tmp/b" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release \
  "${launcher[@]}" >/dev/null
cmake --build "$tmp/b" -j2 >/dev/null
exe="$tmp/b/own_walker"
config="$src/examples/own_walker/own_walker.yaml"
out=$("$exe" analyze "$config" --json)
echo "$out" | /usr/bin/python3 -c "
import json, sys
r = json.load(sys.stdin)
assert r['model'] == 'rod_leg_walker', r['model']
assert r['verdict'] == 'stable', r['verdict']
assert r['converged'] and r['exact_vs_finite_difference'] < 1e-6, r['exact_vs_finite_difference']
print('analyze: rod_leg_walker', r['verdict'], 'spectral radius', r['spectral_radius'],
      'finite differences agree to', r['exact_vs_finite_difference'])
"
# up the slope the branch loses stability by a period doubling (a multiplier through -1)
"$exe" continue "$config" --param ground.slope --to 0.045 --out "$tmp/branch" >"$tmp/continue.txt"
grep -q "branch of period-1 points in ground.slope" "$tmp/continue.txt" &&
  grep -q "period_doubling" "$tmp/continue.txt" || { cat "$tmp/continue.txt"; exit 1; }
test -s "$tmp/branch/branch.csv"
# --plot of the user's program: the scripts of the install it was built against (cli.hpp's run_cli)
"$exe" continue "$config" --param ground.slope --to 0.03 --out "$tmp/branch_plot" --plot >/dev/null
test -s "$tmp/branch_plot/branch.png"
grep -E "stable|period_doubling" "$tmp/continue.txt"
# simulate: 20 steps of the passive gait; on the cycle each step's impact loses what gravity gave over
# the step, kinetic_energy_loss = (2 m + m_h) g L sin(slope) with L its step length, and the energy is
# constant between impacts (the trajectory's energy channel)
"$exe" simulate "$config" --json --out "$tmp/walk" >"$tmp/walk.json"
/usr/bin/python3 - "$tmp/walk.json" "$tmp/walk/trajectory.csv" <<'PY'
import csv, json, math, sys
w = json.load(open(sys.argv[1]))
assert w['model'] == 'rod_leg_walker' and w['outcome'] == 'walking', (w['model'], w['outcome'])
assert w['steps_completed'] == w['steps_requested'] == 20, w['steps_completed']
last = w['steps'][-1]
mass, g, slope = 2 * 5.0 + 10.0, 9.81, 0.02
gained = mass * g * last['step_length'] * math.sin(slope)
assert abs(last['kinetic_energy_loss'] - gained) < 1e-8 * gained, (last['kinetic_energy_loss'], gained)
rows = [{c.split(' [')[0]: v for c, v in r.items()}  # columns named with their units: 'energy [J]'
        for r in csv.DictReader(line for line in open(sys.argv[2]) if not line.startswith('#'))]
drift = 0.0
for k in range(20):
    e = [float(r['energy']) for r in rows if int(float(r['step'])) == k]
    drift = max(drift, max(e) - min(e))
assert len(rows) > 100 and drift < 1e-6, (len(rows), drift)
print('simulate: 20 steps walked; impact loss %.10f J = (2m+m_h) g L sin(slope) %.10f J; energy drift within '
      'steps %.1e J' % (last['kinetic_energy_loss'], gained, drift))
PY
# model: M symmetric positive definite, kinetic energy qd' M qd / 2
"$exe" model "$config" --q=-0.2,0.25 --qd=1.1,-0.3 --json >"$tmp/model.json"
/usr/bin/python3 - "$tmp/model.json" <<'PY'
import json, sys
import numpy as np
j = json.load(open(sys.argv[1]))
M, qd = np.array(j['M']), np.array([1.1, -0.3])
assert j['model'] == 'rod_leg_walker'
assert np.allclose(M, M.T, rtol=0, atol=1e-12) and np.all(np.linalg.eigvalsh(M) > 0), M
ke = 0.5 * qd @ M @ qd
assert abs(j['kinetic_energy'] - ke) < 1e-12 * ke, (j['kinetic_energy'], ke)
print('model: M symmetric positive definite, kinetic energy %.12f = qd\' M qd / 2' % ke)
PY
# impact at the walk's last heel strike (its pre-impact state): angular momentum about the impact
# point kept, kinetic energy lost, the post-impact state the walk's
read -r q qd < <(/usr/bin/python3 -c "
import json, sys
x = json.load(open(sys.argv[1]))['steps'][-1]['x_minus']
print('%.17g,%.17g %.17g,%.17g' % tuple(x))" "$tmp/walk.json")
"$exe" impact "$config" --q="$q" --qd="$qd" --json >"$tmp/impact.json"
/usr/bin/python3 - "$tmp/impact.json" "$tmp/walk.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
L = j['angular_momentum_about_impact_point']
assert j['model'] == 'rod_leg_walker' and j['valid'], j
x_plus = json.load(open(sys.argv[2]))['steps'][-1]['x_plus']
assert max(abs(a - b) for a, b in zip(j['q_plus'] + j['qd_plus'], x_plus)) < 1e-12, (j['q_plus'], x_plus)
assert abs(L['after'] - L['before']) < 1e-12 * abs(L['before']), L
assert j['kinetic_energy_after'] < j['kinetic_energy_before'], j
print('impact: angular momentum about the impact point %.12f -> %.12f, kinetic energy %.6f -> %.6f J'
      % (L['before'], L['after'], j['kinetic_energy_before'], j['kinetic_energy_after']))
PY
# report: one HTML page embedding the walker's analysis and its drawing (hip at l cos(q_stance) above
# the stance foot, the swing toe on the ground at each heel strike)
"$exe" report "$config" --out "$tmp/report" >"$tmp/report.txt"
/usr/bin/python3 - "$tmp/report/report.html" <<'PY'
import json, math, re, sys
html = open(sys.argv[1]).read()
data = json.loads(re.search(r'<script type="application/json" id="stridemap-data">(.*?)</script>', html, re.S).group(1))
assert data['report']['model'] == 'rod_leg_walker' and data['report']['verdict'] == 'stable', data['report']['model']
cyc = data['cycle']
assert cyc['ok'] and cyc['model'] == 'rod_leg_walker' and cyc['dimensions'] == 2, cyc.get('detail')
cols = [c.split(' [')[0] for c in cyc['columns']]
iq, istep = cols.index('q_stance'), cols.index('step')
hip_err = max(abs(h[2] - f[2] - math.cos(r[iq])) for h, f, r in zip(cyc['bodies']['hip'], cyc['bodies']['stance_foot'], cyc['rows']))
ends = [i for i in range(len(cyc['rows']) - 1) if cyc['rows'][i + 1][istep] != cyc['rows'][i][istep]] + [len(cyc['rows']) - 1]
toe_err = max(abs(cyc['bodies']['toe'][i][2]) for i in ends)
assert hip_err < 1e-12 and toe_err < 1e-8, (hip_err, toe_err)
print('report: %d bytes, %d drawn samples over %.4f s; hip height = l cos(q_stance) to %.1e, toe on the ground '
      'at heel strike to %.1e m' % (len(html), len(cyc['t']), cyc['duration'], hip_err, toe_err))
PY
# robustness and stability-map on the user's walker, and under mpirun (the program finds the installed
# MPI module through the RUNPATH stridemapConfig.cmake gives it): the same cells from 2 ranks as from 1
"$exe" robustness "$config" --measure basin --threads 1 --out "$tmp/basin1" >/dev/null
"$exe" stability-map "$config" --x ground.slope:0.01:0.04:4 --y model.rod_mass:2:8:3 --out "$tmp/smap" >/dev/null
test -s "$tmp/basin1/basin.csv" && test -s "$tmp/smap/stability_map.csv"
if command -v mpirun >/dev/null && ls "$tmp/prefix"/lib*/libstridemap_mpi.so >/dev/null 2>&1; then
  mpirun --allow-run-as-root --oversubscribe -n 2 "$exe" robustness "$config" --measure basin --threads 1 \
    --out "$tmp/basin2" >/dev/null
  cmp <(grep -v '^#' "$tmp/basin1/basin.csv") <(grep -v '^#' "$tmp/basin2/basin.csv")
  echo "mpirun -n 2: the user's walker's basin equals the 1-rank run's, byte for byte"
fi
# the walker's library in the Python module (stridemap.load_walker; the module of this build)
if [ -d "$build/python" ] && ls "$build"/python/stridemap*.so >/dev/null 2>&1; then
  PYTHONPATH="$build/python" OWN_WALKER_LIBRARY="$tmp/b/librod_leg_walker.so" OWN_WALKER_CLI="$exe" \
    OWN_WALKER_CONFIG="$config" /usr/bin/python3 -m pytest -q -p no:cacheprovider \
    "$src/examples/own_walker/test_load_walker.py"
else
  echo "python: no stridemap module in $build/python, load_walker not tested"
fi
echo "out-of-tree walker: passed"
