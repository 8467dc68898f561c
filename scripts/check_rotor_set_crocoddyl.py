#!/usr/bin/env python3
"""Check uam's rotor effectiveness matrix (`uam_model::rotor_set`) against crocoddyl's thrusters.

crocoddyl's `ActuationModelFloatingBaseThrusters` maps thrusts to the base wrench (`Wthrust`,
6 x n: force then torque, base frame, about the base origin) from `Thruster(M, ctorque, type)`:
a frame M whose z axis is the thrust axis, the drag-to-thrust ratio `ctorque` (uam's
k_m / k_f), and `CCW` (drag torque -ctorque about the axis: uam's spin +1) or `CW` (uam's -1).
For each rotor set below the script writes the rotors in the robot data file's schema, prints
uam's matrix through `cargo run --example effectiveness`, builds crocoddyl's, and reports the
largest difference. Not run by CI.

    python3 -m venv /tmp/croco && /tmp/croco/bin/pip install crocoddyl
    /tmp/croco/bin/python scripts/check_rotor_set_crocoddyl.py
"""
import math
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

import crocoddyl
import numpy as np
import pinocchio as pin

ROOT = Path(__file__).resolve().parent.parent


def borinot(tilt_deg):
    """IRI's Borinot: six rotors at 0.185 m every 60 deg, alternating spin, k_f 4.138e-6,
    k_m 6.99e-8, 0-10 N; tilted alternately by +-tilt about their arm."""
    t = math.radians(tilt_deg)
    rotors = []
    for j in range(6):
        th = j * math.pi / 3
        arm = np.array([math.cos(th), math.sin(th), 0.0])
        sign = 1.0 if j % 2 == 0 else -1.0
        axis = np.array([0, 0, math.cos(t)]) + np.cross(arm, [0, 0, 1]) * math.sin(sign * t)
        rotors.append(dict(name=f"rotor_{j + 1}", position=list(arm * 0.185), axis=list(axis),
                           k_f=4.138e-6, k_m=6.99e-8, spin=1 if j % 2 == 0 else -1))
    return dict(inertia=0.0, thrust_min=0.0, thrust_max=10.0, rotor=rotors)


def paper():
    with open(ROOT / "robot/aerial_manipulator.toml", "rb") as f:
        r = tomllib.load(f)["rotors"]
    r.pop("dynamics", None)
    return r


def to_toml(rotors):
    lines = ["[rotors]", f"inertia = {rotors['inertia']!r}", f"thrust_min = {rotors['thrust_min']!r}",
             f"thrust_max = {rotors['thrust_max']!r}"]
    for r in rotors["rotor"]:
        lines.append("[[rotors.rotor]]")
        lines.append(f"name = \"{r['name']}\"")
        lines.append("position = [" + ", ".join(repr(float(x)) for x in r["position"]) + "]")
        if "axis" in r:
            lines.append("axis = [" + ", ".join(repr(float(x)) for x in r["axis"]) + "]")
        lines.append(f"k_f = {r['k_f']!r}")
        lines.append(f"k_m = {r['k_m']!r}")
        lines.append(f"spin = {r['spin']}")
    return "\n".join(lines) + "\n"


def uam_matrix(rotors):
    with tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
        f.write(to_toml(rotors))
    out = subprocess.run(["cargo", "run", "--release", "-q", "-p", "uam-model", "--example",
                          "effectiveness", "--", f.name], cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout
    return np.array([[float(x) for x in line.split()] for line in out.strip().splitlines()])


def frame_with_z(axis):
    z = np.asarray(axis, float) / np.linalg.norm(axis)
    helper = np.array([1.0, 0, 0]) if abs(z[0]) < 0.9 else np.array([0, 1.0, 0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def crocoddyl_matrix(rotors):
    model = pin.Model()
    jid = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "root_joint")
    model.appendBodyToJoint(jid, pin.Inertia.FromSphere(1.0, 0.1), pin.SE3.Identity())
    state = crocoddyl.StateMultibody(model)
    thrusters = []
    for r in rotors["rotor"]:
        m = pin.SE3(frame_with_z(r.get("axis", [0, 0, 1])), np.array(r["position"], float))
        kind = crocoddyl.ThrusterType.CCW if r["spin"] == 1 else crocoddyl.ThrusterType.CW
        thrusters.append(crocoddyl.Thruster(m, r["k_m"] / r["k_f"], kind,
                                            rotors["thrust_min"], rotors["thrust_max"]))
    return np.array(crocoddyl.ActuationModelFloatingBaseThrusters(state, thrusters).Wthrust)


def main():
    worst = 0.0
    for name, rotors in [("paper quadrotor", paper()), ("Borinot hexarotor", borinot(0.0)),
                         ("Borinot tilted +-30 deg", borinot(30.0))]:
        ours, theirs = uam_matrix(rotors), crocoddyl_matrix(rotors)
        diff = float(np.abs(ours - theirs).max())
        worst = max(worst, diff)
        print(f"{name}: {ours.shape[1]} rotors, rank {np.linalg.matrix_rank(ours)}, "
              f"largest difference {diff:.3e}")
    print(f"crocoddyl {crocoddyl.__version__}: largest difference over all sets {worst:.3e}")
    return 0 if worst < 1e-12 else 1


if __name__ == "__main__":
    sys.exit(main())
