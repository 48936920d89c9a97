#!/usr/bin/python3
"""Figures from `stridemap robustness CONFIG --measure NAME --out DIR`.

Usage: /usr/bin/python3 analysis/plot_robustness.py DIR
For each result in DIR it writes a figure (.png and .svg):
  push_map.json   -> push_map:   survival map over push magnitude and phase (cells: steps walked, the fall
                                 label where the walker fell; a line at the largest push survived from 0);
  push_limit.json -> push_limit: largest tolerated push against phase, one line per direction, with the
                                 bisection bracket;
  basin.json      -> basin:      basin of attraction slice (converged, walking, fallen by label);
  mfpt.json       -> mfpt:       mean first-passage time against terrain roughness, Markov chain and Monte
                                 Carlo with its confidence interval (log scale);
  MEASURE_along.json   -> MEASURE_along:   the measure's headline figures against the continued parameter
                                 (`--along KEY=FROM:TO:COUNT`), above the cycle's spectral radius (open
                                 markers: unstable cycle; crosses: no cycle; dashed: bifurcations located);
  MEASURE_compare.json -> MEASURE_compare: the configs side by side (`--compare`): push limits against
                                 phase per config and direction, or the headline figures as bars.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

FALLS = ["hip_too_low", "roll_limit", "no_heel_strike", "invalid_impact", "integrator_error", "non_finite"]
FALL_COLOURS = ["tab:red", "tab:orange", "tab:purple", "tab:brown", "tab:gray", "black"]


def load(path):
    with open(path) as f:
        return json.load(f)


def save(fig, d, name):
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(d, f"{name}.{ext}"), dpi=120, bbox_inches="tight")
    plt.close(fig)


def push_map(d, j):
    s, recs = j["summary"], j["records"]
    mags, phases = s["magnitudes"], s["phases"]
    steps_req = s["steps_required"]
    grid = [[0.0] * len(mags) for _ in phases]
    label = [[""] * len(mags) for _ in phases]
    for r in recs:
        ip, im = phases.index(r["phase"]), mags.index(r["magnitude"])
        grid[ip][im] = r["steps"]
        label[ip][im] = "" if r["survived"] else r["outcome"]
    fig, ax = plt.subplots(figsize=(1.2 + 0.7 * len(mags), 1.2 + 0.6 * len(phases)))
    im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis", vmin=0, vmax=steps_req)
    ax.set_xticks(range(len(mags)), [f"{m:g}" for m in mags])
    ax.set_yticks(range(len(phases)), [f"{p:g}" for p in phases])
    for ip in range(len(phases)):
        for imag in range(len(mags)):
            if label[ip][imag]:
                ax.text(imag, ip, label[ip][imag].replace("_", "\n"), ha="center", va="center", fontsize=6, color="w")
    direction = s.get("direction", [1, 0, 0])
    ax.set_xlabel(f"push magnitude [N s], direction ({direction[0]:g}, {direction[1]:g}, {direction[2]:g})")
    ax.set_ylabel("phase of the step")
    ax.set_title(f"steps walked (of {steps_req}) after a push at step {s.get('pushed_step', 0)}")
    fig.colorbar(im, ax=ax, label="steps walked")
    save(fig, d, "push_map")


def push_limit(d, j):
    recs = [r for r in j["records"] if r]
    fig, ax = plt.subplots(figsize=(6, 4))
    for name in sorted({r["direction"] for r in recs}, key=lambda n: [r["direction"] for r in recs].index(n)):
        rs = sorted((r for r in recs if r["direction"] == name), key=lambda r: r["phase"])
        ph = [r["phase"] for r in rs]
        lo = [r["survived"] if r["survived"] is not None else 0.0 for r in rs]
        hi = [r["fell"] if r["fell"] is not None else float("nan") for r in rs]
        line, = ax.plot(ph, lo, "o-", label=name)
        ax.fill_between(ph, lo, hi, color=line.get_color(), alpha=0.25)
    ax.set_xlabel("phase of the step")
    ax.set_ylabel("largest push survived [N s]")
    ax.set_title(f"push limit (survive {j['summary']['steps_required']} steps)")
    ax.legend()
    save(fig, d, "push_limit")


def basin(d, j):
    s, recs = j["summary"], j["records"]
    n = s["cells"]
    lo1, hi1, lo2, hi2 = s["range"]
    cats = ["converged", "walking"] + FALLS
    grid = [[0] * n for _ in range(n)]
    for r in recs:
        if r["converged"]:
            c = 0
        elif r["survived"]:
            c = 1
        else:
            c = cats.index(r["outcome"]) if r["outcome"] in cats else len(cats) - 1
        grid[r["i2"]][r["i1"]] = c
    cmap = ListedColormap(["tab:green", "yellowgreen"] + FALL_COLOURS)
    fig, ax = plt.subplots(figsize=(6, 5))
    dx, dy = (hi1 - lo1) / max(n - 1, 1) / 2, (hi2 - lo2) / max(n - 1, 1) / 2
    ax.imshow(grid, origin="lower", aspect="auto", cmap=cmap, vmin=-0.5, vmax=len(cats) - 0.5,
              extent=[lo1 - dx, hi1 + dx, lo2 - dy, hi2 + dy], interpolation="nearest")
    ax.plot([0], [0], "w+", ms=12)
    used = sorted({v for row in grid for v in row})
    handles = [plt.Rectangle((0, 0), 1, 1, color=cmap(v)) for v in used]
    ax.legend(handles, [cats[v] for v in used], fontsize=7, loc="upper right")
    ax.set_xlabel(f"offset of {s['axes'][0]}")
    ax.set_ylabel(f"offset of {s['axes'][1]}")
    ax.set_title(f"basin slice around the cycle ({s['steps_required']} steps)")
    save(fig, d, "basin")


def mfpt(d, j):
    res = j["summary"]["results"]
    r = [e["roughness"] for e in res]
    fig, ax = plt.subplots(figsize=(6, 4))
    mc = [e.get("monte_carlo") for e in res]
    lo = [e["ci"][0] if e.get("ci") else None for e in res]
    hi = [e["ci"][1] if e.get("ci") and e["ci"][1] is not None else None for e in res]
    pts = [(x, m, a, b) for x, m, a, b in zip(r, mc, lo, hi) if m is not None]
    if pts:
        ax.errorbar([p[0] for p in pts], [p[1] for p in pts],
                    yerr=[[p[1] - p[2] for p in pts], [(p[3] if p[3] else p[1]) - p[1] for p in pts]],
                    fmt="o", capsize=4, label=f"Monte Carlo ({100 * j['summary']['confidence']:g}% interval)")
    mk = [(x, e["markov"]) for x, e in zip(r, res) if "markov" in e]
    if mk:
        ax.plot([p[0] for p in mk], [p[1] for p in mk], "s--", label="Markov chain")
    ax.set_yscale("log")
    ax.set_xlabel("terrain roughness: standard deviation of the landing height")
    ax.set_ylabel("mean first-passage time [steps]")
    ax.legend()
    save(fig, d, "mfpt")


# The measures' figures: MEASURE.json -> its plot (stridemap's Measure::plot names the same ones).
PLOTS = {"push_map": push_map, "push_limit": push_limit, "basin": basin, "mfpt": mfpt}


def pick(*names):
    return lambda all_names: list(names)


def pick_prefixed(*prefixes):
    return lambda all_names: [n for n in all_names if n.startswith(prefixes)]


# Along a branch, per measure: the headline figures drawn against the parameter, the axis label, and
# what else the figure shows (band: up to NAME_max; fractions: survival and recovery on a second axis;
# log: a log axis whatever the spread).
ALONG = {
    "push_limit": dict(figures=lambda names: [n for n in names if n.endswith("_min")],
                       ylabel="largest push survived [N s]", band=True),
    "survival": dict(figures=pick("mean_steps"), ylabel="mean steps walked", fractions=True),
    "recovery": dict(figures=pick("mean_steps"), ylabel="mean steps walked", fractions=True),
    "gsn": dict(figures=pick("gsn_linear", "gsn_simulated"), ylabel="gait sensitivity norm"),
    "basin": dict(figures=pick("survived_fraction", "converged_fraction"), ylabel="fraction of the slice"),
    "push_map": dict(figures=pick("from_zero_min"), ylabel="every push survived up to [N s] (weakest phase)"),
    "mfpt": dict(figures=pick_prefixed("markov@", "monte_carlo@"), ylabel="mean first-passage time [steps]", log=True),
}


def along_style(measure, names):
    style = ALONG.get(measure, dict(figures=lambda n: n, ylabel=measure))
    return style["figures"](names), style["ylabel"], style


def value(row, name):
    v = row.get(name)
    return float("nan") if v is None else float(v)


def along(d, j, name):
    s, rows, measure = j["along"], j["rows"], j["measure"]
    key = s["key"]
    figs, ylabel, style = along_style(measure, s["figures"])
    ok = [r for r in rows if r["status"] == "ok"]
    fig, (ax, axr) = plt.subplots(2, 1, figsize=(6.5, 6), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    for f in figs:
        xs = [r["param"] for r in ok]
        ys = [value(r, f) for r in ok]
        line, = ax.plot(xs, ys, "o-", label=f.replace("_min", " (weakest phase; band: up to the strongest)"))
        if style.get("band"):
            hi = [value(r, f[:-4] + "_max") for r in ok]
            ax.fill_between(xs, ys, hi, color=line.get_color(), alpha=0.15)
        if f.startswith("monte_carlo@"):
            at = f[len("monte_carlo"):]
            lo = [value(r, "ci_low" + at) for r in ok]
            up = [value(r, "ci_high" + at) for r in ok]
            ax.fill_between(xs, lo, up, color=line.get_color(), alpha=0.2)
    if style.get("fractions"):  # and the fractions on a second axis
        axf = ax.twinx()
        for f, marker in (("survival_fraction", "s--"), ("recovered_fraction", "^:")):
            axf.plot([r["param"] for r in ok], [value(r, f) for r in ok], marker, color="tab:green", label=f)
        axf.set_ylim(-0.05, 1.05)
        axf.set_ylabel("fraction of the samples", color="tab:green")
        axf.legend(fontsize=8, loc="lower right")
    finite = [value(r, f) for r in ok for f in figs if value(r, f) > 0]
    if style.get("log") or (finite and max(finite) > 100 * min(finite)):
        ax.set_yscale("log")
    failed = [r for r in rows if r["status"] != "ok"]
    if failed:
        ax.plot([r["param"] for r in failed], [0] * len(failed), "kx", ms=9, label="no cycle / measure failed")
    ax.set_ylabel(ylabel)
    ax.set_title(f"{measure} along the branch in {key} (robustness.start = {s['start']})", fontsize=10)
    ax.legend(fontsize=8)
    rho = [(r["param"], r["cycle_spectral_radius"]) for r in rows if r.get("cycle_spectral_radius") is not None]
    stable = [p for p in rho if p[1] < 1]
    unstable = [p for p in rho if p[1] >= 1]
    axr.plot([p[0] for p in rho], [p[1] for p in rho], "-", color="tab:gray")
    axr.plot([p[0] for p in stable], [p[1] for p in stable], "o", color="tab:blue", label="stable")
    axr.plot([p[0] for p in unstable], [p[1] for p in unstable], "o", mfc="none", color="tab:red", label="unstable")
    axr.axhline(1.0, color="k", lw=0.8)
    for b in s.get("bifurcations", []):
        for a in (ax, axr):
            a.axvline(b["param"], ls="--", lw=0.8, color="tab:purple")
        axr.text(b["param"], axr.get_ylim()[1], b["type"].replace("_", " "), rotation=90, va="top", fontsize=7)
    axr.set_xlabel(key)
    axr.set_ylabel("spectral radius")
    axr.legend(fontsize=8)
    save(fig, d, name)


# Side by side, per measure, a figure of its own instead of the headline figures as bars.
def compare_push_limits(d, rows, name):
    fig, ax = plt.subplots(figsize=(6.5, 4))
    styles = ["-", "--", ":", "-."]
    for ic, r in enumerate(rows):
        recs = [x for x in r.get("records", []) if x]
        for idir, dname in enumerate(dict.fromkeys(x["direction"] for x in recs)):
            rs = sorted((x for x in recs if x["direction"] == dname), key=lambda x: x["phase"])
            ax.plot([x["phase"] for x in rs], [x["survived"] or 0.0 for x in rs], "o" + styles[ic % 4],
                    color=f"C{idir}", label=f"{os.path.basename(r['config'])}: {dname}")
    ax.set_xlabel("phase of the step")
    ax.set_ylabel("largest push survived [N s]")
    ax.set_title("push limits side by side")
    ax.legend(fontsize=7)
    save(fig, d, name)


COMPARE = {"push_limit": compare_push_limits}


def compare(d, j, name):
    s, rows, measure = j["compare"], j["rows"], j["measure"]
    def label(r):
        ref = r.get("reference", r["status"])
        if r.get("spectral_radius") is not None:
            ref += f", {'stable' if r['stable'] else 'unstable'} rho {r['spectral_radius']:.2f}"
        return f"{os.path.basename(r['config'])}\n({ref})"
    labels = [label(r) for r in rows]
    if measure in COMPARE:
        COMPARE[measure](d, rows, name)
        return
    figs = [f for f in s["figures"] if any(isinstance(r.get(f), (int, float)) and not isinstance(r.get(f), bool)
                                           for r in rows)][:6]
    fig, axes = plt.subplots(1, max(len(figs), 1), figsize=(2.6 * max(len(figs), 1) + 1, 3.8), squeeze=False)
    for ax, f in zip(axes[0], figs):
        ax.bar(range(len(rows)), [value(r, f) for r in rows], color=[f"C{i}" for i in range(len(rows))])
        ax.set_xticks(range(len(rows)), labels, fontsize=7)
        ax.set_title(f, fontsize=9)
    fig.suptitle(f"{measure} side by side, disturbances of {os.path.basename(s['disturbances_from'])}")
    fig.tight_layout()
    save(fig, d, name)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    done = []
    for name in PLOTS:
        path = os.path.join(d, f"{name}.json")
        if os.path.exists(path):
            j = load(path)
            PLOTS[j["measure"]](d, j)
            done.append(name)
    for f in sorted(os.listdir(d)):
        for kind, fn in (("_along.json", along), ("_compare.json", compare)):
            if f.endswith(kind):
                fn(d, load(os.path.join(d, f)), f[:-5])
                done.append(f[:-5])
    if not done:
        sys.exit(f"no push_map.json, push_limit.json, basin.json, mfpt.json, *_along.json or *_compare.json in {d}: "
                 f"run `stridemap robustness CONFIG --measure NAME --out {d}` first")
    print("wrote " + ", ".join(f"{d}/{n}.png" for n in done))


if __name__ == "__main__":
    main()
