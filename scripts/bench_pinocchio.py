#!/usr/bin/env python3
"""Pinocchio's times for what `cargo bench -p uam-model --bench multibody` times (issue 29,
"Speed"; docs/performance.md): `crba` (M), `nle` (C v + G), `crba` + `nle`, `aba` (forward
dynamics), and `rnea`, on the same URDFs (the bundled paper robot, its fingers locked at 0 as
uam's model freezes them; example-robot-data's `hextilt_flying_arm_5` and
`borinot_flying_arm_2`) with a floating base `pin.JointModelFreeFlyer()`, gravity 9.81 m/s^2.

Per-call microseconds through Pinocchio's Python bindings: `timeit` with NUMBER calls per
repetition, best of 5 repetitions. The bindings add their call overhead (argument conversion,
the returned array), so this is an upper bound on the C++ time; the time of the cheapest
Python call on the model (`model.nq`, an attribute read) is printed for scale.

The free flyer's configuration is a position and a unit quaternion (nq = nv + 1) and its
velocity the body twist; uam's base is a position and ZYX Euler angles with their rates
(nv = nq). The two are different parametrisations of the same motion: the tree, the bodies
and the floating-point work per body are the same, uam's M differs from Pinocchio's by the
congruence S^T M S of the Euler-rate map (python/tests/test_model_pinocchio.py), which uam
folds into its base columns instead of applying afterwards. So the times compare like for like
algorithms; the numbers differ.

Usage: .venv/bin/python scripts/bench_pinocchio.py [--number N]
Needs numpy, `pin` and `example-robot-data` (the `test` extra of python/pyproject.toml);
without example-robot-data only the paper robot is timed.
"""

import argparse
import timeit
from pathlib import Path

import numpy as np
import pinocchio as pin

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "robot" / "aerial_manipulator.urdf"
# The paper robot's gripper fingers: frozen at 0 by `Model::paper_options`.
PAPER_LOCKED = ("finger_left_joint", "finger_right_joint")


def example_robot_data():
    """(label, URDF) of example-robot-data's hextilt and Borinot, or [] without it."""
    try:
        from example_robot_data import robots_loader
    except ImportError:
        print("note: example-robot-data not installed: only the paper robot is timed")
        return []
    out = []
    for label, key in [("hextilt_flying_arm_5", "hextilt"), ("borinot_flying_arm_2", "borinot")]:
        loader = robots_loader.ROBOTS[key]
        sub = Path(loader.path) / loader.urdf_subpath / loader.urdf_filename
        out.append((label, Path(robots_loader.getModelPath(str(sub))) / sub))
    return out


def model_of(urdf, locked=()):
    full = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    ids = [full.getJointId(n) for n in locked if full.existJointName(n)]
    model = pin.buildReducedModel(full, ids, pin.neutral(full)) if ids else full
    model.gravity.linear = np.array([0.0, 0.0, -9.81])
    return model


def best_us(stmt, number):
    """Best of 5 repetitions of `number` calls, microseconds per call."""
    return min(timeit.repeat(stmt, number=number, repeat=5)) / number * 1e6


def time_model(label, model, number):
    data = model.createData()
    rng = np.random.default_rng(3)
    q = pin.randomConfiguration(model, -0.8 * np.ones(model.nq), 0.8 * np.ones(model.nq))
    v = rng.uniform(-1.0, 1.0, model.nv)
    tau = rng.uniform(-1.0, 1.0, model.nv)
    a = np.zeros(model.nv)
    rows = {
        "crba": lambda: pin.crba(model, data, q),
        "nle": lambda: pin.nonLinearEffects(model, data, q, v),
        "crba+nle": lambda: (pin.crba(model, data, q), pin.nonLinearEffects(model, data, q, v)),
        "rnea (a=0)": lambda: pin.rnea(model, data, q, v, a),
        "aba": lambda: pin.aba(model, data, q, v, tau),
        "(model.nq)": lambda: model.nq,
    }
    return [(label, model.nv, name, best_us(f, number)) for name, f in rows.items()]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--number", type=int, default=200_000, help="calls per repetition")
    args = parser.parse_args()
    robots = [("paper", model_of(PAPER, PAPER_LOCKED))]
    robots += [(label, model_of(urdf)) for label, urdf in example_robot_data()]
    print(f"pinocchio {pin.__version__}, free flyer, best of 5 x {args.number} calls")
    print(f"{'robot':<22} {'nv':>3}  {'algorithm':<13} {'us/call':>8}")
    for label, model in robots:
        for robot, nv, name, us in time_model(label, model, args.number):
            print(f"{robot:<22} {nv:>3}  {name:<13} {us:>8.3f}")


if __name__ == "__main__":
    main()
