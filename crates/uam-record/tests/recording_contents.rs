//! A recording of a short synthetic run, read back with Rerun's own decoder, holds every
//! documented entity on both timelines, at the documented rates, up to the last frame.

mod common;

use uam_record::{
    EE_PATH_ACTUAL, EE_PATH_DESIRED, EVENTS, GROUND, PAYLOAD, Q_NAMES, RecordOptions, RecordSink,
    SIM_TIME, STEP, TASK_ERROR_NAMES, THRUST, U_LIMIT_NAMES, U_NAMES, WIND, WORLD, WORLD_AXES,
    link_path, plot_path, record_run,
};

/// 2 s at 1 kHz, both ends included.
const FRAMES: usize = 2001;
const DT: f64 = 1e-3;

fn slash(p: &str) -> String {
    if p.starts_with('/') {
        p.to_string()
    } else {
        format!("/{p}")
    }
}

fn record(name: &str, options: RecordOptions) -> (common::Contents, uam_record::RecordStats) {
    let path = common::temp_rrd(name);
    let stats = record_run(
        RecordSink::File(path.path().into()),
        &common::robot(),
        &common::layout(),
        &common::frames(FRAMES, DT),
        &common::events(),
        options,
    )
    .expect("recording succeeds");
    assert_eq!(
        stats.file_bytes,
        Some(std::fs::metadata(path.path()).expect("file exists").len())
    );
    (common::read(path.path()), stats)
}

#[test]
fn every_documented_entity_is_present() {
    let (c, stats) = record("entities.rrd", RecordOptions::default());
    let robot = common::robot();
    let mut expected: Vec<String> = vec![
        WORLD.into(),
        WORLD_AXES.into(),
        GROUND.into(),
        "world/stands/pick".into(),
        "world/stands/place".into(),
        PAYLOAD.into(),
        THRUST.into(),
        WIND.into(),
        EE_PATH_ACTUAL.into(),
        EE_PATH_DESIRED.into(),
        EVENTS.into(),
        "plots/contact_force".into(),
        "plots/saturated".into(),
    ];
    for link in &robot.links {
        expected.push(link_path(&link.name));
        for k in 0..link.visuals.len() {
            expected.push(format!("{}/visual_{k}", link_path(&link.name)));
        }
    }
    for n in Q_NAMES {
        for g in ["q", "q_des", "disturbance"] {
            expected.push(plot_path(g, n));
        }
    }
    expected.extend(TASK_ERROR_NAMES.iter().map(|n| plot_path("task_error", n)));
    expected.extend(U_NAMES.iter().map(|n| plot_path("u", n)));
    expected.extend(U_LIMIT_NAMES.iter().map(|n| plot_path("u_limit", n)));
    let missing: Vec<String> = expected
        .iter()
        .map(|p| slash(p))
        .filter(|p| !c.entities.contains_key(p))
        .collect();
    assert!(
        missing.is_empty(),
        "missing {missing:?}; present {:?}",
        c.entities.keys()
    );
    assert!(
        stats.skipped_visuals.is_empty(),
        "{:?}",
        stats.skipped_visuals
    );
    assert!(
        c.has_blueprint,
        "the default layout is sent with the recording"
    );
    // Static geometry is static, the robot base moves.
    assert!(c.entities["/world/ground"].has_static);
    assert!(c.entities["/world/robot/base_link/visual_0"].has_static);
    assert!(c.entities["/world/robot/base_link"].rows > 0);
}

#[test]
fn both_timelines_exist_and_end_at_the_last_frame() {
    let (c, _) = record("timelines.rrd", RecordOptions::default());
    assert!(c.timelines.contains(SIM_TIME), "{:?}", c.timelines);
    assert!(c.timelines.contains(STEP), "{:?}", c.timelines);
    assert!(!c.timelines.contains("log_time"), "{:?}", c.timelines);
    let x = &c.entities[&slash(&plot_path("q", "x"))];
    let last_ns = *x.times[SIM_TIME].last().expect("times");
    assert!(
        (last_ns as f64 * 1e-9 - 2.0).abs() < 1e-6,
        "last sim_time {last_ns} ns"
    );
    assert_eq!(*x.times[STEP].last().expect("steps"), (FRAMES - 1) as i64);
    let base = &c.entities[&slash(&link_path("base_link"))];
    let last_ns = *base.times[SIM_TIME].last().expect("times");
    assert!((last_ns as f64 * 1e-9 - 2.0).abs() < 1e-6);
    // Events are at their own times.
    let events = &c.entities["/events"];
    let event_times: Vec<f64> = events.times[SIM_TIME]
        .iter()
        .map(|&t| t as f64 * 1e-9)
        .collect();
    assert_eq!(event_times.len(), common::events().len());
    for (got, e) in event_times.iter().zip(common::events()) {
        assert!((got - e.time).abs() < 1e-9, "{got} vs {}", e.time);
    }
}

#[test]
fn transform_and_scalar_counts_follow_the_rates() {
    let (c, stats) = record("rates_default.rrd", RecordOptions::default());
    // 2 s at 100 Hz, both ends: 201 transforms; scalars at 1 kHz: every frame.
    for path in [
        link_path("base_link"),
        link_path("link_2"),
        THRUST.into(),
        WIND.into(),
        PAYLOAD.into(),
    ] {
        let e = &c.entities[&slash(&path)];
        assert_eq!(e.points(SIM_TIME), 201, "{path}");
        assert_eq!(e.points(STEP), 201, "{path}");
    }
    assert_eq!(stats.transform_ticks, 201);
    for path in [
        plot_path("q", "x"),
        plot_path("u", "F1"),
        "plots/saturated".into(),
    ] {
        let e = &c.entities[&slash(&path)];
        assert_eq!(e.points(SIM_TIME), FRAMES, "{path}");
        assert_eq!(e.rows, FRAMES, "{path}");
    }
    // Limits at 1 Hz: t = 0, 1, 2.
    assert_eq!(
        c.entities[&slash(&plot_path("u_limit", "F_max"))].points(SIM_TIME),
        3
    );

    let options = RecordOptions {
        transform_rate_hz: 30.0,
        scalar_rate_hz: 250.0,
        ..RecordOptions::default()
    };
    let (c, stats) = record("rates_custom.rrd", options);
    // floor(2 s * 30 Hz) + 1 = 61 periods; 250 Hz: 501.
    assert_eq!(c.entities["/world/robot/base_link"].points(SIM_TIME), 61);
    assert_eq!(
        c.entities[&slash(&plot_path("q", "theta1"))].points(SIM_TIME),
        501
    );
    assert_eq!(stats.scalar_rows, 501);
}

#[test]
fn a_scalar_rate_above_the_frame_rate_logs_every_frame() {
    let options = RecordOptions {
        scalar_rate_hz: 5000.0,
        ..RecordOptions::default()
    };
    let (c, _) = record("rates_capped.rrd", options);
    assert_eq!(
        c.entities[&slash(&plot_path("q", "x"))].points(SIM_TIME),
        FRAMES
    );
}

/// A copy of the bundled robot whose hull is drawn by the unit-cube Collada fixture scaled to
/// the hull's box: the recording holds the hull visual as a `Mesh3D` (positions, triangles,
/// normals) where the bundled robot's holds a `Boxes3D`, and nothing is skipped.
#[test]
fn a_mesh_visual_is_recorded_as_a_mesh3d() {
    let dir = std::env::temp_dir().join(format!("uam-record-mesh-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    let bundled = uam_model::bundled_robot_path();
    let urdf = std::fs::read_to_string(&bundled).unwrap();
    let hull = r#"<geometry><box size="0.14 0.14 0.05"/></geometry>"#;
    let at = urdf.find(hull).expect("the bundled hull's box");
    assert!(
        urdf[..at].contains(r#"<visual name="hull">"#),
        "the visual comes first"
    );
    let mesh = r#"<geometry><mesh filename="meshes/cube.dae" scale="0.14 0.14 0.05"/></geometry>"#;
    std::fs::write(dir.join("robot.urdf"), urdf.replacen(hull, mesh, 1)).unwrap();
    std::fs::copy(bundled.with_extension("toml"), dir.join("robot.toml")).unwrap();
    std::fs::copy(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../uam-model/tests/fixtures/meshes/cube.dae"),
        dir.join("meshes/cube.dae"),
    )
    .unwrap();
    let robot = uam_model::RobotModel::load(dir.join("robot.urdf")).unwrap();
    let record = |robot: &uam_model::RobotModel, name: &str| {
        let path = common::temp_rrd(name);
        let stats = record_run(
            RecordSink::File(path.path().into()),
            robot,
            &common::layout(),
            &common::frames(11, DT),
            &[],
            RecordOptions::default(),
        )
        .expect("recording succeeds");
        (common::read(path.path()), stats)
    };
    let hull_components = |c: &common::Contents| {
        c.entities[&slash(&format!("{}/visual_0", link_path("base_link")))]
            .components
            .clone()
    };
    let (c, stats) = record(&robot, "mesh-visual.rrd");
    assert!(
        stats.skipped_visuals.is_empty(),
        "{:?}",
        stats.skipped_visuals
    );
    let got = hull_components(&c);
    for field in ["vertex_positions", "triangle_indices", "vertex_normals"] {
        assert!(
            got.iter()
                .any(|n| n.starts_with("Mesh3D") && n.ends_with(field)),
            "no Mesh3D {field}: {got:?}"
        );
    }
    assert!(!got.iter().any(|n| n.starts_with("Boxes3D")), "{got:?}");
    let (c, _) = record(&common::robot(), "box-visual.rrd");
    let want = hull_components(&c);
    assert!(
        want.iter().any(|n| n.starts_with("Boxes3D"))
            && !want.iter().any(|n| n.starts_with("Mesh3D")),
        "{want:?}"
    );
}
