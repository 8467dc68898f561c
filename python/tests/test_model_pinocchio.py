"""`uam model` and `uam fk --frame` on any URDF against Pinocchio (issue 29): for the paper
robot (its closed forms, and the generic multibody model through `--data`), IRI's Borinot
(`borinot_flying_arm_2`, rotors in `python/tests/data/borinot_flying_arm_2.toml`), PX4's iris
(`iris`, rotors by link, propeller joints frozen) and the tilted-rotor hexarotor with a 5-joint
arm (`hextilt_flying_arm_5`, its URDF alone: every movable joint a coordinate), over seeded
random states: the mass matrix M, C(q, q_dot) q_dot and G(q), the pose of a link, and (through `uam.Multibody`)
the tool link's Jacobian and the forward dynamics, each to 1e-9 relative
(max |a - b| / max(1, max |b|)). uam's own `robot/hexarm.urdf` (a hexacopter with a 3-joint arm,
one joint prismatic) is in the set with `hexarm.toml` and with `hexarm_tilted.toml`.

uam's coordinates are the base position, ZYX Euler angles and the joints; its velocities their
plain time derivatives. Pinocchio's free flyer takes a quaternion and the body twist, so with
v = S q_dot, S = blkdiag(R^T, W, P) (W the Euler-rate-to-body-rate Jacobian, P the joint
permutation): M_uam = S^T M_pin S, C q_dot + G = S^T (nle_pin + M_pin S_dot q_dot), G_uam =
S^T G_pin; the Jacobian J_uam = J_pin S (J_pin LOCAL_WORLD_ALIGNED), the generalized forces
tau_uam = S^T tau_pin and the accelerations v_dot = S q_ddot + S_dot q_dot (Pinocchio's ABA).
Joints that are no coordinate of uam's model (the paper's gripper fingers, iris's
propellers) are locked at 0 in Pinocchio's model too.

Needs `pin` and `example-robot-data` (PyPI; the `test` extra, installed by `cargo xtask ci`):
skipped, saying which is missing, where they are not installed.
"""

import json
import os
from pathlib import Path

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio", reason="needs `pin` (pip install pin)")
robots_loader = pytest.importorskip(
    "example_robot_data.robots_loader",
    reason="needs `example-robot-data` (pip install example-robot-data)",
)

DATA = Path(__file__).resolve().parent / "data"
TOL = 1e-9
STATES = 100


def erd_urdf(key) -> Path:
    loader = robots_loader.ROBOTS[key]
    path = Path(loader.path) / loader.urdf_subpath / loader.urdf_filename
    return Path(robots_loader.getModelPath(str(path))) / path


def erd_share() -> Path:
    """The folder holding the package `example-robot-data`, whose meshes the URDFs name by
    `package://example-robot-data/...`: the `uam` calls' `--package-path`."""
    return erd_urdf("borinot").resolve().parents[4]


def erd_packages():
    return ["--package-path", str(erd_share())]


def cases(root):
    """(label, URDF, extra `uam` arguments, the method that must answer)."""
    paper = root / "robot" / "aerial_manipulator.urdf"
    return [
        ("paper", paper, [], "closed-form"),
        ("paper-multibody", paper, ["--data", str(root / "robot" / "aerial_manipulator.toml")],
         "multibody"),
        ("borinot_flying_arm_2", erd_urdf("borinot"),
         ["--data", str(DATA / "borinot_flying_arm_2.toml"), *erd_packages()], "multibody"),
        ("iris", erd_urdf("iris"), ["--data", str(DATA / "iris.toml"), *erd_packages()],
         "multibody"),
        ("hextilt_flying_arm_5", erd_urdf("hextilt"), erd_packages(), "multibody"),
        # uam's own hexacopter with a 3-joint arm (a prismatic extension), its fingers frozen by
        # [gripper]: robot/hexarm.toml beside it, and the tilted variant (same URDF).
        ("hexarm", root / "robot" / "hexarm.urdf", [], "multibody"),
        ("hexarm_tilted", root / "robot" / "hexarm.urdf",
         ["--data", str(root / "robot" / "hexarm_tilted.toml")], "multibody"),
    ]


IDS = ["paper", "paper-multibody", "borinot_flying_arm_2", "iris", "hextilt_flying_arm_5",
       "hexarm", "hexarm_tilted"]

# The tool (or last) link of each robot of `cases`, whose Jacobian is checked: the paper's
# end effector, Borinot's and the hextilt's arm tips, an iris rotor's link (welded to the
# base, off its origin), the hexarm's tool frame.
TOOL = ["end_effector", "end_effector", "flying_arm_2__ee", "iris__rotor_0",
        "flying_arm_5__gripper", "tool_frame", "tool_frame"]


def euler_maps(psi, theta, phi, dtheta, dphi):
    """R = Rz Ry Rx, W (Euler rates to body rates) and its time derivative."""
    cps, sps = np.cos(psi), np.sin(psi)
    cth, sth = np.cos(theta), np.sin(theta)
    cph, sph = np.cos(phi), np.sin(phi)
    rz = np.array([[cps, -sps, 0], [sps, cps, 0], [0, 0, 1]])
    ry = np.array([[cth, 0, sth], [0, 1, 0], [-sth, 0, cth]])
    rx = np.array([[1, 0, 0], [0, cph, -sph], [0, sph, cph]])
    w = np.array([[-sth, 0, 1], [sph * cth, cph, 0], [cph * cth, -sph, 0]])
    w_dot = np.array([
        [-cth * dtheta, 0, 0],
        [cph * cth * dphi - sph * sth * dtheta, -sph * dphi, 0],
        [-sph * cth * dphi - cph * sth * dtheta, -cph * dphi, 0],
    ])
    return rz @ ry @ rx, w, w_dot


class Reference:
    """Pinocchio's model of the URDF with uam's coordinates: the joints uam does not have
    locked at 0, and the maps between the two state conventions."""

    def __init__(self, urdf, coordinates, gravity):
        full = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
        joints = coordinates[6:]
        locked = [j for j in range(2, full.njoints) if full.names[j] not in joints]
        self.model = (
            pin.buildReducedModel(full, locked, pin.neutral(full)) if locked else full
        )
        self.model.gravity.linear = np.array([0.0, 0.0, -gravity])
        self.data = self.model.createData()
        assert self.model.nv == len(coordinates), (self.model.nv, coordinates)
        ids = [self.model.getJointId(j) for j in joints]
        assert all(i < self.model.njoints for i in ids), joints
        self.idx_v = [self.model.joints[i].idx_v for i in ids]
        self.idx_q = [self.model.joints[i].idx_q for i in ids]
        self.nq_joint = [self.model.joints[i].nq for i in ids]

    def config(self, q):
        r, _, _ = euler_maps(q[3], q[4], q[5], 0.0, 0.0)
        qp = np.zeros(self.model.nq)
        qp[0:3] = q[0:3]
        qp[3:7] = pin.Quaternion(r).coeffs()
        for k, (iq, nq) in enumerate(zip(self.idx_q, self.nq_joint)):
            if nq == 2:  # a continuous joint: (cos, sin)
                qp[iq:iq + 2] = [np.cos(q[6 + k]), np.sin(q[6 + k])]
            else:
                qp[iq] = q[6 + k]
        return qp

    def maps(self, q, qd):
        """S (v = S q_dot), S_dot q_dot and Pinocchio's velocity v at (q, q_dot)."""
        n = len(q)
        r, w, w_dot = euler_maps(q[3], q[4], q[5], qd[4], qd[5])
        s = np.zeros((n, n))
        s[0:3, 0:3] = r.T
        s[3:6, 3:6] = w
        for k, iv in enumerate(self.idx_v):
            s[iv, 6 + k] = 1.0
        v = s @ qd
        s_dot_qd = np.zeros(n)
        s_dot_qd[0:3] = -np.cross(v[3:6], v[0:3])  # d/dt(R^T) p_dot = -omega_b x v_b
        s_dot_qd[3:6] = w_dot @ qd[3:6]
        return s, s_dot_qd, v

    def terms(self, q, qd):
        """uam's M, C q_dot and G at (q, q_dot), from Pinocchio's."""
        s, s_dot_qd, v = self.maps(q, qd)
        qp = self.config(q)
        m = pin.crba(self.model, self.data, qp)
        m = np.triu(m) + np.triu(m, 1).T
        nle = pin.nonLinearEffects(self.model, self.data, qp, v)
        g = pin.computeGeneralizedGravity(self.model, self.data, qp)
        return s.T @ m @ s, s.T @ (nle + m @ s_dot_qd) - s.T @ g, s.T @ g

    def frame_jacobian(self, q, frame):
        """uam's frame Jacobian (q_dot to the frame origin's velocity and angular velocity,
        world axes): Pinocchio's LOCAL_WORLD_ALIGNED Jacobian of v, times S."""
        s, _, _ = self.maps(q, np.zeros(len(q)))
        j = pin.computeFrameJacobian(self.model, self.data, self.config(q),
                                     self.model.getFrameId(frame), pin.LOCAL_WORLD_ALIGNED)
        return j @ s

    def forward_dynamics(self, q, qd, tau):
        """uam's q_ddot under its generalized forces tau (conjugate to q: tau = S^T tau_pin),
        from Pinocchio's ABA: v_dot = S q_ddot + S_dot q_dot."""
        s, s_dot_qd, v = self.maps(q, qd)
        a = pin.aba(self.model, self.data, self.config(q), v, np.linalg.solve(s.T, tau))
        return np.linalg.solve(s, a - s_dot_qd)

    def frame_pose(self, q, frame):
        qp = self.config(q)
        pin.framesForwardKinematics(self.model, self.data, qp)
        m = self.data.oMf[self.model.getFrameId(frame)]
        return np.array(m.translation), np.array(m.rotation)


def random_state(rng, n):
    q = np.concatenate([
        rng.uniform(-1.0, 1.0, 3),
        [rng.uniform(-np.pi, np.pi), rng.uniform(-1.2, 1.2), rng.uniform(-1.2, 1.2)],
        rng.uniform(-1.5, 1.5, n - 6),
    ])
    qd = rng.uniform(-1.0, 1.0, n)
    return q, qd


def csv(v):
    return ",".join(repr(float(x)) for x in v)


def rel(a, b):
    return float(np.max(np.abs(np.asarray(a) - b)) / max(1.0, float(np.max(np.abs(b)))))


def coordinates_of(cli, urdf, extra):
    """The robot's coordinates, from the error `uam model` gives for a wrong count."""
    p = cli("model", "--robot", str(urdf), *extra, "--q", "0", "--qd", "0", check=False)
    assert p.returncode == 2, p.stderr
    line = p.stderr.strip().splitlines()[0]
    assert "one per coordinate of robot" in line, line
    names = line.split("(", 1)[1].split(")", 1)[0].split(", ")
    return names


@pytest.mark.parametrize("which", range(len(IDS)), ids=IDS)
def test_mass_matrix_coriolis_and_gravity_match_pinocchio(cli, root, which):
    label, urdf, extra, method = cases(root)[which]
    assert urdf.is_file(), urdf
    names = coordinates_of(cli, urdf, extra)
    n = len(names)
    rest = json.loads(
        cli("model", "--robot", str(urdf), *extra, "--q", csv(np.zeros(n)),
            "--qd", csv(np.zeros(n))).stdout
    )
    assert rest["coordinates"] == names and rest["method"] == method, label
    # The gravity the model uses: G_z at rest is the weight, Pinocchio's total mass times g.
    full = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    gravity = rest["gravity"][2] / pin.computeTotalMass(full)
    assert abs(gravity - 9.81) < 1e-9, (label, gravity)
    ref = Reference(urdf, names, gravity)
    rng = np.random.default_rng(29)
    worst = {"M": 0.0, "C qd": 0.0, "G": 0.0}
    for _ in range(STATES):
        q, qd = random_state(rng, n)
        out = json.loads(
            cli("model", "--robot", str(urdf), *extra, "--q", csv(q), "--qd", csv(qd)).stdout
        )
        m, c, g = ref.terms(q, qd)
        worst["M"] = max(worst["M"], rel(out["mass_matrix"], m))
        worst["C qd"] = max(worst["C qd"], rel(out["coriolis"], c))
        worst["G"] = max(worst["G"], rel(out["gravity"], g))
    print(f"{label}: largest relative errors {worst}")
    assert max(worst.values()) <= TOL, f"{label}: {worst}"


@pytest.mark.parametrize(
    "which,frame",
    [(2, "flying_arm_2__ee"), (4, "flying_arm_5__gripper"), (1, "link_2"),
     (5, "tool_frame"), (6, "slider")],
    ids=["borinot", "hextilt", "paper", "hexarm", "hexarm_tilted"],
)
def test_a_links_pose_matches_pinocchio(cli, root, which, frame):
    label, urdf, extra, _ = cases(root)[which]
    names = coordinates_of(cli, urdf, extra)
    full = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    if not full.existFrame(frame):
        pytest.fail(f"{label} has no frame {frame}: {[f.name for f in full.frames]}")
    ref = Reference(urdf, names, 9.81)
    rng = np.random.default_rng(5)
    for _ in range(STATES):
        q, _ = random_state(rng, len(names))
        out = json.loads(
            cli("fk", "--robot", str(urdf), *extra, "--frame", frame, "--q", csv(q)).stdout
        )
        assert out["method"] == "multibody" and out["frame"] == frame
        p, r = ref.frame_pose(q, frame)
        assert rel(out["position"], p) <= TOL, label
        assert rel(out["rotation"], r) <= TOL, label


def multibody_of(urdf, extra):
    """`uam.Multibody` of a case: its `--data` and `--package-path` arguments as Python's."""
    import uam

    args = dict(zip(extra[::2], extra[1::2]))
    paths = [args["--package-path"]] if "--package-path" in args else None
    return uam.Multibody.load(urdf, args.get("--data"), package_paths=paths)


@pytest.mark.parametrize("which", range(len(IDS)), ids=IDS)
def test_tool_jacobian_and_forward_dynamics_match_pinocchio(cli, root, which):
    """`uam.Multibody.jacobian` of the tool (or last) link against Pinocchio's
    `computeFrameJacobian` (LOCAL_WORLD_ALIGNED, mapped by S), and `forward_dynamics` under
    random generalized forces against Pinocchio's ABA (the forces and accelerations mapped
    by S), each to 1e-9 relative over 100 seeded states."""
    label, urdf, extra, _ = cases(root)[which]
    names = coordinates_of(cli, urdf, extra)
    mb = multibody_of(urdf, extra)
    assert mb.coordinates == names, label
    gravity = 9.81
    ref = Reference(urdf, names, gravity)
    frame = TOOL[which]
    assert ref.model.existFrame(frame), (label, frame)
    rng = np.random.default_rng(30)
    worst = {"J": 0.0, "qdd": 0.0}
    n = len(names)
    for _ in range(STATES):
        q, qd = random_state(rng, n)
        tau = rng.uniform(-5.0, 5.0, n)
        j = mb.jacobian(q, frame)
        assert j.shape == (6, n), (label, j.shape)
        worst["J"] = max(worst["J"], rel(j, ref.frame_jacobian(q, frame)))
        worst["qdd"] = max(worst["qdd"], rel(mb.forward_dynamics(q, qd, tau),
                                             ref.forward_dynamics(q, qd, tau)))
    print(f"{label}: largest relative errors {worst}")
    assert max(worst.values()) <= TOL, f"{label}: {worst}"


def test_jacobian_and_forward_dynamics_refuse_a_wrong_count_and_an_unknown_link(root):
    mb = multibody_of(root / "robot" / "hexarm.urdf", [])
    with pytest.raises(ValueError, match="q: expected 9 values, one per coordinate of robot `hexarm`"):
        mb.jacobian(np.zeros(8), "tool_frame")
    with pytest.raises(ValueError, match="`nope`: robot `hexarm` has no such link"):
        mb.jacobian(np.zeros(9), "nope")
    with pytest.raises(ValueError, match="tau: expected 9 values"):
        mb.forward_dynamics(np.zeros(9), np.zeros(9), np.zeros(3))
    with pytest.raises(ValueError, match=r"tau\[2\] = NaN: must be finite"):
        mb.forward_dynamics(np.zeros(9), np.zeros(9), [0, 0, float("nan"), 0, 0, 0, 0, 0, 0])


def test_a_wrong_count_and_an_unknown_frame_are_refused_naming_them(cli, root):
    urdf = erd_urdf("hextilt")
    pkg = erd_packages()
    p = cli("model", "--robot", str(urdf), *pkg, "--q", csv(np.zeros(8)), "--qd",
            csv(np.zeros(8)), check=False)
    assert p.returncode == 2
    assert "--q 0,0,0,0,0,0,0,0: expected 11 values" in p.stderr and "got 8" in p.stderr, p.stderr
    p = cli("fk", "--robot", str(urdf), *pkg, "--q", csv(np.zeros(11)), check=False)
    assert p.returncode == 2 and "--frame" in p.stderr, p.stderr
    p = cli("fk", "--robot", str(urdf), *pkg, "--q", csv(np.zeros(11)), "--frame", "nope",
            check=False)
    assert p.returncode == 2 and "`nope`" in p.stderr and "no such link" in p.stderr, p.stderr


def test_multibody_from_python_sizes_itself_by_the_robot(cli):
    """`uam.Multibody` on the hextilt (11 coordinates): the CLI's numbers exactly."""
    import uam

    urdf = erd_urdf("hextilt")
    mb = uam.Multibody.load(str(urdf), package_paths=[erd_share()])
    assert mb.method == "multibody" and len(mb.coordinates) == 11
    q, qd = random_state(np.random.default_rng(7), 11)
    m, c, g = mb.dynamics(q, qd)
    out = json.loads(
        cli("model", "--robot", str(urdf), *erd_packages(), "--q", csv(q), "--qd", csv(qd)).stdout
    )
    assert m.shape == (11, 11) and m.tolist() == out["mass_matrix"]
    assert c.tolist() == out["coriolis"] and g.tolist() == out["gravity"]


@pytest.mark.parametrize(
    "which,frame,hold",
    [(2, "flying_arm_2__ee", "theta,phi"), (4, "flying_arm_5__gripper", "none")],
    ids=["borinot-level", "hextilt-fully-actuated"],
)
def test_numerical_ik_reaches_the_pose_by_pinocchios_kinematics(cli, root, which, frame, hold):
    """`uam ik --frame`: the pose of a random reachable configuration (roll and pitch level
    where they are held) is reached, and Pinocchio's forward kinematics of the answer gives it
    back to 1e-9; the held coordinates keep the posture's values."""
    label, urdf, extra, _ = cases(root)[which]
    names = coordinates_of(cli, urdf, extra)
    ref = Reference(urdf, names, 9.81)
    rng = np.random.default_rng(11)
    held = [] if hold == "none" else [names.index(h) for h in hold.split(",")]
    for _ in range(10):
        q, _ = random_state(rng, len(names))
        q[held] = 0.0
        p, r = ref.frame_pose(q, frame)
        # ZYX Euler angles of r (R = Rz(psi) Ry(theta) Rx(phi)).
        euler = [np.arctan2(r[1, 0], r[0, 0]), -np.arcsin(r[2, 0]), np.arctan2(r[2, 1], r[2, 2])]
        out = json.loads(
            cli("ik", "--robot", str(urdf), *extra, "--frame", frame, "--hold", hold,
                "--pose", csv([*p, *euler]), "--require-within-limits").stdout
        )
        assert out["converged"] and out["method"] == "numerical", out
        for s in out["solutions"]:
            got_p, got_r = ref.frame_pose(np.array(s["q"]), frame)
            assert rel(got_p, p) <= TOL and rel(got_r, r) <= TOL, (label, s)
            assert all(s["q"][i] == 0.0 for i in held)


def test_borinots_meshes_are_found_through_the_package_path(uam_bin, root, monkeypatch):
    """Borinot's meshes are `package://example-robot-data/robots/borinot_description/...`
    URIs: with neither `--package-path` nor `ROS_PACKAGE_PATH` the package is not found (exit
    2, naming it); with the folder that holds it in either (or, from Python, the package's own
    folder) the robot loads and a link's pose is Pinocchio's to 1e-9."""
    import subprocess

    import uam

    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    _, urdf, _, _ = cases(root)[2]
    data = ["--data", str(DATA / "borinot_flying_arm_2.toml")]
    env = dict(os.environ)

    def fk(extra, ros_package_path=None):
        e = dict(env, ROS_PACKAGE_PATH=ros_package_path) if ros_package_path else env
        return subprocess.run(
            [str(uam_bin), "fk", "--robot", str(urdf), *data, *extra, "--frame",
             "flying_arm_2__link2", "--q", csv(q)],
            cwd=root, env=e, capture_output=True, text=True, check=False,
        )

    q, _ = random_state(np.random.default_rng(6), 8)
    p = fk([])
    assert p.returncode == 2, p.stderr
    assert ("package `example-robot-data` (in package://example-robot-data/robots/"
            "borinot_description/meshes/") in p.stderr and "not found in: " in p.stderr, p.stderr

    names = ["x", "y", "z", "psi", "theta", "phi", "flying_arm_2__j_bl_link1",
             "flying_arm_2__j_link1_link2"]
    want_p, want_r = Reference(urdf, names, 9.81).frame_pose(q, "flying_arm_2__link2")
    share = str(erd_share())
    for p in [fk(["--package-path", share]), fk([], ros_package_path=f"/nonexistent:{share}")]:
        assert p.returncode == 0, p.stderr
        out = json.loads(p.stdout)
        assert out["coordinates"] == names, out["coordinates"]
        assert rel(out["position"], want_p) <= TOL and rel(out["rotation"], want_r) <= TOL, out

    mb = uam.Multibody.load(urdf, DATA / "borinot_flying_arm_2.toml",
                            package_paths=[erd_share() / "example-robot-data"])
    pose = mb.pose(q, "flying_arm_2__link2")
    assert rel(pose["position"], want_p) <= TOL and rel(pose["rotation"], want_r) <= TOL
    with pytest.raises(ValueError, match="package `example-robot-data`"):
        uam.Multibody.load(urdf, DATA / "borinot_flying_arm_2.toml",
                           package_paths=[root / "robot"])
    with pytest.raises(ValueError, match="package_paths: expected a list of paths"):
        uam.Multibody.load(urdf, package_paths=share)
