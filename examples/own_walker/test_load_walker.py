"""The out-of-tree walker in the Python module (issue 20: a user's own walker through the C++
interface, importable once built): stridemap.load_walker registers the example's library
rod_leg_walker, and Config/analyze/ReturnMap/simulate run on it as on a shipped walker.

Run by .ci/out-of-tree-test.sh (the ctest out_of_tree_walker) with /usr/bin/python3 -m pytest; the
environment gives the module's folder (PYTHONPATH), the walker library (OWN_WALKER_LIBRARY), the
example's command line (OWN_WALKER_CLI) and its config (OWN_WALKER_CONFIG).
"""
import json
import math
import os
import subprocess

import numpy as np
import pytest

import stridemap

LIBRARY = os.environ["OWN_WALKER_LIBRARY"]
CLI = os.environ["OWN_WALKER_CLI"]
CONFIG = os.environ["OWN_WALKER_CONFIG"]


@pytest.fixture(scope="module")
def walker():
    with pytest.raises(ImportError, match="no-such-walker.so"):  # a clear error, nothing registered
        stridemap.load_walker("/nonexistent/no-such-walker.so")
    assert stridemap.load_walker(LIBRARY) == ["rod_leg_walker"]
    return stridemap.Config(CONFIG)


def test_analyze_equals_the_walkers_command_line(walker):
    a = stridemap.analyze(walker)
    r = subprocess.run([CLI, "analyze", CONFIG, "--json"], capture_output=True, text=True, check=True)
    assert a.report == json.loads(r.stdout)  # the same library code, bit for bit
    assert a.report["model"] == "rod_leg_walker" and a.stable
    assert a.report["exact_vs_finite_difference"] < 1e-6
    J = a.monodromy
    for k, lam in enumerate(a.multipliers):  # multipliers: eigenvalues of the monodromy matrix
        v = a.eigenvectors[:, k]
        assert np.linalg.norm(J @ v - lam * v) < 1e-8 * max(1.0, abs(lam))


def test_exact_jacobian_equals_central_differences(walker):
    cfg = walker.copy().set("integrator.rtol", 1e-12).set("integrator.atol", 1e-12)
    m = stridemap.ReturnMap(cfg)
    x = m.initial_state() + 1e-3  # off the cycle: the Jacobian is not the monodromy's
    J = m.jacobian(x)

    # central differences: their error falls as h^2 (a factor 4 per halving) toward the exact
    # Jacobian (sensitivities and saltation matrices), until the integrator's noise takes over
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


def test_simulate_walks_and_loses_at_impact_what_gravity_gave(walker):
    s = stridemap.simulate(walker, steps=10)
    assert s["summary"]["model"] == "rod_leg_walker" and s["summary"]["steps_completed"] == 10
    last = s["summary"]["steps"][-1]
    gained = (2 * walker["model.rod_mass"] + walker["model.pelvis"]) * walker["model.g"] * last["step_length"] * \
        math.sin(walker["ground.slope"])
    assert abs(last["kinetic_energy_loss"] - gained) < 1e-7 * gained


def test_its_keys_are_checked_like_a_shipped_walkers(walker):
    with pytest.raises(stridemap.ConfigError, match="model.rod_mass"):
        walker.copy().set("model.rod_mass", -1.0)
    with pytest.raises(RuntimeError, match="rod_leg_walker"):  # the registry is fixed once read
        stridemap.load_walker(LIBRARY)
