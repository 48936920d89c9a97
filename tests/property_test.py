#!/usr/bin/env python3
# Property test of the command line (issue 16 part 5): random configs drawn within the registry's
# documented key bounds (`stridemap keys --markdown`), for the three models, never crash or hang:
# `analyze --json` (and some `simulate --json`) exit 0, 1 or 2 within a timeout, with one parseable
# JSON document on stdout unless the config was refused (exit 2, with a message on stderr).
# Seeded and deterministic. Usage: property_test.py STRIDEMAP DATA_DIR [N [SEED [TIMEOUT]]]
# TIMEOUT is CPU seconds per run (prlimit), so that a loaded machine does not fail it; a run that
# sits without using CPU (a deadlock) is caught by a wall-clock limit of 10 x TIMEOUT.
import concurrent.futures
import json
import math
import os
import random
import re
import signal
import subprocess
import sys
import tempfile

exe, data = sys.argv[1], sys.argv[2]
N = int(sys.argv[3]) if len(sys.argv) > 3 else 60
SEED = int(sys.argv[4]) if len(sys.argv) > 4 else 16
TIMEOUT = float(sys.argv[5]) if len(sys.argv) > 5 else 20.0

# The keys `analyze` and `simulate` read; robustness.* and the disturbance samplers are other commands'.
PREFIXES = ("model.", "ground.", "control.", "initial.", "falls.", "section.", "integrator.",
            "disturbance.plant.", "disturbance.torque.limit", "simulate.")
BASES = {"compass_gait": "compass_gait.yaml", "simplest_walker": "simplest_walker.yaml",
         "biped3d": ["passive_3d.yaml", "controlled_spline.yaml", "controlled_empirical.yaml"]}


def registry():
    md = subprocess.run([exe, "keys", "--markdown"], capture_output=True, text=True, check=True).stdout
    keys = {}
    for line in md.splitlines():
        cells = [c.strip() for c in line.split("|")[1:-1]]
        if len(cells) != 5 or not cells[0].startswith("`"):
            continue
        key, default, bounds, doc = cells[0].strip("`"), cells[2], cells[3], cells[4]
        if not key.startswith(PREFIXES) or key == "model.type":
            continue
        m = re.fullmatch(r"\[(\S+), (\S+)\]", bounds)
        keys[key] = {"default": default, "doc": doc,
                     "lo": float(m.group(1)) if m else None, "hi": float(m.group(2)) if m else None,
                     "choices": None if m else [c.strip() for c in bounds.split(",") if c.strip()]}
    return keys


def applies(key, spec, model):
    # Keys documented as one model's are only varied for that model (others ignore them anyway).
    for name in ("biped3d", "compass_gait", "simplest_walker"):
        if spec["doc"].startswith(name + ":") and name != model:
            return False
    if model != "biped3d" and key.startswith(("control.", "disturbance.", "initial.side")):
        return False
    return True


def draw_number(rng, lo, hi, near, integer):
    if near is not None and rng.random() < 0.5:
        v = near * rng.uniform(0.8, 1.2) if near != 0 else rng.uniform(-0.05, 0.05) * (hi - lo)
    elif lo > 0 and hi / lo > 100:
        v = math.exp(rng.uniform(math.log(lo), math.log(hi)))  # wide positive ranges: log-uniform
    else:
        v = rng.uniform(lo, hi)
    v = min(max(v, lo), hi)
    return str(int(round(v))) if integer else repr(v)


def draw(rng, key, spec, model):
    if key == "simulate.steps":
        return str(rng.randint(1, 30))  # a run's length, not a property: bounded for the test's time
    if spec["choices"] is not None:
        if key == "control.terms":
            return "[" + ", ".join(c for c in spec["choices"] if rng.random() < 0.3) + "]"
        return rng.choice(spec["choices"]) if spec["choices"] else None
    lo, hi = spec["lo"], spec["hi"]
    if key in ("initial.q", "initial.qd"):
        n = 3 if model == "biped3d" else 2
        return "[" + ", ".join(draw_number(rng, lo, hi, None, False) for _ in range(n)) + "]"
    if key.startswith("disturbance."):
        return "[" + ", ".join(draw_number(rng, lo, hi, 1.0 if "scale" in key else None, False)
                               for _ in range(3)) + "]"
    try:
        near = float(spec["default"])
    except ValueError:
        near = None
    integer = lo == round(lo) and hi == round(hi) and near is not None and near == round(near) and (
        "steps" in key or "period" in key)
    return draw_number(rng, lo, hi, near, integer)


def case(i, keys, rng):
    model = ("compass_gait", "simplest_walker", "biped3d")[i % 3]
    base = BASES[model]
    base = rng.choice(base) if isinstance(base, list) else base
    candidates = sorted(k for k, s in keys.items() if applies(k, s, model))
    sets = []
    for key in rng.sample(candidates, rng.randint(1, 3)):
        v = draw(rng, key, keys[key], model)
        if v is not None:
            sets += ["--set", key + "=" + v]
    command = "simulate" if i % 5 == 4 else "analyze"
    return command, base, sets


def run(i, command, base, sets):
    limit = ["prlimit", f"--cpu={TIMEOUT:.0f}:{TIMEOUT + 5:.0f}", "--"]
    args = limit + [exe, command, os.path.join(data, base), "--json"] + sets
    out_dir = None
    if command == "simulate":
        out_dir = tempfile.mkdtemp(prefix="stridemap_property_")
        args += ["--out", out_dir]
    try:
        p = subprocess.run(args, capture_output=True, text=True, timeout=10 * TIMEOUT)
    except subprocess.TimeoutExpired:
        return f"case {i}: hung: no exit after {10 * TIMEOUT:.0f} s wall clock"
    finally:
        if out_dir:
            subprocess.run(["rm", "-rf", out_dir])
    if p.returncode in (-signal.SIGXCPU, -signal.SIGKILL):
        return f"case {i}: over its budget of {TIMEOUT:.0f} CPU seconds"
    if p.returncode < 0:
        return f"case {i}: killed by signal {-p.returncode}\n{p.stderr[-2000:]}"
    if p.returncode not in (0, 1, 2):
        return f"case {i}: exit {p.returncode}\n{p.stderr[-2000:]}"
    if p.returncode == 2:
        return None if p.stderr.strip() else f"case {i}: exit 2 without a message"
    try:
        json.loads(p.stdout)
    except ValueError as e:
        return f"case {i}: stdout is not one JSON document ({e})\n{p.stdout[:500]}"
    return None


def main():
    keys = registry()
    rng = random.Random(SEED)
    cases = [case(i, keys, rng) for i in range(N)]
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        results = list(pool.map(lambda ic: run(ic[0], *ic[1]), enumerate(cases)))
    failures = 0
    for i, (result, (command, base, sets)) in enumerate(zip(results, cases)):
        if result:
            failures += 1
            print(f"FAIL {result}\n  stridemap {command} data/{base} --json {' '.join(sets)}")
    print(f"{N - failures}/{N} random configs (seed {SEED}) ended in a labelled outcome")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
