#!/usr/bin/env python3
"""MuJoCo as a third plant for slung: replay a slung trace in an exported MJCF model.

    python/mujoco_peer.py MODEL.xml TRACE.csv [--substeps K | --timestep H]
                          [--rows N] [--trace-out FILE] [--json FILE]

MODEL.xml is `slung export MODEL.urdf --to mjcf`; TRACE.csv a slung trace of the same
model (docs/trace-format.md). The checker

1. sets MuJoCo's state from the trace's first row (the map below), reads it back through
   MuJoCo's own kinematics and refuses a row that is not a state of this model;
2. replays the trace's inputs: the f, M1..M3 of row k held over [t_k, t_k+1) (zero-order
   hold, in the body frame through the exported site actuators), integrated by MuJoCo's
   RK4 at K steps per row interval;
3. reports, per body, the largest difference from the trace over the rows replayed
   (JSON on stdout or --json), and writes MuJoCo's own trace with --trace-out (the same
   columns, the inputs copied), which every slung command reads.

The hold is exact when the trace has one row per control step (what `slung crossval
--peer mujoco` writes) or when its inputs change only on its output grid.

Frames (DESIGN.md section 2). The trace is in the thesis frame (e3 down); MuJoCo works z up.
T = diag(1, -1, -1): v_mj = T v, R_mj = T R T. MuJoCo's state (its XML reference,
"Floating objects" in its overview):
  free joint (the root): qpos = world position of the body frame (the centre of mass)
    and its world orientation (w, x, y, z); qvel = linear velocity (world), angular
    velocity (body frame) = T Omega for a rigid root;
  ball joint: qpos = rotation of the child relative to its rest pose in the parent,
    R_rel = R_restᵀ R_parentᵀ R_child as (w, x, y, z); qvel = relative angular velocity
    in the child frame, R_childᵀ (w_child - w_parent) (world angular velocities).
A rigid body's world rotation is T R T and its world angular velocity T R Omega. A cable
link's rotation is the shortest arc from its rest axis -z to T q (no spin about the link,
as the rapier plant chooses it), its angular velocity T omega (tangent to q, thesis).
Back: x = T x_com, v = T v_com (MuJoCo's centre-of-mass Jacobian), R = T R_mj T,
Omega = T (R_mjᵀ w_mj), q = T (R_mj (-z)), omega = T w_mj.

Exit status: 0 done, 2 bad input (a message names the file, the column or body),
3 MuJoCo or numpy missing (with how to install them).
"""

import argparse
import csv
import json
import math
import sys

INSTALL = (
    "create the virtual environment and install the pinned wheels: "
    "`python3 -m venv .venv && .venv/bin/pip install -r python/requirements.txt` "
    "(scripts/test does this), then run this script with .venv/bin/python "
    "or set SLUNG_PYTHON=.venv/bin/python for the Rust tests"
)

try:
    import numpy as np
    import mujoco
except ImportError as e:  # pragma: no cover - the message is the point
    print(
        f"mujoco_peer.py: cannot import {e.name or 'a module'} into {sys.executable} ({e}); {INSTALL}",
        file=sys.stderr,
    )
    sys.exit(3)

T = np.diag([1.0, -1.0, -1.0])
LINK_REST_AXIS = np.array([0.0, 0.0, -1.0])
# A row that differs from the state MuJoCo reads back by more than this is not a state
# of this model (m, rad, m/s, rad/s; far above round-off, far below any modelling error).
INITIAL_STATE_TOLERANCE = 1e-9


class Bad(Exception):
    """Bad input: exit 2 with the message."""


def mat_to_quat(r):
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(r).reshape(9))
    return q


def shortest_arc(a, b):
    """The rotation of least angle taking unit vector a to unit vector b."""
    a = a / np.linalg.norm(a)
    b = b / np.linalg.norm(b)
    c = float(np.dot(a, b))
    axis = np.cross(a, b)
    s = np.linalg.norm(axis)
    if s < 1e-300:
        if c > 0:
            return np.eye(3)
        # Opposite: a half turn about any axis normal to a.
        n = np.cross(a, [1.0, 0.0, 0.0])
        if np.linalg.norm(n) < 1e-6:
            n = np.cross(a, [0.0, 1.0, 0.0])
        n /= np.linalg.norm(n)
        return 2.0 * np.outer(n, n) - np.eye(3)
    k = axis / s
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + s * kx + (1 - c) * kx @ kx


def rotation_angle(r):
    """The angle of rotation r, rad (well conditioned near 0 and pi)."""
    w = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return math.atan2(0.5 * np.linalg.norm(w), 0.5 * (np.trace(r) - 1.0))


def angle_between(a, b):
    return math.atan2(np.linalg.norm(np.cross(a, b)), float(np.dot(a, b)))


class Trace:
    """A slung trace: header and rows of floats, bodies by their column prefixes."""

    def __init__(self, path):
        self.path = path
        try:
            with open(path, newline="") as f:
                rows = list(csv.reader(f))
        except OSError as e:
            raise Bad(f"{path}: cannot read the trace: {e}")
        if not rows or not rows[0] or rows[0][0].strip() != "t":
            raise Bad(f"{path}: not a slung trace (the first column must be `t`)")
        self.columns = [c.strip() for c in rows[0]]
        self.index = {c: i for i, c in enumerate(self.columns)}
        self.rows = []
        for k, r in enumerate(rows[1:]):
            if len(r) != len(self.columns):
                raise Bad(f"{path}: line {k + 2}: {len(r)} cells for {len(self.columns)} columns")
            try:
                self.rows.append([float(x) for x in r])
            except ValueError:
                raise Bad(f"{path}: line {k + 2}: a cell is not a number")
        if len(self.rows) < 1:
            raise Bad(f"{path}: the trace has no rows")
        self.bodies = []
        for c in self.columns:
            if c.endswith(".x"):
                self.bodies.append(c[:-2])

    def has(self, body, q):
        return f"{body}.{q}" in self.index

    def vec(self, row, body, names):
        try:
            return np.array([row[self.index[f"{body}.{n}"]] for n in names])
        except KeyError as e:
            raise Bad(f"{self.path}: column {e.args[0]} is missing")

    def kind(self, body):
        if self.has(body, "R11"):
            return "rigid"
        if self.has(body, "qx"):
            return "link"
        raise Bad(f"{self.path}: body {body} has neither R11…R33 nor qx…qz columns")


RNAMES = [f"R{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]


class Peer:
    """The exported model with the trace's bodies, vehicles and their actuators."""

    def __init__(self, model_path, trace):
        try:
            self.m = mujoco.MjModel.from_xml_path(model_path)
        except Exception as e:  # MuJoCo's own message names the element
            raise Bad(f"{model_path}: MuJoCo cannot load it: {e}")
        self.d = mujoco.MjData(self.m)
        self.trace = trace
        m = self.m
        names = {mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b): b for b in range(1, m.nbody)}
        for b in trace.bodies:
            if b not in names:
                raise Bad(f"{model_path}: the trace's body {b} is not in the model (bodies: {', '.join(names)})")
        for b in names:
            if b not in trace.bodies:
                raise Bad(f"{trace.path}: the model's body {b} has no columns in the trace")
        self.body_id = {b: names[b] for b in trace.bodies}
        self.kind = {b: trace.kind(b) for b in trace.bodies}
        self.actuators = []
        for b in trace.bodies:
            if trace.has(b, "f"):
                ids = []
                for q in ("f", "M1", "M2", "M3"):
                    a = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, f"{b}_{q}")
                    if a < 0:
                        raise Bad(f"{model_path}: no actuator {b}_{q} for the trace's column {b}.{q}")
                    ids.append((a, trace.index[f"{b}.{q}"]))
                self.actuators.append(ids)
        if m.nu != 4 * len(self.actuators):
            raise Bad(f"{model_path}: {m.nu} actuators, the trace has inputs for {len(self.actuators)} vehicles")
        m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
        self.jacp = np.zeros((3, m.nv))
        self.jacr = np.zeros((3, m.nv))

    # The map thesis → MuJoCo (module docstring).
    def world_motion(self, row):
        """Each body's world rotation and angular velocity (z up) from a trace row."""
        rot, angvel = {}, {}
        tr = self.trace
        for b in tr.bodies:
            if self.kind[b] == "rigid":
                r = tr.vec(row, b, RNAMES).reshape(3, 3)
                w = tr.vec(row, b, ["Wx", "Wy", "Wz"])
                rot[b] = T @ r @ T
                angvel[b] = T @ (r @ w)
            else:
                q = tr.vec(row, b, ["qx", "qy", "qz"])
                rot[b] = shortest_arc(LINK_REST_AXIS, T @ q)
                angvel[b] = T @ tr.vec(row, b, ["wx", "wy", "wz"])
        return rot, angvel

    def set_state(self, row):
        m, d, tr = self.m, self.d, self.trace
        rot, angvel = self.world_motion(row)
        by_id = {self.body_id[b]: b for b in tr.bodies}
        for j in range(m.njnt):
            bid = m.jnt_bodyid[j]
            b = by_id[bid]
            qa, va = m.jnt_qposadr[j], m.jnt_dofadr[j]
            parent = m.body_parentid[bid]
            if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
                if parent != 0:
                    raise Bad("a free joint below the root: not a slung export")
                d.qpos[qa:qa + 3] = T @ tr.vec(row, b, ["x", "y", "z"])
                d.qpos[qa + 3:qa + 7] = mat_to_quat(rot[b])
                d.qvel[va:va + 3] = T @ tr.vec(row, b, ["vx", "vy", "vz"])
                d.qvel[va + 3:va + 6] = rot[b].T @ angvel[b]
            elif m.jnt_type[j] == mujoco.mjtJoint.mjJNT_BALL:
                p = by_id[parent]
                rest = np.zeros(9)
                mujoco.mju_quat2Mat(rest, m.body_quat[bid])
                rel = rest.reshape(3, 3).T @ rot[p].T @ rot[b]
                d.qpos[qa:qa + 4] = mat_to_quat(rel)
                d.qvel[va:va + 3] = rot[b].T @ (angvel[b] - angvel[p])
            else:
                raise Bad(f"joint {j} of body {b} is neither free nor ball: not a slung export")
        mujoco.mj_forward(m, d)

    # The map MuJoCo → thesis.
    def state(self):
        """Per body, its thesis-frame quantities as trace columns."""
        m, d = self.m, self.d
        out = {}
        for b, bid in self.body_id.items():
            mujoco.mj_jacBodyCom(m, d, self.jacp, self.jacr, bid)
            v = self.jacp @ d.qvel
            w = self.jacr @ d.qvel
            r = d.xmat[bid].reshape(3, 3)
            cols = {}
            for n, x in zip(("x", "y", "z"), T @ d.xipos[bid]):
                cols[n] = x
            for n, x in zip(("vx", "vy", "vz"), T @ v):
                cols[n] = x
            if self.kind[b] == "rigid":
                rt = T @ r @ T
                for n, x in zip(RNAMES, rt.reshape(9)):
                    cols[n] = x
                for n, x in zip(("Wx", "Wy", "Wz"), T @ (r.T @ w)):
                    cols[n] = x
            else:
                for n, x in zip(("qx", "qy", "qz"), T @ (r @ LINK_REST_AXIS)):
                    cols[n] = x
                for n, x in zip(("wx", "wy", "wz"), T @ w):
                    cols[n] = x
            out[b] = cols
        return out

    def differences(self, row, state):
        """Per body: position, velocity, angle (attitude or link direction), rate."""
        tr = self.trace
        diff = {}
        for b in tr.bodies:
            s = state[b]
            g = lambda names: np.array([s[n] for n in names])  # noqa: E731
            e = {
                "position": float(np.linalg.norm(g(["x", "y", "z"]) - tr.vec(row, b, ["x", "y", "z"]))),
                "velocity": float(np.linalg.norm(g(["vx", "vy", "vz"]) - tr.vec(row, b, ["vx", "vy", "vz"]))),
            }
            if self.kind[b] == "rigid":
                r_mj = g(RNAMES).reshape(3, 3)
                r_tr = tr.vec(row, b, RNAMES).reshape(3, 3)
                e["angle"] = rotation_angle(r_tr.T @ r_mj)
                e["rate"] = float(np.linalg.norm(g(["Wx", "Wy", "Wz"]) - tr.vec(row, b, ["Wx", "Wy", "Wz"])))
            else:
                e["angle"] = angle_between(g(["qx", "qy", "qz"]), tr.vec(row, b, ["qx", "qy", "qz"]))
                e["rate"] = float(np.linalg.norm(g(["wx", "wy", "wz"]) - tr.vec(row, b, ["wx", "wy", "wz"])))
            diff[b] = e
        return diff

    def apply_inputs(self, row):
        for ids in self.actuators:
            for a, col in ids:
                self.d.ctrl[a] = row[col]


def fmt(x):
    return repr(float(x)) if math.isfinite(x) else ("NaN" if math.isnan(x) else ("inf" if x > 0 else "-inf"))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("model", help="the exported MJCF (slung export … --to mjcf)")
    ap.add_argument("trace", help="a slung trace.csv of the same model")
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--substeps", type=int, default=None, help="RK4 steps per row interval (default 4)")
    g.add_argument("--timestep", type=float, default=None, help="RK4 step, s (a whole fraction of the row interval)")
    ap.add_argument("--rows", type=int, default=None, help="replay only the first N rows")
    ap.add_argument("--trace-out", help="write MuJoCo's trace here (same columns)")
    ap.add_argument("--json", help="write the report here instead of stdout")
    a = ap.parse_args(argv)

    tr = Trace(a.trace)
    rows = tr.rows if a.rows is None else tr.rows[: a.rows]
    if a.rows is not None and a.rows < 1:
        raise Bad("--rows must be at least 1")
    times = [r[0] for r in rows]
    dt = times[1] - times[0] if len(times) > 1 else None
    if dt is not None:
        for k in range(1, len(times)):
            if abs((times[k] - times[k - 1]) - dt) > 1e-9 * max(1.0, abs(times[k])):
                raise Bad(f"{tr.path}: rows are not evenly spaced (t = {times[k - 1]} to {times[k]} after steps of {dt} s)")
    if a.timestep is not None:
        if not (a.timestep > 0 and math.isfinite(a.timestep)):
            raise Bad(f"--timestep must be positive, got {a.timestep}")
        k = round(dt / a.timestep) if dt else 1
        if dt and (k < 1 or abs(k * a.timestep - dt) > 1e-9 * dt):
            raise Bad(f"--timestep {a.timestep} s does not divide the trace's row interval {dt} s")
        substeps = max(k, 1)
    else:
        substeps = a.substeps if a.substeps is not None else 4
        if substeps < 1:
            raise Bad(f"--substeps must be at least 1, got {substeps}")
    peer = Peer(a.model, tr)
    h = dt / substeps if dt else peer.m.opt.timestep
    peer.m.opt.timestep = h

    peer.set_state(rows[0])
    initial = peer.differences(rows[0], peer.state())
    worst0 = max((v, b, q) for b, e in initial.items() for q, v in e.items())
    if not worst0[0] <= INITIAL_STATE_TOLERANCE:
        raise Bad(
            f"{tr.path}: the first row is not a state of {a.model}: body {worst0[1]}'s {worst0[2]} "
            f"read back {worst0[0]:.3e} from the row (tolerance {INITIAL_STATE_TOLERANCE}); "
            "is it a trace of this model?"
        )

    worst = {b: {q: 0.0 for q in e} for b, e in initial.items()}
    at = {b: {q: 0.0 for q in e} for b, e in initial.items()}
    out_rows = []

    def record(row, state):
        out = list(row)
        for b, cols in state.items():
            for n, x in cols.items():
                out[tr.index[f"{b}.{n}"]] = x
        out_rows.append(out)

    record(rows[0], peer.state())
    for k in range(len(rows) - 1):
        peer.apply_inputs(rows[k])
        for _ in range(substeps):
            mujoco.mj_step(peer.m, peer.d)
        s = peer.state()
        record(rows[k + 1], s)
        diff = peer.differences(rows[k + 1], s)
        for b, e in diff.items():
            for q, v in e.items():
                if not v <= worst[b][q]:  # NaN counts as worst
                    worst[b][q] = v
                    at[b][q] = rows[k + 1][0]

    report = {
        "model": a.model,
        "trace": a.trace,
        "mujoco_version": mujoco.__version__,
        "integrator": "RK4",
        "timestep": h,
        "substeps_per_row": substeps,
        "rows": len(rows),
        "t_end": rows[-1][0],
        "initial_state_readback": worst0[0],
        "bodies": {b: {"kind": peer.kind[b], "max": worst[b], "at": at[b]} for b in tr.bodies},
    }
    if a.trace_out:
        tmp = a.trace_out + ".partial"
        with open(tmp, "w", newline="") as f:
            f.write(",".join(tr.columns) + "\n")
            for r in out_rows:
                f.write(",".join(fmt(x) for x in r) + "\n")
        import os

        os.replace(tmp, a.trace_out)
    text = json.dumps(report, indent=1, allow_nan=True)
    if a.json:
        import os

        tmp = a.json + ".partial"
        with open(tmp, "w") as f:
            f.write(text + "\n")
        os.replace(tmp, a.json)
    else:
        print(text)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except Bad as e:
        print(f"mujoco_peer.py: {e}", file=sys.stderr)
        sys.exit(2)
