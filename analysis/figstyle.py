"""What every stridemap figure shares: CSVs read with their units, axis labels with units, one
colour-blind-safe palette, and saving that never clips a label and records what the figure shows.

CSV headers name columns "name [unit]" (docs/conventions.md, "Units"); read_csv returns rows keyed by
the bare name and the units apart. save() writes PREFIX.png and PREFIX.svg (tight bounding box: no
label outside the image) and PREFIX.labels.json: per axes its labels, scales, legend entries and how
many plotted points lie under the legend (tests/plots_test.sh checks units and that this is 0).
"""
import csv
import json
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Okabe & Ito (2008), "Color universal design": distinguishable under the common colour-vision deficiencies.
OKABE_ITO = {"black": "#000000", "orange": "#E69F00", "sky": "#56B4E9", "green": "#009E73", "yellow": "#F0E442",
             "blue": "#0072B2", "vermillion": "#D55E00", "purple": "#CC79A7", "grey": "#999999"}
CYCLE = [OKABE_ITO[k] for k in ("blue", "vermillion", "green", "orange", "purple", "sky", "black", "yellow")]
STABLE, UNSTABLE = OKABE_ITO["blue"], OKABE_ITO["vermillion"]
# the bifurcations, named and marked alike in every figure
BIFURCATION = {
    "fold": dict(color=OKABE_ITO["green"], marker="s", label="fold"),
    "period_doubling": dict(color=OKABE_ITO["vermillion"], marker="o", label="period doubling"),
    "neimark_sacker": dict(color=OKABE_ITO["purple"], marker="D", label="Neimark-Sacker"),
    "branch_point": dict(color=OKABE_ITO["orange"], marker="^", label="branch point"),
    "event_sequence_changed": dict(color=OKABE_ITO["grey"], marker="v", label="event sequence change"),
    "event_sequence_change": dict(color=OKABE_ITO["grey"], marker="v", label="event sequence change"),
}

# the codimension-two points (Codim2Point::type, continuation/bifurcation_curve.hpp), marked and named
# alike in every figure: marker, short name (beside a curve), full name (a legend)
CODIM2 = {
    "resonance_1_1": ("s", "1:1", "1:1 resonance"), "resonance_1_2": ("D", "1:2", "1:2 resonance"),
    "resonance_1_3": ("^", "1:3", "1:3 resonance"), "resonance_1_4": ("v", "1:4", "1:4 resonance"),
    "fold_flip": ("P", "fold-flip", "fold-flip"), "fold_neimark_sacker": ("X", "fold-NS", "fold-Neimark-Sacker"),
    "flip_neimark_sacker": ("X", "flip-NS", "flip-Neimark-Sacker"),
    "double_neimark_sacker": ("*", "double NS", "double Neimark-Sacker"), "cusp": ("o", "cusp", "cusp"),
    "generalised_flip": ("o", "GPD", "generalised flip"), "chenciner": ("o", "Chenciner", "Chenciner"),
}

plt.rcParams.update({"axes.prop_cycle": matplotlib.cycler(color=CYCLE), "font.size": 10, "axes.titlesize": 10,
                     "legend.fontsize": 8, "savefig.dpi": 150})

_UNIT = re.compile(r"^(.*?) \[(.*)\]$")


def split_unit(column):
    """'t [s]' -> ('t', 's'); 'outcome' -> ('outcome', '')."""
    m = _UNIT.match(column)
    return (m.group(1), m.group(2)) if m else (column, "")


def read_csv(path):
    """(rows, units): rows as dicts keyed by the bare column names (after the '#' provenance lines)."""
    with open(path) as f:
        reader = csv.reader(l for l in f if not l.startswith("#"))
        header = next(reader, None)
        if header is None:
            raise SystemExit(f"{path}: no header line")
        names, units = zip(*(split_unit(h) for h in header))
        rows = [dict(zip(names, r)) for r in reader]
    return rows, dict(zip(names, units))


def label(name, unit):
    """An axis label: 'name [unit]', or the bare name for a dimensionless quantity."""
    return f"{name} [{unit}]" if unit else name


def key_label(key, units, fallback=""):
    """A config key's axis label with its unit (from a CSV's units, else `fallback`)."""
    return label(key, units.get(key, fallback))


def _legend_overlap(ax, legend):
    """Plotted points (lines, markers, scatter offsets) that fall under the legend's box."""
    box, inside = legend.get_window_extent(), ax.bbox  # points outside the axes are clipped, not drawn
    n = 0
    for line in ax.get_lines():
        xy = line.get_xydata()
        if len(xy) == 0 or not line.get_visible():
            continue
        for x, y in ax.transData.transform(xy):
            n += box.contains(x, y) and inside.contains(x, y)
    for coll in ax.collections:
        off = coll.get_offsets()
        if len(off) == 0:
            continue
        for x, y in coll.get_offset_transform().transform(off):
            n += box.contains(x, y) and inside.contains(x, y)
    return int(n)


def _too_long(fig, ax):
    """Axis labels reaching past the figure's edge along their own direction (a y label above its top or
    below its bottom, an x label past its sides): cut off, whatever the bounding box."""
    r = fig.canvas.get_renderer()
    out = []
    for t, lo, hi in ((ax.yaxis.label, "y0", "y1"), (ax.xaxis.label, "x0", "x1")):
        e = t.get_window_extent(r)
        span = getattr(fig.bbox, hi) - getattr(fig.bbox, lo)
        margin = 0.04 * span  # the edge itself is no safe place either (tight bounding boxes round)
        # longer than its axes by much: it runs into the neighbouring axes' label
        own = getattr(ax.bbox, hi) - getattr(ax.bbox, lo)
        if t.get_text() and (getattr(e, lo) < getattr(fig.bbox, lo) + margin or getattr(e, hi) > getattr(fig.bbox, hi) - margin
                             or getattr(e, hi) - getattr(e, lo) > 1.15 * own):
            out.append(t.get_text())
    return out


def save(fig, prefix, extra=None):
    """PREFIX.png/.svg and PREFIX.labels.json (what the figure shows, for tests and readers)."""
    fig.canvas.draw()
    axes = []
    for ax in fig.axes:
        if ax.get_label() == "<colorbar>":
            axes.append({"colorbar": ax.get_ylabel() or ax.get_xlabel()})
            continue
        leg = ax.get_legend()
        axes.append({"title": ax.get_title(), "xlabel": ax.get_xlabel(), "ylabel": ax.get_ylabel(),
                     "xscale": ax.get_xscale(), "yscale": ax.get_yscale(),
                     "legend": [t.get_text() for t in leg.get_texts()] if leg else [],
                     "legend_overlap": _legend_overlap(ax, leg) if leg else 0, "too_long": _too_long(fig, ax)})
    if any(a.get("too_long") for a in axes):
        print(f"{prefix}: labels longer than the figure: {[a['too_long'] for a in axes if a.get('too_long')]}")
    info = {"suptitle": fig._suptitle.get_text() if fig._suptitle else "", "axes": axes}
    info.update(extra or {})
    for ext in ("png", "svg"):
        fig.savefig(f"{prefix}.{ext}", bbox_inches="tight")
    with open(f"{prefix}.labels.json", "w") as f:
        json.dump(info, f, indent=1)
    plt.close(fig)
    return f"{prefix}.png"


def symlog_if_spiky(ax, values):
    """A symmetric log axis where a few values dwarf the rest by decades (the empirical roll law's
    torque peaks at the leg switch, thousands of N m against tens): both stay readable."""
    a = sorted(abs(v) for v in values if v == v)
    if not a or a[-1] == 0:
        return
    typical = a[int(0.9 * (len(a) - 1))]
    if a[-1] > 30 * max(typical, 1e-12):
        ax.set_yscale("symlog", linthresh=max(typical, 1e-12), linscale=3)


def outside_legend(ax, **kw):
    """A legend beside the axes (never over the data)."""
    return ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, **kw)
