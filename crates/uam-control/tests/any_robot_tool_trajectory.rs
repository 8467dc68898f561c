//! The trajectory generator of any robot (`uam_control::any_robot::ToolTrajectory`) against
//! independent facts:
//!
//! - on the paper's robot, loaded by the generic model, it gives the paper's closed-form
//!   reference (`JointTrajectory`: Eq. 7-14 and their analytic rates) on the paper scene's
//!   waypoints and circle;
//! - on the hexarm (redundant: seven free coordinates for a five-dimensional reachable pose
//!   set) its coordinates put the tool on its reference pose, its rates give the reference
//!   twist through the Jacobian, and rates and accelerations are the central differences of
//!   the coordinates and rates;
//! - a waypoint or a path out of reach is refused, naming the waypoint or the segment.

use std::f64::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::{DVector, Vector3};
use uam_control::ControlError;
use uam_control::TaskPath;
use uam_control::any_robot::ToolTrajectory;
use uam_control::path_segment::PathSegment;
use uam_control::trajectory::{JointTrajectory, TaskTrajectory, Waypoint};
use uam_model::aerial_robot::AerialRobot;
use uam_model::multibody::{Model, forward_kinematics, frame_jacobian, frame_placement};
use uam_model::{RobotModel, bundled_robot_path};

fn robot_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robot")
}

fn model(urdf: &str) -> Arc<Model> {
    Arc::new(
        AerialRobot::load(&robot_dir().join(urdf), None)
            .unwrap()
            .model,
    )
}

fn wp(time: f64, position: [f64; 3], euler_zyx: [f64; 3]) -> Waypoint {
    Waypoint {
        time,
        position,
        euler_zyx,
    }
}

/// The paper scene's first waypoints and its circle scene's path (after a hold).
fn paper_reference() -> (TaskTrajectory, TaskPath) {
    let down = [-FRAC_PI_2, 1.2708, 0.0];
    let task = TaskTrajectory::new(vec![
        wp(0.0, [0.0, 0.0, 0.64], down),
        wp(4.0, [0.0, 0.0, 0.52], down),
        wp(8.0, [0.0, 0.0, 0.75], down),
        wp(14.0, [0.4, 0.3, 0.85], [-0.4723, 1.0187, 0.5261]),
        wp(20.0, [0.0, 0.0, 0.75], down),
    ])
    .unwrap();
    let circle: PathSegment = toml::from_str(
        r#"
        type = "circle"
        center = [-0.3, 0.0, 0.75]
        radius = 0.3
        normal = [0.0, 0.0, 1.0]
        start_direction = [1.0, 0.0, 0.0]
        period = 5.0
        laps = 1
        ramp = 2.0
        orientation = { mode = "fixed", euler_zyx = [-1.5707963267948966, 1.2708, 0.0] }
        "#,
    )
    .unwrap();
    (task, TaskPath::new(&[circle]).unwrap())
}

/// The arm's home posture: every joint at the middle of its limits.
fn home(model: &Model) -> Vec<f64> {
    let mut q = vec![0.0; model.nv()];
    for (i, l) in model.limits().iter().enumerate().skip(6) {
        if let Some(l) = l {
            q[i] = 0.5 * (l.lower + l.upper);
        }
    }
    q
}

#[test]
fn on_the_paper_robot_it_gives_the_closed_form_reference() {
    let (task, path) = paper_reference();
    let paper = RobotModel::load(bundled_robot_path()).unwrap();
    let mut closed = JointTrajectory::new(&paper, task.clone())
        .unwrap()
        .with_path(path.clone())
        .unwrap();
    let m = model("aerial_manipulator.urdf");
    // The paper's tool point (Eq. 6): the URDF's `end_effector` link.
    let frame = m.frame_index("end_effector").unwrap();
    let mut generic = ToolTrajectory::new(Arc::clone(&m), frame, task, &home(&m))
        .unwrap()
        .with_path(path)
        .unwrap();
    let nv = m.nv();
    assert_eq!(nv, 8);
    let (mut q, mut qd, mut qdd) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
    let mut worst = [0.0_f64; 3];
    let end = generic.end();
    assert!(
        (end - 27.0).abs() < 1e-9,
        "end {end}: 20 s of waypoints, a 5 s lap and its 2 s of ramps"
    );
    let dt = 1e-3;
    for k in 0..=(end / dt).round() as usize {
        let t = k as f64 * dt;
        generic.sample(t, &mut q, &mut qd, &mut qdd).unwrap();
        let r = closed.sample(t).unwrap().reference;
        for i in 0..nv {
            worst[0] = worst[0].max((q[i] - r.q[i]).abs());
            worst[1] = worst[1].max((qd[i] - r.qd[i]).abs());
            worst[2] = worst[2].max((qdd[i] - r.qdd[i]).abs());
        }
    }
    // The solver stops below 1e-9 of pose error; rates and accelerations follow from the
    // Jacobian at that solution.
    assert!(worst[0] < 1e-8, "q differs by {:e}", worst[0]);
    assert!(worst[1] < 1e-7, "q_dot differs by {:e}", worst[1]);
    assert!(worst[2] < 1e-6, "q_ddot differs by {:e}", worst[2]);
    eprintln!(
        "paper robot: largest differences q {:.2e}, q_dot {:.2e}, q_ddot {:.2e}",
        worst[0], worst[1], worst[2]
    );
}

/// The hexarm's tool pose at `q`, for references the hexarm can reach.
fn tool_pose(m: &Model, frame: usize, q: &[f64]) -> (Vector3<f64>, [f64; 3]) {
    let mut data = m.data();
    forward_kinematics(m, &mut data, q);
    let t = frame_placement(m, &data, frame);
    (t.p, uam_model::math::euler_zyx(&t.r))
}

#[test]
fn on_the_hexarm_the_reference_is_consistent_with_the_kinematics() {
    let m = model("hexarm.urdf");
    let frame = m.frame_index("tool_frame").unwrap();
    let nv = m.nv();
    // Waypoints the hexarm reaches: the tool at poses of configurations with the body level.
    let mut a = home(&m);
    a[2] = 1.0;
    let mut b = a.clone();
    b[0] = 0.4;
    b[1] = -0.2;
    b[3] = 0.7;
    for (i, v) in b.iter_mut().enumerate().skip(6) {
        *v += 0.25 * if i % 2 == 0 { 1.0 } else { -1.0 };
    }
    let (pa, ea) = tool_pose(&m, frame, &a);
    let (pb, eb) = tool_pose(&m, frame, &b);
    let task = TaskTrajectory::new(vec![
        wp(0.0, pa.into(), ea),
        wp(3.0, pb.into(), eb),
        wp(6.0, pa.into(), ea),
    ])
    .unwrap();
    let mut t = ToolTrajectory::new(Arc::clone(&m), frame, task.clone(), &home(&m)).unwrap();
    t.check(f64::INFINITY, 1e-3, 0.05, &mut |_| Ok(())).unwrap();
    let mut data = m.data();
    let (mut q, mut qd, mut qdd) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
    let h = 1e-4;
    let (mut pose_err, mut twist_err, mut fd_rate, mut fd_acc) =
        (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    let mut peak_rate = 0.0_f64;
    for k in 1..60 {
        let tc = k as f64 * 0.1;
        // t - h, t, t + h in time order (the generator is warm-started in time order).
        let mut at = |tt: f64| {
            let (mut q, mut qd, mut qdd) = (vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]);
            let s = t.sample(tt, &mut q, &mut qd, &mut qdd).unwrap();
            (q, qd, qdd, s)
        };
        let (q0, qd0, _, _) = at(tc - h);
        let (q1, qd1, qdd1, s) = at(tc);
        let (q2, qd2, _, _) = at(tc + h);
        q.clone_from(&q1);
        qd.clone_from(&qd1);
        qdd.clone_from(&qdd1);
        forward_kinematics(&m, &mut data, &q);
        let placed = frame_placement(&m, &data, frame);
        pose_err = pose_err
            .max((placed.p - s.position).norm())
            .max((placed.r - s.rotation).norm());
        let j = frame_jacobian(&m, &mut data, &q, frame).clone();
        let v = &j * DVector::from_column_slice(&qd);
        let want = [s.velocity, s.angular_velocity];
        for r in 0..6 {
            twist_err = twist_err.max((v[r] - want[r / 3][r % 3]).abs());
        }
        for i in 0..nv {
            fd_rate = fd_rate.max(((q2[i] - q0[i]) / (2.0 * h) - qd[i]).abs());
            fd_acc = fd_acc.max(((qd2[i] - qd0[i]) / (2.0 * h) - qdd[i]).abs());
            peak_rate = peak_rate.max(qd[i].abs());
        }
        // Roll and pitch stay level.
        assert_eq!(
            (q[4], q[5], qd[4], qd[5], qdd[4], qdd[5]),
            (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        );
    }
    eprintln!(
        "hexarm: pose {pose_err:.2e}, twist {twist_err:.2e}, rates vs central differences \
         {fd_rate:.2e} (peak rate {peak_rate:.3}), accelerations {fd_acc:.2e}"
    );
    assert!(peak_rate > 0.1, "the reference moves");
    assert!(pose_err < 1e-8, "pose {pose_err:e}");
    assert!(twist_err < 1e-9, "twist {twist_err:e}");
    assert!(fd_rate < 1e-5, "rates vs differences {fd_rate:e}");
    assert!(fd_acc < 3e-4, "accelerations vs differences {fd_acc:e}");
}

#[test]
fn poses_out_of_reach_are_refused_naming_the_waypoint_or_segment() {
    let m = model("hexarm.urdf");
    let frame = m.frame_index("tool_frame").unwrap();
    let mut a = home(&m);
    a[2] = 1.0;
    a[6] = -0.3;
    let (pa, ea) = tool_pose(&m, frame, &a);
    assert!((ea[1] - (FRAC_PI_2 - 0.3)).abs() < 1e-12, "{ea:?}");
    // The tool's orientations with the body level are Rz(psi) Ry(theta): a ZYX roll phi of
    // 0.5 rad is out of reach of the planar arm (away from theta = pi/2, where phi is yaw).
    let rolled = [ea[0], ea[1], ea[2] + 0.5];
    let task =
        TaskTrajectory::new(vec![wp(0.0, pa.into(), ea), wp(2.0, pa.into(), rolled)]).unwrap();
    match ToolTrajectory::new(Arc::clone(&m), frame, task, &home(&m)) {
        Err(ControlError::UnreachableWaypoint {
            index: 1, detail, ..
        }) => {
            assert!(detail.contains("tool_frame"), "{detail}");
        }
        other => panic!("expected waypoint 1 out of reach, got {other:?}"),
    }
    // A line from the reachable pose straight down through the floor: the base follows the
    // tool down until the tool meets the ground.
    let task = TaskTrajectory::new(vec![wp(0.0, pa.into(), ea)]).unwrap();
    let down: PathSegment = toml::from_str(&format!(
        r#"
        type = "line"
        start = [{}, {}, {}]
        end = [{}, {}, -0.5]
        max_speed = 1.0
        max_acceleration = 1.0
        orientation = {{ mode = "fixed", euler_zyx = [{}, {}, {}] }}
        "#,
        pa.x, pa.y, pa.z, pa.x, pa.y, ea[0], ea[1], ea[2]
    ))
    .unwrap();
    let mut t = ToolTrajectory::new(Arc::clone(&m), frame, task, &home(&m))
        .unwrap()
        .with_path(TaskPath::new(&[down]).unwrap())
        .unwrap();
    match t.check(f64::INFINITY, 1e-3, 0.05, &mut |_| Ok(())) {
        Err(ControlError::UnreachablePath {
            segment: 0, detail, ..
        }) => {
            assert!(detail.contains("ground"), "{detail}");
        }
        other => panic!("expected the path refused at the ground, got {other:?}"),
    }
}
