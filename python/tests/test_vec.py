"""``uam.VecEnv`` is N copies of ``AerialGraspEnv``: copy i equals the single environment
seeded with s + i, step for step through terminations and Gymnasium's NEXT_STEP autoresets
(checked against Gymnasium's own ``SyncVectorEnv`` over ``AerialGraspEnv``); its spaces and
shapes are a vector environment's; bad input is a ``ValueError`` naming what is wrong."""

import sys
import threading
import time

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import data_equivalence  # noqa: E402
from gymnasium.vector import AutoresetMode, SyncVectorEnv  # noqa: E402

import uam  # noqa: E402
from uam.gym import AerialGraspEnv  # noqa: E402
from uam.vector import VecEnv  # noqa: E402

# Short analytic episodes: 40 periods of 1 ms, so a run of 130 steps autoresets every copy.
SHORT = dict(engine="analytic", duration=0.04)
NUMERIC_INFO = ("time", "position_error_m", "attitude_error_rad", "saturated", "held", "dropped")


def actions_for(rng, n, action):
    a = rng.uniform(-1.0, 1.0, size=(n, 6)).astype(np.float32)
    if action == "direct":
        # Copy 0 at full thrust climbs away and diverges (a termination), the rest random.
        a[0] = [1, 1, 1, 1, 0, 0]
    return a


@pytest.mark.parametrize("action", ["residual", "direct"])
def test_each_copy_equals_the_single_environment_through_autoresets(in_root, action):
    n, seed = 3, 11
    vec = VecEnv("scenes/hover.toml", n, action, threads=2, **SHORT)
    ref = SyncVectorEnv(
        [lambda: AerialGraspEnv("scenes/hover.toml", action, **SHORT) for _ in range(n)]
    )
    assert ref.metadata["autoreset_mode"] == vec.metadata["autoreset_mode"]
    obs, info = vec.reset(seed=seed)
    obs_r, info_r = ref.reset(seed=seed)
    assert np.array_equal(obs, obs_r)
    assert np.array_equal(info["seed"], info_r["seed"]) and np.array_equal(info["time"], info_r["time"])
    rng = np.random.default_rng(0)
    ends = resets = 0
    for _ in range(130):
        a = actions_for(rng, n, action)
        obs, rew, term, trunc, info = vec.step(a)
        obs_r, rew_r, term_r, trunc_r, info_r = ref.step(a)
        assert np.array_equal(obs, obs_r)
        assert np.array_equal(rew, rew_r)
        assert np.array_equal(term, term_r) and np.array_equal(trunc, trunc_r)
        for key in NUMERIC_INFO + ("seed",):
            assert (key in info) == (key in info_r), key
            if key in info:
                assert np.array_equal(info[key], info_r[key]), key
                assert np.array_equal(info["_" + key], info_r["_" + key]), key
        if "stop" in info:
            names = [None if s < 0 else VecEnv.STOP_KINDS[s] for s in info["stop"]]
            assert [names[i] for i in range(n) if info["_stop"][i]] == [
                info_r["stop"][i] for i in range(n) if info_r["_stop"][i]
            ]
        ends += int(np.sum(term | trunc))
        resets += int(np.sum(info.get("_seed", np.zeros(n, bool))))
    assert ends >= n * 2 and resets >= n * 2


def test_copy_i_is_the_single_environment_seeded_with_s_plus_i(in_root):
    n, seed = 4, 100
    vec = VecEnv("scenes/hover.toml", n, "residual", **SHORT)
    singles = [AerialGraspEnv("scenes/hover.toml", "residual", **SHORT) for _ in range(n)]
    obs, _ = vec.reset(seed=seed)
    for i, env in enumerate(singles):
        o, _ = env.reset(seed=seed + i)
        assert np.array_equal(obs[i], o)
    a = np.full((n, 6), 0.3, dtype=np.float64)
    for _ in range(20):
        obs, rew, _, _, _ = vec.step(a)
        for i, env in enumerate(singles):
            o, r, _, _, _ = env.step(a[i])
            assert np.array_equal(obs[i], o) and rew[i] == r


def test_reset_with_a_seed_is_reproducible_and_seeds_differ_between_copies(in_root):
    vec = VecEnv("scenes/hover.toml", 2, "residual", **SHORT)
    a = np.zeros((2, 6))

    def trajectory():
        first, info = vec.reset(seed=5)
        rows = [first]
        for _ in range(60):  # through one autoreset
            rows.append(vec.step(a)[0])
        return np.stack(rows), info["seed"]

    t1, s1 = trajectory()
    t2, s2 = trajectory()
    assert np.array_equal(t1, t2) and np.array_equal(s1, s2)
    assert s1[0] != s1[1]
    assert not np.array_equal(t1[:, 0], t1[:, 1])  # different sensor noise


def test_autoreset_is_next_step(in_root):
    vec = VecEnv("scenes/hover.toml", 2, "residual", **SHORT)
    assert vec.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    first, _ = vec.reset(seed=3)
    a = np.zeros((2, 6), dtype=np.float32)
    for k in range(1, 41):
        obs, rew, term, trunc, info = vec.step(a)
        assert not info.get("_seed", np.zeros(2, bool)).any()
    assert trunc.all() and not term.any()  # the 40th period reaches the duration
    obs, rew, term, trunc, info = vec.step(np.ones((2, 6)))  # ignored: this step resets
    assert np.array_equal(rew, [0.0, 0.0]) and not term.any() and not trunc.any()
    assert info["_seed"].all() and "position_error_m" not in info
    assert np.array_equal(info["time"], [0.0, 0.0])
    # The new episodes' seeds come from each copy's generator, as the single env's would.
    env = AerialGraspEnv("scenes/hover.toml", "residual", **SHORT)
    env.reset(seed=3)
    assert info["seed"][0] == env.reset()[1]["seed"]
    assert vec.observation_space.contains(obs)


def test_spaces_and_shapes_are_a_vector_environments(in_root):
    n = 3
    vec = gym.make_vec(
        "uam/AerialGrasp-v0",
        num_envs=n,
        vectorization_mode="vector_entry_point",
        scene="scenes/hover.toml",
        **SHORT,
    )
    assert isinstance(vec, VecEnv) and isinstance(vec, gym.vector.VectorEnv)
    assert vec.num_envs == n
    assert vec.single_observation_space.shape == (len(AerialGraspEnv.OBSERVATION_NAMES),)
    assert vec.observation_space.shape == (n, len(AerialGraspEnv.OBSERVATION_NAMES))
    assert vec.action_space.shape == (n, 6)
    obs, info = vec.reset(seed=0)
    assert obs.dtype == np.float32 and vec.observation_space.contains(obs)
    vec.action_space.seed(0)
    for _ in range(50):
        obs, rew, term, trunc, info = vec.step(vec.action_space.sample())
        assert vec.observation_space.contains(obs)
        assert rew.shape == (n,) and rew.dtype == np.float64
        assert term.dtype == np.bool_ and trunc.dtype == np.bool_ and term.shape == (n,)
        for key, value in info.items():
            assert isinstance(value, np.ndarray) and value.shape[0] == n, key
    # Returned arrays are the caller's (copy=True): the next step does not change them.
    kept = obs.copy()
    held = obs
    vec.step(vec.action_space.sample())
    assert data_equivalence(held, kept)
    vec.close()


def test_bad_input_is_a_value_error_naming_it(in_root):
    vec = VecEnv("scenes/hover.toml", 2, **SHORT)
    vec.reset(seed=0)
    with pytest.raises(ValueError, match=r"actions: shape \(2, 5\), expected \(num_envs, 6\)"):
        vec.step(np.zeros((2, 5)))
    with pytest.raises(ValueError, match=r"actions: shape \(6,\)"):
        vec.step(np.zeros(6))
    with pytest.raises(ValueError, match="actions: dtype int64"):
        vec.step(np.zeros((2, 6), dtype=np.int64))
    bad = np.zeros((2, 6))
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match=r"actions\[1\]: .* must be finite"):
        vec.step(bad)
    with pytest.raises(ValueError, match="num_envs: expected an integer from 1 to"):
        VecEnv("scenes/hover.toml", 0, **SHORT)
    with pytest.raises(ValueError, match="action `torque`"):
        VecEnv("scenes/hover.toml", 2, "torque", **SHORT)
    with pytest.raises(ValueError, match="residual_scale"):
        VecEnv("scenes/hover.toml", 2, residual_scale=0.0, **SHORT)
    with pytest.raises(ValueError, match="duration"):
        VecEnv("scenes/hover.toml", 2, duration=0.0)
    with pytest.raises(ValueError, match="seed: 1 seeds, expected num_envs = 2"):
        vec.reset(seed=[1])


def test_uam_vec_env_is_the_vector_environment():
    assert uam.VecEnv is VecEnv


def test_the_interpreter_is_released_during_step(in_root):
    # With a long switch interval another thread runs only when this one releases the GIL:
    # not during pure-Python work (the control), but during the native steps. A step must
    # outlast the time the waiting thread takes to wake up and take the released GIL (tens of
    # microseconds on a virtual machine), or this thread takes it back first: 64 copies make a
    # step of about 0.3 ms on one thread.
    n = 64
    vec = VecEnv("scenes/hover.toml", n, threads=1, engine="analytic", duration=1.0)
    vec.reset(seed=0)
    batch = vec._batch
    a, reset, seeds = np.zeros((n, 6)), np.zeros(n, dtype=np.bool_), np.zeros(n, dtype=np.uint64)
    count, stop = [0], [False]

    def spin():
        while not stop[0]:
            count[0] += 1
            time.sleep(0)  # hands the GIL back at once

    old = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    try:
        t = threading.Thread(target=spin)
        t.start()
        before = count[0]
        sum(range(200_000))
        control = count[0] - before
        before = count[0]
        for _ in range(200):
            batch.step(a, reset, seeds)
        during = count[0] - before
        stop[0] = True
        t.join()
    finally:
        sys.setswitchinterval(old)
    assert control == 0 and during > 0


def test_onboard_copies_observe_their_estimators_as_the_single_environment(in_root):
    kw = dict(engine="analytic", duration=0.1, sensing="onboard")
    vec = VecEnv("scenes/onboard.toml", 2, threads=2, **kw)
    assert vec.sensing == "onboard"
    single = AerialGraspEnv("scenes/onboard.toml", **kw)
    obs, _ = vec.reset(seed=11)
    one, _ = single.reset(seed=12)
    zeros = np.zeros((2, 6), dtype=np.float32)
    for _ in range(60):
        assert np.array_equal(obs[1], one)
        obs, *_ = vec.step(zeros)
        one, *_ = single.step(zeros[1])
    # Each copy has its own sensor noise: their estimates differ.
    assert not np.array_equal(obs[0, :3], obs[1, :3])
    with pytest.raises(ValueError, match=r"sensing `onboard`: the scene .*hover\.toml"):
        VecEnv("scenes/hover.toml", 2, sensing="onboard", **SHORT)
    vec.close()
