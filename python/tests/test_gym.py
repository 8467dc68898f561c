"""The Gymnasium environment passes Gymnasium's checker and ends episodes as documented."""

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

import uam  # noqa: E402
from uam.gym import AerialGraspEnv  # noqa: E402


@pytest.mark.filterwarnings("ignore:.*Box observation space (minimum|maximum) value")
@pytest.mark.parametrize("action", ["residual", "direct"])
def test_the_environment_passes_the_checker(in_root, action):
    env = AerialGraspEnv("scenes/paper.toml", action=action, duration=2.0)
    check_env(env, skip_render_check=True)
    assert env.observation_space.shape == (len(AerialGraspEnv.OBSERVATION_NAMES),)


def test_a_zero_residual_flies_the_baseline_to_the_end(in_root):
    env = AerialGraspEnv("scenes/paper.toml", action="residual", duration=0.5)
    obs, info = env.reset(seed=1)
    steps = 0
    while True:
        obs, reward, terminated, truncated, info = env.step(np.zeros(6, dtype=np.float32))
        steps += 1
        assert np.isfinite(reward)
        if terminated or truncated:
            break
    assert truncated and not terminated and steps == 500 and info["stop"] == "completed"
    assert info["position_error_m"] < 0.05


def test_full_thrust_direct_actions_terminate_on_divergence(in_root):
    env = AerialGraspEnv("scenes/hover.toml", action="direct")
    env.reset(seed=0)
    a = np.array([1, 1, 1, 1, 0, 0], dtype=np.float32)
    for _ in range(5000):
        _, reward, terminated, truncated, info = env.step(a)
        if terminated or truncated:
            break
    assert terminated and info["stop"] == "diverged" and info["saturated"]


def test_registered_with_gymnasium(in_root):
    env = gym.make("uam/AerialGrasp-v0", scene="scenes/hover.toml", action="residual")
    obs, _ = env.reset(seed=0)
    assert obs.dtype == np.float32
    env.close()


def test_bad_environment_arguments(in_root):
    with pytest.raises(ValueError, match="action `torque`"):
        AerialGraspEnv("scenes/hover.toml", action="torque")
    with pytest.raises(ValueError, match="duration"):
        AerialGraspEnv("scenes/hover.toml", duration=0.0)
    loaded = uam.Scene.load("scenes/hover.toml")
    with pytest.raises(ValueError, match="go to Scene.load"):
        AerialGraspEnv(loaded, duration=1.0)


def test_shaking_the_arm_drops_the_payload_and_terminates(in_root):
    # The baseline lifts the payload (lift-off at about 16.1 s); from 17.5 s full residual
    # torques swing both joints back and forth until the cube slips out of the closed gripper.
    env = AerialGraspEnv("scenes/paper.toml", action="residual", residual_scale=1.0, duration=40.0)
    env.reset(seed=0)
    held_once = False
    for k in range(40000):
        a = np.zeros(6, dtype=np.float32)
        if k >= 17500:
            a[4], a[5] = (-1) ** (k // 150), (-1) ** (k // 100)
        _, _, terminated, truncated, info = env.step(a)
        held_once = held_once or info["held"]
        if terminated or truncated:
            break
    assert held_once and terminated and not truncated
    assert info["dropped"] and not info["held"] and info["stop"] is None


ONBOARD = dict(engine="analytic", duration=0.3)


def test_onboard_observations_are_the_estimate_never_the_truth(in_root):
    env = AerialGraspEnv("scenes/onboard.toml", sensing="onboard", **ONBOARD)
    assert env.sensing == "onboard"
    obs, info = env.reset(seed=3)
    # The same episode stepped through uam.Sim, whose observation is the estimator's output.
    sim = uam.Sim(uam.Scene.load("scenes/onboard.toml", seed=info["seed"], **ONBOARD))
    for _ in range(150):
        obs, *_ = env.step(np.zeros(6, dtype=np.float32))
        sim.step_controller()
    ob = sim.onboard()
    assert ob is not None and ob.valid
    names = AerialGraspEnv.OBSERVATION_NAMES
    at = {n: i for i, n in enumerate(names)}
    position = obs[[at["meas_x"], at["meas_y"], at["meas_z"]]]
    velocity = obs[[at["meas_vx"], at["meas_vy"], at["meas_vz"]]]
    assert np.array_equal(position, ob.position.astype(np.float32))
    assert np.array_equal(velocity, ob.velocity.astype(np.float32))
    truth = sim.truth()
    assert not np.array_equal(position, truth.q[:3].astype(np.float32))
    assert np.allclose(position, truth.q[:3], atol=0.01)


def test_paper_sensing_is_unchanged_and_a_mismatch_is_refused(in_root):
    plain = AerialGraspEnv("scenes/paper.toml", duration=0.05)
    stated = AerialGraspEnv("scenes/paper.toml", sensing="paper", duration=0.05)
    assert plain.sensing == stated.sensing == "paper"
    a, _ = plain.reset(seed=7)
    b, _ = stated.reset(seed=7)
    for _ in range(20):
        assert np.array_equal(a, b)
        a, *_ = plain.step(np.zeros(6, dtype=np.float32))
        b, *_ = stated.step(np.zeros(6, dtype=np.float32))
    with pytest.raises(ValueError, match=r"sensing `onboard`: the scene .*paper\.toml has sensing = \"paper\""):
        AerialGraspEnv("scenes/paper.toml", sensing="onboard")
    with pytest.raises(ValueError, match=r"sensing `paper`: .*has sensing = \"onboard\""):
        AerialGraspEnv("scenes/onboard.toml", sensing="paper")
    with pytest.raises(ValueError, match="sensing `ekf`: expected `paper` or `onboard`"):
        AerialGraspEnv("scenes/paper.toml", sensing="ekf")
