"""``uam.sb3.VecEnv``: the batch of ``uam.VecEnv`` behind Stable-Baselines3's ``VecEnv``
interface, so SB3's algorithms (PPO, SAC, ...) and wrappers (``VecNormalize``,
``VecMonitor``) train on it directly (needs stable-baselines3, which the package does not
require).

It follows SB3's conventions, not Gymnasium's:

* ``reset()`` returns the observations only (``reset_infos[i]`` holds copy ``i``'s
  ``{"seed", "randomized"}``); the seeds set by ``seed(s)`` (copy ``i``: ``s + i``) are used
  by the next ``reset()`` only, as in SB3's own vector environments;
* ``step_async(actions)`` / ``step_wait()`` (or ``step``) give ``(obs, rewards, dones,
  infos)`` with ``dones = terminated | truncated``; a copy that ends is reset in the same
  step (in Rust, without a Python round trip): its row of ``obs`` is the new episode's first
  observation, and its ``infos[i]`` holds ``terminal_observation`` (the last one),
  ``TimeLimit.truncated`` (truncated and not terminated), ``stop`` (how it ended: a name of
  ``uam.VecEnv.STOP_KINDS``) and the new episode's ``seed`` (and ``randomized``). The other
  copies' ``infos[i]`` are empty (no per-step Python objects beyond the list SB3 requires).

Each copy is ``AerialGraspEnv`` exactly, with the same episode seeds as SB3's
``DummyVecEnv`` over ``AerialGraspEnv``s: copy ``i`` reset with seed ``s + i`` (or its own
generator) draws every episode's seed from its generator as ``AerialGraspEnv.reset`` does.
There is one Python object for the batch, not one per copy: ``get_attr``, ``set_attr``,
``env_method`` act on a small per-copy view (``render_mode``, the single ``observation_space``
and ``action_space``, ``scene``, ``mode``, ``episode_seed``, ``randomized``,
``stop_reason()``), and ``env_is_wrapped`` is ``False`` for every copy.
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence

import numpy as np

try:
    from stable_baselines3.common.vec_env.base_vec_env import VecEnv as _Sb3VecEnv
except ImportError as e:  # pragma: no cover - exercised only without stable-baselines3
    raise ImportError(
        "uam.sb3 needs stable-baselines3 (not a requirement of uam): pip install stable-baselines3"
    ) from e

from .gym import randomized_values
from .vector import VecEnv as _GymVecEnv

__all__ = ["VecEnv"]


class _Copy:
    """What ``get_attr``, ``set_attr`` and ``env_method`` see of one copy."""

    render_mode = None

    def __init__(self, owner: "VecEnv", index: int):
        self._owner = owner
        self._index = index
        self.observation_space = owner.observation_space
        self.action_space = owner.action_space
        self.metadata = owner._gym.metadata
        self.scene = owner._gym.scene
        self.mode = owner._gym.mode
        self.spec = None

    @property
    def episode_seed(self) -> int:
        """The seed of the copy's current episode."""
        return int(self._owner._gym._batch.seed[self._index])

    @property
    def randomized(self) -> Dict[str, Any]:
        """The copy's randomized values of its current episode (empty without ``randomize``)."""
        return randomized_values(self._owner._gym._batch, self._index)

    def stop_reason(self) -> str:
        """Why the copy's last episode ended (empty while running; a copy that ended was
        reset at once, so this is empty after ``step``: see ``infos[i]["stop"]``)."""
        return self._owner._gym._batch.stop_reason(self._index)

    def get_wrapper_attr(self, name: str) -> Any:
        return getattr(self, name)

    def render(self) -> None:
        return None


class VecEnv(_Sb3VecEnv):
    """``num_envs`` copies of ``AerialGraspEnv(scene, action, **kwargs)`` behind SB3's
    ``VecEnv``; the keyword arguments are ``uam.VecEnv``'s (``threads``, ``randomize``,
    ``engine`` and the other scene overrides)."""

    def __init__(
        self,
        scene: Any = "scenes/paper.toml",
        num_envs: int = 1,
        action: str = "residual",
        **kwargs: Any,
    ):
        kwargs.pop("copy", None)
        self._gym = _GymVecEnv(scene, num_envs, action, copy=False, **kwargs)
        g = self._gym
        self._batch = g._batch
        # SB3's __init__ reads `render_mode` through get_attr: the views must exist first.
        self.observation_space = g.single_observation_space
        self.action_space = g.single_action_space
        self._copies = [_Copy(self, i) for i in range(g.num_envs)]
        super().__init__(g.num_envs, g.single_observation_space, g.single_action_space)
        self._actions: Optional[np.ndarray] = None
        # The seed each copy's next episode takes (drawn from its generator when the last
        # one started, as AerialGraspEnv's next reset() would draw it).
        self._next_seeds = np.zeros(self.num_envs, dtype=np.uint64)

    @property
    def threads(self) -> int:
        """Threads a step runs on."""
        return self._gym.threads

    def _predraw(self, indices: Sequence[int]) -> None:
        g = self._gym
        for i in indices:
            g._draw_seed(int(i), None)
            self._next_seeds[i] = g._seeds[i]

    def _copy_info(self, i: int) -> Dict[str, Any]:
        info: Dict[str, Any] = {"seed": int(self._batch.seed[i])}
        if self._batch.randomized_names:
            info["randomized"] = randomized_values(self._batch, i)
        return info

    # -- SB3's VecEnv ------------------------------------------------------------------------

    def reset(self) -> np.ndarray:
        if any(self._options):
            raise ValueError("options: not supported by uam.sb3.VecEnv (set_options)")
        g = self._gym
        batch = g._live()
        for i, s in enumerate(self._seeds):
            g._draw_seed(i, s)
        batch.reset(g._seeds)
        self._predraw(range(self.num_envs))
        self.reset_infos = [self._copy_info(i) for i in range(self.num_envs)]
        self._reset_seeds()
        self._reset_options()
        return batch.observations.copy()

    def step_async(self, actions: np.ndarray) -> None:
        self._gym._live()
        a = np.asarray(actions)
        if a.dtype.kind != "f":
            raise ValueError(
                f"actions: dtype {a.dtype}, expected floating point (float32 or float64)"
            )
        if a.shape != (self.num_envs, 6):
            raise ValueError(
                f"actions: shape {a.shape}, expected (num_envs, 6) = ({self.num_envs}, 6)"
            )
        self._actions = np.ascontiguousarray(a, dtype=np.float64)

    def step_wait(self):
        if self._actions is None:
            raise RuntimeError("step_wait() without step_async()")
        b = self._gym._live()
        b.step_autoreset(self._actions, self._next_seeds)
        self._actions = None
        terminated, truncated = b.terminated, b.truncated
        dones = terminated | truncated
        infos: List[Dict[str, Any]] = [{} for _ in range(self.num_envs)]
        ended = np.flatnonzero(b.was_reset)
        if ended.size:
            terminal, stop = b.terminal_observations, b.stop
            for i in ended:
                info = infos[i]
                info["terminal_observation"] = terminal[i].copy()
                info["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
                info["stop"] = self._gym.STOP_KINDS[int(stop[i])]
                self.reset_infos[i] = self._copy_info(int(i))
                info.update(self.reset_infos[i])
            self._predraw(ended)
        return b.observations.copy(), b.rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        self._gym.close()

    def _views(self, indices: Any) -> List[_Copy]:
        return [self._copies[i] for i in self._get_indices(indices)]

    def get_attr(self, attr_name: str, indices: Any = None) -> List[Any]:
        return [getattr(c, attr_name) for c in self._views(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        for c in self._views(indices):
            setattr(c, attr_name, value)

    def env_method(self, method_name: str, *method_args, indices: Any = None, **method_kwargs) -> List[Any]:
        return [getattr(c, method_name)(*method_args, **method_kwargs) for c in self._views(indices)]

    def env_is_wrapped(self, wrapper_class: Any, indices: Any = None) -> List[bool]:
        return [False for _ in self._views(indices)]

    def get_images(self) -> Sequence[Optional[np.ndarray]]:
        return [None for _ in range(self.num_envs)]
