"""Domain randomization (``randomize=``): each key drawn within its range at every reset,
recorded in ``info``, reproducible from the episode's seed and different across seeds, the
same in ``uam.VecEnv`` as in ``AerialGraspEnv``; a degenerate range at the nominal value is the
nominal episode bit for bit, and a randomized quantity changes the dynamics the way physics
says; bad ranges are a ``ValueError`` naming the key."""

import numpy as np
import pytest

pytest.importorskip("gymnasium")

from uam.gym import AerialGraspEnv  # noqa: E402
from uam.vector import VecEnv  # noqa: E402

SHORT = dict(engine="analytic", duration=0.3)
HOVER = "scenes/hover.toml"  # paper sensing, a wind, no payload
RANGES = {
    "robot.mass_scale": (0.8, 1.2),
    "rotors.thrust_scale": (0.9, 1.1),
    "wind.mean_speed": (0.0, 4.0),
    "wind.gust_std": (0.1, 0.5),
    "wind.direction": (-0.3, 0.3),
    "noise.mean": (-1e-3, 1e-3),
    "noise.std": (1e-3, 1e-2),
    "start.position": (-0.05, 0.05),
    "start.yaw": (-0.1, 0.1),
}
X, Z, PSI = 0, 2, 3  # observation columns: meas_x, meas_z, meas_psi


def rollout(env, seed, steps=100):
    obs, info = env.reset(seed=seed)
    out = [obs]
    for _ in range(steps):
        obs, *_ = env.step(np.zeros(6, dtype=np.float32))
        out.append(obs)
    return np.array(out), info


def test_draws_lie_in_their_ranges_are_recorded_and_follow_the_seed(in_root):
    env = AerialGraspEnv(HOVER, randomize=RANGES, **SHORT)
    seen = []
    for seed in range(8):
        _, info = env.reset(seed=seed)
        r = info["randomized"]
        assert set(r) == set(RANGES)
        for key, (lo, hi) in RANGES.items():
            values = np.atleast_1d(r[key])
            assert np.all((lo <= values) & (values <= hi)), (key, values)
        assert len(r["robot.mass_scale"]) == 3 and len(r["rotors.thrust_scale"]) == 4
        assert len(r["start.position"]) == 3
        seen.append(r)
    # Different seeds, different draws (each key, each component).
    for key in RANGES:
        assert len({str(s[key]) for s in seen}) == len(seen), key
    # The same seed, the same draws and the same episode.
    a, info_a = rollout(env, 3, 50)
    b, info_b = rollout(AerialGraspEnv(HOVER, randomize=RANGES, **SHORT), 3, 50)
    assert info_a["randomized"] == info_b["randomized"] == seen[3]
    assert np.array_equal(a, b)


def test_a_key_draws_the_same_whatever_else_is_given(in_root):
    one = AerialGraspEnv(HOVER, randomize={"wind.mean_speed": (0.0, 4.0)}, **SHORT)
    all_ = AerialGraspEnv(HOVER, randomize=RANGES, **SHORT)
    for seed in (0, 5):
        r1 = one.reset(seed=seed)[1]["randomized"]
        r2 = all_.reset(seed=seed)[1]["randomized"]
        assert r1 == {"wind.mean_speed": r2["wind.mean_speed"]}


def test_each_vecenv_copy_draws_as_the_single_environment(in_root):
    n, seed = 3, 21
    vec = VecEnv(HOVER, n, threads=2, randomize=RANGES, **SHORT)
    singles = [AerialGraspEnv(HOVER, randomize=RANGES, **SHORT) for _ in range(n)]
    obs, infos = vec.reset(seed=seed)
    assert infos["_randomized"].all()
    for i, env in enumerate(singles):
        o, info = env.reset(seed=seed + i)
        assert np.array_equal(obs[i], o)
        for key, value in info["randomized"].items():
            assert np.array_equal(infos["randomized"][key][i], np.asarray(value)), key
    rng = np.random.default_rng(1)
    for _ in range(40):
        a = rng.uniform(-1, 1, size=(n, 6)).astype(np.float32)
        obs, *_ = vec.step(a)
        for i, env in enumerate(singles):
            assert np.array_equal(obs[i], env.step(a[i])[0])


def test_a_degenerate_range_at_the_nominal_value_is_the_nominal_episode(in_root):
    nominal = {
        "robot.mass_scale": (1.0, 1.0),
        "rotors.thrust_scale": (1.0, 1.0),
        "wind.mean_speed": (2.0, 2.0),  # the scene's own wind and noise
        "noise.std": (5e-3, 5e-3),
        "start.yaw": (0.0, 0.0),
    }
    a, _ = rollout(AerialGraspEnv(HOVER, **SHORT), 4)
    b, info = rollout(AerialGraspEnv(HOVER, randomize=nominal, **SHORT), 4)
    assert info["randomized"]["robot.mass_scale"] == [1.0, 1.0, 1.0]
    assert np.array_equal(a, b)


@pytest.mark.parametrize(
    "key, value", [("robot.mass_scale", (1.3, 1.3)), ("rotors.thrust_scale", (0.8, 0.8))]
)
def test_a_heavier_robot_or_weaker_rotors_sag_below_the_nominal_one(in_root, key, value):
    # Same seed, same noise: the built-in controller commands the nominal robot's hover
    # thrust at first, so less thrust per weight makes the robot sink before it recovers.
    a, _ = rollout(AerialGraspEnv(HOVER, **SHORT), 9, 150)
    b, _ = rollout(AerialGraspEnv(HOVER, randomize={key: value}, **SHORT), 9, 150)
    assert b[50, Z] < a[50, Z] - 1e-4
    assert b[:, Z].min() < a[:, Z].min() - 1e-4


def test_the_start_pose_moves_by_the_draw(in_root):
    # The same seed draws the same noise, so the first measurement moves by the offset exactly.
    a = AerialGraspEnv(HOVER, **SHORT).reset(seed=2)[0]
    env = AerialGraspEnv(HOVER, randomize={"start.position": (0.1, 0.1), "start.yaw": (0.2, 0.2)}, **SHORT)
    b = env.reset(seed=2)[0]
    assert b[X] - a[X] == pytest.approx(0.1, abs=1e-6)
    assert b[Z] - a[Z] == pytest.approx(0.1, abs=1e-6)
    assert b[PSI] - a[PSI] == pytest.approx(0.2, abs=1e-6)


def test_zero_noise_makes_the_first_measurement_the_same_for_every_seed(in_root):
    plain = AerialGraspEnv(HOVER, **SHORT)
    assert not np.array_equal(plain.reset(seed=1)[0], plain.reset(seed=2)[0])
    quiet = AerialGraspEnv(HOVER, randomize={"noise.mean": (0, 0), "noise.std": (0, 0)}, **SHORT)
    assert np.array_equal(quiet.reset(seed=1)[0], quiet.reset(seed=2)[0])


def test_payload_and_motor_keys_reach_the_scene(in_root):
    env = AerialGraspEnv(
        "scenes/paper.toml", randomize={"payload.mass": (0.1, 0.2), "payload.size": (0.03, 0.05)}, **SHORT
    )
    r = env.reset(seed=0)[1]["randomized"]
    assert 0.1 <= r["payload.mass"] <= 0.2 and 0.03 <= r["payload.size"] <= 0.05
    # A motor lag far longer than nominal delays the thrust: another trajectory.
    onboard = dict(engine="analytic", duration=0.2)
    a, _ = rollout(AerialGraspEnv("scenes/onboard.toml", **onboard), 1, 150)
    b, info = rollout(
        AerialGraspEnv("scenes/onboard.toml", randomize={"motor_time_constant": (0.3, 0.3)}, **onboard), 1, 150
    )
    assert info["randomized"]["motor_time_constant"] == 0.3
    assert not np.array_equal(a, b)


@pytest.mark.parametrize(
    "scene, ranges, words",
    [
        (HOVER, {"payload.weight": (1, 2)}, ["unknown key `payload.weight`", "`payload.mass`"]),
        (HOVER, {"robot.mass_scale": (1.2, 0.8)}, ["`robot.mass_scale`", "low must be <= high"]),
        (HOVER, {"robot.mass_scale": (0.0, 1.0)}, ["`robot.mass_scale`", "out of range"]),
        (HOVER, {"noise.std": (-1.0, 1.0)}, ["`noise.std`", "out of range"]),
        (HOVER, {"wind.mean_speed": (0.0, float("nan"))}, ["`wind.mean_speed`", "finite"]),
        (HOVER, {"start.yaw": (0.0, 0.1, 0.2)}, ["`start.yaw`", "3 numbers"]),
        (HOVER, {"start.yaw": "wide"}, ["`start.yaw`", "range (low, high)"]),
        (HOVER, {"payload.mass": (0.1, 0.2)}, ["`payload.mass`", "no payload"]),
        (HOVER, {"motor_time_constant": (0.01, 0.03)}, ["`motor_time_constant`", "dynamic"]),
        (HOVER, {"motor_time_constant": (0.5, 1.5)}, ["`motor_time_constant`", "out of range"]),
        ("scenes/onboard.toml", {"noise.std": (0.0, 0.1)}, ["`noise.std`", "paper"]),
        (HOVER, [("noise.std", (0, 1))], ["randomize", "dict"]),
    ],
)
def test_bad_ranges_are_value_errors_naming_the_key(in_root, scene, ranges, words):
    for make in (lambda: AerialGraspEnv(scene, randomize=ranges, **SHORT),
                 lambda: VecEnv(scene, 2, randomize=ranges, **SHORT)):
        with pytest.raises(ValueError) as e:
            make()
        for w in words:
            assert w in str(e.value), (w, str(e.value))


def test_a_heavier_payload_changes_the_flight_from_the_grasp_on(in_root):
    # The paper scene closes the gripper at 13.5 s: until then the payload is on its stand and
    # the two flights are the same bit for bit; once held, the heavier cube pulls the robot down.
    runs = {}
    for mass in (0.15, 0.40):
        env = AerialGraspEnv(
            "scenes/paper.toml", randomize={"payload.mass": (mass, mass)}, engine="analytic", duration=14.2
        )
        env.reset(seed=3)
        z, held = [], []
        for _ in range(14_200):
            obs, _, terminated, truncated, info = env.step(np.zeros(6, dtype=np.float32))
            z.append(obs[Z])
            held.append(info["held"])
            assert not terminated
        runs[mass] = np.array(z), np.array(held)
    (z_light, held_light), (z_heavy, held_heavy) = runs[0.15], runs[0.40]
    grasp = int(np.argmax(held_light))
    assert 13_000 < grasp < 14_000 and held_light[-1] and held_heavy[-1]
    assert np.array_equal(z_light[:grasp], z_heavy[:grasp])
    assert z_heavy[-1] < z_light[-1] - 5e-3


def test_a_scene_randomize_table_draws_what_uam_run_draws(in_root, tmp_path):
    # The scene's own [randomize] table: AerialGraspEnv draws for an episode the values `uam run`
    # records for the episode's seed (info["seed"]), and randomize= replaces a key's range, keeping the others.
    import uam

    text = open(HOVER).read() + (
        "\n[randomize]\nwind.mean_speed = [0.5, 4.0]\nrobot.mass_scale = [0.9, 1.1]\n"
    )
    scene = tmp_path / "randomized.toml"
    scene.write_text(text)
    env = AerialGraspEnv(str(scene), **SHORT)
    for seed in (5, 6):
        info = env.reset(seed=seed)[1]
        drawn = info["randomized"]
        summary = uam.run(str(scene), seed=info["seed"], timeseries=False, **SHORT).summary
        assert summary["randomized"] == drawn, seed
        assert 0.5 <= drawn["wind.mean_speed"] <= 4.0
    over = AerialGraspEnv(str(scene), randomize={"wind.mean_speed": (1.0, 1.0)}, **SHORT)
    r = over.reset(seed=5)[1]["randomized"]
    assert r["wind.mean_speed"] == 1.0
    assert r["robot.mass_scale"] == env.reset(seed=5)[1]["randomized"]["robot.mass_scale"]


def test_a_bad_scene_randomize_table_is_refused_naming_the_key(in_root, tmp_path):
    scene = tmp_path / "bad.toml"
    scene.write_text(open(HOVER).read() + "\n[randomize]\npayload.mass = [0.1, 0.2]\n")
    with pytest.raises(ValueError, match=r"randomize\.payload\.mass: the scene has no payload"):
        AerialGraspEnv(str(scene), **SHORT)
