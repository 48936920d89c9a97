#!/usr/bin/python3
"""Branch (bifurcation) diagram from `stridemap continue CONFIG --param KEY --to V --out DIR`.

Usage: /usr/bin/python3 analysis/plot_branch.py DIR [--y COLUMN]
Writes DIR/branch.png/.svg: COLUMN (default step_length) of every branch in DIR (branch.csv and, with
--switch-pd, branch_period2.csv) against the parameter, stable parts solid, unstable dashed, with the
bifurcations of bifurcations.json marked; below, the moduli of the multipliers with the unit level; and
DIR/multipliers.png/.svg, the multipliers of each branch point in the complex plane.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MARK = {"fold": ("s", "tab:green"), "period_doubling": ("o", "tab:red"), "neimark_sacker": ("D", "tab:purple"),
        "branch_point": ("^", "tab:olive"), "event_sequence_change": ("v", "tab:orange")}


def load(path):
    with open(path) as f:
        return list(csv.DictReader(l for l in f if not l.startswith("#")))  # after the provenance lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--y", default="step_length")
    a = ap.parse_args()
    files = [f for f in ("branch.csv", "branch_period2.csv") if os.path.exists(os.path.join(a.dir, f))]
    if not files:
        sys.exit(f"no branch.csv in {a.dir}: run `stridemap continue ... --out {a.dir}` first")
    fig, (ax, am) = plt.subplots(2, 1, figsize=(8, 7), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    figc, axc = plt.subplots(figsize=(5, 5))
    t = [2 * math.pi * k / 400 for k in range(401)]
    axc.plot([math.cos(x) for x in t], [math.sin(x) for x in t], "k", lw=0.8)
    param = None
    for fname, colour in zip(files, ("tab:blue", "tab:red")):
        rows = load(os.path.join(a.dir, fname))
        param = list(rows[0])[0]
        if a.y not in rows[0]:
            sys.exit(f"column {a.y} not in {fname}; columns: {', '.join(rows[0])}")
        p = [float(r[param]) for r in rows]
        y = [float(r[a.y]) for r in rows]
        st = [r["stable"] == "1" for r in rows]
        label = "period 1" if fname == "branch.csv" else "period 2"
        for k in range(len(p) - 1):
            ax.plot(p[k:k + 2], y[k:k + 2], color=colour, lw=1.8 if st[k] and st[k + 1] else 1.0,
                    ls="-" if st[k] and st[k + 1] else "--", label=label if k == 0 else None)
        nm = sum(1 for c in rows[0] if c.startswith("mult") and c.endswith("_re"))
        for m in range(1, nm + 1):
            mod = [math.hypot(float(r[f"mult{m}_re"]), float(r[f"mult{m}_im"])) for r in rows]
            am.plot(p, mod, ".", color=colour, markersize=3)
            axc.plot([float(r[f"mult{m}_re"]) for r in rows], [float(r[f"mult{m}_im"]) for r in rows], ".",
                     color=colour, markersize=3)
    am.axhline(1.0, color="k", lw=0.8)
    bif_path = os.path.join(a.dir, "bifurcations.json")
    if os.path.exists(bif_path):
        with open(bif_path) as f:
            bifs = json.load(f).get("bifurcations", [])
        for b in bifs:
            kind = b.get("type", b.get("kind", ""))
            marker, colour = MARK.get(kind, ("x", "k"))
            ax.axvline(b["p"], color=colour, lw=0.6, ls=":")
            ax.annotate(f"{kind.replace('_', ' ')}\n{b['p']:.6g}", (b["p"], ax.get_ylim()[1]),
                        fontsize=7, color=colour, va="top", rotation=90)
    ax.set_ylabel(a.y)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("branches: solid stable, dashed unstable", fontsize=9)
    am.set_ylabel("|multipliers|")
    # the branch's own name for its parameter (the CSV's first column is only "param")
    branch_json = os.path.join(a.dir, "branch.json")
    if os.path.exists(branch_json):
        with open(branch_json) as f:
            param = json.load(f).get("branch", {}).get("parameter", param)
    am.set_xlabel(param)
    am.grid(alpha=0.3)
    fig.tight_layout()
    axc.set_aspect("equal")
    axc.grid(alpha=0.3)
    axc.set_title("multipliers along the branches", fontsize=9)
    figc.tight_layout()
    for e in ("png", "svg"):
        fig.savefig(os.path.join(a.dir, f"branch.{e}"), dpi=130)
        figc.savefig(os.path.join(a.dir, f"multipliers.{e}"), dpi=130)
    print(f"wrote {a.dir}/branch.png/.svg and multipliers.png/.svg")


if __name__ == "__main__":
    main()
