"""How fast the Python API steps (docs/python.md, "Speed"). Run from the repository root,
beside ``cargo bench -p uam-sim --bench engine --bench period`` in the same window:

    python python/bench/step_speed.py

Times, per control period of the hover scene (1 ms): ``Sim.step(u)`` with a fixed hover
command (episodes of 200 periods, the reset not timed), ``Sim.step_controller()`` (the
built-in DOb-FLC), ``uam.run`` (the whole run in Rust) and ``uam.run`` with a Python
controller (periods per second), on both engines. Prints the median of 5 repeats.
"""

import statistics
import time

import numpy as np

import uam


def median_of(f, repeats=5):
    return statistics.median(f() for _ in range(repeats))


def step_u(sim, u, episodes=50, length=200):
    total = 0.0
    for _ in range(episodes):
        sim.reset()
        t = time.perf_counter()
        for _ in range(length):
            sim.step(u)
        total += time.perf_counter() - t
    return total / (episodes * length)


def step_controller(sim, n=10000):
    sim.reset()
    t = time.perf_counter()
    for _ in range(n):
        sim.step_controller()
    return (time.perf_counter() - t) / n


def whole_run(scene):
    t = time.perf_counter()
    r = uam.run(scene, timeseries=False)
    return (time.perf_counter() - t) / r.summary["steps"]


def python_controller_run(scene, u):
    def hold(m, r):
        return u

    t = time.perf_counter()
    r = uam.run(scene, controller=hold, timeseries=False)
    return (time.perf_counter() - t) / r.summary["steps"]


def main():
    for engine in ("rapier", "analytic"):
        scene = uam.Scene.load("scenes/hover.toml", engine=engine, duration=10.0)
        sim = uam.Sim(scene)
        u = np.array(sim.controller_command())
        short = uam.Scene.load("scenes/hover.toml", engine=engine, duration=0.2)
        rows = [
            ("Sim.step(u)", median_of(lambda: step_u(sim, u))),
            ("Sim.step_controller()", median_of(lambda: step_controller(sim))),
            ("uam.run (built-in)", median_of(lambda: whole_run(scene))),
            ("uam.run (Python controller)", median_of(lambda: python_controller_run(short, u))),
        ]
        for name, s in rows:
            print(f"{engine:>8}  {name:<28} {s * 1e6:7.2f} us/period  {1 / s:10.0f} periods/s")


if __name__ == "__main__":
    main()
