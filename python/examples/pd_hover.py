"""A hover PD controller written in Python, flown on both plants.

The Ch. 3 vehicle (a 0.5 kg quadrotor with a cable of five 0.1 kg links) starts at
rest 0.3 m from the set point with its cable hanging straight down; a position PD
on the total mass sets the thrust direction, and an attitude PD on SO(3) turns the
vehicle to it. Each plant is stepped by hand at 1 ms for 4 s, and the distance of the
vehicle from the set point is printed.

    python python/examples/pd_hover.py
"""

from __future__ import annotations

import pathlib
import sys

import numpy as np

import slung

ROOT = pathlib.Path(__file__).resolve().parents[2]
E3 = np.array([0.0, 0.0, 1.0])
G = 9.81


def vee(m: np.ndarray) -> np.ndarray:
    return np.array([m[2, 1], m[0, 2], m[1, 0]])


class HoverPD:
    """Hover at `target` (thesis frame, e3 down): thrust f along -R e3, moment M."""

    def __init__(self, model: slung.Model, target, kx=4.0, kv=3.0, kr=0.4, kw=0.08):
        d = model.describe()
        self.mass = d["total_mass"]                  # the thrust carries the cable too
        self.J = np.asarray(d["vehicles"][0]["inertia"])
        self.target = np.asarray(target, dtype=float)
        self.kx, self.kv, self.kr, self.kw = kx, kv, kr, kw

    def step(self, t: float, s: dict) -> np.ndarray:
        R, W = s["R"], s["Omega"]
        # The force the rotors must make: M a = -kx e_x - kv e_v against gravity.
        a = self.mass * G * E3 + self.kx * (s["x"] - self.target) + self.kv * s["v"]
        b3 = a / np.linalg.norm(a)
        b2 = np.cross(b3, [1.0, 0.0, 0.0])
        b2 /= np.linalg.norm(b2)
        Rd = np.column_stack([np.cross(b2, b3), b2, b3])
        eR = 0.5 * vee(Rd.T @ R - R.T @ Rd)
        M = -self.kr * eR - self.kw * W + np.cross(W, self.J @ W)
        f = a @ (R @ E3)
        return np.array([[f, *M]])


def fly(plant, controller: HoverPD, seconds: float = 4.0, dt: float = 1e-3) -> float:
    for _ in range(int(round(seconds / dt))):
        s = plant.state()
        plant.step(controller.step(s["t"], s), dt)
    return float(np.linalg.norm(plant.state()["x"] - controller.target))


def main() -> int:
    model = slung.load_model(ROOT / "models" / "ch3-five-link.urdf")
    target = [0.3, 0.0, 0.0]
    worst = 0.0
    for plant in (slung.AnalyticPlant(model), slung.RapierPlant(model, substeps=8)):
        start = model.hanging()          # at rest at the origin, cable straight down
        plant.reset(start)
        miss = fly(plant, HoverPD(model, target))
        print(f"{plant.name}: {miss * 1000:.2f} mm from the set point after 4 s")
        worst = max(worst, miss)
    return 0 if worst < 0.02 else 1


if __name__ == "__main__":
    sys.exit(main())
