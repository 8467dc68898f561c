"""How fast ``uam.VecEnv`` steps, beside Gymnasium's own vector environments over
``AerialGraspEnv`` (docs/python.md, "Speed"). Not part of CI. Run from the repository root:

    python python/bench/vec_speed.py [--steps N] [--engines analytic,rapier] [--copies 1,2,8,64]

Steps per second (copies x vector steps / wall time) on the hover scene with zero residual
actions, for each engine and number of copies, of:

* ``uam.VecEnv`` on one thread and on one thread per core (``threads=None``), and the parallel
  efficiency of the second over the first (its rate over ``threads`` times the one-thread rate);
* ``uam.sb3.VecEnv`` (Stable-Baselines3's interface, one thread per core), if SB3 is installed;
* ``gymnasium.vector.SyncVectorEnv`` and ``AsyncVectorEnv`` (one process per copy) over
  ``AerialGraspEnv``.

Each measurement is a fixed number of copy-steps (``--steps``, default 40,000; at least 20
vector steps), after 10 untimed vector steps; the episodes are 10 s long, so autoresets are
rare. Prints the machine's load average before and after: on a shared machine the numbers
move with the other jobs.
"""

import argparse
import importlib
import os
import time

import numpy as np

import uam
from uam.gym import AerialGraspEnv

SCENE = "scenes/hover.toml"


def rate(env, n, steps, sb3=False):
    """Copy-steps per second of `env` (a vector env of `n` copies)."""
    a = np.zeros((n, 6), dtype=np.float32)
    if sb3:
        env.seed(0)
        env.reset()
    else:
        env.reset(seed=0)
    for _ in range(10):
        env.step(a)
    vector_steps = max(20, steps // n)
    t = time.perf_counter()
    for _ in range(vector_steps):
        env.step(a)
    return vector_steps * n / (time.perf_counter() - t)


def measure(kind, engine, n, steps):
    kw = dict(engine=engine, duration=10.0)
    if kind == "vec1":
        env = uam.VecEnv(SCENE, n, "residual", threads=1, **kw)
    elif kind == "vec":
        env = uam.VecEnv(SCENE, n, "residual", **kw)
    elif kind == "sb3":
        try:
            sb3 = importlib.import_module("uam.sb3")
        except ImportError:
            return None
        env = sb3.VecEnv(SCENE, n, "residual", **kw)
    else:
        from gymnasium.vector import AsyncVectorEnv, SyncVectorEnv

        make = [lambda: AerialGraspEnv(SCENE, "residual", **kw) for _ in range(n)]
        env = SyncVectorEnv(make) if kind == "sync" else AsyncVectorEnv(make)
    try:
        return rate(env, n, steps, sb3=(kind == "sb3"))
    finally:
        env.close()


KINDS = [
    ("vec1", "uam.VecEnv 1 thread"),
    ("vec", "uam.VecEnv threads=cores"),
    ("sb3", "uam.sb3.VecEnv"),
    ("sync", "SyncVectorEnv"),
    ("async", "AsyncVectorEnv"),
]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--steps", type=int, default=40_000, help="copy-steps per measurement")
    p.add_argument("--engines", default="analytic,rapier")
    p.add_argument("--copies", default="1,2,8,64")
    args = p.parse_args()
    start = time.perf_counter()
    print(f"cores: {os.cpu_count()}, load average before: {os.getloadavg()}")
    header = (
        ["engine", "copies"] + [label for _, label in KINDS] + ["efficiency", "VecEnv / Async"]
    )
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for engine in args.engines.split(","):
        for n in (int(c) for c in args.copies.split(",")):
            r = {kind: measure(kind, engine, n, args.steps) for kind, _ in KINDS}
            cells = [engine, str(n)] + [
                "-" if r[k] is None else f"{r[k]:,.0f}" for k, _ in KINDS
            ]
            threads = min(os.cpu_count() or 1, n)
            cells.append(f"{r['vec'] / (threads * r['vec1']):.0%}" if threads > 1 else "-")
            cells.append(f"{max(r['vec'], r['vec1']) / r['async']:.1f}x")
            print("| " + " | ".join(cells) + " |", flush=True)
    print(f"load average after: {os.getloadavg()}; wall time {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
