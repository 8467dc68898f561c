"""`uam.AnySim`: a scene of any robot stepped one control period at a time from Python. With
the built-in controller it is `uam.run_any`'s run period for period (the same errors to the
bit, on both engines, with a tool path and with body waypoints); its sizes and names are the
robot's; your command is clamped to the rotors' and joints' limits and counted as saturated;
a seed reproduces an episode; bad commands are refused by name."""

import math

import numpy as np
import pytest

import uam

HOVER = "scenes/hover_any.toml"
CIRCLE = "scenes/hexarm_circle.toml"
HEXARM = "robot/hexarm.urdf"
TILTED = "robot/hexarm_tilted.toml"


def fly(sim):
    """Steps `sim` with its controller to the episode's end; the periods stepped."""
    n = 0
    while not sim.done:
        sim.step_controller()
        n += 1
    return n


@pytest.mark.parametrize(
    "scene,data,engine,controller",
    [
        (HOVER, None, "rapier", "dob-pd"),
        (CIRCLE, TILTED, "analytic", "dob-task"),
        (CIRCLE, None, "analytic", "dob-flc"),
    ],
)
def test_the_built_in_controller_steps_exactly_the_run(in_root, tmp_path, scene, data, engine, controller):
    kw = dict(data=data, duration=2.0, engine=engine, controller=controller)
    sim = uam.AnySim(scene, HEXARM, **kw)
    assert fly(sim) == 2000
    assert sim.stop_kind == "completed"
    m = sim.metrics()
    r = uam.run_any(scene, HEXARM, out=tmp_path / "run", **kw)
    assert r.complete, r.stop
    assert m["periods"] == r.summary["periods"] == 2000
    assert m["saturated_periods"] == r.summary["thrust_saturated_periods"]
    for name, e in r.summary["errors"].items():
        # Bit for bit: the same loop, noise and controller.
        assert m["errors"][name]["rms"] == e["rms"], name
        assert m["errors"][name]["max"] == e["max"], name


def test_sizes_and_names_are_the_robots(in_root):
    sim = uam.AnySim(HOVER, HEXARM, data=TILTED, duration=0.05, engine="analytic")
    names = uam.Multibody.load(HEXARM, data=TILTED).coordinates
    assert sim.coordinates == names
    assert names[6:] == ["shoulder", "elbow", "extension"]
    o = sim.observation
    assert o["time"] == 0.0
    for k in ["q", "qd", "q_ref", "qd_ref", "qdd_ref", "q_true", "qd_true"]:
        assert o[k].shape == (9,), k
    # The measurement is the truth plus the scene's noise (std 1e-4).
    assert 0 < np.abs(o["q"] - o["q_true"]).max() < 1e-3
    assert len(sim.thrust_limits) == 6
    assert len(sim.effort_limits) == 3
    assert all(lo < hi for lo, hi in sim.thrust_limits + sim.effort_limits)
    assert sim.control_dt == pytest.approx(1e-3)


def test_your_command_is_clamped_and_counted_as_saturated(in_root):
    sim = uam.AnySim(HOVER, HEXARM, duration=0.05, engine="analytic")
    # The controller's first command, held by hand, is not saturated.
    sim.step_controller()
    f, e = sim.last_command
    assert f.shape == (6,) and e.shape == (3,)
    sim.step(f, e)
    assert sim.metrics()["saturated_periods"] == 0 and not sim.saturated
    assert sim.metrics()["stop_kind"] is None  # still running
    # Beyond the rotors' range: clamped, the command kept as given, one saturated period.
    lo, hi = sim.thrust_limits[0]
    big = np.full(6, 10.0 * hi)
    sim.step(big, e)
    assert np.array_equal(sim.last_command[0], big)
    assert sim.metrics()["saturated_periods"] == 1 and sim.saturated
    assert math.isclose(sim.time, 3e-3)


def test_a_seed_reproduces_an_episode(in_root):
    sim = uam.AnySim(HOVER, HEXARM, duration=0.05, engine="analytic")
    runs = []
    for _ in range(2):
        sim.reset(seed=11)
        for _ in range(20):
            o = sim.step_controller()
        runs.append(o)
    assert sim.seed == 11
    for k in ["q", "qd", "q_true"]:
        assert np.array_equal(runs[0][k], runs[1][k]), k
    o = sim.reset(seed=12)
    for _ in range(20):
        o = sim.step_controller()
    assert not np.array_equal(o["q"], runs[0]["q"])


def test_bad_commands_are_refused_by_name(in_root):
    sim = uam.AnySim(HOVER, HEXARM, duration=0.003, engine="analytic")
    with pytest.raises(ValueError, match=r"thrusts: expected 6 values \(one per rotor of robot `hexarm`\), got 4"):
        sim.step([5.0] * 4, [0.0] * 3)
    with pytest.raises(ValueError, match=r"efforts: expected 3 values \(one per joint of robot `hexarm`\), got 2"):
        sim.step([5.0] * 6, [0.0] * 2)
    with pytest.raises(ValueError, match="thrusts"):
        sim.step([5.0] * 5 + [float("nan")], [0.0] * 3)
    fly(sim)
    assert sim.done
    # A finished episode's observation: the final truth against the last period's reference.
    o = sim.observation
    assert o["q_ref"].shape == (9,) and np.isfinite(o["q_ref"]).all()
    assert np.array_equal(o["q"], o["q_true"])
    assert sim.metrics()["stop_kind"] == "completed"
    # A scene without a single control period is refused.
    with pytest.raises(ValueError, match="the scene has no first control period"):
        uam.AnySim(HOVER, HEXARM, duration=1e-4)
    with pytest.raises(RuntimeError, match=r"the episode is over \(completed\); call reset\(\)"):
        sim.step_controller()
    with pytest.raises(ValueError, match="robot"):
        uam.AnySim(HOVER, "robot/nope.urdf")


def test_a_residual_adds_to_the_built_in_command(in_root):
    a = uam.AnySim(HOVER, HEXARM, duration=0.05, engine="analytic")
    b = uam.AnySim(HOVER, HEXARM, duration=0.05, engine="analytic")
    # A zero residual is the built-in command exactly.
    for _ in range(10):
        oa = a.step_controller(residual=np.zeros(9))
        ob = b.step_controller()
    assert np.array_equal(oa["q_true"], ob["q_true"])
    # A residual shifts the command by itself (the controller's own part unchanged, before
    # the clamp): 0.5 N on rotor 0, 0.01 N m on the shoulder.
    du = np.zeros(9)
    du[0], du[6] = 0.5, 0.01
    a.step_controller(residual=du)
    b.step_controller()
    fa, ea = a.last_command
    fb, eb = b.last_command
    assert fa[0] - fb[0] == pytest.approx(0.5, abs=1e-12)
    assert ea[0] - eb[0] == pytest.approx(0.01, abs=1e-12)
    assert np.array_equal(fa[1:], fb[1:]) and np.array_equal(ea[1:], eb[1:])
    with pytest.raises(ValueError, match=r"residual: expected 9 values \(one per rotor, then one per joint of robot `hexarm`\), got 6"):
        a.step_controller(residual=np.zeros(6))
