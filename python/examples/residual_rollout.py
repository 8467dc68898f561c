"""A residual-policy rollout in the Gymnasium environment (docs/python.md).

The policy adds a small correction to the built-in DOb-FLC's command; here it is a fixed
random linear map of the observation (a stand-in for a trained network), and the zero action
is the baseline itself. Run from the repository root:
``python python/examples/residual_rollout.py``.
"""

import numpy as np

from uam.gym import AerialGraspEnv


def rollout(env, policy, seed):
    obs, info = env.reset(seed=seed)
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        steps += 1
        if terminated or truncated:
            return total, steps, info


if __name__ == "__main__":
    env = AerialGraspEnv("scenes/paper.toml", action="residual", duration=20.0)
    rng = np.random.default_rng(0)
    w = rng.normal(scale=1e-3, size=(6, env.observation_space.shape[0]))

    def policy(o):
        return np.clip(w @ o, -1.0, 1.0).astype(np.float32)

    def baseline(o):
        return np.zeros(6, dtype=np.float32)

    for name, p in [("baseline (zero residual)", baseline), ("random linear residual", policy)]:
        total, steps, info = rollout(env, p, seed=1)
        print(f"{name:>26}: return {total:9.1f} over {steps} steps, ended {info['stop']}, "
              f"final position error {info['position_error_m'] * 1e3:.1f} mm")
