#!/usr/bin/python3
"""Bifurcation curves from `stridemap curve CONFIG --bifurcation ... --params K1,K2 --out DIR`.

Usage: /usr/bin/python3 analysis/plot_curve.py DIR [DIR2 ...] [--x KEY] [--out FILE.png]
Draws each DIR/curve.json in its two parameters (axis labels with the keys' units): the curve solid
where the normal-form coefficient says supercritical, dashed where subcritical, dotted where it is
degenerate or not computed; codimension-two points marked and named (uncertain ones with a '?').
--x KEY puts that parameter on the horizontal axis (default: the first curve's first parameter).
Writes DIR/curve.png, curve.svg and curve.labels.json (the first DIR), or --out FILE.png (and .svg,
.labels.json); the legend beside the axes.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# the shared style: the codimension-two points' markers and names, the bifurcations' colours and names
# (colour-blind safe), a legend beside the axes, and save() with its labels.json (tests/plots_test.sh)
from figstyle import BIFURCATION, CODIM2, outside_legend, save  # noqa: E402

COLOR = {k: BIFURCATION[k]["color"] for k in ("fold", "period_doubling", "neimark_sacker")}
NAME = {k: BIFURCATION[k]["label"] for k in ("fold", "period_doubling", "neimark_sacker")}


def label(key, units):
    return f"{key} [{units}]" if units else key


def segments(points, ix, iy):
    """Runs of consecutive points with one criticality: (criticality, xs, ys), sharing their end points."""
    runs = []
    for p in points:
        nf = p.get("normal_form")
        crit = nf["criticality"] if nf else "none"
        xy = (p["p"][ix], p["p"][iy])
        if runs and runs[-1][0] == crit:
            runs[-1][1].append(xy)
        else:
            if runs:
                runs[-1][1].append(xy)
            runs.append((crit, [xy]))
    return runs


def main(argv):
    dirs, xkey, out = [], None, None
    i = 0
    while i < len(argv):
        if argv[i] == "--x" and i + 1 < len(argv):
            xkey = argv[i + 1]
            i += 2
        elif argv[i] == "--out" and i + 1 < len(argv):
            out = argv[i + 1]
            i += 2
        else:
            dirs.append(argv[i])
            i += 1
    if not dirs:
        print(__doc__, file=sys.stderr)
        return 2
    curves = []
    for d in dirs:
        path = os.path.join(d, "curve.json")
        try:
            with open(path) as f:
                curves.append(json.load(f))
        except (OSError, ValueError) as e:
            print(f"plot_curve.py: cannot read {path}: {e}", file=sys.stderr)
            return 2
    keys = curves[0]["parameters"]
    units = dict(zip(keys, curves[0].get("units", ["", ""])))
    xkey = xkey or keys[0]
    if xkey not in keys:
        print(f"plot_curve.py: --x {xkey} is not one of {keys}", file=sys.stderr)
        return 2
    ykey = keys[1] if xkey == keys[0] else keys[0]
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    styles = {"supercritical": "-", "subcritical": "--", "nondegenerate": "-"}
    drawn = set()
    placed = []
    for c in curves:
        if sorted(c["parameters"]) != sorted(keys):
            print(f"plot_curve.py: a curve in {c['parameters']}, not {keys}; not drawn", file=sys.stderr)
            continue
        ix, iy = c["parameters"].index(xkey), c["parameters"].index(ykey)
        color = COLOR.get(c["type"], "black")
        for crit, xy in segments(c["points"], ix, iy):
            lab = f"{NAME.get(c['type'], c['type'])}, {crit}" if crit != "none" else None
            if lab in drawn:
                lab = None
            drawn.add(lab)
            ax.plot([p[0] for p in xy], [p[1] for p in xy], styles.get(crit, ":"), color=color, lw=2, label=lab)
        xs = [p["p"][ix] for p in c["points"]] or [0.0]
        ys = [p["p"][iy] for p in c["points"]] or [0.0]
        span = (max(xs) - min(xs) or 1.0, max(ys) - min(ys) or 1.0)
        for q in c.get("codim2", []):
            marker, name, _ = CODIM2.get(q["type"], ("o", q["type"], q["type"]))
            if "note" in q:
                name += "?"
            x, y = q["p"][ix], q["p"][iy]
            ax.plot([x], [y], marker, color="black", ms=8, mfc="yellow", zorder=5)
            # labels of points close together (a fraction of the curve's extent) stacked, not overprinted
            near = sum(1 for (u, v) in placed if abs(u - x) < 0.05 * span[0] and abs(v - y) < 0.05 * span[1])
            placed.append((x, y))
            ax.annotate(name, (x, y), textcoords="offset points", xytext=(8, 6 - 13 * near), fontsize=9)
    ax.set_xlabel(label(xkey, units.get(xkey, "")))
    ax.set_ylabel(label(ykey, units.get(ykey, "")))
    model = curves[0].get("model", "")
    ax.set_title(f"{NAME.get(curves[0]['type'], '')} curve{'s' if len(curves) > 1 else ''} of "
                 f"{os.path.basename(curves[0].get('config', ''))} ({model})", fontsize=10)
    ax.grid(alpha=0.3)
    if drawn - {None}:
        outside_legend(ax)
    png = out or os.path.join(dirs[0], "curve.png")
    print(f"wrote {save(fig, os.path.splitext(png)[0])}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
