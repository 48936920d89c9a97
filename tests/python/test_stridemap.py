"""The Python module against the command line and against calculus (issue 20).

Run by ctest (tests/CMakeLists.txt) with Debian's /usr/bin/python3 -m pytest; the environment gives
the module's folder (PYTHONPATH), the command (STRIDEMAP_CLI) and data/ (STRIDEMAP_DATA).
"""
import glob
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import stridemap

CLI = os.environ["STRIDEMAP_CLI"]
DATA = os.environ["STRIDEMAP_DATA"]
CONFIGS = sorted(glob.glob(os.path.join(DATA, "*.yaml")))


def cli_json(*args):
    r = subprocess.run([CLI, *args, "--json"], capture_output=True, text=True)
    assert r.returncode in (0, 1), r.stderr
    return json.loads(r.stdout)


def cli_error(*args):
    r = subprocess.run([CLI, *args], capture_output=True, text=True)
    assert r.returncode == 2, (r.returncode, r.stderr)
    prefix = "stridemap: error: "
    assert r.stderr.startswith(prefix), r.stderr
    return r.stderr[len(prefix):].strip()


@pytest.mark.parametrize("path", CONFIGS, ids=os.path.basename)
def test_analyze_equals_the_commands_json(path):
    a = stridemap.analyze(stridemap.Config(path))
    assert a.report == cli_json("analyze", path)  # every number bit for bit
    if a.converged:
        rep = a.report
        assert np.array_equal(a.fixed_point, rep["fixed_point"])
        # the multipliers are eigenvalues of the monodromy matrix, the eigenvectors its eigenvectors
        J = a.monodromy
        for k, lam in enumerate(a.multipliers):
            v = a.eigenvectors[:, k]
            assert np.linalg.norm(J @ v - lam * v) < 1e-8 * max(1.0, abs(lam))
        # the largest modulus, as hypot (the library's std::abs); numpy's complex abs can differ from
        # it in the last bit (the kneed walker's 0.6551684757578216 vs ...217)
        assert a.spectral_radius == max(np.hypot(a.multipliers.real, a.multipliers.imag))
        assert a.stable == (a.spectral_radius < 1)


def test_config_errors_name_the_key_with_the_commands_message():
    path = os.path.join(DATA, "compass_gait.yaml")
    cfg = stridemap.Config(path)
    with pytest.raises(stridemap.ConfigError) as e:
        cfg.set("ground.slop", 0.05)
    assert "ground.slop" in str(e.value) and "ground.slope" in str(e.value)
    assert str(e.value) == cli_error("analyze", path, "--set", "ground.slop=0.05")
    for key, value, text in [("ground.slope", 99.0, "99"), ("model.a", float("nan"), ".nan"),
                             ("initial.q", [1.0, 2.0, 3.0], "[1, 2, 3]"), ("integrator.method", "rk9", "rk9")]:
        with pytest.raises(stridemap.ConfigError) as e:
            stridemap.analyze(stridemap.Config(path).set(key, value)) if key == "initial.q" else \
                stridemap.Config(path).set(key, value)
        assert key in str(e.value), str(e.value)
    assert issubclass(stridemap.ConfigError, ValueError)
    # a dict goes through the same checks as a file: unknown keys, nesting, the required model.type
    with pytest.raises(stridemap.ConfigError, match="model.leg_mas"):
        stridemap.Config({"model": {"type": "compass_gait", "leg_mas": 5.0}})
    with pytest.raises(stridemap.ConfigError, match="model.type"):
        stridemap.Config({"ground": {"slope": 0.05}})
    with pytest.raises(stridemap.ConfigError, match="ground.slope"):
        stridemap.Config({"model.type": "compass_gait", "ground.slope": "steep"})
    with pytest.raises(stridemap.ConfigError, match="x"):
        stridemap.stride_map(cfg, [0.1, 0.2, 0.3])  # a 4-dimensional map
    cfg.set("ground.slope", 0.05)
    assert cfg["ground.slope"] == 0.05


def test_a_dict_config_equals_its_file():
    path = os.path.join(DATA, "compass_gait.yaml")
    d = {"model": {"type": "compass_gait", "leg_mass": 5.0, "hip_mass": 10.0, "a": 0.5, "b": 0.5},
         "ground.slope": 0.0523598775598, "initial": {"q": [-0.271, 0.542], "qd": [1.092, -0.715]},
         "simulate": {"steps": 20}}
    a, b = stridemap.analyze(stridemap.Config(d)).report, stridemap.analyze(stridemap.Config(path)).report
    assert a == b


@pytest.mark.parametrize("name", ["compass_gait.yaml", "controlled_spline.yaml"])
def test_exact_jacobian_equals_finite_differences_of_stride_map(name):
    cfg = stridemap.Config(os.path.join(DATA, name))
    cfg.set("integrator.rtol", 1e-12).set("integrator.atol", 1e-12)
    m = stridemap.ReturnMap(cfg)
    x = stridemap.analyze(cfg).fixed_point + 1e-3  # off the cycle: the Jacobian is not the monodromy's
    J = m.jacobian(x)
    # central differences of P itself: their error falls as h^2 (a factor 4 per halving) toward the
    # exact Jacobian, until the integrator's noise (~tol / h) takes over below h ~ 1e-5
    def central(h):
        D = np.empty_like(J)
        for j in range(m.dim):
            e = np.zeros(m.dim)
            e[j] = h
            D[:, j] = (m.stride_map(x + e)["x_next"] - m.stride_map(x - e)["x_next"]) / (2 * h)
        return D
    err = [np.abs(J - central(h)).max() for h in (4e-4, 2e-4, 1e-4)]
    assert all(3.0 < err[k] / err[k + 1] < 5.5 for k in range(2)), err
    assert err[-1] < 2e-5 * max(1.0, np.abs(J).max()), err
    ev = m.evaluate(x, jacobian=True)
    assert np.array_equal(ev["jacobian"], J) and ev["ok"]


def test_a_fall_is_a_labelled_result():
    cfg = stridemap.Config(os.path.join(DATA, "compass_gait.yaml"))
    r = stridemap.stride_map(cfg, [0.3, -0.6, 4.0, 3.0])
    assert not r["ok"] and r["outcome"] != "walking" and r["x_next"] is None


@pytest.mark.parametrize("name", ["compass_gait.yaml", "passive_3d.yaml"])
def test_simulate_equals_the_command(name, tmp_path):
    path = os.path.join(DATA, name)
    cfg = stridemap.Config(path)
    assert stridemap.simulate(cfg, record=False)["summary"] == cli_json("simulate", path)
    s = stridemap.simulate(cfg, steps=6)
    subprocess.run([CLI, "simulate", path, "--steps", "6", "--out", str(tmp_path)], check=True, capture_output=True)
    written = json.loads((tmp_path / "summary.json").read_text())
    written.pop("provenance")  # the output file's record of its run, not a result
    assert s["summary"] == written
    n = len(s["t"])
    nq = len(s["coordinates"]) // 2
    assert s["q"].shape == (n, nq) and s["qd"].shape == (n, nq) and np.all(np.diff(s["t"]) >= 0)
    steps = s["summary"]["steps"]
    strikes = [t for t, k in zip(s["events"]["t"], s["events"]["kind"]) if k == "heel_strike"]
    assert np.allclose(strikes, np.cumsum([st["duration"] for st in steps])[:len(strikes)])
    if name == "passive_3d.yaml":  # biped3d: every torque term, N x 3
        assert set(s["torques"]) >= {"tau_dcp", "tau_g", "tau_ef", "tau_lock", "tau_roll", "tau"}
        assert s["torques"]["tau"].shape == (n, 3) and "pitch_energy" in s["energies"]


def test_sweeps_equal_the_commands():
    path = os.path.join(DATA, "compass_gait.yaml")
    cfg = stridemap.Config(path)
    m = stridemap.stability_map(cfg, ("ground.slope", 0.03, 0.05, 2), ("model.hip_mass", 8, 10, 2), threads=2)
    assert m["report"] == cli_json("stability-map", path, "--x", "ground.slope:0.03:0.05:2",
                                   "--y", "model.hip_mass:8:10:2")
    assert m["spectral_radius"].shape == (2, 2) and m["outcome"][0][0] == m["report"]["cells"][0]["outcome"]
    o = stridemap.orbit_diagram(cfg, "ground.slope", 0.06, 0.09, n=4, transient=40, record=8)
    assert o["report"] == cli_json("orbit-diagram", path, "--param", "ground.slope", "--from", "0.06", "--to", "0.09",
                                   "--n", "4", "--transient", "40", "--record", "8")
    o3 = stridemap.orbit_diagram(cfg, "ground.slope", 0.06, 0.09, n=4, transient=40, record=8, chains=2, threads=2)
    assert o3["report"] == cli_json("orbit-diagram", path, "--param", "ground.slope", "--from", "0.06", "--to", "0.09",
                                    "--n", "4", "--transient", "40", "--record", "8", "--chains", "2", "--threads", "1")
    assert np.array_equal(o3["step_time"][:2], o["step_time"][:2])  # the first chain is the sweep's start
    c = stridemap.continue_(cfg, "ground.slope", 0.09, switch_pd=True)
    j = cli_json("continue", path, "--param", "ground.slope", "--to", "0.09", "--switch-pd")
    c["report"].pop("seconds"), j.pop("seconds")  # the run's duration
    assert c["report"] == j
    pd = [b for b in c["branch"]["bifurcations"] if b["type"] == "period_doubling"]
    assert pd and c["period2"] is not None and len(c["branch"]["param"]) == len(j["branch"]["points"])


def test_robustness_equals_the_command():
    path = os.path.join(DATA, "compass_gait.yaml")
    sets = {"robustness.samples": 4, "robustness.steps": 5}
    cfg = stridemap.Config(path)
    for k, v in sets.items():
        cfg.set(k, v)
    args = sum((["--set", f"{k}={v}"] for k, v in sets.items()), [])
    r = stridemap.robustness(cfg, "survival", threads=2)
    assert r["report"] == cli_json("robustness", path, "--measure", "survival", *args)


def test_design_equals_the_command():
    path = os.path.join(DATA, "controlled_spline.yaml")
    cfg = stridemap.Config(path).set("control.energy_feedback.E0", 150.2)
    d = stridemap.design(cfg, ["control.energy_feedback.E0"], {"step_time": 0.725})
    assert d == cli_json("design", path, "--free", "control.energy_feedback.E0", "--target", "step_time=0.725",
                         "--set", "control.energy_feedback.E0=150.2")
    assert d["converged"]


INTERRUPTED = r"""
import sys, time, stridemap
cfg = stridemap.Config(sys.argv[1])
t0 = time.time()
print("start", flush=True)
try:
    stridemap.orbit_diagram(cfg, "ground.slope", 0.03, 0.09, n=400, transient=100000, record=8)
    print("finished")
except KeyboardInterrupt:
    print("KeyboardInterrupt after %.2f s" % (time.time() - t0), flush=True)
# the next call runs normally (the cancellation was cleared)
print(stridemap.analyze(cfg).verdict)
"""


def test_sigint_during_a_long_call_raises_keyboard_interrupt():
    p = subprocess.Popen([sys.executable, "-c", INTERRUPTED, os.path.join(DATA, "compass_gait.yaml")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "start"
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    lines = out.splitlines()
    assert lines[0].startswith("KeyboardInterrupt"), (out, err)
    # stopped within one map evaluation of the signal (sent 1 s after the start), not at the sweep's end
    assert float(lines[0].split()[2]) < 1.0 + 5.0, lines[0]
    assert lines[1] == "stable", (out, err)


def test_a_long_call_releases_the_gil():
    import threading
    cfg = stridemap.Config(os.path.join(DATA, "compass_gait.yaml"))
    count, stop = [0], threading.Event()

    def spin():  # pure Python: runs only while nobody holds the GIL
        while not stop.is_set():
            count[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    time.sleep(0.05)
    before = count[0]
    o = stridemap.orbit_diagram(cfg, "ground.slope", 0.06, 0.09, n=6, transient=200, record=8)
    during = count[0] - before
    stop.set()
    t.join()
    assert len(o["parameter"]) == 6
    assert during > 10000, during  # the other thread went on during the call


def pd_controller(cfg):
    """The PD term of control/pd_reference.hpp, written in Python from the config's control.pd.*."""
    kp, kd = np.array(cfg["control.pd.kp"]), np.array(cfg["control.pd.kd"])
    q_ref, qd_ref = np.array(cfg["control.pd.q_ref"]), np.array(cfg["control.pd.qd_ref"])
    mirror = np.array([-1.0, 1.0, 1.0])  # biped3d's left support reverses the roll

    def controller(t, q, qd, side, locked):
        s = 1.0 if side > 0 else mirror
        return kp * (s * (q_ref + qd_ref * t) - q) + kd * (s * qd_ref - qd)

    return controller


def test_a_python_controller_reproduces_the_built_in_pd():
    builtin_cfg = stridemap.Config(os.path.join(DATA, "controlled_pd.yaml"))
    calls = [0]
    pd = pd_controller(builtin_cfg)

    def counted(*args):
        calls[0] += 1
        return pd(*args)

    py_cfg = builtin_cfg.copy().set("control.terms", ["lc"]).set_controller(counted)
    builtin, python = stridemap.analyze(builtin_cfg), stridemap.analyze(py_cfg)
    assert calls[0] > 1000 and builtin.converged and python.converged
    # The field is the same arithmetic in the same order (the PD's torque is added last in both), so
    # the fixed point is the built-in one to the solver's and integrator's precision (rtol = atol =
    # 1e-10; the stopping test of the Newton iteration 1e-10): 1e-9.
    assert np.max(np.abs(python.fixed_point - builtin.fixed_point)) < 1e-9
    # The exact multipliers use the callable's Jacobian by central differences (relative step 1e-6):
    # the PD is linear, so only rounding remains, eps |tau| / h ~ 1e-8 on entries of order 1e2 of
    # dtau/dx, seen through the sensitivities: 1e-6 on the monodromy matrix and the multipliers.
    assert np.max(np.abs(python.monodromy - builtin.monodromy)) < 1e-6
    assert np.max(np.abs(python.multipliers - builtin.multipliers)) < 1e-6
    assert python.verdict == builtin.verdict == "stable"
    # its finite-difference multipliers involve no derivative of the callable
    assert np.max(np.abs(python.multipliers_finite_differences - builtin.multipliers_finite_differences)) < 1e-6
    # simulate records the callable's torque as tau_user, as the built-in PD's
    s_b, s_p = stridemap.simulate(builtin_cfg, steps=2), stridemap.simulate(py_cfg, steps=2)
    assert (s_b["summary"]["control"], s_p["summary"]["control"]) == (
        "decoupling + gravity + energy_feedback + hip_lock + pd", "decoupling + gravity + energy_feedback + hip_lock + python")
    assert np.max(np.abs(s_p["torques"]["tau_user"] - s_b["torques"]["tau_user"])) < 1e-9
    assert np.max(np.abs(s_b["torques"]["tau_user"][:, 0])) > 1.0


def test_a_python_controller_that_raises_or_misbehaves():
    cfg = stridemap.Config(os.path.join(DATA, "controlled_pd.yaml")).set("control.terms", ["lc"])

    def broken(t, q, qd, side, locked):
        raise ZeroDivisionError("my controller")

    with pytest.raises(stridemap.ControllerError, match="ZeroDivisionError: my controller"):
        stridemap.simulate(cfg.copy().set_controller(broken), steps=1)
    with pytest.raises(stridemap.ControllerError, match="not 3 torques"):
        stridemap.simulate(cfg.copy().set_controller(lambda t, q, qd, side, locked: [0.0, 0.0]), steps=1)
    with pytest.raises(stridemap.ConfigError, match="not callable"):
        cfg.copy().set_controller(3.0)
    passive = stridemap.Config(os.path.join(DATA, "compass_gait.yaml"))
    with pytest.raises(stridemap.ConfigError, match="controller: a controller function acts on biped3d"):
        stridemap.analyze(passive.set_controller(lambda t, q, qd, side, locked: [0.0, 0.0]))
    # None removes it
    removed = cfg.copy().set_controller(broken).set_controller(None)
    assert stridemap.simulate(removed, steps=1)["summary"]["control"] == "decoupling + gravity + energy_feedback + hip_lock"
