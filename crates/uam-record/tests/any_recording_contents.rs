//! The recording of a run of any robot (`AnyRecorder`), read back with Rerun's own decoder: the
//! project's hexarm with its rotors tilted (six rotors on their own axes, a 3-joint arm with a
//! prismatic joint) holds every documented entity, sized and named by its model, at the
//! documented rates; the link poses are the generic model's forward kinematics and the thrust
//! arrows run along each rotor's own axis; frames of another robot's sizes are refused.

mod common;

use std::path::Path;
use std::sync::Arc;

use nalgebra::Vector3;
use uam_model::aerial_robot::AerialRobot;
use uam_model::math::{Transform, rotation_zyx};
use uam_model::multibody::{forward_kinematics, frame_placement};
use uam_model::record::AerialFrame;
use uam_record::{
    AnyRecorder, EE_PATH_ACTUAL, EE_PATH_DESIRED, GROUND, RecordError, RecordOptions, RecordSink,
    SIM_TIME, THRUST, WIND, WORLD, WORLD_AXES, link_path, plot_path,
};

/// 2 s at 1 kHz, both ends included.
const FRAMES: usize = 2001;
const DT: f64 = 1e-3;

fn hexarm() -> Arc<AerialRobot> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robot");
    Arc::new(
        AerialRobot::load(
            &dir.join("hexarm.urdf"),
            Some(&dir.join("hexarm_tilted.toml")),
        )
        .expect("the hexarm loads"),
    )
}

/// Frame `i`'s coordinates: a slow drift of the base with some tilt, the arm swinging and
/// extending.
fn q(i: usize) -> Vec<f64> {
    let t = i as f64 * DT;
    let s = (1.3 * t).sin();
    vec![
        0.1 * s,
        -0.05 * t,
        1.0 + 0.02 * s,
        0.3 * t,
        0.1 * s,
        -0.05,
        0.4 * s,
        -0.3 + 0.2 * s,
        0.02 * t,
    ]
}

/// Frame `i`'s thrusts (N): each rotor its own.
fn thrusts(i: usize) -> Vec<f64> {
    (0..6)
        .map(|k| 4.0 + 0.1 * k as f64 + 1e-4 * i as f64)
        .collect()
}

/// Records the synthetic run; the recorder's figures.
fn record(path: &Path, robot: &Arc<AerialRobot>, tool: usize) -> uam_record::RecordStats {
    let mut rec = AnyRecorder::create(
        RecordSink::File(path.into()),
        Arc::clone(robot),
        Some(tool),
        RecordOptions::default(),
    )
    .expect("the recording opens");
    let zeros = vec![0.0; 9];
    for i in 0..FRAMES {
        let (q, f) = (q(i), thrusts(i));
        let frame = AerialFrame {
            time: i as f64 * DT,
            q: &q,
            q_ref: &zeros,
            qd: &zeros,
            thrusts: &f,
            efforts: &[0.1, -0.2, 0.3],
            wind: Vector3::new(0.5, 0.0, 0.0),
        };
        let p = Vector3::new(0.01 * i as f64 * DT, 0.0, 0.7);
        rec.log_frame(
            i as u64,
            &frame,
            Some(&[p, p + Vector3::new(0.002, 0.0, 0.0)]),
        )
        .expect("a frame logs");
    }
    rec.finish().expect("the recording closes")
}

fn slash(p: &str) -> String {
    format!("/{}", p.trim_start_matches('/'))
}

#[test]
fn a_hexarm_recording_holds_its_links_rotors_and_coordinates() {
    let robot = hexarm();
    let tool = robot.model.frame_index("tool_frame").expect("a tool frame");
    let rrd = common::temp_rrd("any_hexarm.rrd");
    let stats = record(rrd.path(), &robot, tool);
    let c = common::read(rrd.path());
    assert_eq!(stats.frames, FRAMES as u64);
    // 2 s at 100 Hz, both ends: 201 transforms; the series at 1 kHz: every frame.
    assert_eq!(stats.transform_ticks, 201);
    assert_eq!(stats.scalar_rows, FRAMES as u64);
    assert!(
        stats.skipped_visuals.is_empty(),
        "{:?}",
        stats.skipped_visuals
    );
    for path in [WORLD, WORLD_AXES, GROUND] {
        assert!(c.entities[&slash(path)].has_static, "{path}");
    }
    let links = [
        "base_link",
        "arm_mount",
        "upper_arm",
        "forearm",
        "slider",
        "finger_left",
        "finger_right",
        "tool_frame",
    ];
    for link in links {
        let e = &c.entities[&slash(&link_path(link))];
        assert_eq!(e.points(SIM_TIME), 201, "{link}");
    }
    // Every URDF visual is drawn under its link (the hexarm's base has several).
    let visuals = c
        .entities
        .keys()
        .filter(|k| k.starts_with("/world/robot/") && k.contains("/visual_"))
        .count();
    let want: usize = robot.visuals.iter().map(Vec::len).sum();
    assert!(want >= 7, "{want}");
    assert_eq!(visuals, want);
    for path in [THRUST, WIND] {
        assert_eq!(c.entities[&slash(path)].points(SIM_TIME), 201, "{path}");
    }
    for path in [EE_PATH_ACTUAL, EE_PATH_DESIRED] {
        assert!(c.entities[&slash(path)].rows > 0, "{path}");
    }
    // The series, named by the model: every coordinate, rotor and joint.
    let names = robot.model.coordinates().names();
    let mut series: Vec<String> = Vec::new();
    for group in ["q", "q_ref", "q_dot"] {
        series.extend(names.iter().map(|n| plot_path(group, n)));
    }
    series.extend((0..6).map(|i| plot_path("thrust", &format!("rotor_{i}"))));
    series.extend(["shoulder", "elbow", "extension"].map(|n| plot_path("effort", n)));
    series.push(plot_path("tool", "error"));
    for s in &series {
        let e = &c.entities[&slash(s)];
        assert_eq!(e.points(SIM_TIME), FRAMES, "{s}");
        assert!(e.has_static, "{s}: its legend");
    }
    let plotted = c
        .entities
        .keys()
        .filter(|k| k.starts_with("/plots/"))
        .count();
    assert_eq!(plotted, series.len(), "{:?}", c.entities.keys());
}

#[test]
fn link_poses_are_the_models_kinematics_and_thrusts_follow_each_rotors_axis() {
    let robot = hexarm();
    let tool = robot.model.frame_index("tool_frame").expect("a tool frame");
    let rrd = common::temp_rrd("any_hexarm_values.rrd");
    record(rrd.path(), &robot, tool);
    // The last transform tick is the last frame's (t = 2 s).
    let last = FRAMES - 1;
    let q = q(last);
    let mut data = robot.model.data();
    forward_kinematics(&robot.model, &mut data, &q);
    for link in ["tool_frame", "slider", "base_link"] {
        let rows = common::rows_f32x3(
            rrd.path(),
            &slash(&link_path(link)),
            "Transform3D:translation",
        );
        assert_eq!(rows.len(), 201, "{link}");
        let got = rows.last().unwrap()[0];
        let want = frame_placement(&robot.model, &data, robot.model.frame_index(link).unwrap()).p;
        for k in 0..3 {
            assert!(
                (f64::from(got[k]) - want[k]).abs() < 1e-6,
                "{link}: {got:?} vs {want}"
            );
        }
    }
    // Arrows: from each hub, along the rotor's own (tilted) axis, 0.05 m per N.
    let base = Transform::new(
        rotation_zyx(q[3], q[4], q[5]),
        Vector3::new(q[0], q[1], q[2]),
    );
    let f = thrusts(last);
    let vectors = common::rows_f32x3(rrd.path(), &slash(THRUST), "Arrows3D:vectors");
    let origins = common::rows_f32x3(rrd.path(), &slash(THRUST), "Arrows3D:origins");
    let (v, o) = (vectors.last().unwrap(), origins.last().unwrap());
    assert_eq!((v.len(), o.len()), (6, 6));
    let mut tilted = 0;
    for (k, r) in robot.rotors.rotors().iter().enumerate() {
        let want_v = base.r * r.axis * (f[k] * 0.05);
        let want_o = base.apply(&r.position);
        for j in 0..3 {
            assert!((f64::from(v[k][j]) - want_v[j]).abs() < 1e-6, "rotor {k}");
            assert!((f64::from(o[k][j]) - want_o[j]).abs() < 1e-6, "rotor {k}");
        }
        if r.axis.z < 0.99 {
            tilted += 1;
        }
    }
    assert_eq!(tilted, 6, "hexarm_tilted.toml tilts every rotor");
}

#[test]
fn a_frame_of_other_sizes_is_refused_naming_what_differs() {
    let robot = hexarm();
    let rrd = common::temp_rrd("any_hexarm_sizes.rrd");
    let mut rec = AnyRecorder::create(
        RecordSink::File(rrd.path().into()),
        Arc::clone(&robot),
        None,
        RecordOptions::default(),
    )
    .expect("the recording opens");
    let q = vec![0.0; 9];
    let paper = vec![0.0; 8];
    let four = [1.0; 4];
    let bad = AerialFrame {
        time: 0.0,
        q: &q,
        q_ref: &q,
        qd: &q,
        thrusts: &four,
        efforts: &[0.0; 3],
        wind: Vector3::zeros(),
    };
    let e = rec.log_frame(0, &bad, None).unwrap_err();
    assert!(matches!(e, RecordError::InvalidFrame { .. }), "{e}");
    assert!(
        e.to_string().contains("thrusts has 4 values, the robot 6"),
        "{e}"
    );
    let bad = AerialFrame {
        q: &paper,
        thrusts: &[1.0; 6],
        ..bad
    };
    let e = rec.log_frame(0, &bad, None).unwrap_err();
    assert!(e.to_string().contains("q has 8 values, the robot 9"), "{e}");
    // A tool position where the recording has no tool frame.
    let good = AerialFrame { q: &q, ..bad };
    let p = Vector3::zeros();
    let e = rec.log_frame(0, &good, Some(&[p, p])).unwrap_err();
    assert!(
        e.to_string().contains("the recording has no tool frame"),
        "{e}"
    );
    rec.log_frame(0, &good, None)
        .expect("a frame of the robot's sizes logs");
    rec.finish().expect("closes");
}
