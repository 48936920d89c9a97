#!/usr/bin/python3
"""Stability-region map from `stridemap stability-map CONFIG --x .. --y .. --out DIR`.

Usage: /usr/bin/python3 analysis/plot_stability_map.py DIR
Writes DIR/stability_map.png/.svg/.labels.json: each cell coloured by the spectral radius of its limit
cycle (blue below 1, red above, white at 1) and marked with the terminal's symbol: S stable cycle,
u unstable cycle, . no cycle found, x falls; the level rho = 1 interpolated over the grid; with
DIR/boundaries.json (`stability-map ... --boundaries`) the bifurcation curves as curves (fold, period
doubling, Neimark-Sacker, branch point, event-sequence change, as in the branch diagrams): a curve
continued in both keys drawn along its trace (boundaries.json curves[].trace, the points of
boundaries_trace.csv) with its grid-row points marked, a linked one through its row points, and the
codimension-two points met on the curves (curves[].codim2) marked and named ('?': uncertain). The
legend below the map, never over it; labels.json also lists the curves and codimension-two points drawn.
"""
import json
import os
import sys

import matplotlib.colors as mcolors
import numpy as np

import figstyle
from figstyle import OKABE_ITO, plt

# the terminal's symbols and words (stridemap stability-map prints them under its grid)
SYMBOL = {"stable": ("S", "stable cycle"), "unstable": ("u", "unstable cycle"), "no_cycle": (".", "no cycle found"),
          "falls": ("x", "falls")}


def draw_boundaries(ax, d, m):
    """The curves of DIR/boundaries.json (if it exists and belongs to this map): a continued curve as
    its trace (the defining system's points, in arclength order) with the row points it was started
    from marked; a linked one through its row points; the codimension-two points met, marked and named.
    Returns what was drawn (for the labels.json sidecar)."""
    drawn = {"curves": [], "codim2": []}
    path = os.path.join(d, "boundaries.json")
    if not os.path.exists(path):
        return drawn
    with open(path) as f:
        b = json.load(f)
    if b.get("x") != m["x"] or b.get("y") != m["y"]:
        print(f"{path}: curves over ({b.get('x')}, {b.get('y')}), not this map's axes; not drawn")
        return drawn
    labelled, placed = set(), []
    span = [(max(v) - min(v)) or 1.0 for v in ([c["x"] for c in m["cells"]], [c["y"] for c in m["cells"]])]

    def once(text):  # one legend entry per kind of thing drawn
        if text in labelled:
            return None
        labelled.add(text)
        return text

    for c in b["curves"]:
        st = figstyle.BIFURCATION.get(c["type"], dict(color="k", marker="x", label=c["type"]))
        rx = [p["x"] for p in c["points"]]
        ry = [p["y"] for p in c["points"]]
        trace = c.get("trace") or []
        continued = c.get("method") == "continued" and len(trace) > 1
        xs = [p["x"] for p in trace] if continued else rx
        ys = [p["y"] for p in trace] if continued else ry
        dashed = c["type"].startswith("event_sequence")
        how = "continued in both keys" if continued else "row points linked"
        ax.plot(xs, ys, ls="--" if dashed else "-", color="k", lw=3.6, zorder=4, solid_capstyle="round")
        ax.plot(xs, ys, ls="--" if dashed else "-", color=st["color"], lw=2.2, zorder=5,
                label=once(f"{st['label']} curve ({how})"),
                marker=None if continued else st["marker"], ms=3.5 if len(xs) > 12 else 5, mec="k", mew=0.5)
        if continued:  # the row points located on the grid, on the continued curve
            ax.plot(rx, ry, ls="none", marker=st["marker"], ms=5, color=st["color"], mec="k", mew=0.6, zorder=6,
                    label=once(f"{st['label']} point located on a grid row"))
        drawn["curves"].append({"type": c["type"], "method": c.get("method", "linked"), "points": len(xs)})
        for q in c.get("codim2", []):
            marker, short, name = figstyle.CODIM2.get(q["type"], ("o", q["type"], q["type"]))
            uncertain = bool(q.get("note"))
            ax.plot([q["x"]], [q["y"]], ls="none", marker=marker, ms=9, color="k", mfc=OKABE_ITO["yellow"], mew=1.0,
                    zorder=7, label=once(f"{name} (codimension two){', uncertain: ?' if uncertain else ''}"))
            # named beside the point, stacked when points lie close together (a fraction of the axes)
            near = sum(1 for (u, v) in placed if abs(u - q["x"]) < 0.05 * span[0] and abs(v - q["y"]) < 0.05 * span[1])
            placed.append((q["x"], q["y"]))
            ax.annotate(short + ("?" if uncertain else ""), (q["x"], q["y"]), textcoords="offset points",
                        xytext=(8, 6 - 12 * near), fontsize=8, zorder=8,
                        bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8))
            drawn["codim2"].append({"type": q["type"], "name": name, "x": q["x"], "y": q["y"],
                                    "uncertain": uncertain})
    return drawn


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    with open(os.path.join(d, "stability_map.json")) as f:
        m = json.load(f)
    units = {}
    if os.path.exists(os.path.join(d, "stability_map.csv")):
        units = figstyle.read_csv(os.path.join(d, "stability_map.csv"))[1]
    nx, ny = m["nx"], m["ny"]
    cells = m["cells"]
    xs = sorted({c["x"] for c in cells})
    ys = sorted({c["y"] for c in cells})
    rho = np.full((ny, nx), np.nan)
    kind = np.empty((ny, nx), dtype=object)
    for c in cells:
        i, j = xs.index(c["x"]), ys.index(c["y"])
        if c["outcome"] in ("stable", "unstable"):
            rho[j, i] = c["spectral_radius"]
        kind[j, i] = c["outcome"]
    fig, ax = plt.subplots(figsize=(7.2, 5))
    vmax = max(2.0, np.nanmax(rho) if np.isfinite(rho).any() else 2.0)
    norm = mcolors.TwoSlopeNorm(vmin=0.0, vcenter=1.0, vmax=vmax)
    dx = (xs[-1] - xs[0]) / max(1, nx - 1) if nx > 1 else 1.0
    dy = (ys[-1] - ys[0]) / max(1, ny - 1) if ny > 1 else 1.0
    ext = [xs[0] - dx / 2, xs[-1] + dx / 2, ys[0] - dy / 2, ys[-1] + dy / 2]
    cmap = plt.get_cmap("RdBu_r").copy()
    cmap.set_bad(OKABE_ITO["grey"], 0.35)  # no cycle, falls: no spectral radius
    im = ax.imshow(np.ma.masked_invalid(rho), origin="lower", aspect="auto", cmap=cmap, norm=norm, extent=ext)
    # two linear halves (0..1 stable, 1..max unstable): ticks on each, not crowded into the longer one
    ticks = [0.0, 0.25, 0.5, 0.75, 1.0] + [1.0 + (vmax - 1.0) * k / 4 for k in range(1, 5)]
    fig.colorbar(im, ax=ax, label="spectral radius of the cycle", pad=0.02, ticks=ticks, format="%.3g")
    # the terminal's symbols in the cells while they stay legible
    if nx * ny <= 900:
        size = max(5, min(12, 220 / max(nx, ny)))
        for j in range(ny):
            for i in range(nx):
                sym = SYMBOL.get(kind[j, i], ("?", ""))[0]
                ax.text(xs[i], ys[j], sym, ha="center", va="center", fontsize=size, color="k", zorder=3)
    if np.isfinite(rho).sum() > 3 and nx > 1 and ny > 1:
        ax.contour(np.array(xs), np.array(ys), rho, levels=[1.0], colors="k", linewidths=1.0, linestyles=":")
        ax.plot([], [], "k:", lw=1.0, label="spectral radius 1 (interpolated on the grid)")
    drawn = draw_boundaries(ax, d, m)
    # the map's window, widened to any curve continued past it (nothing drawn is cut off)
    lines = [ln for ln in ax.get_lines() if len(ln.get_xdata())]
    cx = [float(v) for ln in lines for v in ln.get_xdata()] + ext[:2]
    cy = [float(v) for ln in lines for v in ln.get_ydata()] + ext[2:]
    ax.set_xlim(min(cx), max(cx))
    ax.set_ylim(min(cy), max(cy))
    present = [k for k in SYMBOL if (kind == k).any()]
    for k in present:  # the symbols' words, as the terminal prints them
        ax.plot([], [], ls="none", marker=f"${SYMBOL[k][0]}$" if SYMBOL[k][0] != "." else "o",
                ms=7 if SYMBOL[k][0] != "." else 2.5, color="k", label=f"{SYMBOL[k][0]}  {SYMBOL[k][1]}")
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.13), ncol=2, frameon=False)
    ax.set_xlabel(figstyle.key_label(m["x"], units))
    ax.set_ylabel(figstyle.key_label(m["y"], units))
    counts = ", ".join(f"{SYMBOL[k][1]} {int((kind == k).sum())}" for k in present)
    ax.set_title(f"stability map ({nx} x {ny} cells: {counts})")
    fig.tight_layout()
    figstyle.save(fig, os.path.join(d, "stability_map"), drawn)
    print(f"wrote {d}/stability_map.png/.svg")


if __name__ == "__main__":
    main()
