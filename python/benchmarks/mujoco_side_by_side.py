#!/usr/bin/env python3
"""MuJoCo RK4 and slung's analytic plant side by side, timed in one invocation.

    python/benchmarks/mujoco_side_by_side.py [--slung target/release/slung] [--repeat N]

For the Ch. 3 five-link vehicle (scenarios/ch3-open-loop-swing.toml) and the Ch. 4
four-vehicle box (harness/tests/data/ch4-box-open-loop.toml), both open loop at a 1 ms
step, this script

1. writes the model as MJCF with `slung export` (the same body tree as the rapier plant,
   point masses at the engine's link inertia) and a converged slung reference: the
   scenario at 16 RKMK4 substeps per 1 ms step, a trace row every step;
2. times the two sides in alternation, `--repeat` rounds of one MuJoCo run and one slung
   run each, so that a change of the host's speed (this project's machine is a shared
   virtual machine) falls on both: MuJoCo is `mj_step(model, data, nstep=N)` with RK4 at
   1 ms from the reference's first state and inputs, N the scenario's steps (in MuJoCo's
   own C loop: no Python per step); slung is `slung bench SCENARIO --repeat 3` (the run
   loop's µs per 1 ms step on the analytic plant with the open-loop schedule, the fastest
   of three adjacent runs). Each side's time is its
   fastest round; the speed-up is reported both as the ratio of the two fastest and as
   the median over the rounds of each round's own ratio;
4. measures each side's accuracy at that step against the converged reference: slung's
   1 ms run against it (largest position difference of any body over the run), and
   MuJoCo replaying the reference's inputs at 1 ms (python/mujoco_peer.py, one RK4 step
   per row) against it;

and prints one table: µs per step of each, their ratio (slung's speed-up), the two
errors, and what a user sees of slung end to end (`slung run`'s own wall time as a
real-time factor, from the same `slung bench`), so the comparison is at equal step and its accuracy is shown beside it.
The MuJoCo error includes the models' own difference (MuJoCo's payload gap to the
analytic plant converges to ≈ 1e-9 m on these models: docs/engine-convergence.md).

Run it with the venv of scripts/bench-mujoco (which creates it and builds slung).
"""

import argparse
import csv
import json
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

import mujoco_peer  # noqa: E402

CASES = [
    ("Ch. 3 five-link vehicle", "scenarios/ch3-open-loop-swing.toml"),
    ("Ch. 4 four-vehicle box", "harness/tests/data/ch4-box-open-loop.toml"),
]
REFERENCE_SUBSTEPS = 16
STEP = 0.001


def run(cmd):
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"{' '.join(map(str, cmd))} failed ({out.returncode}):\n{out.stderr}")
    return out


def variant(scenario, tmp, substeps):
    """The scenario with its model path absolute, a row every control step, and
    `substeps` RKMK4 steps per control step."""
    text = scenario.read_text()
    model = re.search(r'^file = "([^"]+)"', text, re.M)
    if not model:
        sys.exit(f"{scenario}: no [model] file")
    absolute = (scenario.parent / model.group(1)).resolve()
    text = text.replace(model.group(0), f'file = "{absolute}"')
    text, n = re.subn(r"^output_step = .*$", f"output_step = {STEP}", text, flags=re.M)
    if n != 1 or "[plant.analytic]" in text:
        sys.exit(f"{scenario}: expected one output_step and no [plant.analytic]")
    text += f"\n[plant.analytic]\nsubsteps = {substeps}\n"
    path = tmp / f"{scenario.stem}-{substeps}.toml"
    path.write_text(text)
    return path, absolute


def positions(trace_path):
    with open(trace_path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    cols = [i for i, c in enumerate(header) if c.endswith((".x", ".y", ".z"))]
    data = np.array([[float(r[i]) for i in cols] for r in rows[1:]])
    return data.reshape(len(data), -1, 3)


class MujocoRun:
    """One MuJoCo run over the scenario's own length (held first inputs: a longer run of
    the open-loop inputs leaves the scenario and can go unstable)."""

    def __init__(self, model_xml, trace_path):
        self.trace = mujoco_peer.Trace(str(trace_path))
        self.peer = mujoco_peer.Peer(str(model_xml), self.trace)
        self.peer.m.opt.timestep = STEP
        self.steps = len(self.trace.rows) - 1

    def us_per_step(self):
        self.peer.set_state(self.trace.rows[0])
        self.peer.apply_inputs(self.trace.rows[0])
        start = time.perf_counter()
        mujoco.mj_step(self.peer.m, self.peer.d, nstep=self.steps)
        return (time.perf_counter() - start) / self.steps * 1e6


def slung_us_per_step(slung, scenario):
    """One `slung bench` of the scenario (the fastest of three runs, so that one round's
    figure is not a cold start): the loop's µs per step and `slung run`'s own end-to-end
    real-time factor (scenario load, traces written) in the same bench."""
    out = run([slung, "bench", str(scenario), "--repeat", "3"])
    for line in out.stdout.splitlines() + out.stderr.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 8 and cells[1] == "analytic":
            return float(cells[4]), float(cells[7])
    sys.exit(f"slung bench {scenario}: no analytic row in\n{out.stdout}")


def side_by_side(mj, slung, scenario, rounds):
    """`rounds` alternations of one MuJoCo and one slung run: each side's fastest, the
    median of the rounds' own ratios, and slung run's best real-time factor."""
    t_mj, t_sl, run_rt = [], [], []
    for _ in range(rounds):
        t_mj.append(mj.us_per_step())
        t, rt = slung_us_per_step(slung, scenario)
        t_sl.append(t)
        run_rt.append(rt)
    paired = float(np.median([m / s for m, s in zip(t_mj, t_sl)]))
    return min(t_mj), min(t_sl), paired, max(run_rt)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--slung", default=str(ROOT / "target/release/slung"))
    ap.add_argument("--repeat", type=int, default=20,
                    help="rounds of one MuJoCo and one slung run (the fastest of each counts)")
    a = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as t:
        tmp = Path(t)
        for name, rel in CASES:
            scenario = ROOT / rel
            coarse, model = variant(scenario, tmp, 1)
            fine, _ = variant(scenario, tmp, REFERENCE_SUBSTEPS)
            xml = tmp / f"{scenario.stem}.xml"
            run([a.slung, "export", str(model), "--to", "mjcf", "--out", str(xml), "--force"])
            for path in (coarse, fine):
                run([a.slung, "run", str(path), "--out", str(tmp / path.stem), "--quiet"])
            ref_trace = tmp / fine.stem / "trace.csv"
            slung_err = float(
                np.max(np.linalg.norm(positions(tmp / coarse.stem / "trace.csv") - positions(ref_trace), axis=2))
            )
            peer_json = tmp / f"{scenario.stem}-peer.json"
            run([sys.executable, str(ROOT / "python/mujoco_peer.py"), str(xml), str(ref_trace),
                 "--substeps", "1", "--json", str(peer_json)])
            report = json.loads(peer_json.read_text())
            mj_err = max(float(v["max"]["position"]) for v in report["bodies"].values())
            t_mj, t_sl, paired, run_rt = side_by_side(
                MujocoRun(xml, ref_trace), a.slung, scenario, a.repeat)
            rows.append((name, t_mj, t_sl, paired, mj_err, slung_err, run_rt))
    print(f"MuJoCo {mujoco.__version__}, RK4 at {STEP * 1e3:g} ms; slung analytic plant, RKMK4 at "
          f"{STEP * 1e3:g} ms; errors: largest position difference of any body from slung at "
          f"{REFERENCE_SUBSTEPS} substeps, over the run\n")
    print(f"{a.repeat} rounds, MuJoCo and slung alternating; µs/step: each side's fastest round; "
          "speed-up: the ratio of the two fastest, and the median of the rounds' own ratios\n")
    print("| model | MuJoCo µs/step | slung µs/step | slung speed-up | paired (median) "
          "| MuJoCo error, m | slung error, m | slung run, × real time |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for name, t_mj, t_sl, paired, e_mj, e_sl, run_rt in rows:
        print(f"| {name} | {t_mj:.2f} | {t_sl:.2f} | {t_mj / t_sl:.1f}× | {paired:.1f}× "
              f"| {e_mj:.2e} | {e_sl:.2e} | {run_rt:g} |")


if __name__ == "__main__":
    main()
