#!/usr/bin/env python3
"""One compass-gait step map with scipy's solve_ivp (DOP853, events) against stridemap's, same tolerance.

The peer for issue 18's "one step map at rtol = atol = 1e-12" row: the same equations as
include/stridemap/model/compass_gait.hpp (M, Christoffel C, g; Goswami, Thuilot & Espiau 1998) and the
same hybrid step as stridemap's map (legs pass arms the heel strike, then the angular-momentum impact
and the leg swap), integrated by scipy.integrate.solve_ivp(method="DOP853") with terminal events.

It starts both at stridemap's own fixed point (read from `stridemap analyze --json` at the tolerance),
checks that the two maps agree, then times each: scipy in this process (median CPU time of --repeats calls),
stridemap's map by `bench_planar`'s BM_StepMap/compass_rtol_1e12 (median CPU time of 5 repetitions), and prints
the ratio. Run: /usr/bin/python3 bench/bench_scipy_compass.py [--build build] [--repeats 30]
"""
import argparse
import json
import math
import pathlib
import re
import statistics
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

M_LEG, M_HIP, A, B, G = 5.0, 10.0, 0.5, 0.5, 9.81
L = A + B


def make_rhs(slope):
    cp, sp = math.cos(slope), math.sin(slope)
    K = M_LEG * A + (M_HIP + M_LEG) * L
    mb = M_LEG * B

    def rhs(_t, x):
        q0, q1, w0, w1 = x
        c2 = math.cos(q1)
        m00 = M_LEG * A * A + M_HIP * L * L + M_LEG * (L * L + B * B - 2.0 * L * B * c2)
        m01 = M_LEG * (B * B - L * B * c2)
        m11 = M_LEG * B * B
        h = M_LEG * L * B * math.sin(q1)
        s1, c1, s12, c12 = math.sin(q0), math.cos(q0), math.sin(q0 + q1), math.cos(q0 + q1)
        g0 = G * (cp * (-K * s1 + mb * s12) - sp * (K * c1 - mb * c12))
        g1 = G * (cp * mb * s12 + sp * mb * c12)
        r0 = -(h * w1 * w0 + h * (w0 + w1) * w1) - g0
        r1 = -(-h * w0 * w0) - g1
        det = m00 * m11 - m01 * m01
        return [w0, w1, (m11 * r0 - m01 * r1) / det, (-m01 * r0 + m00 * r1) / det]

    return rhs


def kinematics(q):
    s1, c1, s12, c12 = math.sin(q[0]), math.cos(q[0]), math.sin(q[0] + q[1]), math.cos(q[0] + q[1])
    st = np.array([A * s1, A * c1])
    hip = np.array([L * s1, L * c1])
    sw = hip - B * np.array([s12, c12])
    toe = hip - L * np.array([s12, c12])
    Js = np.array([[A * c1, 0.0], [-A * s1, 0.0]])
    Jh = np.array([[L * c1, 0.0], [-L * s1, 0.0]])
    Jw = np.array([[L * c1 - B * c12, -B * c12], [-L * s1 + B * s12, B * s12]])
    return st, hip, sw, toe, Js, Jh, Jw


def cross(r, v):
    return r[1] * v[0] - r[0] * v[1]


def impact(x):
    """Angular momentum about the new foot (whole walker) and about the hip (trailing leg) conserved."""
    qm, qdm = x[:2], x[2:]
    qp = np.array([qm[0] + qm[1], -qm[1]])
    st, hip, sw, toe, Js, Jh, Jw = kinematics(qm)
    stp, hipp, swp, _, Jsp, Jhp, Jwp = kinematics(qp)
    Qm, Qp = np.zeros((2, 2)), np.zeros((2, 2))
    for j in range(2):
        e = np.eye(2)[j]
        Qm[0, j] = (M_LEG * cross(st - toe, Js @ e) + M_HIP * cross(hip - toe, Jh @ e)
                    + M_LEG * cross(sw - toe, Jw @ e))
        Qm[1, j] = M_LEG * cross(st - hip, Js @ e)
        Qp[0, j] = M_LEG * cross(stp, Jsp @ e) + M_HIP * cross(hipp, Jhp @ e) + M_LEG * cross(swp, Jwp @ e)
        Qp[1, j] = M_LEG * cross(swp - hipp, Jwp @ e)
    return np.concatenate([qp, np.linalg.solve(Qp, Qm @ qdm)])


def legs_pass(_t, x):
    return L * (math.sin(x[0]) - math.sin(x[0] + x[1]))


def heel_strike(_t, x):
    return 2.0 * L * math.sin(x[0] + 0.5 * x[1]) * math.sin(0.5 * x[1])


legs_pass.terminal = True
heel_strike.terminal = True
heel_strike.direction = -1.0


def step_map(x, rhs, tol, t_max=5.0):
    """Post-impact state -> next post-impact state, and the step time."""
    a = solve_ivp(rhs, (0.0, t_max), x, method="DOP853", rtol=tol, atol=tol, events=legs_pass)
    t1, x1 = a.t_events[0][0], a.y_events[0][0]
    b = solve_ivp(rhs, (t1, t_max), x1, method="DOP853", rtol=tol, atol=tol, events=heel_strike)
    return impact(b.y_events[0][0]), b.t_events[0][0], a.nfev + b.nfev


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--repeats", type=int, default=30)
    ap.add_argument("--tol", type=float, default=1e-12)
    args = ap.parse_args()
    root = pathlib.Path(__file__).resolve().parent.parent
    build = (root / args.build).resolve()
    cfg = root / "data" / "compass_gait.yaml"
    tol = repr(args.tol)
    rep = json.loads(subprocess.run(
        [str(build / "stridemap"), "analyze", str(cfg), "--json", "--set", "integrator.rtol=" + tol,
         "--set", "integrator.atol=" + tol], check=True, capture_output=True, text=True).stdout)
    x0 = np.array(rep["fixed_point"], dtype=float)  # (q_stance, q_hip, qd_stance, qd_hip) after impact
    slope = float(re.search(r"^\s*slope:\s*([-+0-9.eE]+)", cfg.read_text(), re.M).group(1))
    rhs = make_rhs(slope)
    x1, t_step, nfev = step_map(x0, rhs, args.tol)
    print(f"fixed point (stridemap): {x0}")
    print(f"scipy map of it:         {x1}  |difference| {np.max(np.abs(x1 - x0)):.2e}, step time {t_step:.12f} s,"
          f" {nfev} RHS evaluations")
    times = []
    for _ in range(args.repeats):
        t0 = time.process_time()  # CPU time, as bench_planar's cpu_time: both robust to a loaded machine
        step_map(x0, rhs, args.tol)
        times.append(time.process_time() - t0)
    scipy_us = statistics.median(times) * 1e6
    out = subprocess.run(
        [str(build / "bench_planar"), "--benchmark_filter=BM_StepMap/compass_rtol_1e12$",
         "--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true", "--benchmark_format=json"],
        check=True, capture_output=True, text=True).stdout
    bench = json.loads(out)["benchmarks"]
    ours = next(b for b in bench if b.get("aggregate_name") == "median")
    ours_us = ours["cpu_time"] if ours["time_unit"] == "us" else ours["cpu_time"] / 1e3
    print(f"scipy solve_ivp DOP853 map: median CPU {scipy_us:.0f} us over {args.repeats} calls")
    print(f"stridemap map (bench_planar): median CPU {ours_us:.1f} us ({ours.get('rhs', float('nan')):.0f} RHS)")
    print(f"ratio: stridemap is {scipy_us / ours_us:.0f}x faster")
    return 0


if __name__ == "__main__":
    sys.exit(main())
