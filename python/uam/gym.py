"""``uam.gym.AerialGraspEnv``: a Gymnasium environment over ``uam.Sim`` (needs gymnasium).

One step is one control period of the scene. The action is six numbers in [-1, 1]:

* ``action="direct"``: mapped linearly onto the actuator limits (F1..F4 in [0, 6] N, tau1 in
  [-0.7, 0.7] N m, tau2 in [-0.4, 0.4] N m for the bundled robot) and applied as is;
* ``action="residual"``: scaled by ``residual_scale`` x half of each input's range and added
  to the built-in DOb-FLC (or DOb-PD) command: the zero action is the baseline controller.

The observation (float32) is the measured state as a controller sees it (the 19 signals of
``uam.MEASURED``, with noise), the reference ``q`` (8) and its rate ``qd`` (8), the gripper's
opening (m) and whether it is commanded closed (0/1): 37 numbers, named in
``AerialGraspEnv.OBSERVATION_NAMES``.

The reward of a step is ``-position_weight * |e_p| - attitude_weight * |e_R| -
saturation_penalty * [an input at its limit] + hold_bonus * [the payload held]``, with
``e_p`` the end effector's position error (m) and ``e_R`` its attitude error (rad, the ZYX
Euler angles' differences wrapped), both from the ground truth. An episode is
``terminated`` when the run diverges (or fails) or the payload, once held, is dropped while
the gripper is closed, and ``truncated`` at the scene's duration.
"""

from __future__ import annotations

import math
import os
from typing import Any, Dict, Optional, Tuple

import numpy as np

try:
    import gymnasium as gym
    from gymnasium import spaces
except ImportError as e:  # pragma: no cover - exercised only without gymnasium
    raise ImportError("uam.gym needs gymnasium: pip install gymnasium") from e

from . import MEASURED, Robot, Scene, Sim

__all__ = ["AerialGraspEnv"]


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


class AerialGraspEnv(gym.Env):
    """The aerial manipulator flying a scene's grasp (or any scene), one control period per
    step. See the module's documentation for the spaces, reward and episode ends."""

    metadata = {"render_modes": []}

    OBSERVATION_NAMES = (
        [f"meas_{n}" for n in MEASURED]
        + [f"ref_{n}" for n in ("x", "y", "z", "psi", "theta", "phi", "theta1", "theta2")]
        + [f"ref_{n}_rate" for n in ("x", "y", "z", "psi", "theta", "phi", "theta1", "theta2")]
        + ["gripper_opening", "gripper_closed"]
    )

    def __init__(
        self,
        scene: str = "scenes/paper.toml",
        action: str = "residual",
        *,
        residual_scale: float = 0.2,
        position_weight: float = 10.0,
        attitude_weight: float = 1.0,
        saturation_penalty: float = 0.1,
        hold_bonus: float = 0.5,
        **overrides: Any,
    ):
        if action not in ("direct", "residual"):
            raise ValueError(f"action `{action}`: expected `direct` or `residual`")
        if not (residual_scale > 0 and math.isfinite(residual_scale)):
            raise ValueError(f"residual_scale {residual_scale}: must be a positive number")
        if isinstance(scene, Scene):
            if overrides:
                raise ValueError(
                    "overrides (" + ", ".join(sorted(overrides)) + ") go to Scene.load, "
                    "not to an already loaded Scene"
                )
            self.scene = scene
        else:
            self.scene = Scene.load(os.fspath(scene), **overrides)
        self.mode = action
        self.residual_scale = float(residual_scale)
        self.weights = (float(position_weight), float(attitude_weight))
        self.saturation_penalty = float(saturation_penalty)
        self.hold_bonus = float(hold_bonus)
        self.robot: Robot = self.scene.robot
        self.sim = Sim(self.scene)
        limits = np.array(self.sim.input_limits, dtype=np.float64)
        self._low, self._high = limits[:, 0], limits[:, 1]
        self._mid = 0.5 * (self._low + self._high)
        self._half = 0.5 * (self._high - self._low)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(6,), dtype=np.float32)
        n = len(self.OBSERVATION_NAMES)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(n,), dtype=np.float32)
        self._was_held = False

    # -- helpers -------------------------------------------------------------------------

    @staticmethod
    def _vector(obs) -> np.ndarray:
        m, r = obs.measurement, obs.reference
        return np.concatenate(
            [m.signals, r.q, r.qd, [obs.gripper, 1.0 if obs.gripper_closed else 0.0]]
        ).astype(np.float32)

    def _errors(self, obs) -> Tuple[float, float]:
        truth = self.sim.truth()
        pose = self.robot.fk(truth.q)
        r = obs.reference
        e_p = float(np.linalg.norm(pose["position"] - r.ee_position))
        e_r = float(np.linalg.norm(_wrap(pose["euler_zyx"] - r.ee_euler)))
        return e_p, e_r

    # -- the Gymnasium API ---------------------------------------------------------------

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        super().reset(seed=seed)
        episode_seed = int(self.np_random.integers(0, 2**63 - 1))
        obs = self.sim.reset(seed=episode_seed)
        self._was_held = False
        return self._vector(obs), {"time": obs.time, "seed": episode_seed}

    def step(self, action):
        a = np.asarray(action, dtype=np.float64).reshape(6)
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action {a.tolist()}: must be finite")
        a = np.clip(a, -1.0, 1.0)
        if self.mode == "direct":
            obs = self.sim.step(self._mid + a * self._half)
        else:
            obs = self.sim.step_controller(a * self.residual_scale * self._half)
        if self.mode == "direct":
            saturated = bool(np.any(np.abs(a) >= 1.0))
        else:
            u = self.sim.last_u
            saturated = bool(np.any(u < self._low) or np.any(u > self._high))
        truth = self.sim.truth()
        held = bool(truth.payload_held) if truth.payload_held is not None else False
        dropped = self._was_held and obs.gripper_closed and not held
        self._was_held = self._was_held or held
        e_p, e_r = self._errors(obs)
        reward = (
            -self.weights[0] * e_p
            - self.weights[1] * e_r
            - (self.saturation_penalty if saturated else 0.0)
            + (self.hold_bonus if held else 0.0)
        )
        kind = self.sim.stop_kind
        terminated = kind in ("diverged", "error", "interrupted") or dropped
        truncated = kind == "completed" and not terminated
        info = {
            "time": obs.time,
            "position_error_m": e_p,
            "attitude_error_rad": e_r,
            "saturated": saturated,
            "held": held,
            "dropped": dropped,
            "stop": kind,
            "stop_reason": self.sim.stop_reason,
        }
        return self._vector(obs), float(reward), bool(terminated), bool(truncated), info


gym.register(id="uam/AerialGrasp-v0", entry_point="uam.gym:AerialGraspEnv")
