#!/usr/bin/python3
"""Stability-region map from `stridemap stability-map CONFIG --x .. --y .. --out DIR`.

Usage: /usr/bin/python3 analysis/plot_stability_map.py DIR
Writes DIR/stability_map.png/.svg: the spectral radius of the limit cycle in each cell (stable cells
below 1 in blue, unstable above 1 in red), cells with no cycle hatched grey, falls black.
With DIR/boundaries.json (`stability-map ... --boundaries`) the bifurcation curves are drawn over the
grid: fold green, period doubling red, Neimark-Sacker purple (branch points olive, event-sequence changes
grey dashed), with a legend.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


CURVE_STYLE = {
    "fold": dict(color="tab:green", ls="-", label="fold"),
    "period_doubling": dict(color="red", ls="-", label="period doubling"),
    "neimark_sacker": dict(color="purple", ls="-", label="Neimark-Sacker"),
    "branch_point": dict(color="olive", ls="-", label="branch point"),
    "event_sequence_changed": dict(color="dimgrey", ls="--", label="event sequence change"),
}


def draw_boundaries(ax, d, m):
    """The curves of DIR/boundaries.json (if it exists and belongs to this map), with a legend."""
    path = os.path.join(d, "boundaries.json")
    if not os.path.exists(path):
        return
    with open(path) as f:
        b = json.load(f)
    if b.get("x") != m["x"] or b.get("y") != m["y"]:
        print(f"{path}: curves over ({b.get('x')}, {b.get('y')}), not this map's axes; not drawn")
        return
    labelled = set()
    for c in b["curves"]:
        st = CURVE_STYLE.get(c["type"], dict(color="k", ls=":", label=c["type"]))
        xs = [p["x"] for p in c["points"]]
        ys = [p["y"] for p in c["points"]]
        label = st["label"] if c["type"] not in labelled else None
        labelled.add(c["type"])
        ax.plot(xs, ys, ls=st["ls"], color=st["color"], lw=2.2, marker="o", ms=5, mec="white", mew=0.8,
                label=label, zorder=5)
    if labelled:
        ax.legend(loc="best", fontsize=8, framealpha=0.85)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    with open(os.path.join(d, "stability_map.json")) as f:
        m = json.load(f)
    nx, ny = m["nx"], m["ny"]
    cells = m["cells"]
    xs = sorted({c["x"] for c in cells})
    ys = sorted({c["y"] for c in cells})
    rho = np.full((ny, nx), np.nan)
    kind = np.zeros((ny, nx))
    for c in cells:
        i, j = xs.index(c["x"]), ys.index(c["y"])
        if c["outcome"] in ("stable", "unstable"):
            rho[j, i] = c["spectral_radius"]
        kind[j, i] = {"stable": 0, "unstable": 1, "no_cycle": 2, "falls": 3}[c["outcome"]]
    fig, ax = plt.subplots(figsize=(7, 5))
    vmax = max(2.0, np.nanmax(rho) if np.isfinite(rho).any() else 2.0)
    norm = mcolors.TwoSlopeNorm(vmin=0.0, vcenter=1.0, vmax=vmax)
    dx = (xs[-1] - xs[0]) / max(1, nx - 1) if nx > 1 else 1.0
    dy = (ys[-1] - ys[0]) / max(1, ny - 1) if ny > 1 else 1.0
    ext = [xs[0] - dx / 2, xs[-1] + dx / 2, ys[0] - dy / 2, ys[-1] + dy / 2]
    im = ax.imshow(rho, origin="lower", aspect="auto", cmap="coolwarm", norm=norm, extent=ext)
    fig.colorbar(im, ax=ax, label="spectral radius")
    for j in range(ny):
        for i in range(nx):
            if kind[j, i] >= 2:
                x = xs[0] + (xs[-1] - xs[0]) * i / max(1, nx - 1)
                y = ys[0] + (ys[-1] - ys[0]) * j / max(1, ny - 1)
                ax.plot(x, y, "k." if kind[j, i] == 3 else "x", color="k" if kind[j, i] == 3 else "grey")
    if np.isfinite(rho).sum() > 3 and nx > 1 and ny > 1:
        ax.contour(np.array(xs), np.array(ys), rho, levels=[1.0], colors="k", linewidths=1.2)
    draw_boundaries(ax, d, m)
    ax.set_xlabel(m["x"])
    ax.set_ylabel(m["y"])
    ax.set_title("stability map: rho < 1 stable (blue); x no cycle; . falls; line rho = 1", fontsize=9)
    fig.tight_layout()
    for e in ("png", "svg"):
        fig.savefig(os.path.join(d, f"stability_map.{e}"), dpi=130)
    print(f"wrote {d}/stability_map.png/.svg")


if __name__ == "__main__":
    main()
