//! Physics facts about the generic multibody model, on every robot of the test set
//! ([`common::multibody::robots`]), each checked against something independent of the
//! algorithm: a walk of the URDF tree, finite differences, the links' energies summed directly.

mod common;

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use uam_model::multibody::{
    self, Data, Model, ModelOptions, MultibodyError, center_of_mass, coriolis_matrix, crba,
    crba_and_nonlinear_effects, forward_dynamics, forward_kinematics, frame_jacobian,
    frame_jacobian_time_variation, frame_placement, gravity_forces, kinetic_energy,
    nonlinear_effects, potential_energy, rnea,
};
use uam_model::rng::Rng;

use common::multibody::{Case, random_state, robots};

const H: f64 = 1e-6;
const STATES: usize = 30;

fn shifted(q: &[f64], dir: &[f64], s: f64) -> Vec<f64> {
    q.iter().zip(dir).map(|(a, b)| a + s * b).collect()
}

fn unit(n: usize, i: usize) -> Vec<f64> {
    (0..n).map(|k| if k == i { 1.0 } else { 0.0 }).collect()
}

fn mass(model: &Model, data: &mut Data, q: &[f64]) -> DMatrix<f64> {
    crba(model, data, q).clone()
}

/// Runs `check` on `STATES` random states of every robot.
fn each_state(seed: u64, mut check: impl FnMut(&Case, &mut Data, &[f64], &[f64])) {
    for case in robots() {
        let mut data = case.model.data();
        let mut rng = Rng::new(seed);
        for _ in 0..STATES {
            let (q, qd) = random_state(&case.model, &mut rng);
            check(&case, &mut data, &q, &qd);
        }
    }
}

#[test]
fn coordinates_are_the_base_then_the_moving_joints_in_file_order() {
    let names: Vec<(&str, Vec<String>)> = robots()
        .into_iter()
        .map(|c| (c.label, c.model.coordinates().joints().to_vec()))
        .collect();
    let expected: [(&str, &[&str]); 7] = [
        (
            "arm5_prismatic",
            &[
                "shoulder_yaw",
                "shoulder_pitch",
                "slide",
                "wrist_roll",
                "wrist_pitch",
            ],
        ),
        // right_elbow is listed before the joint of its parent link: it comes after it.
        (
            "branched",
            &[
                "right_shoulder",
                "left_shoulder",
                "left_elbow",
                "right_elbow",
            ],
        ),
        // elbow and finger_b_joint mimic: no coordinates of their own.
        ("mimic", &["shoulder", "finger_a_joint"]),
        ("paper", &["joint_1", "joint_2"]),
        (
            "paper_fingers_moving",
            &["joint_1", "joint_2", "finger_left_joint"],
        ),
        // The fingers, frozen by [gripper], and the fixed mount and tool are no coordinates.
        ("hexarm", &["shoulder", "elbow", "extension"]),
        ("hexarm_tilted", &["shoulder", "elbow", "extension"]),
    ];
    assert_eq!(names.len(), expected.len());
    for ((label, got), (l, want)) in names.iter().zip(expected) {
        assert_eq!(*label, l);
        assert_eq!(got, want, "{label}");
    }
    let first = &robots()[0];
    let c = first.model.coordinates();
    assert_eq!(&c.names()[..6], &["x", "y", "z", "psi", "theta", "phi"]);
    assert_eq!(c.index("slide"), Some(8));
}

#[test]
fn every_link_pose_matches_a_walk_of_the_urdf_tree() {
    each_state(1, |case, data, q, _| {
        let m = &case.model;
        forward_kinematics(m, data, q);
        let walk = case.link_poses(q);
        for (l, link) in case.links.iter().enumerate() {
            let f = m.frame_index(&link.name).unwrap();
            let x = frame_placement(m, data, f);
            let err = (x.r - walk[l].r).norm() + (x.p - walk[l].p).norm();
            assert!(err < 1e-12, "{}: link {}: {err:e}", case.label, link.name);
        }
    });
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    each_state(2, |case, data, q, _| {
        let m = mass(&case.model, data, q);
        assert!(
            (&m - m.transpose()).norm() < 1e-14 * m.norm(),
            "{}",
            case.label
        );
        let eig = SymmetricEigen::new(m).eigenvalues;
        assert!(eig.min() > 0.0, "{}: eigenvalues {eig}", case.label);
    });
}

#[test]
fn kinetic_energy_equals_sum_over_urdf_links() {
    each_state(3, |case, data, q, qd| {
        let m = mass(&case.model, data, q);
        let v = DVector::from_column_slice(qd);
        let quadratic = 0.5 * v.dot(&(&m * &v));
        let (links, _) = case.link_energies(q, qd, case.model.gravity());
        let direct = kinetic_energy(&case.model, data, q, qd);
        assert!(
            (quadratic - links).abs() < 1e-7 * (1.0 + links),
            "{}: 1/2 qd^T M qd = {quadratic}, links {links}",
            case.label
        );
        assert!((direct - quadratic).abs() < 1e-12 * (1.0 + quadratic));
    });
}

#[test]
fn potential_energy_and_centre_of_mass_match_the_urdf_links() {
    each_state(4, |case, data, q, qd| {
        let m = &case.model;
        let (_, links) = case.link_energies(q, qd, m.gravity());
        let v = potential_energy(m, data, q);
        assert!(
            (v - links).abs() < 1e-12 * (1.0 + links.abs()),
            "{}",
            case.label
        );
        let com = center_of_mass(m, data, q);
        assert!((com.z * m.total_mass() * m.gravity() - v).abs() < 1e-12 * (1.0 + v.abs()));
    });
}

#[test]
fn gravity_is_the_gradient_of_the_urdf_potential() {
    each_state(5, |case, data, q, qd| {
        let m = &case.model;
        let g = gravity_forces(m, data, q).clone();
        for i in 0..m.nv() {
            let e = unit(m.nv(), i);
            let dv = (case.link_energies(&shifted(q, &e, H), qd, m.gravity()).1
                - case.link_energies(&shifted(q, &e, -H), qd, m.gravity()).1)
                / (2.0 * H);
            assert!(
                (g[i] - dv).abs() < 1e-7,
                "{}: G[{i}] {} vs {dv}",
                case.label,
                g[i]
            );
        }
    });
}

#[test]
fn mdot_minus_two_c_is_skew_symmetric() {
    each_state(6, |case, data, q, qd| {
        let m = &case.model;
        let m_dot =
            (mass(m, data, &shifted(q, qd, H)) - mass(m, data, &shifted(q, qd, -H))) / (2.0 * H);
        let c = coriolis_matrix(m, data, q, qd).clone();
        let n = &m_dot - &c * 2.0;
        let asym = (&n + n.transpose()).norm();
        assert!(
            asym < 1e-6 * (1.0 + m_dot.norm()),
            "{}: {asym:e}",
            case.label
        );
    });
}

#[test]
fn coriolis_matrix_times_qd_equals_the_rnea_velocity_terms() {
    each_state(7, |case, data, q, qd| {
        let m = &case.model;
        let c = coriolis_matrix(m, data, q, qd).clone();
        let nle = nonlinear_effects(m, data, q, qd).clone();
        let g = gravity_forces(m, data, q).clone();
        let cqd = &c * DVector::from_column_slice(qd);
        let err = (&cqd - (nle - g)).norm();
        assert!(err < 1e-12 * (1.0 + cqd.norm()), "{}: {err:e}", case.label);
    });
}

#[test]
fn coriolis_forces_match_the_finite_difference_lagrangian() {
    // d/dt dT/dqd - dT/dq = M qdd + Mdot qd - dT/dq, so C qd = Mdot qd - dT/dq.
    each_state(8, |case, data, q, qd| {
        let m = &case.model;
        let n = m.nv();
        let v = DVector::from_column_slice(qd);
        let m_dot =
            (mass(m, data, &shifted(q, qd, H)) - mass(m, data, &shifted(q, qd, -H))) / (2.0 * H);
        let dt_dq = DVector::from_fn(n, |i, _| {
            let e = unit(n, i);
            (kinetic_energy(m, data, &shifted(q, &e, H), qd)
                - kinetic_energy(m, data, &shifted(q, &e, -H), qd))
                / (2.0 * H)
        });
        let expected = m_dot * &v - dt_dq;
        let nle = nonlinear_effects(m, data, q, qd).clone();
        let cqd = nle - gravity_forces(m, data, q);
        assert!(
            (&cqd - &expected).norm() < 1e-6 * (1.0 + cqd.norm()),
            "{}: {cqd} vs {expected}",
            case.label
        );
    });
}

#[test]
fn rnea_inverts_forward_dynamics() {
    each_state(9, |case, data, q, qd| {
        let m = &case.model;
        let mut rng = Rng::new(q.len() as u64);
        let tau: Vec<f64> = (0..m.nv()).map(|_| rng.uniform_in(-5.0, 5.0)).collect();
        let qdd = forward_dynamics(m, data, q, qd, &tau).unwrap().clone();
        let back = rnea(m, data, q, qd, qdd.as_slice());
        let err = (back - DVector::from_column_slice(&tau)).norm();
        assert!(err < 1e-10, "{}: {err:e}", case.label);
    });
}

#[test]
fn frame_jacobians_match_finite_differences_of_forward_kinematics() {
    each_state(10, |case, data, q, qd| {
        let m = &case.model;
        let n = m.nv();
        for f in 0..m.frames().len() {
            let (j, j_dot) = frame_jacobian_time_variation(m, data, q, qd, f);
            let (j, j_dot) = (j.clone(), j_dot.clone());
            let mut pose = |q: &[f64]| {
                forward_kinematics(m, data, q);
                frame_placement(m, data, f)
            };
            let x0 = pose(q);
            for i in 0..n {
                let e = unit(n, i);
                let (xp, xm) = (pose(&shifted(q, &e, H)), pose(&shifted(q, &e, -H)));
                let v = (xp.p - xm.p) / (2.0 * H);
                let w = (xp.r - xm.r) / (2.0 * H) * x0.r.transpose();
                let omega = nalgebra::Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
                for r in 0..3 {
                    assert!((j[(r, i)] - v[r]).abs() < 1e-7, "{}: frame {f}", case.label);
                    assert!((j[(r + 3, i)] - omega[r]).abs() < 1e-7);
                }
            }
            let jp = frame_jacobian(m, data, &shifted(q, qd, H), f).clone();
            let jm = frame_jacobian(m, data, &shifted(q, qd, -H), f).clone();
            let fd = (jp - jm) / (2.0 * H);
            assert!(
                (&fd - &j_dot).norm() < 1e-6 * (1.0 + j_dot.norm()),
                "{}: frame {f}: J_dot {j_dot} vs {fd}",
                case.label
            );
        }
    });
}

#[test]
fn a_frozen_joint_welds_its_link_at_the_given_value() {
    // The bundled robot's fingers frozen open: the same as moving them there with zero rate.
    let (robot, paper) = common::multibody::paper();
    let mut open = Model::paper_options(&robot);
    for f in &mut open.frozen {
        f.1 = 0.004;
    }
    let frozen = Model::from_robot(&robot, &open).unwrap();
    let moving = Model::from_robot(
        &robot,
        &ModelOptions {
            gravity: robot.gravity,
            ..ModelOptions::default()
        },
    )
    .unwrap();
    assert_eq!(paper.nv(), 8);
    let mut rng = Rng::new(11);
    let (mut df, mut dm) = (frozen.data(), moving.data());
    for _ in 0..20 {
        let (q, _) = random_state(&frozen, &mut rng);
        let mut qm = q.clone();
        qm.push(0.004);
        let mf = crba(&frozen, &mut df, &q).clone();
        let mm = crba(&moving, &mut dm, &qm).clone();
        assert!((mf - mm.view((0, 0), (8, 8))).norm() < 1e-12);
    }
}

#[test]
fn bad_options_are_refused_with_the_name() {
    let (robot, _) = common::multibody::paper();
    let with = |o: ModelOptions| Model::from_robot(&robot, &o).unwrap_err().to_string();
    let e = with(ModelOptions {
        frozen: vec![("tool_frame".into(), 0.0)],
        ..ModelOptions::default()
    });
    assert!(e.contains("`tool_frame`"), "{e}");
    let e = with(ModelOptions {
        frozen: vec![("joint_1".into(), f64::NAN)],
        ..ModelOptions::default()
    });
    assert!(e.contains("`joint_1`") && e.contains("NaN"), "{e}");
    let e = with(ModelOptions {
        root: Some("nowhere".into()),
        ..ModelOptions::default()
    });
    assert!(e.contains("`nowhere`"), "{e}");
    let mut model = Model::from_robot(&robot, &ModelOptions::default()).unwrap();
    let err = model.add_frame("end_effector", 0, uam_model::Transform::identity());
    assert!(matches!(err, Err(MultibodyError::DuplicateFrame { .. })));
    let _ = multibody::BASE_BODY;
}

/// A two-link URDF: `a` -> `b` through `j` of the given type and extra joint text; with
/// `two_roots`, a third link `c` hangs from nothing.
fn tiny_urdf(kind: &str, extra: &str, two_roots: bool) -> String {
    let inertial = r#"<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;
    let c = if two_roots {
        format!(r#"<link name="c">{inertial}</link>"#)
    } else {
        String::new()
    };
    format!(
        r#"<robot name="tiny"><link name="a">{inertial}</link><link name="b">{inertial}</link>{c}
        <link name="d">{inertial}</link>
        <joint name="j" type="{kind}"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/>{extra}</joint>
        <joint name="k" type="revolute"><parent link="b"/><child link="d"/><axis xyz="1 0 0"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j"/></joint></robot>"#
    )
}

#[test]
fn the_generic_loader_takes_continuous_joints_that_the_paper_loader_refuses() {
    let urdf = tiny_urdf("continuous", "", false);
    let model = Model::from_urdf_str(&urdf, &ModelOptions::default()).unwrap();
    assert_eq!(model.coordinates().joints(), ["j"]);
    assert_eq!(model.limits()[6], None);
    let e = uam_model::RobotModel::from_strs(&urdf, uam_model::BUNDLED_DATA)
        .unwrap_err()
        .to_string();
    assert!(e.contains("`j`") && e.contains("continuous"), "{e}");
}

#[test]
fn an_unclear_root_and_a_mimic_loop_are_refused() {
    let e = Model::from_urdf_str(&tiny_urdf("revolute", "", true), &ModelOptions::default())
        .unwrap_err();
    assert!(
        matches!(e, MultibodyError::AmbiguousRoot { roots: 2 }),
        "{e}"
    );
    let rooted = ModelOptions {
        root: Some("a".into()),
        ..ModelOptions::default()
    };
    // Naming the root does not join the stray link to the tree.
    let e = Model::from_urdf_str(&tiny_urdf("revolute", "", true), &rooted)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`c` is not connected to the root link `a`"),
        "{e}"
    );
    let below = ModelOptions {
        root: Some("b".into()),
        ..ModelOptions::default()
    };
    let e = Model::from_urdf_str(&tiny_urdf("revolute", "", false), &below)
        .unwrap_err()
        .to_string();
    assert!(e.contains("root link `b` is the child of joint `j`"), "{e}");
    let e = Model::from_urdf_str(
        &tiny_urdf("revolute", r#"<mimic joint="k"/>"#, false),
        &ModelOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, MultibodyError::MimicLoop { .. }), "{e}");
}

/// `crba_and_nonlinear_effects` (one kinematic pass and the RNEA in the CRBA's frame, what
/// forward dynamics runs) gives what `crba` and `nonlinear_effects` give apart (M bit for bit,
/// C q_dot + G to 1e-12 relative), and its M is the kinetic energy's (`q_dot^T M q_dot / 2`
/// equals the links' energies summed directly).
#[test]
fn one_pass_mass_matrix_and_nonlinear_effects_equal_the_two_calls() {
    each_state(31, |case, data, q, qd| {
        let m = &case.model;
        let (mass, nle) = crba_and_nonlinear_effects(m, data, q, qd);
        let (mass, nle) = (mass.clone(), nle.clone());
        assert_eq!(mass, *crba(m, data, q), "{}: M", case.label);
        let apart = nonlinear_effects(m, data, q, qd);
        let err = (&nle - apart).amax() / apart.amax().max(1.0);
        assert!(err <= 1e-12, "{}: C qd + G off by {err:e}", case.label);
        let qd_v = DVector::from_column_slice(qd);
        let t = 0.5 * qd_v.dot(&(&mass * &qd_v));
        let direct = kinetic_energy(m, data, q, qd);
        assert!(
            (t - direct).abs() <= 1e-12 * direct.abs().max(1.0),
            "{}: {t} vs {direct}",
            case.label
        );
    });
}
