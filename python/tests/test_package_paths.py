"""ROS package paths from Python (issue 29, item 6): a copy of the bundled robot whose hull is
drawn by a ``package://uam_py_meshes/...`` mesh, its package in a folder apart from the URDF,
is refused without a package path (``ValueError`` naming the package) and loads through
``package_paths=[...]`` (``uam.Robot.load`` also through ``ROS_PACKAGE_PATH``) on
``uam.Robot.load``, ``uam.Scene.load`` (so ``uam.run``), ``uam.sweep``, ``uam.study`` and
``uam.tune``. The mesh is a visual only, so the copy is the
bundled robot: the same mass and pose, and the same run number for number."""

import shutil
from pathlib import Path

import numpy as np
import pytest

import uam

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = "uam_py_meshes"
HULL = '<geometry><box size="0.14 0.14 0.05"/></geometry>'
MESH = f'<geometry><mesh filename="package://{PACKAGE}/meshes/body.stl"/></geometry>'


@pytest.fixture
def copy(tmp_path, monkeypatch):
    """``(urdf, share)``: the copied robot and the folder holding its package, with
    ``ROS_PACKAGE_PATH`` unset."""
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    text = (ROOT / "robot" / "aerial_manipulator.urdf").read_text()
    # The hull's visual box comes first; its collision box (the same size) stays.
    assert '<visual name="hull">' in text[: text.index(HULL)]
    (tmp_path / "robot").mkdir()
    urdf = tmp_path / "robot" / "am.urdf"
    urdf.write_text(text.replace(HULL, MESH, 1))
    shutil.copy(ROOT / "robot" / "aerial_manipulator.toml", tmp_path / "robot" / "am.toml")
    meshes = tmp_path / "share" / PACKAGE / "meshes"
    meshes.mkdir(parents=True)
    shutil.copy(
        ROOT
        / "crates/uam-cli/tests/fixtures/package_meshes/share/uam_test_meshes/meshes/body.stl",
        meshes / "body.stl",
    )
    return urdf, tmp_path / "share"


def not_found(urdf: Path) -> str:
    return (
        f"package `{PACKAGE}` \\(in package://{PACKAGE}/meshes/body.stl\\) not found in: "
        f"{urdf.parent}"
    )


def test_robot_load_finds_the_package_through_package_paths(copy, monkeypatch):
    urdf, share = copy
    with pytest.raises(ValueError, match=not_found(urdf)):
        uam.Robot.load(urdf)
    with pytest.raises(ValueError, match="package_paths: expected a list of paths"):
        uam.Robot.load(urdf, package_paths=str(share))
    bundled = uam.Robot.load(ROOT / "robot" / "aerial_manipulator.urdf")
    q = [0.1, -0.2, 1.0, 0.3, 0.05, -0.04, 0.7, 0.2]
    for robot in (
        uam.Robot.load(urdf, package_paths=[share]),
        uam.Robot.load(str(urdf), package_paths=[str(share / PACKAGE)]),
    ):
        assert robot.path == str(urdf)
        assert robot.mass == bundled.mass
        assert np.array_equal(robot.fk(q)["position"], bundled.fk(q)["position"])
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(share))
    assert uam.Robot.load(urdf).mass == bundled.mass


def test_a_run_and_a_sweep_take_package_paths(copy):
    urdf, share = copy
    scene = ROOT / "scenes" / "hover.toml"
    with pytest.raises(ValueError, match=not_found(urdf)):
        uam.Scene.load(scene, robot=urdf, duration=0.05)
    with pytest.raises(ValueError, match=not_found(urdf)):
        uam.run(scene, robot=urdf, duration=0.05)
    ran = uam.run(scene, robot=urdf, package_paths=[share], duration=0.05)
    plain = uam.run(scene, robot=ROOT / "robot" / "aerial_manipulator.urdf", duration=0.05)
    assert ran.summary["complete"]
    for k, v in plain.timeseries.items():
        if isinstance(v, np.ndarray):
            assert np.array_equal(ran.timeseries[k], v, equal_nan=True), k
        else:
            assert ran.timeseries[k] == v, k

    sweep = dict(seeds=2, controller="dob-flc", duration=0.05, jobs=1, robot=urdf)
    with pytest.raises(ValueError, match=not_found(urdf)):
        uam.sweep(scene, **sweep)
    rows = uam.sweep(scene, package_paths=[share], **sweep)
    assert len(rows) == 2 and list(rows.columns["complete"]) == [1.0, 1.0]


def test_a_study_and_a_tuning_take_package_paths(copy):
    urdf, share = copy
    scene = ROOT / "scenes" / "hover.toml"
    study = dict(seeds=2, duration=0.05, jobs=1, resamples=100, robot=urdf)
    with pytest.raises(ValueError, match=not_found(urdf)):
        uam.study(scene, **study)
    report = uam.study(scene, package_paths=[share], **study)
    assert report["study"]["seeds"] == 2 and report["study"]["metrics"]

    tune = dict(controller="dob-pd", engine="analytic", duration=0.05, budget=4, particles=2,
                seeds="1000..1001", holdout="2000..2001", rapier=False, jobs=1, robot=urdf)
    with pytest.raises(ValueError, match=not_found(urdf)):
        uam.tune(scene, **tune)
    tuned = uam.tune(scene, package_paths=[share], **tune)
    assert tuned["complete"] and tuned["evaluations"] == 4
