"""The thesis' controllers, usable from Python: each is built from a scenario whose
``[controller]`` table configures it (gains, reference, integral terms;
docs/scenario-format.md) and is stepped with ``step(t, state) -> inputs`` like any
Python controller, so it can be wrapped, compared, or handed to ``slung.run``.

    sc = slung.load_scenario("scenarios/ch2-flip.toml")
    geometric = slung.controllers.Geometric(sc)
    u = geometric.step(0.0, sc.initial_state())     # shape (1, 4)
"""

from __future__ import annotations

from ._slung import ThesisController

__all__ = ["Geometric", "FlexibleCable", "PayloadAssembly"]


def _load(scenario):
    from . import _scenario
    return _scenario(scenario)


def Geometric(scenario) -> ThesisController:
    """The Ch. 2 geometric controller of a scenario with ``[controller] kind =
    "geometric"`` (a Scenario or a path)."""
    return ThesisController(_load(scenario), "geometric")


def FlexibleCable(scenario) -> ThesisController:
    """The Ch. 3 flexible-cable controller of a scenario with ``[controller] kind =
    "flexible-cable"`` (a Scenario or a path)."""
    return ThesisController(_load(scenario), "flexible-cable")


def PayloadAssembly(scenario) -> ThesisController:
    """The Ch. 4 payload-assembly controller of an assembly scenario with a
    ``[controller]`` (a Scenario or a path)."""
    return ThesisController(_load(scenario), "payload-assembly")
