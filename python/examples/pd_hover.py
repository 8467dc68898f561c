"""A PD controller written in Python flying the hover scene (docs/python.md).

Computed torque on the actuated coordinates: a PD on every coordinate gives desired
accelerations; the x/y ones become the roll and pitch the thrust must tilt to; then
``B(q)[2:] u = (M(q) a + C(q, qd) qd + G(q))[2:]`` is solved for the six commands.
Run from the repository root: ``python python/examples/pd_hover.py``.
"""

import math

import numpy as np

import uam


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


class ComputedTorquePD:
    """``controller(measurement, reference) -> u`` for ``uam.run`` and ``uam.Sim.step``."""

    def __init__(self, robot, kp=(2.0, 2.0, 9.0, 9.0, 0.0, 0.0, 60.0, 60.0),
                 kd=(2.5, 2.5, 6.0, 6.0, 0.0, 0.0, 15.0, 15.0), kp_tilt=80.0, kd_tilt=16.0,
                 max_tilt=0.35):
        self.robot = robot
        self.kp, self.kd = np.array(kp), np.array(kd)
        self.kp_tilt, self.kd_tilt, self.max_tilt = kp_tilt, kd_tilt, max_tilt
        limits = np.array(robot.input_limits)
        self.low, self.high = limits[:, 0], limits[:, 1]

    def __call__(self, m, r):
        q, qd = m.q, m.qd
        e = r.q - q
        e[3:6] = wrap(e[3:6])
        a = r.qdd + self.kp * e + self.kd * (r.qd - qd)
        # The horizontal accelerations wanted become the tilt of the thrust (ZYX, small angles).
        g, psi = self.robot.gravity, q[3]
        theta_d = (a[0] * math.cos(psi) + a[1] * math.sin(psi)) / g
        phi_d = (a[0] * math.sin(psi) - a[1] * math.cos(psi)) / g
        theta_d, phi_d = np.clip([theta_d, phi_d], -self.max_tilt, self.max_tilt)
        a[4] = self.kp_tilt * wrap(theta_d - q[4]) - self.kd_tilt * qd[4]
        a[5] = self.kp_tilt * wrap(phi_d - q[5]) - self.kd_tilt * qd[5]
        M, cqd, G = self.robot.dynamics(q, qd)
        forces = M @ a + cqd + G
        B = self.robot.input_matrix(q)
        u = np.linalg.solve(B[2:], forces[2:])
        return np.clip(u, self.low, self.high)


if __name__ == "__main__":
    scene = uam.Scene.load("scenes/hover.toml")
    pd = ComputedTorquePD(scene.robot)
    mine = uam.run(scene, controller=pd)
    theirs = uam.run(scene)
    for name, res in [("Python PD", mine), ("built-in " + scene.controller, theirs)]:
        e = res.summary["rms_error"]
        print(f"{name:>18}: {res.stop['kind']}, RMS x {e['x']*1e3:.1f} mm, "
              f"y {e['y']*1e3:.1f} mm, z {e['z']*1e3:.1f} mm")
