"""Bad inputs raise the right exceptions with the CLI's messages, and never take the
interpreter down."""

import subprocess

import numpy as np
import pytest

import slung
from conftest import DATA, MODELS, SCENARIOS

TRACK = DATA / "ch2-attitude-track.toml"


def cli_error(cli, *args):
    r = subprocess.run([cli, *map(str, args)], capture_output=True, text=True)
    assert r.returncode != 0
    return r.stderr


def test_missing_files_raise_file_not_found(cli, tmp_path):
    missing = tmp_path / "nope.toml"
    with pytest.raises(FileNotFoundError) as e:
        slung.load_scenario(missing)
    assert str(e.value) in cli_error(cli, "run", missing, "--out", tmp_path / "o")
    with pytest.raises(FileNotFoundError):
        slung.load_model(tmp_path / "nope.urdf")
    with pytest.raises(FileNotFoundError) as e:
        slung.read_trace(tmp_path / "nope.csv")
    assert str(e.value) in cli_error(cli, "diff", tmp_path / "nope.csv", tmp_path / "nope.csv")
    with pytest.raises(FileNotFoundError):
        slung.run(missing)


def test_bad_scenario_raises_value_error_with_the_cli_message(cli, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(TRACK.read_text().replace("control_step = 0.001", "control_step = -1.0")
                   .replace("../../../models", str(MODELS)))
    with pytest.raises(ValueError) as e:
        slung.load_scenario(bad)
    assert "control_step" in str(e.value)
    assert str(e.value) in cli_error(cli, "run", bad, "--out", tmp_path / "o")
    garbage = tmp_path / "garbage.toml"
    garbage.write_text("this is [[ not toml")
    with pytest.raises(ValueError):
        slung.load_scenario(garbage)


def test_bad_plant_inputs():
    model = slung.load_model(MODELS / "ch3-five-link.urdf")
    plant = slung.AnalyticPlant(model)
    hover = [model.hover_thrust, 0.0, 0.0, 0.0]
    with pytest.raises(ValueError, match=r"expected shape \(1, 4\)"):
        plant.step(np.zeros((2, 4)), 1e-3)
    with pytest.raises(ValueError, match=r"expected shape"):
        plant.step(np.zeros(3), 1e-3)
    with pytest.raises(ValueError, match="not a finite number"):
        plant.step([np.nan, 0, 0, 0], 1e-3)
    with pytest.raises(TypeError):
        plant.step("thrust", 1e-3)
    with pytest.raises(ValueError, match="expected shape"):
        plant.step(None, 1e-3)
    for dt in (-1e-3, 0.0, float("nan")):
        with pytest.raises(ValueError):
            plant.step(hover, dt)
    plant.step(hover, 1e-3)                  # still usable
    s = plant.state()
    with pytest.raises(ValueError, match="initial state"):
        plant.reset(dict(s, R=2 * np.eye(3)))
    with pytest.raises(ValueError, match="expected shape"):
        plant.reset(dict(s, q=np.zeros((4, 3))))
    with pytest.raises(ValueError, match="no `Omega`"):
        plant.reset({k: v for k, v in s.items() if k != "Omega"})
    with pytest.raises(TypeError):
        plant.reset([1, 2, 3])
    with pytest.raises(ValueError, match="solver"):
        slung.AnalyticPlant(model, solver="magic")
    with pytest.raises(ValueError):
        slung.RapierPlant(model, substeps=0)
    with pytest.raises(ValueError, match="plant"):
        slung.run(TRACK, plant="mujoco")


def test_a_plant_that_diverges_raises_simulation_error():
    model = slung.load_model(MODELS / "ch2-quadrotor.urdf")
    plant = slung.AnalyticPlant(model)
    with pytest.raises(slung.SimulationError):
        for _ in range(100000):
            plant.step([0.0, 1e9, 0.0, 0.0], 1e-3)


class Boom(Exception):
    pass


def test_controller_failures():
    def raises(t, s):
        if t > 0.01:
            raise Boom("the controller's own error")
        return [9.81 * 0.755, 0, 0, 0]

    with pytest.raises(Boom, match="own error"):
        slung.run(TRACK, controller=raises)
    with pytest.raises(ValueError, match=r"expected shape \(1, 4\)"):
        slung.run(TRACK, controller=lambda t, s: np.zeros(5))
    with pytest.raises(ValueError, match="not a finite number"):
        slung.run(TRACK, controller=lambda t, s: [np.inf, 0, 0, 0])
    with pytest.raises(ValueError, match="expected shape"):
        slung.run(TRACK, controller=lambda t, s: None)
    with pytest.raises(TypeError):
        slung.run(TRACK, controller=lambda: [0, 0, 0, 0])   # wrong signature
    with pytest.raises(TypeError, match="callable"):
        slung.run(TRACK, controller=42)


def test_a_run_that_diverges_raises_simulation_error(tmp_path):
    with pytest.raises(slung.SimulationError, match="diverged"):
        slung.run(TRACK, controller=lambda t, s: [1e7, 0, 0, 0])
    with pytest.raises(slung.SimulationError, match="diverged"):
        slung.run(TRACK, controller=lambda t, s: [1e7, 0, 0, 0], out=tmp_path)
    assert (tmp_path / "trace.failed.csv").exists() and not (tmp_path / "trace.csv").exists()


def test_controller_objects_with_step():
    class Hover:
        def __init__(self):
            self.calls = 0

        def step(self, t, s):
            self.calls += 1
            return np.array([[9.81 * 0.755, 0.0, 0.0, 0.0]])

    h = Hover()
    trace = slung.run(TRACK, controller=h)
    sc = slung.load_scenario(TRACK)
    assert h.calls == sc.steps
    assert len(trace["t"]) == sc.steps // sc.output_every + 1
