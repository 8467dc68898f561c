"""``uam.any_gym.AnyRobotEnv``: a Gymnasium environment over ``uam.AnySim`` (needs gymnasium):
any robot (a URDF and its robot data file) tracking a scene of any robot, its spaces sized
by the robot's model.

One step is one control period of the scene. With ``n`` rotors, ``m`` joints and ``nv = 6 +
m`` coordinates (``AnyRobotEnv.coordinates``, the model's order: ``x y z psi theta phi`` then
the URDF's joints):

* the action is ``n + m`` numbers in [-1, 1]: with ``action="residual"`` (the default) scaled
  by ``residual_scale`` x half of each actuator's range (a rotor's thrust range; a joint's
  URDF effort limit) and added to the built-in controller's command (the scene's DOb-PD,
  DOb-FLC or DOb-Task, or ``controller=``), so the zero action is the baseline controller; with
  ``action="direct"`` mapped linearly onto each actuator's range and applied as is. A joint
  without an effort limit (a continuous joint, or a URDF ``<limit>`` without ``effort``) has
  no range to scale by and is refused here;
* the observation (float32) is ``2 nv`` numbers: the measured coordinates minus their
  reference (angles wrapped to (-pi, pi]) and the measured rates minus the reference rates,
  named in ``AnyRobotEnv.observation_names``;
* the reward of a step is ``-position_weight * |e_p| - attitude_weight * |e_a| -
  joint_weight * |e_j| - saturation_penalty * [the period saturated]`` from the ground
  truth: ``e_p`` the base position's error (m), ``e_a`` its attitude's (rad, the ZYX angles'
  differences wrapped), ``e_j`` the joints' (rad or m), against the reference of the period
  the step led to; the period saturated when the built-in allocation left part of its wrench
  unmet or the command was clamped to a limit (``AnySim.saturated``: an action of exactly
  +-1 in ``direct`` mode is each range's end, not clamped);
* an episode is ``terminated`` when the run diverges or fails (that step scores
  ``position_weight`` less, its errors 0 where the state is not finite), ``truncated`` at the
  scene's duration.

It is a Python environment over the Rust step API (one copy, no vector version yet), unlike
``uam.gym.AerialGraspEnv``, whose task is computed in Rust for ``uam.VecEnv``.
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional

import numpy as np

try:
    import gymnasium as gym
    from gymnasium import spaces
except ImportError as e:  # pragma: no cover - exercised only without gymnasium
    raise ImportError("uam.any_gym needs gymnasium: pip install gymnasium") from e

from ._uam import AnySim
from .gym import SEED_BOUND, check_seed

__all__ = ["AnyRobotEnv"]


def _error(q: np.ndarray, q_ref: np.ndarray) -> np.ndarray:
    """``q - q_ref``, the base's angles (ZYX psi, theta, phi) wrapped to (-pi, pi]."""
    e = q - q_ref
    e[3:6] = np.pi - np.mod(np.pi - e[3:6], 2.0 * np.pi)
    return e


class AnyRobotEnv(gym.Env):
    """Any robot flying a scene of any robot, one control period per step. See the module's
    documentation for the spaces, reward and episode ends."""

    metadata = {"render_modes": []}

    def __init__(
        self,
        scene: str = "scenes/hover_any.toml",
        robot: str = "robot/hexarm.urdf",
        action: str = "residual",
        *,
        residual_scale: float = 0.2,
        position_weight: float = 10.0,
        attitude_weight: float = 1.0,
        joint_weight: float = 1.0,
        saturation_penalty: float = 0.1,
        **overrides: Any,
    ):
        if action not in ("direct", "residual"):
            raise ValueError(f"action `{action}`: expected `direct` or `residual`")
        checked = {}
        for name, value, low in [
            ("residual_scale", residual_scale, "> 0"),
            ("position_weight", position_weight, ">= 0"),
            ("attitude_weight", attitude_weight, ">= 0"),
            ("joint_weight", joint_weight, ">= 0"),
            ("saturation_penalty", saturation_penalty, ">= 0"),
        ]:
            try:
                v = None if isinstance(value, (bool, str, bytes)) else float(value)
            except (TypeError, ValueError, OverflowError):
                v = None
            if v is None or not np.isfinite(v) or v < 0 or (low == "> 0" and v == 0):
                raise ValueError(f"{name}: expected a finite number {low}, got {value!r}")
            checked[name] = v
        self.sim = AnySim(scene, robot, **overrides)
        self.mode = action
        self.weights = (checked["position_weight"], checked["attitude_weight"], checked["joint_weight"])
        self.saturation_penalty = checked["saturation_penalty"]
        #: The model's coordinates, in order.
        self.coordinates: List[str] = self.sim.coordinates
        limits = self.sim.thrust_limits + self.sim.effort_limits
        unbounded = [
            self.coordinates[6 + j]
            for j, (lo, hi) in enumerate(self.sim.effort_limits)
            if not (np.isfinite(lo) and np.isfinite(hi))
        ]
        if unbounded:
            raise ValueError(
                f"joint(s) {', '.join(unbounded)}: no effort limit in the URDF (a continuous "
                "joint, or a <limit> without effort), so no range to map an action onto"
            )
        lo = np.array([a for a, _ in limits])
        hi = np.array([b for _, b in limits])
        self._mid, self._half = (hi + lo) / 2.0, (hi - lo) / 2.0
        self._scale = checked["residual_scale"] * self._half
        self._n = len(self.sim.thrust_limits)
        nv = len(self.coordinates)
        #: Names of the observation's numbers.
        self.observation_names: List[str] = [f"{c}_error" for c in self.coordinates] + [
            f"{c}_rate_error" for c in self.coordinates
        ]
        self.action_space = spaces.Box(-1.0, 1.0, shape=(len(limits),), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(2 * nv,), dtype=np.float32)
        self._obs = self.sim.observation

    def _observation(self, o: Dict[str, Any]) -> np.ndarray:
        e = _error(o["q"], o["q_ref"])
        return np.concatenate([e, o["qd"] - o["qd_ref"]]).astype(np.float32)

    def _errors(self, o: Dict[str, Any]):
        """The true errors of the base's position, attitude and the joints (norms)."""
        e = _error(o["q_true"], o["q_ref"])
        return np.linalg.norm(e[:3]), np.linalg.norm(e[3:6]), np.linalg.norm(e[6:])

    # -- the Gymnasium API ---------------------------------------------------------------

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        super().reset(seed=None if seed is None else check_seed("seed", seed))
        episode_seed = int(self.np_random.integers(0, SEED_BOUND))
        self._obs = self.sim.reset(seed=episode_seed)
        return self._observation(self._obs), {"time": self._obs["time"], "seed": episode_seed}

    def step(self, action):
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.shape != self.action_space.shape or not np.all(np.isfinite(a)):
            raise ValueError(
                f"action {a.tolist()}: expected {self.action_space.shape[0]} finite numbers"
            )
        a = np.clip(a, -1.0, 1.0)
        # The reward scores the state this step's command led to, against its period's
        # reference (the last period's once the episode is over).
        if self.mode == "residual":
            o = self.sim.step_controller(residual=a * self._scale)
        else:
            u = self._mid + a * self._half
            o = self.sim.step(u[: self._n], u[self._n :])
        was_saturated = self.sim.saturated
        self._obs = o
        terminated = self.sim.done and self.sim.stop_kind != "completed"
        truncated = self.sim.done and not terminated
        ep, ea, ej = self._errors(o)
        if not all(np.isfinite([ep, ea, ej])):
            ep, ea, ej = 0.0, 0.0, 0.0  # a diverged state: scored by the termination below
        wp, wa, wj = self.weights
        reward = -wp * ep - wa * ea - wj * ej - self.saturation_penalty * float(was_saturated)
        if terminated:
            reward -= wp  # a diverged or failed run scores worse than a step that kept flying
        info = {
            "time": o["time"],
            "position_error_m": float(ep),
            "attitude_error_rad": float(ea),
            "joint_error": float(ej),
            "saturated": bool(was_saturated),
            "stop": self.sim.stop_kind,
            "stop_reason": self.sim.stop_reason,
        }
        return self._observation(o), float(reward), bool(terminated), bool(truncated), info


gym.register(
    id="uam/AnyRobot-v0",
    entry_point="uam.any_gym:AnyRobotEnv",
)
