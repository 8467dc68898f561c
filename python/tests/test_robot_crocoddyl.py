"""`uam robot --json` against crocoddyl and Pinocchio (issue 29): for the paper robot, IRI's
Borinot (`borinot_flying_arm_2` of example-robot-data, its rotors in
`python/tests/data/borinot_flying_arm_2.toml`), PX4's iris (`iris`, its rotors given by
their URDF links in `python/tests/data/iris.toml`) and uam's hexacopter with a 3-joint arm
(`robot/hexarm.urdf` with `hexarm.toml`, and with `hexarm_tilted.toml`, whose `tilt_deg` is
given to crocoddyl as each thruster's placement turned about its radial arm), the 6 x n
effectiveness matrix equals
crocoddyl's `ActuationModelFloatingBaseThrusters.Wthrust` built from the same rotors (a rotor
link's pose from Pinocchio's frame placement at the neutral configuration), the total mass
Pinocchio's, and the hover thrusts balance Pinocchio's weight and centre of mass at the
neutral configuration, each to 1e-9.

Needs `pin`, `crocoddyl` and `example-robot-data` (PyPI; the `test` extra of
python/pyproject.toml, which `cargo xtask ci` installs): skipped, saying which is missing,
where they are not installed. Reads the `uam` binary as the other tests do (``UAM_BIN``, else
``target/release/uam``).
"""

import json
from pathlib import Path

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio", reason="needs `pin` (pip install pin)")
crocoddyl = pytest.importorskip("crocoddyl", reason="needs `crocoddyl` (pip install crocoddyl)")
robots_loader = pytest.importorskip(
    "example_robot_data.robots_loader",
    reason="needs `example-robot-data` (pip install example-robot-data)",
)
try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11
    tomllib = pytest.importorskip("tomli", reason="needs tomllib (Python >= 3.11) or tomli")

DATA = Path(__file__).resolve().parent / "data"
TOL = 1e-9


def frame_with_z(axis):
    """A rotation whose third column is the unit `axis` (crocoddyl's thrust direction)."""
    z = np.asarray(axis, float) / np.linalg.norm(axis)
    helper = np.array([1.0, 0, 0]) if abs(z[0]) < 0.9 else np.array([0, 1.0, 0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def crocoddyl_wthrust(model, rotors):
    """crocoddyl's thrust-to-base-wrench matrix (the base rows and thruster columns of its
    `Wthrust`, nv x nu, whose other block maps the joint torques): spin +1 is its CCW, -1 its
    CW."""
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    thrusters = []
    tilt = np.radians(rotors.get("tilt_deg", 0.0))
    for r in rotors["rotor"]:
        if "link" in r:
            # The base at the origin, level: the frame's placement in the world is in the base.
            m = pin.SE3(data.oMf[model.getFrameId(r["link"])])
        elif tilt != 0.0:
            # `tilt_deg`: the thruster's placement turned by spin * tilt about the unit vector
            # from the base z axis to its hub (Pinocchio's exponential map of that rotation).
            p = np.array(r["position"], float)
            radial = np.array([p[0], p[1], 0.0]) / np.hypot(p[0], p[1])
            m = pin.SE3(pin.exp3(r["spin"] * tilt * radial), p)
        else:
            m = pin.SE3(frame_with_z(r.get("axis", [0, 0, 1])), np.array(r["position"], float))
        kind = crocoddyl.ThrusterType.CCW if r["spin"] == 1 else crocoddyl.ThrusterType.CW
        thrusters.append(
            crocoddyl.Thruster(
                m, r["k_m"] / r["k_f"], kind, rotors["thrust_min"], rotors["thrust_max"]
            )
        )
    state = crocoddyl.StateMultibody(model)
    w = np.array(crocoddyl.ActuationModelFloatingBaseThrusters(state, thrusters).Wthrust)
    n = len(thrusters)
    assert w.shape == (model.nv, n + model.nv - 6)
    # The joint block is the identity and the thrusters move no joint: only the base block.
    assert np.array_equal(w[6:, n:], np.eye(model.nv - 6)) and not w[6:, :n].any()
    return w[:6, :n]


def borinot_urdf() -> Path:
    return erd_urdf("borinot")


def erd_urdf(key) -> Path:
    loader = robots_loader.ROBOTS[key]
    path = Path(loader.path) / loader.urdf_subpath / loader.urdf_filename
    return Path(robots_loader.getModelPath(str(path))) / path


def erd_package() -> Path:
    """The folder of the package `example-robot-data` itself, where its meshes'
    `package://example-robot-data/...` URIs lie: the `uam` calls' `--package-path`."""
    return erd_urdf("borinot").resolve().parents[3]


def robots(root):
    return [
        ("paper", root / "robot" / "aerial_manipulator.urdf", root / "robot" / "aerial_manipulator.toml"),
        ("borinot_flying_arm_2", borinot_urdf(), DATA / "borinot_flying_arm_2.toml"),
        ("iris", erd_urdf("iris"), DATA / "iris.toml"),
        ("hexarm", root / "robot" / "hexarm.urdf", root / "robot" / "hexarm.toml"),
        ("hexarm_tilted", root / "robot" / "hexarm.urdf", root / "robot" / "hexarm_tilted.toml"),
    ]


IDS = ["paper", "borinot_flying_arm_2", "iris", "hexarm", "hexarm_tilted"]


@pytest.mark.parametrize("which", range(len(IDS)), ids=IDS)
def test_effectiveness_mass_and_hover_match_crocoddyl_and_pinocchio(cli, root, which):
    name, urdf, data = robots(root)[which]
    assert name == IDS[which] and urdf.is_file(), urdf
    out = json.loads(cli("robot", str(urdf), "--data", str(data), "--package-path", str(erd_package()),
                         "--json").stdout)
    with open(data, "rb") as f:
        rd = tomllib.load(f)
    model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())

    ours = np.array(out["effectiveness"])
    theirs = crocoddyl_wthrust(model, rd["rotors"])
    assert ours.shape == theirs.shape == (6, len(rd["rotors"]["rotor"]))
    assert np.abs(ours - theirs).max() <= TOL, f"{name}: {ours} vs {theirs}"

    total = pin.computeTotalMass(model)
    assert abs(out["mass"]["total"] - total) <= TOL * total, name
    links = {f.name for f in model.frames if f.type == pin.FrameType.BODY}
    assert {l["name"] for l in out["mass"]["links"]} == links, name

    # Hover at rest: the thrusts (within the limits) give [0, 0, W, W y_c, -W x_c, 0] with
    # Pinocchio's weight and centre of mass at the neutral configuration.
    q0 = pin.neutral(model)
    com = pin.centerOfMass(model, model.createData(), q0)
    w = total * rd["gravity"]
    f = np.array(out["hover_thrusts"])
    lo, hi = rd["rotors"]["thrust_min"], rd["rotors"]["thrust_max"]
    assert np.all(f >= lo) and np.all(f <= hi), f
    want = np.array([0.0, 0.0, w, w * com[1], -w * com[0], 0.0])
    assert np.abs(theirs @ f - want).max() <= TOL * w, name
    assert np.abs(np.array(out["hover_residual"])).max() <= TOL * w, name


@pytest.mark.parametrize("which,rank", [(3, 4), (4, 6)], ids=["hexarm", "hexarm_tilted"])
def test_the_hexarms_rank_is_crocoddyls(cli, root, which, rank):
    """The hexarm's rotors on +z give rank 4 (force z and the three torques), tilted by
    `tilt_deg` rank 6 (fully actuated), by the rank of crocoddyl's own matrix too; the
    coordinates are Pinocchio's with the fingers locked (base, shoulder, elbow, extension)."""
    name, urdf, data = robots(root)[which]
    out = json.loads(cli("robot", str(urdf), "--data", str(data), "--json").stdout)
    with open(data, "rb") as f:
        rd = tomllib.load(f)
    model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    assert np.linalg.matrix_rank(crocoddyl_wthrust(model, rd["rotors"])) == rank, name
    assert out["rank"] == rank and out["fully_actuated"] is (rank == 6), (name, out["rank"])
    joints = [model.names[i] for i in range(2, model.njoints)]
    assert joints == ["shoulder", "elbow", "extension", "finger_left_joint", "finger_right_joint"]
    assert out["coordinates"] == ["x", "y", "z", "psi", "theta", "phi", *joints[:3]], name


def test_borinot_has_pinocchios_coordinates(cli):
    urdf = borinot_urdf()
    out = json.loads(
        cli("robot", str(urdf), "--data", str(DATA / "borinot_flying_arm_2.toml"),
            "--package-path", str(erd_package()), "--json").stdout
    )
    model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    # The free flyer's six velocities, then the arm's joints in Pinocchio's order.
    assert len(out["coordinates"]) == model.nv == 8
    assert out["coordinates"][6:] == [model.names[i] for i in range(2, model.njoints)]
    assert out["rank"] == 4 and out["fully_actuated"] is False
    assert out["controllable"] == ["force z", "torque x", "torque y", "torque z"]


def test_iris_propeller_joints_are_frozen(cli):
    """The iris's four propeller joints (revolute about their own z, limits of effort and
    velocity 0) are no coordinates of uam's model, nor of Pinocchio's (which welds them too);
    their links' masses are in the total."""
    urdf = erd_urdf("iris")
    out = json.loads(cli("robot", str(urdf), "--data", str(DATA / "iris.toml"),
                          "--package-path", str(erd_package()), "--json").stdout)
    model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    assert out["coordinates"] == ["x", "y", "z", "psi", "theta", "phi"]
    assert model.nv == len(out["coordinates"])
    masses = {l["name"]: l["mass"] for l in out["mass"]["links"]}
    assert all(masses[f"iris__rotor_{j}"] == 0.005 for j in range(4))
