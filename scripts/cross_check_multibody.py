#!/usr/bin/env python3
"""Cross-checks uam-model's generic multibody model against Pinocchio.

For each robot, runs the `multibody_dump` example (seeded random states in uam's coordinates:
base position, ZYX Euler angles, joints; velocities their plain time derivatives), converts
every state to Pinocchio's (free-flyer quaternion, body twist), and compares

- the mass matrix: M_uam = S^T M_pin S, with v_pin = S q_dot, S = blkdiag(R^T, W, P) (W the
  ZYX Euler-rate Jacobian, P the joint permutation);
- the nonlinear effects: nle_uam = S^T (nle_pin + M_pin S_dot q_dot), and the gravity
  G_uam = S^T G_pin;
- forward dynamics: q_ddot = S^-1 (ABA(q, v, S^-T tau) - S_dot q_dot).

Prints the largest relative error (max |a - b| / max(1, max |b|) per quantity) of each robot.
Needs `pip install pin example-robot-data` (a venv outside the repository); not run in CI.

    python3 scripts/cross_check_multibody.py [--states N]
"""

import argparse
import json
import os
import subprocess
import sys

import numpy as np
import pinocchio as pin

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def example_robot_data_urdf(folder, name):
    """A URDF from the installed example-robot-data package's robots/ folder (the wheel puts
    it under site-packages/cmeel.prefix/share/example-robot-data/robots)."""
    import sysconfig

    for base in {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}:
        path = os.path.join(base, "cmeel.prefix", "share", "example-robot-data", "robots",
                            folder, "urdf", f"{name}.urdf")
        if os.path.exists(path):
            return path
    sys.exit(f"cannot find {name}.urdf: pip install example-robot-data")


def dump(source, states):
    out = subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", "uam-model", "--example", "multibody_dump",
         "--", source, str(states)],
        cwd=REPO, check=True, capture_output=True, text=True,
    ).stdout
    return json.loads(out)


def pinocchio_model(urdf, frozen):
    # Meshes are not needed for dynamics: only the kinematic tree and the inertias are read.
    model = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer())
    if frozen:
        q0 = pin.neutral(model)
        locked = []
        for name, value in frozen:
            jid = model.getJointId(name)
            locked.append(jid)
            q0[model.joints[jid].idx_q] = value
        model = pin.buildReducedModel(model, locked, q0)
    return model


def euler_maps(psi, theta, phi, dtheta, dphi):
    """R = Rz Ry Rx, W (Euler rates to body rates) and its time derivative."""
    cps, sps = np.cos(psi), np.sin(psi)
    cth, sth = np.cos(theta), np.sin(theta)
    cph, sph = np.cos(phi), np.sin(phi)
    rz = np.array([[cps, -sps, 0], [sps, cps, 0], [0, 0, 1]])
    ry = np.array([[cth, 0, sth], [0, 1, 0], [-sth, 0, cth]])
    rx = np.array([[1, 0, 0], [0, cph, -sph], [0, sph, cph]])
    w = np.array([[-sth, 0, 1], [sph * cth, cph, 0], [cph * cth, -sph, 0]])
    w_dot = np.array([
        [-cth * dtheta, 0, 0],
        [cph * cth * dphi - sph * sth * dtheta, -sph * dphi, 0],
        [-sph * cth * dphi - cph * sth * dtheta, -cph * dphi, 0],
    ])
    return rz @ ry @ rx, w, w_dot


def check(label, source, urdf, states):
    d = dump(source, states)
    model = pinocchio_model(urdf, d["frozen"])
    model.gravity.linear = np.array([0.0, 0.0, -d["gravity"]])
    data = model.createData()
    names = d["coordinates"][6:]
    n = len(d["coordinates"])
    if model.nv != n:
        sys.exit(f"{label}: Pinocchio has nv = {model.nv}, uam {n}")
    # Joint permutation: uam coordinate 6 + k is Pinocchio's velocity index idx_v of that joint.
    idx_v = [model.joints[model.getJointId(j)].idx_v for j in names]
    idx_q = [model.joints[model.getJointId(j)].idx_q for j in names]
    worst = {"M": 0.0, "nle": 0.0, "g": 0.0, "ddq": 0.0}

    def rel(a, b):
        return float(np.max(np.abs(a - b)) / max(1.0, float(np.max(np.abs(b)))))

    for s in d["states"]:
        q, qd, tau = np.array(s["q"]), np.array(s["qd"]), np.array(s["tau"])
        r, w, w_dot = euler_maps(q[3], q[4], q[5], qd[4], qd[5])
        sm = np.zeros((n, n))
        sm[0:3, 0:3] = r.T
        sm[3:6, 3:6] = w
        for k, iv in enumerate(idx_v):
            sm[iv, 6 + k] = 1.0
        v = sm @ qd
        s_dot_qd = np.zeros(n)
        s_dot_qd[0:3] = -np.cross(v[3:6], v[0:3])  # d/dt(R^T) p_dot = -omega_b x v_b
        s_dot_qd[3:6] = w_dot @ qd[3:6]
        qp = np.zeros(model.nq)
        qp[0:3] = q[0:3]
        qp[3:7] = pin.Quaternion(r).coeffs()
        for k, iq in enumerate(idx_q):
            qp[iq] = q[6 + k]
        m_pin = pin.crba(model, data, qp)
        m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
        nle_pin = pin.nonLinearEffects(model, data, qp, v)
        g_pin = pin.computeGeneralizedGravity(model, data, qp)
        a_pin = pin.aba(model, data, qp, v, np.linalg.solve(sm.T, tau))
        worst["M"] = max(worst["M"], rel(np.array(s["M"]), sm.T @ m_pin @ sm))
        worst["nle"] = max(worst["nle"], rel(np.array(s["nle"]), sm.T @ (nle_pin + m_pin @ s_dot_qd)))
        worst["g"] = max(worst["g"], rel(np.array(s["g"]), sm.T @ g_pin))
        worst["ddq"] = max(worst["ddq"], rel(np.array(s["ddq"]), np.linalg.solve(sm, a_pin - s_dot_qd)))
    cells = ", ".join(f"{k} {e:.2e}" for k, e in worst.items())
    print(f"{label} (nv = {n}, {len(d['states'])} states): largest relative errors: {cells}")
    return max(worst.values())


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--states", type=int, default=50)
    args = p.parse_args()
    paper = os.path.join(REPO, "robot", "aerial_manipulator.urdf")
    worst = check("paper robot", "bundled", paper, args.states)
    for folder, name in [("borinot_description", "borinot_flying_arm_2"),
                         ("hextilt_description", "hextilt_flying_arm_5")]:
        urdf = example_robot_data_urdf(folder, name)
        worst = max(worst, check(name, urdf, urdf, args.states))
    sys.exit(0 if worst < 1e-9 else 1)


if __name__ == "__main__":
    main()
