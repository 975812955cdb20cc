"""slung from Python: step either plant from numpy, run the harness on a controller
written in Python.

Everything is in the thesis frame (e3 down, gravity +g e3, thrust -f R e3, R body to
inertial, Omega in the body frame, link q from the vehicle toward the payload, omega
inertial), SI units. A state is a dict of numpy arrays (see ``State`` in the stubs and
python/README.md); inputs are an array of shape (n_vehicles, 4), one row
[f, M1, M2, M3] per vehicle.

    import slung
    scenario = slung.load_scenario("scenarios/ch3-five-link.toml")
    trace = slung.run(scenario, plant="analytic", controller=my_controller)
    trace["payload.x"]          # a numpy column
"""

from __future__ import annotations

import os
from typing import Any, Callable, Dict, Mapping, Optional, Sequence, Union

import numpy as np

from . import _slung
from ._slung import (
    AnalyticPlant,
    Model,
    RapierPlant,
    Scenario,
    SimulationError,
    ThesisController,
    load_model,
    load_scenario,
)
from . import controllers

__version__ = _slung.__version__

__all__ = [
    "AnalyticPlant",
    "Model",
    "RapierPlant",
    "Scenario",
    "SimulationError",
    "ThesisController",
    "Trace",
    "controllers",
    "crossval",
    "diff",
    "load_model",
    "load_scenario",
    "read_trace",
    "run",
]

PathLike = Union[str, "os.PathLike[str]"]


class Trace(dict):
    """A trace: a dict of numpy columns named as trace.csv names them (``t``,
    ``quad.x1``, ``payload.x``, ``f``, ...; docs/trace-format.md), in file order.

    ``info`` holds what the run reports (steps, wall time, real-time factor, plant,
    controller) when the trace comes from ``slung.run``; ``path`` the file it was read
    from when it comes from ``slung.read_trace``.
    """

    def __init__(self, columns: Sequence[str], rows: np.ndarray,
                 info: Optional[Dict[str, Any]] = None, path: Optional[str] = None):
        super().__init__((c, np.ascontiguousarray(rows[:, j])) for j, c in enumerate(columns))
        self.columns = list(columns)
        self.info = dict(info or {})
        self.path = path

    def to_numpy(self) -> np.ndarray:
        """The rows as one array (rows x columns), columns in ``self.columns`` order."""
        return np.column_stack([self[c] for c in self.columns])

    def to_pandas(self):
        """The trace as a ``pandas.DataFrame`` (needs pandas installed)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Trace.to_pandas() needs pandas: pip install pandas") from e
        return pd.DataFrame({c: self[c] for c in self.columns})

    def __repr__(self) -> str:
        n = len(self["t"]) if "t" in self else 0
        return f"Trace({len(self.columns)} columns, {n} rows)"


def _scenario(scenario: Union[Scenario, PathLike]) -> Scenario:
    if isinstance(scenario, Scenario):
        return scenario
    return load_scenario(os.fspath(scenario))


Controller = Union[Callable[[float, Dict[str, Any]], Any], Any]


def run(scenario: Union[Scenario, PathLike], plant: str = "analytic",
        controller: Optional[Controller] = None,
        out: Optional[PathLike] = None, format: str = "csv") -> Trace:
    """Runs ``scenario`` on the ``"analytic"`` or ``"rapier"`` plant.

    ``controller``: None flies the scenario's own controller (or input schedule);
    otherwise a callable ``f(t, state) -> inputs`` or an object with a method
    ``step(t, state) -> inputs``, called once per control step with the measured state
    at its start (a dict of numpy arrays) and returning the inputs held over the step,
    shape (n_vehicles, 4). An exception it raises stops the run and is raised here as it
    was; inputs of the wrong shape or not finite raise ``ValueError``.

    ``out``: when given, the directory gets trace.csv, control.csv (the scenario's own
    closed loop) and run.json as ``slung run SCENARIO --out DIR`` writes them; a run
    that fails there leaves trace.failed.csv and run.failed.json. ``format="parquet"``
    writes trace.parquet and control.parquet instead, as ``slung run --format parquet``.

    Raises ``FileNotFoundError`` / ``ValueError`` for a scenario that cannot be read,
    ``slung.SimulationError`` when the run diverges or a plant step fails.
    """
    sc = _scenario(scenario)
    columns, rows, info = _slung.run(sc, plant, controller,
                                     None if out is None else os.fspath(out), format)
    return Trace(columns, rows, info)


def read_trace(path: PathLike) -> Trace:
    """Reads a trace (``trace.csv``, or ``trace.parquet`` from ``slung run --format
    parquet``, told apart by their content) into a ``Trace``. A Parquet file from
    pandas or pyarrow reads too when its columns are float64, the first named ``t``,
    without nulls."""
    p = os.fspath(path)
    columns, rows = _slung.read_trace(p)
    return Trace(columns, rows, path=p)


def diff(a: PathLike, b: PathLike, *, atol: float = 1e-9, rtol: float = 0.0,
         columns: Optional[Sequence[str]] = None, interpolate: bool = False) -> Dict[str, Any]:
    """Compares trace files ``a`` and ``b`` as ``slung diff`` does: per column the
    largest |a - b|, when, and the first time it exceeds atol + rtol max(|a|, |b|).
    Returns a dict with ``agrees`` (True when ``slung diff`` prints SAME),
    ``first_divergence`` ((t, column) or None), ``columns``, ``only_in_a``,
    ``only_in_b``, ``samples``, ``span_mismatch``, ``interpolated``."""
    return _slung.diff(os.fspath(a), os.fspath(b), atol=atol, rtol=rtol,
                       columns=None if columns is None else list(columns),
                       interpolate=interpolate)


def crossval(scenario: Union[Scenario, PathLike], out: PathLike, *,
             ladder: Optional[Sequence[int]] = None, long: bool = False,
             horizon: Optional[float] = None) -> Dict[str, Any]:
    """Cross-validates the scenario (its own controller or schedule) as
    ``slung crossval`` does: the analytic reference against the engine on a ladder of
    substeps; writes crossval.md and its plots to ``out``. Returns a dict with ``pass``
    (the verdict), ``quantities`` (the table: per quantity its errors per rung, order,
    gap, tolerance verdict), ``summary`` (the lines the CLI prints) and ``report``."""
    sc = _scenario(scenario)
    return _slung.crossval(sc, os.fspath(out), ladder=None if ladder is None else list(ladder),
                           long=long, horizon=horizon)
