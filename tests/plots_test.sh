#!/usr/bin/env bash
# Every figure of `--plot` and of the analysis scripts: made from the command line's outputs, non-empty,
# with units on its axes (each script writes FIGURE.labels.json beside FIGURE.png: labels, scales,
# legend entries, plotted points under the legend), and the CSV headers with units. A plot that fails
# is exit 3 with the reason. Usage: plots_test.sh BIN SRC
set -u
bin="$1"; src="$2"; tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
py=/usr/bin/python3
pass=0; fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
run() { "$@" >"$tmp/last.out" 2>"$tmp/last.err" || { bad "exit $?: $*"; cat "$tmp/last.err"; }; }

run "$bin" simulate "$src/data/controlled_spline.yaml" --steps 4 --out "$tmp/sim" --plot --plot-stride 1
run "$bin" analyze "$src/data/compass_gait.yaml" --json --out "$tmp/anc" > "$tmp/report.json"
run $py "$src/analysis/plot_multipliers.py" "$tmp/anc/report.json"
run "$bin" continue "$src/data/compass_gait.yaml" --param ground.slope --to 0.08 --switch-pd --out "$tmp/cont" --plot
run "$bin" orbit-diagram "$src/data/compass_gait.yaml" --param ground.slope --from 0.07 --to 0.09 --n 9 --out "$tmp/orbit" --plot
run "$bin" stability-map "$src/data/compass_gait.yaml" --x ground.slope:0.03:0.09:4 --y model.hip_mass:5:15:3 \
  --out "$tmp/smap" --plot --boundaries
# the map's figure marks and names the codimension-two points of boundaries.json: the compass gait's flip
# curve meets none over this window, so two are placed on its traced curve in a copy (the figure's test,
# not a result): a certain 1:2 resonance and an uncertain Chenciner point
cp -r "$tmp/smap" "$tmp/smapc2"
$py - "$tmp/smapc2/boundaries.json" <<'PY' || bad "placing codimension-two points in a copy of boundaries.json"
import json, sys
b = json.load(open(sys.argv[1]))
c = next(c for c in b["curves"] if c["method"] == "continued")
t = c["trace"]
c["codim2"] = [dict(type="resonance_1_2", x=t[len(t) // 3]["x"], y=t[len(t) // 3]["y"], note=""),
               dict(type="chenciner", x=t[2 * len(t) // 3]["x"], y=t[2 * len(t) // 3]["y"], note="d's sign within its accuracy")]
json.dump(b, open(sys.argv[1], "w"))
PY
run $py "$src/analysis/plot_stability_map.py" "$tmp/smapc2"
# --plot of analyze (multipliers, the cycle's phase portraits, torques, energy); --json stays one document
"$bin" analyze "$src/data/controlled_spline.yaml" --out "$tmp/an" --plot --json > "$tmp/an.json" 2>/dev/null \
  && $py -c 'import json,sys; json.load(open(sys.argv[1]))' "$tmp/an.json" && ok || bad "analyze --plot --json"
run "$bin" simulate "$src/data/simplest_walker.yaml" --steps 3 --out "$tmp/simp" --plot
# every measure's --plot draws its own figure, and only its own: survival does not redraw push_limit.png
rob=(--set robustness.steps=6 --set robustness.phases=[0.3,0.7] --set robustness.directions=[forward,backward])
run "$bin" robustness "$src/data/compass_gait.yaml" --measure push_limit --out "$tmp/rob" --plot "${rob[@]}"
before=$(stat -c %Y.%s "$tmp/rob/push_limit.png" 2>/dev/null); sleep 1.1
for m in survival recovery gsn push_map; do
  run "$bin" robustness "$src/data/compass_gait.yaml" --measure $m --out "$tmp/rob" --plot "${rob[@]}" \
    --set disturbance.push.magnitude=2 --set robustness.samples=3 --set disturbance.seed=4 \
    --set robustness.push_map.magnitudes=[0,4]
done
[ "$(stat -c %Y.%s "$tmp/rob/push_limit.png")" = "$before" ] && ok || bad "survival --plot redrew push_limit.png"
# the paper's figures (analysis/paper_figures.sh) from the same outputs
run $py "$src/analysis/plot_paper.py" 4 "$tmp/an"
run $py "$src/analysis/plot_paper.py" 6 "$tmp/an"
run "$bin" simulate "$src/data/passive_3d.yaml" --steps 4 --out "$tmp/p2"
run $py "$src/analysis/plot_paper.py" 2 "$tmp/p2"
# a plot that fails: exit 3, the script's reason on stderr, the data written
"$bin" simulate "$src/data/controlled_spline.yaml" --set simulate.steps=3 --out "$tmp/bad" --plot --plot-stride 4 \
  >/dev/null 2>"$tmp/bad.err"
code=$?
[ $code = 3 ] && grep -q "stride 4" "$tmp/bad.err" && grep -q "plotting failed" "$tmp/bad.err" && [ -s "$tmp/bad/trajectory.csv" ] \
  && ok || bad "a failed plot: exit $code, $(cat "$tmp/bad.err")"
# curve --plot: the flip curve in two parameters from the branch's located doubling
run "$bin" curve "$src/data/compass_gait.yaml" --bifurcation period_doubling --params ground.slope,model.hip_mass \
  --from-branch "$tmp/cont" --max-points 3 --out "$tmp/curve" --plot
[ -s "$tmp/curve/curve.png" ] && [ -s "$tmp/curve/curve.svg" ] && ok || bad "curve --plot: curve.png/.svg"

figs="sim/trajectory_phase sim/trajectory_torques sim/trajectory_energy anc/report_multipliers cont/branch
      cont/multipliers orbit/orbit_diagram smap/stability_map smapc2/stability_map an/report_multipliers an/trajectory_phase
      an/trajectory_torques an/trajectory_energy simp/trajectory_phase simp/trajectory_energy rob/push_limit
      rob/survival rob/recovery rob/gsn rob/push_map an/paper_fig4 an/paper_fig6 p2/paper_fig2 curve/curve"
for f in $figs; do
  [ -s "$tmp/$f.png" ] && [ -s "$tmp/$f.svg" ] && [ -s "$tmp/$f.labels.json" ] && ok || bad "missing $f.png/.svg/.labels.json"
done

# what the figures show: every axis labelled, a physical quantity's with its unit, no legend over data;
# and the CSV headers with units (docs/conventions.md, "Units")
$py - "$tmp" $figs <<'PY' && ok || bad "figure labels and CSV units"
import csv, json, sys
d, figs = sys.argv[1], sys.argv[2:]
L = {f: json.load(open(f"{d}/{f}.labels.json")) for f in figs}
problems = []
def check(cond, what):
    if not cond:
        problems.append(what)
for f, info in L.items():
    for ax in info["axes"]:
        if "colorbar" in ax:
            check(ax["colorbar"], f"{f}: colour bar without a label")
            continue
        check(ax["xlabel"] or ax["ylabel"], f"{f}: an axes without labels")
        check(ax["legend_overlap"] == 0, f"{f}: {ax['legend_overlap']} plotted points under the legend")
        check(not ax["too_long"], f"{f}: labels cut off: {ax['too_long']}")
def labels(f, k):
    return [a[k] for a in L[f]["axes"] if k in a]
def has(f, text, k=("xlabel", "ylabel", "colorbar")):
    return any(text in s for key in k for s in labels(f, key))
# units physics fixes: angles rad, rates rad/s, torques N m, energy J, time s, lengths m, pushes N s
for f in ("sim/trajectory_phase", "an/trajectory_phase"):
    check(has(f, "[rad]") and has(f, "[rad/s]"), f"{f}: phase portrait axes without rad, rad/s")
check(has("simp/trajectory_phase", "[rad/sqrt(l/g)]"), "simplest walker: rates not in rad per sqrt(l/g)")
check(has("sim/trajectory_torques", "[N m]") and has("sim/trajectory_torques", "t [s]"), "torques: units")
check(L["sim/trajectory_torques"]["stride_steps"] == [2, 3], "--plot-stride 1 is steps 2 and 3")
check(has("sim/trajectory_energy", "[J]"), "energy: J")
check(labels("cont/branch", "xlabel")[-1] == "ground.slope [rad]", "branch: x is the key with its unit")
check(has("cont/branch", "step length [m]"), "branch: step length [m]")
check(labels("cont/multipliers", "xlabel")[0] == "Re" and labels("cont/multipliers", "ylabel")[0] == "Im",
      "multipliers: axes Re / Im")
check(has("cont/multipliers", "ground.slope [rad]", ("colorbar",)), "multipliers coloured by the parameter")
check(any("unstable" in t for t in L["cont/branch"]["axes"][0]["legend"]), "branch: stable/unstable in the legend")
check(labels("smap/stability_map", "xlabel")[0] == "ground.slope [rad]" and
      labels("smap/stability_map", "ylabel")[0] == "model.hip_mass [kg]", "stability map: keys with units")
leg = L["smap/stability_map"]["axes"][0]["legend"]
check("S  stable cycle" in leg and "u  unstable cycle" in leg and "period doubling curve (continued in both keys)" in leg,
      f"stability map: the terminal's symbols and the curves in the legend: {leg}")
# the curves drawn as boundaries.json has them: a continued curve along its whole trace (the points of
# boundaries_trace.csv), its codimension-two points marked and named
for f in ("smap", "smapc2"):
    b = json.load(open(f"{d}/{f}/boundaries.json"))
    drawn = L[f"{f}/stability_map"]
    trace_rows = [r for r in csv.reader(l for l in open(f"{d}/{f}/boundaries_trace.csv") if not l.startswith("#"))][1:]
    check([(c["type"], c["method"]) for c in drawn["curves"]] == [(c["type"], c["method"]) for c in b["curves"]],
          f"{f}: curves drawn {drawn['curves']}")
    for c, k in zip(b["curves"], drawn["curves"]):
        n = len(c["trace"]) if c["method"] == "continued" else len(c["points"])
        check(k["points"] == n and n > 1, f"{f}: curve {c['id']} drawn with {k['points']} of its {n} points")
    check(any(c["method"] == "continued" for c in b["curves"]), f"{f}: the flip curve is continued in both keys")
    check(sum(len(c["trace"]) for c in b["curves"]) == len(trace_rows), f"{f}: trace and boundaries_trace.csv")
    want = [(q["type"], q["x"], q["y"], bool(q["note"])) for c in b["curves"] for q in c["codim2"]]
    check([(q["type"], q["x"], q["y"], q["uncertain"]) for q in drawn["codim2"]] == want,
          f"{f}: codimension-two points drawn {drawn['codim2']}, boundaries.json has {want}")
c2 = L["smapc2/stability_map"]
check([q["name"] for q in c2["codim2"]] == ["1:2 resonance", "Chenciner"], f"codim2 names: {c2['codim2']}")
check({"1:2 resonance (codimension two)", "Chenciner (codimension two), uncertain: ?"} <= set(c2["axes"][0]["legend"]),
      f"codimension-two points in the legend: {c2['axes'][0]['legend']}")
check(has("orbit/orbit_diagram", "ground.slope [rad]") and has("orbit/orbit_diagram", "step time [s]"), "orbit: units")
check(has("rob/push_map", "push magnitude [N s]") and has("rob/push_map", "steps walked [steps]", ("colorbar",)),
      "push map: units")
check(has("rob/push_limit", "[N s]") and has("rob/survival", "[steps]") and has("rob/recovery", "[steps]")
      and has("rob/gsn", "/(N s)"), "robustness figures: units")
check(L["an/paper_fig6"]["paper_vs_computed"][0][0] == "step time [s]", "paper Fig. 6: the printed step time")
def header(path):
    return next(csv.reader(l for l in open(path) if not l.startswith("#")))
h = header(f"{d}/cont/branch.csv")
check(h[0] == "param [rad]" and "period [s]" in h and "step_length [m]" in h and "q_stance [rad]" in h
      and "qd_hip [rad/s]" in h and "stable" in h, f"branch.csv header: {h}")
h2 = header(f"{d}/cont/branch_period2.csv")
check("step_length_1 [m]" in h2 and "step_length_2 [m]" in h2, f"branch_period2.csv: both step lengths: {h2}")
# a period-2 orbit's two steps: their mean is the branch's step length; equal at the doubling point
# (the period-1 orbit there), apart at the end of the branch
rows = list(csv.reader(l for l in open(f"{d}/cont/branch_period2.csv") if not l.startswith("#")))[1:]
i, i1, i2, il = h2.index("step_length [m]"), h2.index("step_length_1 [m]"), h2.index("step_length_2 [m]"), h2.index("label")
for r in rows:
    check(abs(0.5 * (float(r[i1]) + float(r[i2])) - float(r[i])) < 1e-12, "period 2: mean of the two step lengths")
sw = [r for r in rows if r[il] == "pd_switch"][0]
check(abs(float(sw[i1]) - float(sw[i2])) < 1e-6, "period 2: the two step lengths meet at the doubling point")
check(abs(float(rows[-1][i1]) - float(rows[-1][i2])) > 1e-3, "period 2: the two step lengths apart past it")
h = header(f"{d}/sim/trajectory.csv")
check(h[:3] == ["t [s]", "step", "step_time [s]"] and "tau1 [N m]" in h and "energy [J]" in h and "q1 [rad]" in h,
      f"trajectory.csv header: {h[:8]}")
h = header(f"{d}/simp/trajectory.csv")
check(h[0] == "t [sqrt(l/g)]" and "theta_dot [rad/sqrt(l/g)]" in h, f"simplest walker trajectory.csv: {h}")
check(header(f"{d}/rob/push_limit.csv")[4:6] == ["survived [N s]", "fell [N s]"], "push_limit.csv: N s")
check(header(f"{d}/smap/stability_map.csv")[:2] == ["ground.slope [rad]", "model.hip_mass [kg]"], "stability_map.csv")
if problems:
    sys.exit("\n".join(problems))
PY

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
