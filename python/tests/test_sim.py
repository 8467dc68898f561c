"""The step API: the built-in controller stepped from Python is the run; a Python PD holds
the hover scene; truth and measurement are apart."""

import json
import sys

import numpy as np
import pytest

import uam


def test_stepping_the_built_in_controller_is_the_run(in_root):
    scene = uam.Scene.load("scenes/hover.toml", duration=1.0)
    sim = uam.Sim(scene)
    while not sim.done:
        sim.step_controller()
    stepped = __import__("json").loads(sim.summary_json())
    run = uam.run(scene).summary
    for key in ("rms_error", "max_abs_error", "task_rms_error", "steps", "stop", "events"):
        assert stepped[key] == run[key], key


def test_reset_is_deterministic_and_the_seed_matters(in_root):
    sim = uam.Sim(uam.Scene.load("scenes/hover.toml", duration=0.5))
    a = [sim.reset(seed=3).measurement.signals] + [sim.step_controller().measurement.signals for _ in range(20)]
    b = [sim.reset(seed=3).measurement.signals] + [sim.step_controller().measurement.signals for _ in range(20)]
    c = [sim.reset(seed=4).measurement.signals] + [sim.step_controller().measurement.signals for _ in range(20)]
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not all(np.array_equal(x, y) for x, y in zip(a, c))
    assert sim.seed == 4


def test_reset_with_a_seed_is_a_fresh_sim_with_that_seed(in_root):
    # A second episode started by reset(seed) is the episode a new Sim of that seed runs:
    # nothing of the first episode (the engine, the noise and wind streams, the controller's
    # filters) carries over.
    reset = uam.Sim(uam.Scene.load("scenes/paper.toml", duration=0.3, engine="analytic"))
    for _ in range(100):
        reset.step_controller()
    reset.reset(seed=5)
    a = [reset.step_controller().measurement.signals for _ in range(200)]
    fresh = uam.Sim(uam.Scene.load("scenes/paper.toml", duration=0.3, engine="analytic", seed=5))
    b = [fresh.step_controller().measurement.signals for _ in range(200)]
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert np.array_equal(reset.truth().q, fresh.truth().q)
    summaries = [json.loads(s.summary_json()) for s in (reset, fresh)]
    for s in summaries:
        for k in ("wall_time_s", "real_time_factor"):  # the clock's, not the run's
            del s[k]
    assert summaries[0] == summaries[1]


def test_truth_is_not_the_measurement(in_root):
    sim = uam.Sim(uam.Scene.load("scenes/hover.toml"))
    obs = sim.step_controller()
    truth = sim.truth()
    assert obs.measurement.q.shape == truth.q.shape == (8,)
    # The hover scene has sensor noise: what the controller sees is not the state.
    assert not np.array_equal(obs.measurement.q, truth.q)
    assert np.allclose(obs.measurement.q, truth.q, atol=0.05)
    assert truth.contact_force is None or truth.contact_force >= 0.0


def test_onboard_observations_are_the_estimate_with_readings_and_truth_apart(in_root):
    sim = uam.Sim(uam.Scene.load("scenes/onboard.toml", duration=0.5, engine="analytic"))
    for _ in range(100):
        obs = sim.step_controller()
    ob = sim.onboard()
    assert ob is not None and ob.valid
    # The controller reads the estimator's output, not the state and not a raw reading.
    assert np.array_equal(obs.measurement.position, ob.position)
    assert np.array_equal(obs.measurement.velocity, ob.velocity)
    assert ob.pose_position is not None and ob.pose_attitude is not None
    taken, arrived = ob.pose_times
    assert abs(arrived - taken - 0.01) < 1e-9  # the mocap's latency
    truth = sim.truth()
    assert not np.array_equal(ob.position, truth.q[:3])
    assert np.allclose(ob.position, truth.q[:3], atol=0.01)
    assert ob.std.shape == (15,)
    # The paper's sensors have no onboard stage.
    assert uam.Sim(uam.Scene.load("scenes/hover.toml")).onboard() is None


def test_step_clamps_to_the_actuator_limits(in_root):
    sim = uam.Sim(uam.Scene.load("scenes/hover.toml"))
    sim.step([100.0, -5.0, 3.0, 3.0, 9.0, -9.0])
    applied = sim.truth().applied
    low, high = np.array(sim.input_limits).T
    assert np.all(applied >= low) and np.all(applied <= high)
    assert applied[0] == high[0] and applied[1] == low[1] and applied[4] == high[4]


def test_an_ended_episode_refuses_steps(in_root):
    sim = uam.Sim(uam.Scene.load("scenes/hover.toml", duration=0.01))
    while not sim.done:
        sim.step_controller()
    assert sim.stop_kind == "completed" and sim.steps_done == sim.steps_total == 10
    with pytest.raises(RuntimeError, match="call reset"):
        sim.step_controller()
    sim.reset()
    assert not sim.done and sim.time == 0.0


def test_bad_commands_are_value_errors(in_root):
    sim = uam.Sim(uam.Scene.load("scenes/hover.toml"))
    with pytest.raises(ValueError, match=r"u\[2\] = NaN: must be finite"):
        sim.step([1, 1, float("nan"), 1, 0, 0])
    with pytest.raises(ValueError, match="u: expected 6 values, got 5"):
        sim.step(np.zeros(5))
    with pytest.raises(ValueError, match="residual: expected 6 values"):
        sim.step_controller(residual=[0.0])


def test_a_python_pd_controller_holds_the_hover_scene(in_root):
    sys.path.insert(0, str(in_root / "python" / "examples"))
    from pd_hover import ComputedTorquePD

    scene = uam.Scene.load("scenes/hover.toml")
    res = uam.run(scene, controller=ComputedTorquePD(scene.robot))
    s = res.summary
    assert s["complete"] and s["controller"] == "python"
    # Within 3 cm RMS in x and y (under a 2 m/s breeze, no disturbance observer), 5 mm in z.
    assert s["rms_error"]["x"] < 0.03 and s["rms_error"]["y"] < 0.03
    assert s["rms_error"]["z"] < 0.005
    # The same controller through the step API gives the same run.
    sim = uam.Sim(scene)
    pd = ComputedTorquePD(scene.robot)
    obs = sim.observation
    while not sim.done:
        obs = sim.step(pd(obs.measurement, obs.reference))
    assert __import__("json").loads(sim.summary_json())["rms_error"] == s["rms_error"]


def test_the_wrist_sensor_reaches_python_in_the_world_frame(in_root):
    # The push on a friction top: noise only before the touch-down (about 4.9 s, the guarded
    # approach), then a normal force near the 2 N set point, pushing up (world +z) on the
    # tool, and a torque about the tool point; without a contact task the reading is zero.
    sim = uam.Sim(uam.Scene.load("scenes/push.toml"))
    readings = []
    while not sim.done and (not readings or readings[-1][0] < 7.0):
        o = sim.step_controller()
        readings.append((o.measurement.time, o.measurement.wrist_force, o.measurement.wrist_torque))
    # Before the touch-down the reading is the sensor's noise alone (0.05 N per axis).
    before = np.array([f for t, f, _ in readings if 0.1 < t < 3.0])
    assert np.abs(before.mean(axis=0)).max() < 0.02, before.mean(axis=0)
    assert abs(before.std() - 0.05) < 0.01, before.std()
    hold = np.array([f for t, f, _ in readings if 6.0 <= t < 7.0])
    assert abs(hold[:, 2].mean() - 2.0) < 0.5, hold[:, 2].mean()  # still settling
    torques = np.array([m for t, _, m in readings if 6.0 <= t < 7.0])
    assert np.abs(torques).max() > 0.0
    hover = uam.Sim(uam.Scene.load("scenes/hover.toml", duration=0.1))
    o = hover.step_controller()
    assert np.array_equal(o.measurement.wrist_force, np.zeros(3))
    assert np.array_equal(o.measurement.wrist_torque, np.zeros(3))
