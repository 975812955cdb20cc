"""The Ch. 2 geometric controller written again in Python (attitude mode, eq. `aM`
with θ̄_R = 0 and the thrust of eq. `f`) matches the Rust one, input by input, to
round-off over a whole run, and the Rust one stepped through Python flies the same
trace as the harness."""

import numpy as np
import pytest

import slung
from conftest import DATA

G = 9.81
E3 = np.array([0.0, 0.0, 1.0])


def hat(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def vee(m):
    return np.array([m[2, 1], m[0, 2], m[1, 0]])


def exp_so3(w):
    th = np.linalg.norm(w)
    if th < 1e-12:
        return np.eye(3) + hat(w)
    k = hat(w / th)
    return np.eye(3) + np.sin(th) * k + (1.0 - np.cos(th)) * (k @ k)


class GeometricAttitude:
    """R_d(t) = exp(ω t ê), Ω_d = ω e, Ω̇_d = 0; e_R = ½(R_dᵀR − RᵀR_d)^∨,
    e_Ω = Ω − RᵀR_dΩ_d; M = −k_R e_R − k_Ω e_Ω + (RᵀR_dΩ_d)^∧ J RᵀR_dΩ_d;
    A = −k_x e_x − k_v e_v − m g e₃, f = −A·Re₃ (x_d = 0)."""

    def __init__(self, model, axis, period, kx, kv, kr, kw):
        d = model.describe()
        self.m = d["total_mass"]
        self.J = np.asarray(d["vehicles"][0]["inertia"])
        self.e = np.asarray(axis, float) / np.linalg.norm(axis)
        self.rate = 2.0 * np.pi / period
        self.kx, self.kv, self.kr, self.kw = kx, kv, kr, kw

    def step(self, t, s):
        R, W = s["R"], s["Omega"]
        Rd = exp_so3(self.e * (self.rate * t))
        Wd = self.e * self.rate
        rdtr = Rd.T @ R
        eR = 0.5 * vee(rdtr - rdtr.T)
        eW = W - rdtr.T @ Wd
        wr = R.T @ Rd @ Wd
        M = -self.kr * eR - self.kw * eW + np.cross(wr, self.J @ wr)
        A = -self.kx * s["x"] - self.kv * s["v"] - self.m * G * E3
        f = -A @ R[:, 2]
        return np.array([[f, *M]])


@pytest.fixture(scope="module")
def scenario():
    return slung.load_scenario(DATA / "ch2-attitude-track.toml")


def mine(scenario):
    return GeometricAttitude(scenario.model, [1.0, 1.0, 0.0], 2.0, 6.0, 3.0, 0.7, 0.12)


def test_python_reimplementation_matches_rust_inputs_over_a_run(scenario):
    rust = slung.controllers.Geometric(scenario)
    py = mine(scenario)
    plant = slung.AnalyticPlant(scenario.model, scenario.initial_state())
    dt = scenario.control_step
    worst = 0.0
    tilt = 0.0
    for k in range(scenario.steps):
        s = plant.state()
        t = k * dt
        u_py, u_rs = py.step(t, s), rust.step(t, s)
        # Round-off: relative to the size of each input, a few ulps of the terms summed.
        scale = np.array([[abs(u_rs[0, 0]), *([np.abs(u_rs[0, 1:]).max() + 1e-3] * 3)]])
        worst = max(worst, float(np.max(np.abs(u_py - u_rs) / scale)))
        plant.step(u_py, dt)
        tilt = max(tilt, np.arccos(np.clip(s["R"][2, 2], -1, 1)))
    assert worst < 1e-12, worst
    # The run did something: the vehicle turned most of half a turn about e_r.
    assert tilt > 2.0


def test_python_reimplementation_flies_the_harness_run(scenario):
    trace = slung.run(scenario, controller=mine(scenario))
    own = slung.run(scenario)
    assert trace.columns == own.columns
    for c in trace.columns:
        np.testing.assert_allclose(trace[c], own[c], rtol=0, atol=1e-9, err_msg=c)


def test_rust_controller_through_python_is_bit_identical(scenario):
    via_python = slung.run(scenario, controller=slung.controllers.Geometric(scenario))
    own = slung.run(scenario)
    for c in own.columns:
        assert np.array_equal(via_python[c], own[c]), c
    assert via_python.info["controller"].startswith("python:")


def test_controller_kinds_are_checked(scenario):
    with pytest.raises(ValueError, match="not `flexible-cable`"):
        slung.controllers.FlexibleCable(scenario)
    fc = slung.controllers.FlexibleCable(DATA.parents[2] / "scenarios" / "ch3-five-link.toml")
    sc = slung.load_scenario(DATA.parents[2] / "scenarios" / "ch3-five-link.toml")
    u = fc.step(0.0, sc.initial_state())
    assert u.shape == (1, 4) and np.all(np.isfinite(u))
    assert set(fc.diagnostics()) >= {"t"}
