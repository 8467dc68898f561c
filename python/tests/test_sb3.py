"""``uam.sb3.VecEnv``: Stable-Baselines3's ``VecEnv`` over the Rust batch. With SB3 installed,
it equals SB3's own ``DummyVecEnv`` over ``AerialGraspEnv`` step for step through its
same-step autoresets (``terminal_observation``), its accessors behave as SB3's, and PPO
trains on it. Without SB3 (it is not a requirement), the batch's autoresetting step is checked
against the single environment directly, and ``import uam.sb3`` says what to install."""

import importlib
import sys

import numpy as np
import pytest

pytest.importorskip("gymnasium")

from uam._uam import GraspBatch  # noqa: E402
from uam.gym import AerialGraspEnv  # noqa: E402

# Short analytic episodes (40 periods), so 130 steps end every copy at least three times.
SHORT = dict(engine="analytic", duration=0.04)
HOVER = "scenes/hover.toml"


def actions_for(rng, n):
    a = rng.uniform(-1.0, 1.0, size=(n, 6)).astype(np.float32)
    a[0] = [1, 1, 1, 1, 0, 0]  # copy 0 at full thrust (direct): climbs away and diverges
    return a


def test_the_autoresetting_step_is_the_single_environment_reset_in_the_same_step(in_root):
    # No SB3 needed: GraspBatch.step_autoreset (what uam.sb3.VecEnv steps) against
    # AerialGraspEnvs, with the next episode's seed given up front.
    n = 3
    env = AerialGraspEnv(HOVER, "direct", **SHORT)
    batch = env.scene  # the same scene for the batch
    b = GraspBatch(batch, n, "direct", 0.2, 10.0, 1.0, 0.1, 0.5, threads=2)
    singles = [AerialGraspEnv(HOVER, "direct", **SHORT) for _ in range(n)]
    seeds = np.array([11, 12, 13], dtype=np.uint64)
    next_seeds = np.array([101, 102, 103], dtype=np.uint64)
    b.reset(seeds)
    obs = []
    for i, e in enumerate(singles):
        e._seeds[0] = seeds[i]
        e._batch.reset(e._seeds)
        obs.append(e._batch.observations[0].copy())
    assert np.array_equal(b.observations, np.array(obs))
    rng = np.random.default_rng(0)
    ends = 0
    for _ in range(130):
        a = actions_for(rng, n).astype(np.float64)
        b.step_autoreset(a, next_seeds)
        for i, e in enumerate(singles):
            o, r, term, trunc, _ = e.step(a[i])
            assert b.rewards[i] == r and b.terminated[i] == term and b.truncated[i] == trunc
            assert b.was_reset[i] == (term or trunc)
            if term or trunc:
                ends += 1
                assert np.array_equal(b.terminal_observations[i], o)
                e._seeds[0] = next_seeds[i]
                e._batch.reset(e._seeds)
                o = e._batch.observations[0]
                assert b.seed[i] == next_seeds[i]
                next_seeds[i] += 10
            assert np.array_equal(b.observations[i], o)
    assert ends >= 3 * n


def test_without_sb3_the_import_says_what_to_install(monkeypatch):
    for name in [m for m in sys.modules if m == "uam.sb3" or m.startswith("stable_baselines3")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "stable_baselines3", None)
    monkeypatch.setitem(sys.modules, "stable_baselines3.common.vec_env.base_vec_env", None)
    with pytest.raises(ImportError, match="pip install stable-baselines3"):
        importlib.import_module("uam.sb3")


def sb3():
    pytest.importorskip("stable_baselines3")
    import uam.sb3

    return uam.sb3


@pytest.mark.parametrize("action", ["direct", "residual"])
def test_equals_sb3s_dummy_vec_env_through_autoresets(in_root, action):
    sb3_module = sb3()  # skips here without SB3
    from stable_baselines3.common.vec_env import DummyVecEnv

    n, seed = 3, 5
    vec = sb3_module.VecEnv(HOVER, n, action, threads=2, **SHORT)
    ref = DummyVecEnv([lambda: AerialGraspEnv(HOVER, action, **SHORT) for _ in range(n)])
    assert vec.seed(seed) == ref.seed(seed)
    assert np.array_equal(vec.reset(), ref.reset())
    assert [i["seed"] for i in vec.reset_infos] == [i["seed"] for i in ref.reset_infos]
    rng = np.random.default_rng(3)
    ends = 0
    for _ in range(130):
        a = actions_for(rng, n)
        obs, rew, done, infos = vec.step(a)
        obs_r, rew_r, done_r, infos_r = ref.step(a)
        assert np.array_equal(obs, obs_r)
        assert np.array_equal(rew, rew_r) and rew.dtype == rew_r.dtype
        assert np.array_equal(done, done_r)
        for i in np.flatnonzero(done):
            ends += 1
            assert np.array_equal(infos[i]["terminal_observation"], infos_r[i]["terminal_observation"])
            assert infos[i]["TimeLimit.truncated"] == infos_r[i]["TimeLimit.truncated"]
            assert infos[i]["seed"] == ref.reset_infos[i]["seed"]
        for i in np.flatnonzero(~done):
            assert "terminal_observation" not in infos[i]
    assert ends >= n


def test_the_accessors_behave_as_sb3s(in_root):
    m = sb3()
    from stable_baselines3.common.monitor import Monitor

    vec = m.VecEnv(HOVER, 2, **SHORT)
    assert vec.num_envs == 2 and vec.render_mode is None
    assert vec.observation_space.shape == (37,) and vec.action_space.shape == (6,)
    assert vec.get_attr("render_mode") == [None, None]
    assert vec.get_attr("mode", indices=1) == ["residual"]
    assert vec.has_attr("scene") and not vec.has_attr("no_such_thing")
    vec.set_attr("tag", "a", indices=[0])
    assert vec.get_attr("tag", indices=0) == ["a"]
    with pytest.raises(AttributeError):
        vec.get_attr("tag", indices=1)
    assert vec.env_is_wrapped(Monitor) == [False, False]
    vec.seed(4)
    vec.reset()
    assert vec.get_attr("episode_seed") == [i["seed"] for i in vec.reset_infos]
    assert vec.env_method("stop_reason") == ["", ""]
    with pytest.raises(ValueError, match="shape"):
        vec.step(np.zeros((3, 6), dtype=np.float32))
    with pytest.raises(ValueError, match="finite"):
        vec.step(np.full((2, 6), np.nan, dtype=np.float32))
    vec.close()


def test_sb3_wrappers_and_ppo_run_on_it(in_root):
    m = sb3()
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_checker import check_env
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    check_env(AerialGraspEnv(HOVER, **SHORT))  # SB3's checker, on the single environment
    vec = VecNormalize(VecMonitor(m.VecEnv(HOVER, 4, threads=2, **SHORT)))
    model = PPO("MlpPolicy", vec, n_steps=32, batch_size=64, n_epochs=1, seed=0, device="cpu")
    model.learn(total_timesteps=256)
    obs = vec.reset()
    action, _ = model.predict(obs, deterministic=True)
    assert action.shape == (4, 6)
    # Episodes of 40 steps: VecMonitor saw whole episodes of that length.
    assert model.ep_info_buffer and all(e["l"] == 40 for e in model.ep_info_buffer)
