#!/usr/bin/env python3
"""Cross-check `uam model` against Pinocchio on the same URDF (an independent implementation).

Pinocchio's free-flyer velocity is the base frame's local linear and angular velocity, so its
joint-space inertia restricted to the base and the two arm joints is uam's body-frame matrix
K; uam's M in Euler coordinates is S^T K S with S = blkdiag(R^T, W, I2). The fingers are held
at their zero position (their rows and columns are dropped, their mass stays in link 2).

    pip install pin numpy
    cargo build --release && python3 scripts/cross_check_pinocchio.py [--samples 50]
"""
import argparse
import json
import subprocess

import numpy as np
import pinocchio as pin


def rot_zyx(psi, theta, phi):
    cz, sz, cy, sy, cx, sx = np.cos(psi), np.sin(psi), np.cos(theta), np.sin(theta), np.cos(phi), np.sin(phi)
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    return rz @ ry @ rx


def w_matrix(theta, phi):
    st, ct, sp, cp = np.sin(theta), np.cos(theta), np.sin(phi), np.cos(phi)
    return np.array([[-st, 0, 1], [sp * ct, cp, 0], [cp * ct, -sp, 0]])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=50)
    ap.add_argument("--uam", default="target/release/uam")
    ap.add_argument("--robot", default="robot/aerial_manipulator.urdf")
    a = ap.parse_args()
    model = pin.buildModelFromUrdf(a.robot, pin.JointModelFreeFlyer())
    data = model.createData()
    j1 = model.joints[model.getJointId("joint_1")]
    j2 = model.joints[model.getJointId("joint_2")]
    keep = list(range(6)) + [j1.idx_v, j2.idx_v]
    rng = np.random.default_rng(1)
    worst = 0.0
    for _ in range(a.samples):
        q8 = np.concatenate([rng.uniform(-1, 1, 3), [rng.uniform(-3, 3), rng.uniform(-1.2, 1.2), rng.uniform(-1.4, 1.4)], rng.uniform(-3, 3, 2)])
        r = rot_zyx(*q8[3:6])
        qp = pin.neutral(model)
        qp[0:3] = q8[0:3]
        qp[3:7] = pin.Quaternion(r).coeffs()  # x, y, z, w
        qp[j1.idx_q] = q8[6]
        qp[j2.idx_q] = q8[7]
        k = pin.crba(model, data, qp)
        k = np.triu(k) + np.triu(k, 1).T
        k = k[np.ix_(keep, keep)]
        s = np.zeros((8, 8))
        s[0:3, 0:3] = r.T
        s[3:6, 3:6] = w_matrix(q8[4], q8[5])
        s[6, 6] = s[7, 7] = 1.0
        m_pin = s.T @ k @ s
        out = subprocess.run([a.uam, "model", "--robot", a.robot, "--q=" + ",".join(repr(float(x)) for x in q8), "--qd=0,0,0,0,0,0,0,0"], capture_output=True, text=True, check=True)
        m_uam = np.array(json.loads(out.stdout)["mass_matrix"])
        worst = max(worst, np.abs(m_uam - m_pin).max() / np.abs(m_pin).max())
    print(f"uam vs Pinocchio {pin.__version__}: max relative mass-matrix error over {a.samples} states: {worst:.3e}")
    return 0 if worst < 1e-9 else 1


if __name__ == "__main__":
    raise SystemExit(main())
