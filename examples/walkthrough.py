"""stridemap from Python (docs/python.md): the main job, a branch diagram and a robustness sweep.
Run from the top of the tree: /usr/bin/python3 examples/walkthrough.py [OUT.png]"""
import sys
import matplotlib; matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import stridemap

a = stridemap.analyze(stridemap.Config("data/controlled_spline.yaml"))           # the paper's Fig. 6 gait
print(a.verdict, "spectral radius %.6f" % a.spectral_radius, "multipliers", np.round(a.multipliers, 6))

cg = stridemap.Config("data/compass_gait.yaml")                                 # branch in the slope
c = stridemap.continue_(cg, "ground.slope", 0.09, switch_pd=True)
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
for b, name in ((c["branch"], "period 1"), (c["period2"], "period 2")):
    for stable, style in ((True, "-"), (False, "--")):  # each stretch joined to its neighbours' points
        m = b["stable"] == stable; m = m | np.r_[m[1:], False] | np.r_[False, m[:-1]]
        ax1.plot(b["param"], np.where(m, b["x"][:, 0], np.nan), style, label=f"{name}, {'stable' if stable else 'unstable'}")
for f in c["branch"]["bifurcations"] + c["period2"]["bifurcations"]:
    ax1.axvline(f["p"], color="gray", lw=0.5); print(f["type"], "at slope", f["p"])
ax1.set(xlabel="ground.slope [rad]", ylabel="q1 after heel strike [rad]", title="compass gait branch"); ax1.legend()

r = stridemap.robustness(cg.copy().set("robustness.steps", 15), "push_limit",       # largest push survived
                         along=("ground.slope", 0.03, 0.07, 5))
for d in ("forward", "backward"):
    ax2.plot(r["columns"]["param"], r["columns"][d + "_min"], "o-", label=d)
ax2.set(xlabel="ground.slope [rad]", ylabel="largest push survived [N s]", title="push limit along the branch"); ax2.legend()
fig.tight_layout(); fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "walkthrough.png", dpi=110)
