"""``uam.VecEnv``: ``num_envs`` copies of ``uam.gym.AerialGraspEnv`` as one Gymnasium
``VectorEnv``, stepped in Rust on a thread pool with the interpreter released (needs
gymnasium).

Each copy is the single environment exactly: the same actions, observations, rewards and
episode ends (computed by the same Rust code, ``python/src/grasp.rs``), and ``reset(seed=s)``
seeds copy ``i`` with ``s + i`` as Gymnasium's own vector environments do, so copy ``i``
equals ``AerialGraspEnv`` reset with seed ``s + i``, step for step.

Autoreset: ``AutoresetMode.NEXT_STEP`` (Gymnasium 1.x's default, in
``metadata["autoreset_mode"]``): the step after a copy terminates or is truncated resets it
(its action is ignored) and returns its first observation, reward 0 and
``terminated = truncated = False``.

``infos`` is a dict of arrays with Gymnasium's ``_key`` masks: ``time`` (every copy);
``position_error_m``, ``attitude_error_rad``, ``saturated``, ``held``, ``dropped`` and
``stop`` (an index into ``VecEnv.STOP_KINDS``, -1 while running; the single environment's
``info["stop"]`` name) for the copies that stepped; ``seed`` for the copies that were reset.
As in Gymnasium's own vector environments, a key is there only when some copy gave it. ``stop_reason(i)`` gives copy ``i``'s reason.
"""

from __future__ import annotations

from typing import Any, Dict, Iterable, Optional, Sequence, Union

import numpy as np

try:
    from gymnasium import spaces
    from gymnasium.utils import seeding
    from gymnasium.vector import AutoresetMode, VectorEnv
    from gymnasium.vector.utils import batch_space
except ImportError as e:  # pragma: no cover - exercised only without gymnasium
    raise ImportError("uam.VecEnv needs gymnasium: pip install gymnasium") from e

from . import _scene
from ._uam import GraspBatch
from .gym import SEED_BOUND, AerialGraspEnv, _randomize, check_seed, check_sensing

__all__ = ["VecEnv"]


class VecEnv(VectorEnv):
    """``num_envs`` copies of ``AerialGraspEnv(scene, action, **kwargs)`` stepped together in
    Rust, on ``threads`` threads (default: one per core, at most one per copy). ``sensing`` is
    the single environment's: with an onboard scene every copy observes its own estimator.

    ``step(actions)`` takes a ``(num_envs, 6)`` float array. With ``copy=True`` (the default,
    as ``SyncVectorEnv``) the arrays returned are the caller's; with ``copy=False`` they are
    the environment's own buffers, overwritten by the next step. Like ``uam.Sim``, a
    ``VecEnv`` belongs to the thread that made it (its own threads do the stepping): a call
    from another thread raises ``RuntimeError``, as does a call after ``close()``. Every
    argument is checked by the native batch (a ``ValueError`` naming it), ``num_envs`` against
    the copies' estimated memory before any copy is made (``docs/python.md``).
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    OBSERVATION_NAMES = AerialGraspEnv.OBSERVATION_NAMES
    STOP_KINDS = tuple(GraspBatch.STOP_KINDS)

    def __init__(
        self,
        scene: Any = "scenes/paper.toml",
        num_envs: int = 1,
        action: str = "residual",
        *,
        residual_scale: float = 0.2,
        position_weight: float = 10.0,
        attitude_weight: float = 1.0,
        saturation_penalty: float = 0.1,
        hold_bonus: float = 0.5,
        threads: Optional[int] = None,
        copy: bool = True,
        randomize: Optional[Dict[str, Any]] = None,
        sensing: Optional[str] = None,
        **overrides: Any,
    ):
        # Every argument is checked by the native batch (a ValueError naming it), num_envs
        # against the copies' estimated memory before any copy is made.
        if action not in ("direct", "residual"):
            raise ValueError(f"action `{action}`: expected `direct` or `residual`")
        self.scene = _scene(scene, overrides)
        check_sensing(self.scene, sensing)
        #: The scene's sensing model (``AerialGraspEnv.sensing``).
        self.sensing: str = self.scene.sensing
        self.mode = action
        self._batch = GraspBatch(
            self.scene,
            num_envs,
            action,
            residual_scale,
            position_weight,
            attitude_weight,
            saturation_penalty,
            hold_bonus,
            threads=threads,
            randomize=_randomize(randomize),
        )
        self.num_envs = self._batch.num_envs
        self.copy = bool(copy)
        # The batch's arrays: allocated once, overwritten by every reset and step.
        b = self._batch
        self._obs, self._rewards = b.observations, b.rewards
        self._terminated, self._truncated = b.terminated, b.truncated
        self._time, self._seed, self._was_reset, self._stop = b.time, b.seed, b.was_reset, b.stop
        self._stepped_info = {
            key: getattr(b, key)
            for key in ("position_error_m", "attitude_error_rad", "saturated", "held", "dropped")
        }
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=(6,), dtype=np.float32)
        self.single_observation_space = spaces.Box(
            -np.inf, np.inf, shape=(len(self.OBSERVATION_NAMES),), dtype=np.float32
        )
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.render_mode = None
        # Copy i's generator of episode seeds (AerialGraspEnv's np_random), made on first use.
        self._rngs: list = [None] * self.num_envs
        self._seeds = np.zeros(self.num_envs, dtype=np.uint64)
        # Copies that ended in the last step: the next step resets them (NEXT_STEP).
        self._autoreset = np.zeros(self.num_envs, dtype=np.bool_)
        # How many copies ended in the last step (0: `_autoreset` is all False).
        self._ended = 0
        self._all = np.ones(self.num_envs, dtype=np.bool_)
        self._randomized = b.randomized
        self._randomized_names = b.randomized_names

    def _randomized_info(self, infos: Dict[str, Any], mask: np.ndarray) -> None:
        # Each randomized key's values ((num_envs,) or (num_envs, width)) for the copies reset.
        if not self._randomized_names:
            return
        values: Dict[str, Any] = {}
        at = 0
        for name, width in self._randomized_names:
            block = self._randomized[:, at : at + width]
            values[name] = (block[:, 0] if width == 1 else block).copy()
            at += width
        infos["randomized"] = values
        infos["_randomized"] = mask.copy()

    @property
    def threads(self) -> int:
        """Threads a step runs on."""
        return self._live().threads

    def _live(self) -> GraspBatch:
        """The batch, or a RuntimeError once ``close()`` was called."""
        if self._batch is None:
            raise RuntimeError(f"{type(self).__name__}: closed (close() was called); make a new one")
        return self._batch

    def _draw_seed(self, i: int, seed: Optional[int]) -> None:
        # As gym.Env.reset(seed=seed) then AerialGraspEnv.reset: a new generator for a seed,
        # else the copy's own (seeded at random on first use); then one draw.
        if seed is not None:
            seed = check_seed("seed", seed)
        if seed is not None or self._rngs[i] is None:
            self._rngs[i], _ = seeding.np_random(seed)
        self._seeds[i] = self._rngs[i].integers(0, SEED_BOUND)

    def _out(self, a: np.ndarray) -> np.ndarray:
        return a.copy() if self.copy else a

    def reset(
        self,
        *,
        seed: Union[None, int, Sequence[Optional[int]]] = None,
        options: Optional[Dict[str, Any]] = None,
    ):
        """Resets every copy: copy ``i`` with ``seed + i`` (an int), ``seed[i]`` (a list), or
        its own generator's next seed (``None``). Returns ``(observations, infos)`` with
        ``infos["time"]`` and ``infos["seed"]`` (the episodes' seeds)."""
        batch = self._live()
        if options and "reset_mask" in options:
            raise ValueError("options['reset_mask']: not supported by uam.VecEnv")
        if seed is None:
            seeds: Sequence[Optional[int]] = [None] * self.num_envs
        elif isinstance(seed, Iterable) and not isinstance(seed, (str, bytes)):
            # Every seed checked before any copy's generator changes.
            seeds = [None if s is None else check_seed("seed", s) for s in seed]
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed: {len(seeds)} seeds, expected num_envs = {self.num_envs}")
        else:
            # One seed: copy i takes seed + i, each a seed in range.
            first = check_seed("seed", seed, self.num_envs - 1)
            seeds = [first + i for i in range(self.num_envs)]
            self._np_random, self._np_random_seed = seeding.np_random(first)
        for i, s in enumerate(seeds):
            self._draw_seed(i, s)
        batch.reset(self._seeds)
        self._autoreset[:] = False
        self._ended = 0
        infos = {
            "time": self._out(self._time),
            "_time": self._all.copy(),
            "seed": self._seed.astype(np.int64),
            "_seed": self._all.copy(),
        }
        self._randomized_info(infos, self._all)
        return self._out(self._obs), infos

    def step(self, actions):
        """One control period of every copy (the copies that ended in the last step are reset
        instead). ``actions``: ``(num_envs, 6)`` floats in [-1, 1] (clipped), finite."""
        batch = self._live()
        a = np.asarray(actions)
        if a.dtype.kind != "f":
            raise ValueError(
                f"actions: dtype {a.dtype}, expected floating point (float32 or float64)"
            )
        if a.shape != (self.num_envs, 6):
            raise ValueError(
                f"actions: shape {a.shape}, expected (num_envs, 6) = ({self.num_envs}, 6)"
            )
        a = np.ascontiguousarray(a, dtype=np.float64)
        # The step's serial part in Python: numpy calls are microseconds each, so the
        # batch's counts stand in for reductions over its arrays where they can.
        if self._ended:
            for i in np.flatnonzero(self._autoreset):
                self._draw_seed(int(i), None)
        resets, ended = batch.step(a, self._autoreset, self._seeds)
        reset = self._was_reset
        # As Gymnasium's `_add_info`: a key is there when a copy gave it, masked per copy.
        infos: Dict[str, Any] = {"time": self._out(self._time), "_time": self._all.copy()}
        if resets < self.num_envs:
            stepped = ~reset if resets else self._all.copy()
            for key, value in self._stepped_info.items():
                infos[key] = self._out(value)
                infos["_" + key] = stepped
            infos["stop"] = self._out(self._stop)
            infos["_stop"] = stepped
        if resets:
            infos["seed"] = np.where(reset, self._seed, 0).astype(np.int64)
            infos["_seed"] = reset.copy()
            self._randomized_info(infos, reset)
        if ended or self._ended:
            np.logical_or(self._terminated, self._truncated, out=self._autoreset)
        self._ended = ended
        return (
            self._out(self._obs),
            self._out(self._rewards),
            self._out(self._terminated),
            self._out(self._truncated),
            infos,
        )

    def stop_reason(self, i: int) -> str:
        """Why copy ``i``'s episode ended (empty while running)."""
        return self._live().stop_reason(i)

    def close_extras(self, **kwargs: Any) -> None:
        self._batch = None
