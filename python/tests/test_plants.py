"""Either plant stepped from numpy: states, resets, a Python PD hover controller, the
example."""

import subprocess
import sys

import numpy as np
import pytest

import slung
from conftest import MODELS, ROOT

import pd_hover


@pytest.fixture(scope="module")
def ch3():
    return slung.load_model(MODELS / "ch3-five-link.urdf")


def test_model_describes_itself(ch3):
    d = ch3.describe()
    assert ch3.kind == "quadrotor_cable" and ch3.vehicle_count == 1 and ch3.link_counts == [5]
    assert d["vehicles"][0]["mass"] == pytest.approx(0.5)
    assert [l["mass"] for l in d["vehicles"][0]["cable"]] == pytest.approx([0.1] * 5)
    assert [l["length"] for l in d["vehicles"][0]["cable"]] == pytest.approx([0.1] * 5)
    assert d["total_mass"] == pytest.approx(1.0)
    assert ch3.hover_thrust == pytest.approx(9.81)
    assert np.asarray(d["vehicles"][0]["inertia"]).shape == (3, 3)
    box = slung.load_model(MODELS / "ch4-box.urdf")
    assert box.kind == "multi_quad_payload" and box.describe()["payload"]["mass"] > 0


def test_scenario_describes_itself():
    sc = slung.load_scenario(ROOT / "scenarios" / "ch3-five-link.toml")
    assert sc.name == "ch3-five-link" and sc.controller == "flexible-cable"
    assert sc.control_step == 1e-3 and sc.steps == 10000 and sc.closed_loop
    s = sc.initial_state()
    assert s["x"] == pytest.approx([0.6, -0.7, 0.2])
    assert s["q"].shape == (5, 3) and s["link_x"].shape == (5, 3)
    assert sc.describe()["control"]["kind"] == "flexible-cable"


@pytest.mark.parametrize("cls", [slung.AnalyticPlant, slung.RapierPlant])
def test_state_names_and_reset(ch3, cls):
    plant = cls(ch3)
    s = plant.state()
    assert set(s) >= {"t", "x", "v", "R", "Omega", "q", "omega", "link_x", "link_v"}
    assert s["R"] == pytest.approx(np.eye(3)) and s["q"] == pytest.approx(np.tile([0, 0, 1.0], (5, 1)))
    # Hanging at rest, the link points lie straight below the vehicle, 0.1 m apart (e3 down).
    assert s["link_x"][:, 2] == pytest.approx(0.1 * np.arange(1, 6))
    hover = np.array([[ch3.hover_thrust, 0.0, 0.0, 0.0]])
    for _ in range(50):
        plant.step(hover, 1e-3)
    s = plant.state()
    assert s["t"] == pytest.approx(0.05)
    assert np.abs(s["x"]).max() < 1e-6          # the weight held: nothing moves
    s2 = dict(s, x=s["x"] + [1.0, 2.0, 3.0])
    plant.reset(s2)
    assert plant.state()["x"] == pytest.approx(s2["x"], abs=1e-12)
    assert plant.t == pytest.approx(0.05)


def test_assembly_state_layout():
    box = slung.load_model(MODELS / "ch4-box.urdf")
    plant = slung.AnalyticPlant(box)
    s = plant.state()
    n = box.vehicle_count
    assert s["x"].shape == (n, 3) and s["R"].shape == (n, 3, 3)
    assert len(s["q"]) == n and s["payload_R"].shape == (3, 3)
    plant.reset(s)
    assert plant.state()["payload_x"] == pytest.approx(s["payload_x"])


def test_python_pd_hover_reaches_the_set_point_on_both_plants(ch3):
    target = [0.3, 0.0, 0.0]
    for plant in (slung.AnalyticPlant(ch3), slung.RapierPlant(ch3, substeps=8)):
        pd = pd_hover.HoverPD(ch3, target)
        start = np.linalg.norm(plant.state()["x"] - target)
        miss = pd_hover.fly(plant, pd, seconds=4.0)
        assert start == pytest.approx(0.3)
        assert miss < 0.02, f"{plant.name}: {miss} m from the set point"


def test_the_example_runs():
    r = subprocess.run([sys.executable, str(ROOT / "python" / "examples" / "pd_hover.py")],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "analytic:" in r.stdout and "rapier:" in r.stdout
