"""How fast ``uam.VecEnv`` steps (docs/python.md, "Speed"). Run from the repository root:

    python python/bench/vec_speed.py [--seconds S]

Steps per second (copies x vector steps / wall time) of ``uam.VecEnv`` on the hover scene
with zero residual actions, for 1, 2, 8 and 64 copies on both engines, on one thread and on
one thread per core (``threads=None``). Episodes are long (10 s) so that autoresets are rare;
the first steps are not timed. Prints the median of 3 repeats and the machine's load.
"""

import argparse
import os
import statistics
import time

import numpy as np

import uam


def rate(env, seconds):
    n = env.num_envs
    a = np.zeros((n, 6), dtype=np.float32)
    env.reset(seed=0)
    for _ in range(20):
        env.step(a)
    steps = 0
    t = time.perf_counter()
    while True:
        env.step(a)
        steps += 1
        dt = time.perf_counter() - t
        if dt >= seconds:
            return steps * n / dt


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--seconds", type=float, default=1.0, help="time per measurement")
    args = p.parse_args()
    print(f"cores: {os.cpu_count()}, load average before: {os.getloadavg()}")
    print(f"{'engine':>8} {'copies':>6} {'threads':>7} {'steps/s':>10}")
    for engine in ("analytic", "rapier"):
        for n in (1, 2, 8, 64):
            for threads in sorted({1, min(n, os.cpu_count() or 1)}):
                env = uam.VecEnv("scenes/hover.toml", n, "residual", threads=threads,
                                 engine=engine, duration=10.0)
                r = statistics.median(rate(env, args.seconds) for _ in range(3))
                print(f"{engine:>8} {n:>6} {env.threads:>7} {r:>10.0f}")
                env.close()
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
