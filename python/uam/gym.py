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

Sensing follows the scene's ``sensing`` (``AerialGraspEnv.sensing``). With ``sensing =
"onboard"`` (``scenes/onboard.toml``: IMU, motion capture, encoders) the 19 ``meas_*``
numbers are the onboard estimator's output (estimated position, attitude and velocity,
bias-corrected gyro and accelerometer, filtered joint angles and rates), never the truth: the
same numbers ``uam.Sim``'s observation holds. The ``sensing`` keyword (``"paper"`` or
``"onboard"``) states which an agent is meant to see; a scene with the other is refused (a
paper scene has no sensors to switch to: load a scene with ``[sensors]``).

The reward of a step is ``-position_weight * |e_p| - attitude_weight * |e_R| -
saturation_penalty * [an input at its limit] + hold_bonus * [the payload held]``, with
``e_p`` the end effector's position error (m) and ``e_R`` its attitude error (rad, the ZYX
Euler angles' differences wrapped), both from the ground truth. An episode is
``terminated`` when the run diverges (or fails) or the payload, once held, is dropped while
the gripper is closed, and ``truncated`` at the scene's duration.

The action mapping, the observation, the reward and the episode's ends are computed in Rust
(``python/src/grasp.rs``), the same code for this environment (a batch of one) and for
``uam.VecEnv`` (``num_envs`` copies stepped together, ``uam/vector.py``).
"""

from __future__ import annotations

from typing import Any, Dict, Optional

import numpy as np

try:
    import gymnasium as gym
    from gymnasium import spaces
except ImportError as e:  # pragma: no cover - exercised only without gymnasium
    raise ImportError("uam.gym needs gymnasium: pip install gymnasium") from e

from . import MEASURED, Robot, _scene
from ._uam import GraspBatch
from ._uam import _integer

__all__ = ["AerialGraspEnv"]

#: The seeds of episodes are drawn from the environment's ``np_random`` in [0, 2^63 - 1).
SEED_BOUND = 2**63 - 1


def check_seed(name: str, seed: Any, room: int = 0) -> int:
    """``seed`` as an int from 0 to 2^64 - 1 - ``room`` (``room``: the seeds after it that a
    vector environment gives its copies), through the native module's one integer check: a
    ``ValueError`` naming ``name`` for a float, a bool, a string, a negative or too large
    value (where Gymnasium's seeding would raise its own error or take a float)."""
    return _integer(name, seed, 0, 2**64 - 1 - room)


def check_sensing(scene: Any, sensing: Optional[str]) -> None:
    """Refuses a ``sensing`` keyword other than ``None``, ``"paper"`` or ``"onboard"``, or one
    that is not the scene's: the observation comes from the scene's own sensing model."""
    if sensing is None:
        return
    if sensing not in ("paper", "onboard"):
        raise ValueError(f"sensing `{sensing}`: expected `paper` or `onboard`")
    if sensing != scene.sensing:
        raise ValueError(
            f"sensing `{sensing}`: the scene {scene.path} has sensing = \"{scene.sensing}\"; "
            + (
                "load a scene with sensing = \"onboard\" and its [sensors] (scenes/onboard.toml)"
                if sensing == "onboard"
                else "load a scene with sensing = \"paper\" (scenes/paper.toml)"
            )
        )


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
        randomize: Optional[Dict[str, Any]] = None,
        sensing: Optional[str] = None,
        **overrides: Any,
    ):
        if action not in ("direct", "residual"):
            raise ValueError(f"action `{action}`: expected `direct` or `residual`")
        self.scene = _scene(scene, overrides)
        check_sensing(self.scene, sensing)
        #: The scene's sensing model: ``"paper"`` or ``"onboard"`` (observations from the
        #: estimator).
        self.sensing: str = self.scene.sensing
        self.mode = action
        self.robot: Robot = self.scene.robot
        self._batch = GraspBatch(
            self.scene,
            1,
            action,
            residual_scale,
            position_weight,
            attitude_weight,
            saturation_penalty,
            hold_bonus,
            threads=1,
            randomize=_randomize(randomize),
        )
        b = self._batch  # its arrays: allocated once, overwritten by every reset and step
        self._arrays = (b.observations, b.rewards, b.terminated, b.truncated)
        self._info_arrays = tuple(
            (key, getattr(b, key))
            for key in ("time", "position_error_m", "attitude_error_rad", "saturated", "held", "dropped")
        )
        self._stop = b.stop
        self._stepped = np.zeros(1, dtype=np.bool_)
        self._seeds = np.zeros(1, dtype=np.uint64)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(6,), dtype=np.float32)
        n = len(self.OBSERVATION_NAMES)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(n,), dtype=np.float32)

    # -- the Gymnasium API ---------------------------------------------------------------

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        super().reset(seed=None if seed is None else check_seed("seed", seed))
        episode_seed = int(self.np_random.integers(0, SEED_BOUND))
        self._seeds[0] = episode_seed
        self._batch.reset(self._seeds)
        obs, time = self._arrays[0], self._info_arrays[0][1]
        info: Dict[str, Any] = {"time": float(time[0]), "seed": episode_seed}
        if self._batch.randomized_names:
            info["randomized"] = randomized_values(self._batch, 0)
        return obs[0].copy(), info

    def step(self, action):
        a = np.asarray(action, dtype=np.float64).reshape(1, 6)
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action {a[0].tolist()}: must be finite")
        self._batch.step(a, self._stepped, self._seeds)
        info: Dict[str, Any] = {key: value[0].item() for key, value in self._info_arrays}
        stop = int(self._stop[0])
        info["stop"] = None if stop < 0 else GraspBatch.STOP_KINDS[stop]
        info["stop_reason"] = self._batch.stop_reason(0)
        obs, reward, terminated, truncated = self._arrays
        return obs[0].copy(), reward[0].item(), terminated[0].item(), truncated[0].item(), info


def _randomize(ranges: Optional[Dict[str, Any]]) -> Optional[Dict[str, Any]]:
    """``randomize=`` as the native side takes it: a dict of ``(low, high)`` (checked there)."""
    if ranges is None:
        return None
    if not isinstance(ranges, dict):
        raise ValueError(f"randomize: {type(ranges).__name__}, expected a dict of (low, high) ranges")
    return {k: list(v) if isinstance(v, (tuple, list, np.ndarray)) else v for k, v in ranges.items()}


def randomized_values(batch: GraspBatch, i: int) -> Dict[str, Any]:
    """Copy ``i``'s randomized values of its episode: ``{key: float}`` or ``{key: [floats]}``."""
    row = batch.randomized[i]
    out: Dict[str, Any] = {}
    at = 0
    for name, width in batch.randomized_names:
        values = row[at : at + width]
        out[name] = float(values[0]) if width == 1 else values.tolist()
        at += width
    return out


gym.register(
    id="uam/AerialGrasp-v0",
    entry_point="uam.gym:AerialGraspEnv",
    vector_entry_point="uam.vector:VecEnv",
)
