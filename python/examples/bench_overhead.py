"""What a Python controller costs in the loop, on the Ch. 3 vehicle (five links, the
analytic plant, 1 ms control step, 10 s: 10,000 control steps).

Runs the scenario three ways with ``slung.run`` and times each:

* the scenario's own controller (Rust; the GIL released for the whole run);
* a Python controller that returns a precomputed array (the cost of crossing into
  Python once per step: the state dict built, the call, the inputs read back);
* the Python hover PD of pd_hover.py (a controller doing numpy work).

and, separately, one ``plant.step(inputs, dt)`` and one ``plant.state()`` called from
Python. Prints the real-time factors and the per-step overhead; asserts nothing.

    python python/examples/bench_overhead.py
"""

from __future__ import annotations

import pathlib
import time

import numpy as np

import slung
from pd_hover import HoverPD

ROOT = pathlib.Path(__file__).resolve().parents[2]


def best(f, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    sc = slung.load_scenario(ROOT / "scenarios" / "ch3-five-link.toml")
    steps, sim = sc.steps, sc.duration
    hover = np.array([[sc.model.hover_thrust, 0.0, 0.0, 0.0]])
    pd = HoverPD(sc.model, [0.0, 0.0, 0.0])
    runs = {
        "own controller (Rust)": lambda: slung.run(sc),
        "Python, constant inputs": lambda: slung.run(sc, controller=lambda t, s: hover),
        "Python hover PD (numpy)": lambda: slung.run(sc, controller=pd),
    }
    wall = {}
    for name, f in runs.items():
        wall[name] = best(f)
        print(f"{name:26s} {wall[name]:7.3f} s  {sim / wall[name]:7.1f}x real time  "
              f"{wall[name] / steps * 1e6:6.1f} us/step")
    # The crossing itself: the same five-link vehicle open loop (a Rust schedule, no
    # controller work) against a Python controller returning the same kind of array.
    swing = slung.load_scenario(ROOT / "scenarios" / "ch3-open-loop-swing.toml")
    rust_open = best(lambda: slung.run(swing))
    py_open = best(lambda: slung.run(swing, controller=lambda t, s: hover))
    over = (py_open - rust_open) / swing.steps
    print(f"open-loop swing ({swing.steps} steps): Rust schedule {rust_open / swing.steps * 1e6:.1f} "
          f"us/step, Python controller {py_open / swing.steps * 1e6:.1f} us/step")
    print(f"overhead of a Python controller call per control step: {over * 1e6:.1f} us")

    plant = slung.AnalyticPlant(sc.model, sc.initial_state())
    n = 20000
    t_step = best(lambda: [plant.step(hover, 1e-3) for _ in range(n)]) / n
    t_state = best(lambda: [plant.state() for _ in range(n)]) / n
    print(f"plant.step(inputs, dt) from Python: {t_step * 1e6:.2f} us per call "
          f"(Ch. 3 analytic step included)")
    print(f"plant.state() from Python: {t_state * 1e6:.2f} us per call")


if __name__ == "__main__":
    main()
