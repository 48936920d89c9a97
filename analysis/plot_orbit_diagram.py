#!/usr/bin/python3
"""Orbit diagram from `stridemap orbit-diagram CONFIG ... --out DIR` (DIR/orbit.csv).

Usage: /usr/bin/python3 analysis/plot_orbit_diagram.py DIR
Writes DIR/orbit_diagram.png/.svg: the recorded step times (and step lengths) against the parameter;
columns where the walker falls are marked along the bottom.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    path = os.path.join(d, "orbit.csv")
    if not os.path.exists(path):
        sys.exit(f"{path} not found")
    with open(os.path.join(d, "orbit.json")) as f:
        meta = json.load(f)
    p, t, l, fell = [], [], [], []
    with open(path) as f:
        for r in csv.DictReader(l for l in f if not l.startswith("#")):  # after the provenance lines
            if r["outcome"] != "walking":
                fell.append(float(r["parameter"]))
                continue
            p.append(float(r["parameter"]))
            t.append(float(r["step_time"]))
            l.append(float(r["step_length"]))
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    axes[0].plot(p, t, "k.", markersize=1.5, linestyle="none")
    axes[0].set_ylabel("step time")
    axes[1].plot(p, l, "k.", markersize=1.5, linestyle="none")
    axes[1].set_ylabel("step length")
    for ax in axes:
        if fell:
            ax.plot(fell, [ax.get_ylim()[0]] * len(fell), "rx", markersize=4, label="falls")
        ax.grid(alpha=0.3)
    axes[1].set_xlabel(meta["param"])
    if fell:
        axes[0].legend(fontsize=8)
    fig.suptitle("orbit diagram (recorded map evaluations after the transient)")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(d, f"orbit_diagram.{ext}"), dpi=130)
    print(f"wrote {d}/orbit_diagram.png/.svg")


if __name__ == "__main__":
    main()
