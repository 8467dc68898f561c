"""`uam.any_gym.AnyRobotEnv` (``uam/AnyRobot-v0``): any robot's Gymnasium task over
`uam.AnySim`, its spaces sized by the model (the hexarm: 9 coordinates, 6 rotors, 3 joints;
the paper robot by the generic model: 8, 4, 2); Gymnasium's own checker passes; the zero
residual is the built-in controller exactly; the episode ends as documented."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import uam
from uam.any_gym import AnyRobotEnv

HOVER = "scenes/hover_any.toml"
HEXARM = "robot/hexarm.urdf"
PAPER = "robot/aerial_manipulator.urdf"


@pytest.mark.parametrize("robot,nv,actuators", [(HEXARM, 9, 9), (PAPER, 8, 6)])
def test_the_spaces_are_sized_by_the_model(in_root, robot, nv, actuators):
    env = AnyRobotEnv(HOVER, robot, duration=0.05, engine="analytic")
    assert env.observation_space.shape == (2 * nv,)
    assert env.action_space.shape == (actuators,)
    assert env.coordinates[:6] == ["x", "y", "z", "psi", "theta", "phi"]
    assert env.observation_names[0] == "x_error" and env.observation_names[nv] == "x_rate_error"
    obs, info = env.reset(seed=3)
    assert obs.shape == (2 * nv,) and obs.dtype == np.float32
    assert info["time"] == 0.0


def test_gymnasiums_checker_passes(in_root):
    check_env(AnyRobotEnv(HOVER, HEXARM, duration=0.05, engine="analytic"), skip_render_check=True)


def test_the_zero_residual_is_the_built_in_controller(in_root):
    env = AnyRobotEnv(HOVER, HEXARM, duration=0.2, engine="analytic")
    _, info = env.reset(seed=5)
    sim = uam.AnySim(HOVER, HEXARM, duration=0.2, engine="analytic")
    o = sim.reset(seed=info["seed"])
    zero = np.zeros(env.action_space.shape, dtype=np.float32)
    steps = 0
    while True:
        obs, reward, terminated, truncated, info = env.step(zero)
        o = sim.step_controller()
        steps += 1
        assert np.array_equal(env.sim.observation["q_true"], o["q_true"])
        # The reward is the documented sum of the true errors the info reports.
        want = -(10.0 * info["position_error_m"] + info["attitude_error_rad"] + info["joint_error"])
        want -= 0.1 * info["saturated"]
        assert reward == pytest.approx(want, rel=1e-12, abs=1e-15)
        assert info["position_error_m"] > 0.0
        if terminated or truncated:
            break
    assert steps == 200 and truncated and not terminated
    assert env.sim.metrics()["errors"] == sim.metrics()["errors"]


def test_full_thrust_diverges_and_terminates(in_root):
    env = gym.make("uam/AnyRobot-v0", scene=HOVER, robot=HEXARM, action="direct", duration=3.0, engine="analytic")
    env.reset(seed=1)
    full = np.ones(env.action_space.shape, dtype=np.float32)
    for _ in range(3000):
        _, reward, terminated, truncated, info = env.step(full)
        if terminated or truncated:
            break
    assert terminated and not truncated, info
    assert info["stop"] == "diverged", info
    # Full thrust on every rotor and full effort on every joint: the arm's reaction tips the
    # base past its tilt limit within 0.2 s (measured: 1.212 rad at 0.131 s).
    assert info["stop_reason"].startswith("tilt") and info["time"] < 0.2, info
    assert info["saturated"] is False  # +1 is each range's end, not beyond it


def test_bad_arguments_are_refused_by_name(in_root):
    with pytest.raises(ValueError, match="action `torque`: expected `direct` or `residual`"):
        AnyRobotEnv(HOVER, HEXARM, action="torque")
    for bad in [float("nan"), 0.0, True, "0.2"]:
        with pytest.raises(ValueError, match="residual_scale: expected a finite number > 0"):
            AnyRobotEnv(HOVER, HEXARM, residual_scale=bad)
    with pytest.raises(ValueError, match="joint_weight: expected a finite number >= 0"):
        AnyRobotEnv(HOVER, HEXARM, joint_weight=-1)
    # numpy numbers are numbers.
    AnyRobotEnv(HOVER, HEXARM, residual_scale=np.float32(0.1), duration=0.05)
    env = AnyRobotEnv(HOVER, HEXARM, duration=0.05, engine="analytic")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="expected 9 finite numbers"):
        env.step(np.zeros(6))
