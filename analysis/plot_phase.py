#!/usr/bin/python3
"""Phase portraits and torques from `stridemap simulate CONFIG --out DIR` (DIR/trajectory.csv).

Usage: /usr/bin/python3 analysis/plot_phase.py DIR [--out PREFIX]
Writes PREFIX_phase.png/.svg (q_i against qd_i for every joint, coloured by support side, as in the
paper's Figs. 2, 4, 6a, 7a) and, for biped3d, PREFIX_torques.png/.svg (every control term against time,
as in Figs. 6b, 7b). PREFIX defaults to DIR/trajectory.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    with open(path) as f:
        rows = list(csv.DictReader(l for l in f if not l.startswith("#")))  # after the provenance lines
    if not rows:
        sys.exit(f"{path}: no samples")
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--out")
    a = ap.parse_args()
    path = os.path.join(a.dir, "trajectory.csv")
    if not os.path.exists(path):
        sys.exit(f"{path} not found: run `stridemap simulate CONFIG --out {a.dir}` first")
    d = load(path)
    prefix = a.out or os.path.join(a.dir, "trajectory")
    cols = list(d)
    n = sum(1 for c in cols if c.startswith("qd") or c.endswith("_dot"))
    q_names = cols[5:5 + n]
    qd_names = cols[5 + n:5 + 2 * n]
    fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 4))
    side = d["side"]
    for ax, qn, qdn in zip(axes, q_names, qd_names):
        for s, colour, label in ((1, "tab:blue", "right support"), (-1, "tab:red", "left support")):
            idx = [i for i, v in enumerate(side) if v == s]
            if not idx:
                continue
            # break the line at heel strikes so jumps are not drawn as motion
            xs, ys = [], []
            for k, i in enumerate(idx):
                if k and i != idx[k - 1] + 1:
                    xs.append(float("nan"))
                    ys.append(float("nan"))
                xs.append(d[qn][i])
                ys.append(d[qdn][i])
            ax.plot(xs, ys, color=colour, lw=0.8, label=label)
        ax.set_xlabel(f"{qn} [rad]")
        ax.set_ylabel(f"{qdn} [rad/s]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle("phase portraits (stridemap simulate)")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(f"{prefix}_phase.{ext}", dpi=130)
    if "tau1" in d:
        fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
        for j, ax in enumerate(axes, start=1):
            for term in ("tau_dcp", "tau_g", "tau_ef", "tau_lock", "tau_roll", "tau"):
                v = d[f"{term}{j}"]
                if max(abs(x) for x in v) > 0:
                    ax.plot(d["t"], v, lw=1.6 if term == "tau" else 0.8, label=term)
            ax.set_ylabel(f"joint {j} [N m]")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7, ncol=3)
        axes[-1].set_xlabel("t [s]")
        fig.suptitle("joint torques by control term")
        fig.tight_layout()
        for ext in ("png", "svg"):
            fig.savefig(f"{prefix}_torques.{ext}", dpi=130)
    print(f"wrote {prefix}_phase.png/.svg" + (" and _torques.png/.svg" if "tau1" in d else ""))


if __name__ == "__main__":
    main()
