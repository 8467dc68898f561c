//! The multibody tests' robot set and the facts they are checked against: link poses from a
//! walk of the URDF tree written here (not the model's bodies), random states.
#![allow(dead_code, unreachable_pub)]

use uam_model::aerial_robot::AerialRobot;
use uam_model::math::{Transform, rotation_zyx};
use uam_model::multibody::{Model, ModelOptions};
use uam_model::rng::Rng;
use uam_model::robot::{Joint, JointKind, Link, urdf_elements};
use uam_model::{BUNDLED_URDF, RobotModel};

/// One robot of the test set.
pub struct Case {
    pub label: &'static str,
    pub model: Model,
    pub links: Vec<Link>,
    pub joints: Vec<Joint>,
    pub frozen: Vec<(String, f64)>,
}

fn fixture(name: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn case(label: &'static str, urdf: &str, options: ModelOptions) -> Case {
    let model = Model::from_urdf_str(urdf, &options).unwrap_or_else(|e| panic!("{label}: {e}"));
    let (_, links, joints) = urdf_elements(urdf).unwrap();
    Case {
        label,
        model,
        links,
        joints,
        frozen: options.frozen,
    }
}

/// A robot of `robot/` as the generic loader builds it from its URDF and the robot data file
/// `data` (`AerialRobot::load`): its `[gripper]` joints `fingers` frozen at 0.
fn robot_case(label: &'static str, urdf: &str, data: &str, fingers: [&str; 2]) -> Case {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robot");
    let robot = AerialRobot::load(&dir.join(urdf), Some(&dir.join(data)))
        .unwrap_or_else(|e| panic!("{label}: {e}"));
    let text = std::fs::read_to_string(dir.join(urdf)).unwrap();
    let (_, links, joints) = urdf_elements(&text).unwrap();
    Case {
        label,
        model: robot.model,
        links,
        joints,
        frozen: fingers.iter().map(|f| (f.to_string(), 0.0)).collect(),
    }
}

/// The bundled robot with its fingers frozen at zero (the closed form's eight coordinates).
pub fn paper() -> (RobotModel, Model) {
    let robot = RobotModel::bundled().unwrap();
    let model = Model::from_robot(&robot, &Model::paper_options(&robot)).unwrap();
    (robot, model)
}

/// The finger joints that `robot/hexarm.toml`'s `[gripper]` names (frozen at 0).
const HEXARM_FINGERS: [&str; 2] = ["finger_left_joint", "finger_right_joint"];

/// Every robot the physics tests run on: the three fixtures (a 5-joint arm with a prismatic
/// and a continuous joint, a branched tree, mimic joints), the bundled robot as the paper
/// reduces it, the bundled robot with its driving finger a coordinate (the other mimics it),
/// and the hexacopter with its 3-joint arm (a prismatic extension) of `robot/hexarm.urdf`,
/// loaded with `hexarm.toml` and with `hexarm_tilted.toml` (the same tree, its fingers frozen by
/// `[gripper]`).
pub fn robots() -> Vec<Case> {
    let robot = RobotModel::bundled().unwrap();
    vec![
        case(
            "arm5_prismatic",
            &fixture("arm5_prismatic.urdf"),
            ModelOptions::default(),
        ),
        case(
            "branched",
            &fixture("branched.urdf"),
            ModelOptions::default(),
        ),
        case("mimic", &fixture("mimic.urdf"), ModelOptions::default()),
        case("paper", BUNDLED_URDF, Model::paper_options(&robot)),
        case(
            "paper_fingers_moving",
            BUNDLED_URDF,
            ModelOptions {
                gravity: robot.gravity,
                ..ModelOptions::default()
            },
        ),
        robot_case("hexarm", "hexarm.urdf", "hexarm.toml", HEXARM_FINGERS),
        robot_case(
            "hexarm_tilted",
            "hexarm.urdf",
            "hexarm_tilted.toml",
            HEXARM_FINGERS,
        ),
    ]
}

impl Case {
    /// The value (rad or m) of joint `k` at `q`: frozen, mimic (recursively), fixed (zero) or
    /// its coordinate.
    pub fn joint_value(&self, k: usize, q: &[f64]) -> f64 {
        let j = &self.joints[k];
        if let Some((_, v)) = self.frozen.iter().find(|(n, _)| *n == j.name) {
            return *v;
        }
        if j.kind == JointKind::Fixed {
            return 0.0;
        }
        if let Some(m) = j.mimic {
            return m.multiplier * self.joint_value(m.joint, q) + m.offset;
        }
        q[self.model.coordinates().index(&j.name).unwrap()]
    }

    /// Every link's world pose at `q`, walking the URDF's joints from the root (the link that
    /// is no joint's child), the base at `q[0..6]` (position, ZYX Euler angles).
    pub fn link_poses(&self, q: &[f64]) -> Vec<Transform> {
        let mut poses: Vec<Option<Transform>> = vec![None; self.links.len()];
        let root = (0..self.links.len())
            .find(|&l| self.joints.iter().all(|j| j.child != l))
            .unwrap();
        poses[root] = Some(Transform::new(
            rotation_zyx(q[3], q[4], q[5]),
            nalgebra::Vector3::new(q[0], q[1], q[2]),
        ));
        while poses.iter().any(Option::is_none) {
            for (k, j) in self.joints.iter().enumerate() {
                if let (Some(p), None) = (poses[j.parent], poses[j.child]) {
                    poses[j.child] = Some(p.compose(&j.transform(self.joint_value(k, q))));
                }
            }
        }
        poses.into_iter().map(Option::unwrap).collect()
    }

    /// Kinetic and potential energy summed over the URDF's links, link velocities from central
    /// differences of their poses along `qd`.
    pub fn link_energies(&self, q: &[f64], qd: &[f64], gravity: f64) -> (f64, f64) {
        let h = 1e-6;
        let shifted = |s: f64| -> Vec<f64> { q.iter().zip(qd).map(|(a, b)| a + s * b).collect() };
        let (p0, pp, pm) = (
            self.link_poses(q),
            self.link_poses(&shifted(h)),
            self.link_poses(&shifted(-h)),
        );
        let (mut t, mut v) = (0.0, 0.0);
        for (l, link) in self.links.iter().enumerate() {
            let Some(b) = &link.inertial else { continue };
            let c = |p: &Transform| p.apply(&b.com);
            let vel = (c(&pp[l]) - c(&pm[l])) / (2.0 * h);
            let w = (pp[l].r - pm[l].r) / (2.0 * h) * p0[l].r.transpose();
            let omega = nalgebra::Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
            let inertia = p0[l].r * b.inertia * p0[l].r.transpose();
            t += 0.5 * b.mass * vel.norm_squared() + 0.5 * omega.dot(&(inertia * omega));
            v += b.mass * gravity * c(&p0[l]).z;
        }
        (t, v)
    }
}

/// A random state of `model`: base as [`super::random_q`], joints in [-1.5, 1.5].
pub fn random_state(model: &Model, rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
    let base = super::random_q(rng);
    let q = (0..model.nv())
        .map(|i| {
            if i < 6 {
                base[i]
            } else {
                rng.uniform_in(-1.5, 1.5)
            }
        })
        .collect();
    let qd = (0..model.nv()).map(|_| rng.uniform_in(-2.0, 2.0)).collect();
    (q, qd)
}
