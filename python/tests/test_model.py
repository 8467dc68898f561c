"""The model from Python gives the CLI's numbers exactly (same code, same floats)."""

import json

import numpy as np
import pytest

import uam

Q = [0.1, -0.2, 1.1, 0.3, 0.05, -0.04, 0.9, -0.3]
QD = [0.2, 0.1, -0.3, 0.05, 0.4, -0.2, 1.0, -0.5]


def csv(v):
    return ",".join(repr(float(x)) for x in v)


def test_fk_matches_the_cli(cli):
    robot = uam.Robot.load()
    mine = robot.fk(Q)
    theirs = json.loads(cli("fk", "--q", csv(Q)).stdout)
    assert mine["position"].tolist() == theirs["position"]
    assert mine["rotation"].tolist() == theirs["rotation"]
    assert mine["euler_zyx"].tolist() == theirs["euler_zyx"]


def test_ik_matches_the_cli_and_round_trips(cli):
    robot = uam.Robot.load()
    pose = [0.1, 0.05, 0.6, 0.2, 0.0, 0.0]
    mine = robot.ik(pose)
    theirs = json.loads(cli("ik", "--pose", csv(pose)).stdout)
    assert mine["case"] == theirs["case"]
    assert mine["within_limits"] == theirs["within_limits"]
    assert len(mine["solutions"]) == len(theirs["solutions"]) >= 1
    for a, b in zip(mine["solutions"], theirs["solutions"]):
        assert a["q"].tolist() == b["q"]
        assert a["within_limits"] == b["within_limits"]
        # FK of each solution gives the pose back.
        back = robot.fk(a["q"])
        assert np.allclose(back["position"], pose[:3], atol=1e-9)


def test_dynamics_matches_the_cli(cli):
    robot = uam.Robot.load()
    M, cqd, G = robot.dynamics(np.array(Q), np.array(QD))
    theirs = json.loads(cli("model", "--q", csv(Q), "--qd", csv(QD)).stdout)
    assert M.tolist() == theirs["mass_matrix"]
    assert cqd.tolist() == theirs["coriolis"]
    assert G.tolist() == theirs["gravity"]
    assert np.allclose(M, M.T, atol=0) and np.all(np.linalg.eigvalsh(M) > 0)


def test_payload_dynamics_matches_the_cli(cli):
    robot = uam.Robot.load()
    M, _, G = robot.dynamics(Q, QD, payload_mass=0.15, payload_offset=[0.0, 0.0, 0.02])
    theirs = json.loads(
        cli(
            "model", "--q", csv(Q), "--qd", csv(QD), "--payload-mass", "0.15",
            "--payload-offset", "0,0,0.02",
        ).stdout
    )
    assert M.tolist() == theirs["mass_matrix"]
    assert G.tolist() == theirs["gravity"]


def test_hover_thrust_balances_gravity():
    robot = uam.Robot.load()
    q = [0, 0, 1, 0, 0, 0, 0, 0]
    _, _, G = robot.dynamics(q, np.zeros(8))
    B = robot.input_matrix(q)
    # Equal thrusts: the z row of B @ u carries the whole weight.
    assert np.isclose((B @ np.array([1.0, 1, 1, 1, 0, 0]))[2], 4.0)
    assert np.isclose(G[2], robot.mass * robot.gravity)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda r: r.fk([0.0] * 7), "q: expected 8 values, got 7"),
        (lambda r: r.fk([0.0] * 7 + [float("nan")]), "q[7] = NaN: must be finite"),
        (lambda r: r.ik([0, 0, 0.5, 0, 0, float("inf")]), "pose[5] = inf: must be finite"),
        (lambda r: r.dynamics([0.0] * 8, "abc"), "qd: expected a sequence of 8 numbers"),
        (lambda r: r.dynamics([0.0] * 8, [0.0] * 8, payload_mass=-1.0), "payload_mass"),
    ],
)
def test_bad_model_input_is_a_value_error(call, message):
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
        call(uam.Robot.load())


def test_a_missing_urdf_names_the_file(tmp_path):
    with pytest.raises(ValueError, match="nope.urdf"):
        uam.Robot.load(tmp_path / "nope.urdf")


def test_multibody_gives_the_clis_answers_on_the_paper_robot(cli, root):
    """`uam.Multibody` answers as `uam model` / `uam fk` (the same code): the closed form by
    default, the generic multibody model with the robot data file given, each equal to the CLI's
    numbers, and the two within 1e-12 of each other."""
    closed = uam.Multibody.load()
    assert closed.method == "closed-form" and closed.closed_form_refused is None
    assert closed.coordinates == ["x", "y", "z", "psi", "theta", "phi", "joint_1", "joint_2"]
    m, c, g = closed.dynamics(Q, QD)
    theirs = json.loads(cli("model", "--q", csv(Q), "--qd", csv(QD)).stdout)
    assert m.tolist() == theirs["mass_matrix"]
    assert c.tolist() == theirs["coriolis"] and g.tolist() == theirs["gravity"]
    mine = uam.Robot.load().dynamics(np.array(Q), np.array(QD))
    assert np.array_equal(m, mine[0]) and np.array_equal(c, mine[1])

    urdf = str(root / "robot" / "aerial_manipulator.urdf")
    data = str(root / "robot" / "aerial_manipulator.toml")
    generic = uam.Multibody.load(urdf, data)
    assert generic.method == "multibody" and generic.coordinates == closed.coordinates
    gm, gc, gg = generic.dynamics(Q, QD)
    assert np.abs(gm - m).max() < 1e-12 and np.abs(gc - c).max() < 1e-12
    assert np.abs(gg - g).max() < 1e-12
    pose = generic.pose(Q, "link_2")
    theirs = json.loads(cli("fk", "--robot", urdf, "--data", data, "--frame", "link_2",
                            "--q", csv(Q)).stdout)
    assert pose["position"].tolist() == theirs["position"] and pose["method"] == "multibody"
    assert closed.pose(Q)["position"].tolist() == json.loads(cli("fk", "--q", csv(Q)).stdout)["position"]


def test_multibody_refuses_a_wrong_count_naming_the_coordinates():
    with pytest.raises(ValueError, match=r"q: expected 8 values, one per coordinate .*got 3"):
        uam.Multibody.load().dynamics([0.0, 0.0, 1.0], [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="no such link"):
        uam.Multibody.load().pose(Q, "tip")
