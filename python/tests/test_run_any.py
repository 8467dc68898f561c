"""`uam.run_any`: a scene of any robot flown by any robot from Python, as `uam run SCENE
--robot URDF [--data FILE]` flies it: the columns named by the model, the hover held by the
robot's weight, the tilted rotors' thrust along their axes, the CLI's run number for number,
and bad arguments refused by name."""

import json
from pathlib import Path

import numpy as np
import pytest

import uam

SCENE = "scenes/hover_any.toml"
HEXARM = "robot/hexarm.urdf"
TILTED = "robot/hexarm_tilted.toml"


def expected_columns(urdf, data=None):
    """The CSV's columns from the model itself (`uam.Multibody`): t, each coordinate with its
    reference and rate, a thrust per rotor, an effort per joint."""
    coords = uam.Multibody.load(urdf, data=data).coordinates
    cols = ["t"]
    for c in coords:
        cols += [c, f"{c}_ref", f"{c}_dot"]
    return cols, coords


def weight(urdf, data=None):
    """m g (N): the gravity force on the base's z coordinate, from the model at rest."""
    mb = uam.Multibody.load(urdf, data=data)
    q = np.zeros(len(mb.coordinates))
    _, _, g = mb.dynamics(q, q)
    return g[2]


def hover_thrust(ts):
    """The rotors' summed thrust (N) over 0.5-1.0 s, where the scene holds the start."""
    total = sum(v for k, v in ts.items() if k.startswith("thrust_"))
    held = (ts["t"] >= 0.5) & (ts["t"] <= 1.0)
    return total[held]


def test_the_hexarm_hovers_with_columns_named_by_its_model(in_root, tmp_path):
    r = uam.run_any(SCENE, HEXARM, duration=2.0, engine="analytic", out=tmp_path / "h")
    assert r.complete, r.stop
    assert r.summary["robot"] == "hexarm" and r.summary["engine"] == "analytic"
    cols, coords = expected_columns(HEXARM)
    rotors = r.summary["rotors"]
    joints = coords[6:]
    assert rotors == 6 and len(coords) == 9
    cols += [f"thrust_{i}" for i in range(rotors)] + [f"effort_{j}" for j in joints]
    assert list(r.timeseries) == cols
    assert len(cols) == 1 + 3 * 9 + 6 + 3
    # log_rate 100 Hz for 2 s.
    assert len(r.timeseries["t"]) == 200
    # Hover: the start held within a millimetre, the rotors carrying the weight.
    held = r.timeseries["t"] <= 1.0
    assert np.abs(r.timeseries["z"][held] - 1.0).max() < 1e-3
    assert hover_thrust(r.timeseries) == pytest.approx(weight(HEXARM), rel=5e-3)
    # The folder holds what the CLI writes, the summary the one returned.
    assert json.loads((tmp_path / "h" / "summary.json").read_text()) == r.summary


def test_the_tilted_hexarm_hovers_its_thrust_along_the_tilted_axes(in_root):
    r = uam.run_any(SCENE, HEXARM, data=TILTED, duration=2.0, engine="analytic")
    assert r.complete, r.stop
    cols, coords = expected_columns(HEXARM, data=TILTED)
    assert len(r.timeseries) == 1 + 3 * len(coords) + r.summary["rotors"] + len(coords) - 6
    assert list(r.timeseries)[: len(cols)] == cols
    held = r.timeseries["t"] <= 1.0
    assert np.abs(r.timeseries["z"][held] - 1.0).max() < 1e-3
    # Each rotor tilted by 20 deg: only cos 20 of its thrust holds the weight up.
    lift = hover_thrust(r.timeseries) * np.cos(np.radians(20.0))
    assert lift == pytest.approx(weight(HEXARM, TILTED), rel=5e-3)
    assert r.summary["data_path"] == TILTED


def test_run_any_is_the_clis_run_number_for_number(in_root, cli, tmp_path):
    cli("run", SCENE, "--robot", HEXARM, "--duration", "0.5", "--out", str(tmp_path / "cli"))
    r = uam.run_any(SCENE, HEXARM, duration=0.5, out=tmp_path / "py")
    csv = (tmp_path / "cli" / "timeseries.csv").read_text().splitlines()
    assert csv[0].split(",") == list(r.timeseries)
    rows = np.array([[float(c) for c in line.split(",")] for line in csv[1:]])
    np.testing.assert_array_equal(rows, np.column_stack(list(r.timeseries.values())))
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    for k in ("scene", "robot", "engine", "seed", "stop", "periods", "errors", "coordinates"):
        assert r.summary[k] == cli_summary[k], k


@pytest.mark.parametrize(
    "kwargs, named",
    [
        ({"engine": "warp"}, "engine `warp`"),
        ({"seed": -1}, "seed"),
        ({"duration": "long"}, "duration"),
        ({"package_paths": "robot"}, "package_paths"),
        ({"data": 3}, "data"),
        ({"data": "robot/nowhere.toml"}, "robot/nowhere.toml"),
    ],
)
def test_a_wrong_argument_is_refused_by_name(in_root, tmp_path, kwargs, named):
    with pytest.raises(ValueError, match=named.replace("`", ".")):
        uam.run_any(SCENE, HEXARM, **{"duration": 0.1, **kwargs}, out=tmp_path / "o")
    assert not (tmp_path / "o" / "summary.json").exists()


def test_a_robot_that_is_not_a_path_is_refused(in_root):
    with pytest.raises(ValueError, match="robot: expected a path"):
        uam.run_any(SCENE, 3)


# The aerial robots of PyPI's example-robot-data (the `test` extra; skipped where it is not
# installed), their rotors from the robot data files beside these tests: IRI's Borinot (six
# coplanar rotors, a 2-joint arm), PX4's iris (four rotors by link, no arm) and the hextilt
# (six rotors tilted, a 5-joint arm: fully actuated). (key, robot data, fully actuated)
ERD_ROBOTS = [
    ("borinot", "borinot_flying_arm_2.toml", False),
    ("iris", "iris.toml", False),
    ("hextilt", "hextilt_flying_arm_5.toml", True),
]


@pytest.mark.parametrize("engine", ["analytic", "rapier"])
@pytest.mark.parametrize("key,data,full", ERD_ROBOTS, ids=[r[0] for r in ERD_ROBOTS])
def test_the_robots_of_example_robot_data_fly_the_scene_of_any_robot(
    in_root, key, data, full, engine
):
    """`scenes/hover_any.toml` (hover, then a 30 cm climb and side step with a quarter turn of
    yaw) on both engines: the base within 5 mm of its reference throughout (measured 1.0-1.5 mm
    on the cascade robots, at most 1.5 mm on the hextilt), the thrust within its limits
    throughout, and only the under-actuated robots tilting to move (measured 0.020-0.024 rad
    against 2.3e-4 to 2.9e-4 rad on the hextilt)."""
    loader = pytest.importorskip(
        "example_robot_data.robots_loader",
        reason="needs `example-robot-data` (pip install example-robot-data)",
    )
    entry = loader.ROBOTS[key]
    rel = Path(entry.path) / entry.urdf_subpath / entry.urdf_filename
    urdf = Path(loader.getModelPath(str(rel))) / rel
    # The folder holding the package `example-robot-data` (the meshes' `package://` URIs).
    share = [p for p in urdf.resolve().parents if (p / "example-robot-data").is_dir()][0]
    r = uam.run_any(
        SCENE,
        urdf,
        data=Path("python/tests/data") / data,
        package_paths=[share],
        engine=engine,
    )
    assert r.complete, r.stop
    assert r.summary["thrust_saturated_periods"] == 0
    errors = r.summary["errors"]
    for c in ("x", "y", "z"):
        assert errors[c]["max"] < 5e-3, (c, errors[c])
    tilt = max(errors["theta"]["max"], errors["phi"]["max"])
    if full:
        assert tilt < 1e-3, tilt
    else:
        assert 5e-3 < tilt < 0.05, tilt


def test_the_hexarm_tool_circle_reports_its_tool(in_root, tmp_path):
    """`scenes/hexarm_circle.toml` (tool waypoints and a tool path, DOb-Task): the tool's
    columns are the forward kinematics of the logged coordinates and of their reference, and
    the summary's tool error is the one those columns give."""
    scene = "scenes/hexarm_circle.toml"
    r = uam.run_any(scene, HEXARM, duration=6.0, engine="analytic", out=tmp_path / "c")
    assert r.complete, r.stop
    assert r.summary["controller"] == "dob-task"
    tool = r.summary["tool"]
    assert tool["frame"] == "tool_frame"
    ts = r.timeseries
    mb = uam.Multibody.load(HEXARM)
    coords = mb.coordinates
    for k in range(0, len(ts["t"]), 50):
        q = np.array([ts[c][k] for c in coords])
        q_ref = np.array([ts[f"{c}_ref"][k] for c in coords])
        p = mb.pose(q, "tool_frame")["position"]
        p_ref = mb.pose(q_ref, "tool_frame")["position"]
        for i, a in enumerate("xyz"):
            assert ts[f"tool_{a}"][k] == pytest.approx(p[i], abs=1e-9)
            assert ts[f"tool_{a}_ref"][k] == pytest.approx(p_ref[i], abs=1e-9)
    # The reference starts at the first waypoint and leaves it on the circle after 2 s.
    start = np.array([ts[f"tool_{a}_ref"][0] for a in "xyz"])
    assert np.abs(start - [0.0, 0.0, 0.75]).max() < 1e-9
    moved = np.hypot(ts["tool_x_ref"] + 0.2, ts["tool_y_ref"])
    on_circle = ts["t"] > 3.0
    assert np.abs(moved[on_circle] - 0.2).max() < 1e-9
    # The columns' RMS (every 10th period) is the summary's (every period) within 10 %.
    e = np.sqrt(sum((ts[f"tool_{a}"] - ts[f"tool_{a}_ref"]) ** 2 for a in "xyz"))
    assert np.sqrt(np.mean(e**2)) == pytest.approx(tool["position_rms"], rel=0.1)
    assert tool["position_max"] >= e.max()


def test_run_any_takes_the_controller_by_name(in_root, tmp_path):
    """``controller`` replaces the scene's kind, by the names a scene's ``type`` takes; another
    name is refused naming both."""
    scene = "scenes/hexarm_circle.toml"
    r = uam.run_any(scene, HEXARM, duration=1.0, engine="analytic", controller="dob-pd", out=tmp_path / "p")
    assert r.complete, r.stop
    assert r.summary["controller"] == "dob-pd"
    with pytest.raises(ValueError, match="controller `dob-lqr`: robot `hexarm` flies one of dob-pd, dob-flc, dob-task"):
        uam.run_any(scene, HEXARM, controller="dob-lqr", out=tmp_path / "f")
    assert not (tmp_path / "f" / "timeseries.csv").exists()


def test_run_any_takes_a_gains_file_keyed_by_coordinate(in_root, tmp_path):
    """``gains`` is ``uam run --gains``'s file: bandwidths by group or coordinate name, what
    flew in ``summary["gains"]``; a coordinate the robot lacks is refused naming it and the
    file's line, before the run."""
    gains = tmp_path / "hexarm_gains.toml"
    gains.write_text("[loop_bandwidth]\nz = 5.0\nelbow = 8.0\n[observer_bandwidth]\njoints = 30.0\n")
    r = uam.run_any("scenes/hover_any.toml", HEXARM, duration=0.5, engine="analytic", gains=gains, out=tmp_path / "g")
    assert r.complete, r.stop
    g = r.summary["gains"]
    assert (g["z"]["loop_bandwidth"], g["x"]["loop_bandwidth"], g["elbow"]["loop_bandwidth"]) == (5.0, 3.0, 8.0)
    assert g["shoulder"]["observer_bandwidth"] == 30.0
    assert g["z"]["kp"] == pytest.approx(g["z"]["nominal_inertia"] * 25.0, rel=1e-12)
    foreign = tmp_path / "paper_gains.toml"
    foreign.write_text("[loop_bandwidth]\njoint_2 = 8.0\n")
    with pytest.raises(ValueError, match=r"paper_gains.toml:2: loop_bandwidth.joint_2: robot `hexarm` has no coordinate `joint_2`"):
        uam.run_any("scenes/hover_any.toml", HEXARM, gains=foreign, out=tmp_path / "f")
    assert not (tmp_path / "f" / "timeseries.csv").exists()


def test_study_of_a_scene_of_any_robot_returns_its_study_json(in_root, tmp_path):
    """``uam.study`` on a scene of any robot: arms of controllers on one robot data file, the
    CLI's study (``uam study SCENE --robot URDF``), its ``study.json`` returned."""
    s = uam.study(
        "scenes/hexarm_circle.toml",
        robot=HEXARM,
        data=["robot/hexarm_tilted.toml"],
        controllers=["dob-task", "dob-pd"],
        seeds=2,
        duration=2.0,
        resamples=100,
        out=tmp_path / "s",
    )
    assert [a["label"] for a in s["arms"]] == ["dob-task", "dob-pd"]
    assert s["all_complete"] == 2
    assert {m["metric"] for m in s["metrics"]} >= {"tool_position_rms", "tool_orientation_rms"}
    assert (tmp_path / "s" / "runs.csv").read_text().count("\n") == 5
    with pytest.raises(ValueError, match="controllers and data: a study varies the controllers or the robot data files, not both"):
        uam.study(
            "scenes/hexarm_circle.toml",
            robot=HEXARM,
            data=["robot/hexarm.toml", "robot/hexarm_tilted.toml"],
            controllers=["dob-task", "dob-pd"],
            seeds=2,
            out=tmp_path / "t",
        )


def test_run_any_flies_dob_flc_with_its_largest_accelerations(in_root, tmp_path):
    """``controller="dob-flc"`` flies the paper's fuzzy loops on any robot; a gains file's
    ``max_acceleration`` reaches summary.json per coordinate."""
    gains = tmp_path / "flc.toml"
    gains.write_text("[max_acceleration]\nposition = 3.0\n")
    r = uam.run_any(
        "scenes/hover_any.toml", HEXARM, duration=0.5, engine="analytic", controller="dob-flc",
        gains=gains, out=tmp_path / "f",
    )
    assert r.complete, r.stop
    assert r.summary["controller"] == "dob-flc"
    assert r.summary["gains"]["z"]["max_acceleration"] == pytest.approx(3.0, rel=1e-12)
    assert r.summary["gains"]["elbow"]["max_acceleration"] == pytest.approx(60.0, rel=1e-12)


def test_tune_of_a_scene_of_any_robot_writes_a_gains_file_run_any_flies(in_root, tmp_path):
    """``uam.tune`` on a scene of any robot is ``uam tune SCENE --robot URDF``'s tuning; its
    ``gains.toml`` flies through ``uam.run_any(gains=)``."""
    t = uam.tune(
        "scenes/hexarm_circle.toml", robot=HEXARM, controller="dob-pd", engine="analytic",
        seeds="1000..1002", holdout="2000..2001", rapier=False, budget=4, particles=2,
        duration=1.0, out=tmp_path / "t",
    )
    assert t["controller"] == "dob-pd" and t["robot"] == "hexarm"
    assert t["knobs"] == [
        "loop_bandwidth.position", "loop_bandwidth.attitude", "loop_bandwidth.joints", "damping",
    ]
    assert t["train"][1] <= t["train"][0]
    r = uam.run_any(
        "scenes/hexarm_circle.toml", HEXARM, duration=1.0, engine="analytic", controller="dob-pd",
        gains=tmp_path / "t" / "gains.toml", out=tmp_path / "r",
    )
    assert r.complete, r.stop
    chosen = t["restarts"][t["chosen"]]["multipliers"]
    want = t["untuned"]["loop_bandwidth"][0] * chosen["loop_bandwidth.position"]
    assert r.summary["gains"]["x"]["loop_bandwidth"] == pytest.approx(want, rel=1e-12)
    with pytest.raises(ValueError, match="vary: not yet in a tuning of a scene of any robot"):
        uam.tune("scenes/hexarm_circle.toml", robot=HEXARM, controller="dob-pd",
                 vary=["noise.std=1e-4,2e-4"], out=tmp_path / "v")
    with pytest.raises(ValueError, match="data: only on a scene of any robot"):
        uam.tune("scenes/hover.toml", controller="dob-pd", data="robot/hexarm.toml",
                 out=tmp_path / "p")
