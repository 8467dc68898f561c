//! A run with onboard sensing and actuator dynamics, recorded with the options that ask for
//! them, holds the estimated pose and paths, each state's error with its 3-sigma bounds and
//! the rotor speeds; recorded without them, the same frames give exactly the entities and
//! rows of a paper-mode recording (nothing is added to the runs that do not ask). The true
//! disturbance likewise, only with its option.

mod common;

use uam_model::estimation_error::{BOUNDED, ESTIMATED};
use uam_record::{
    DISTURBANCE_TRUE_GROUP, ESTIMATE_PATH, ESTIMATE_POSE, ESTIMATE_TRUE_PATH, Q_NAMES,
    ROTOR_SPEED_NAMES, RecordOptions, RecordSink, SIM_TIME, plot_path, record_run,
};

/// 2 s at 1 kHz, both ends included.
const FRAMES: usize = 2001;
const DT: f64 = 1e-3;

fn record(
    name: &str,
    frames: &[uam_model::record::Frame],
    options: RecordOptions,
) -> common::Contents {
    let path = common::temp_rrd(name);
    record_run(
        RecordSink::File(path.path().into()),
        &common::robot(),
        &common::layout(),
        frames,
        &common::events(),
        options,
    )
    .expect("recording succeeds");
    common::read(path.path())
}

fn onboard_frames() -> Vec<uam_model::record::Frame> {
    common::frames(FRAMES, DT)
        .iter()
        .map(common::with_onboard)
        .collect()
}

fn slash(p: &str) -> String {
    format!("/{p}")
}

#[test]
fn the_estimate_and_the_rotor_speeds_are_recorded_when_asked() {
    let options = RecordOptions {
        estimate: true,
        rotor_speeds: true,
        ..RecordOptions::default()
    };
    let c = record("onboard.rrd", &onboard_frames(), options);
    for p in [ESTIMATE_POSE, ESTIMATE_PATH, ESTIMATE_TRUE_PATH] {
        assert!(
            c.entities.contains_key(&slash(p)),
            "{p}: {:?}",
            c.entities.keys()
        );
    }
    // The estimated pose at the transform rate (100 Hz over 2 s, both ends), its axes static.
    let pose = &c.entities[&slash(ESTIMATE_POSE)];
    assert_eq!(pose.points(SIM_TIME), 201);
    assert!(pose.has_static);
    assert!(c.entities[&slash(ESTIMATE_TRUE_PATH)].rows > 0);
    for state in &ESTIMATED[..BOUNDED] {
        for leaf in ["error", "plus_3sigma", "minus_3sigma"] {
            let p = slash(&format!("{}/{leaf}", plot_path("estimate", state)));
            let e = c.entities.get(&p).unwrap_or_else(|| panic!("{p} missing"));
            assert_eq!(e.points(SIM_TIME), FRAMES, "{p}");
            assert!(e.has_static, "{p}: its legend");
        }
    }
    assert_eq!(
        c.entities[&slash(&plot_path("estimate", "valid"))].points(SIM_TIME),
        FRAMES
    );
    // Rotor speeds from the first frame that has them (the second).
    for n in ROTOR_SPEED_NAMES {
        let p = slash(&plot_path("rotor_speeds", n));
        assert_eq!(c.entities[&p].points(SIM_TIME), FRAMES - 1, "{p}");
    }
    // Joint states have no bound: no series for them.
    assert!(!c.entities.contains_key(&slash(&format!(
        "{}/error",
        plot_path("estimate", "theta1")
    ))));
}

#[test]
fn without_the_options_nothing_is_added_to_a_paper_recording() {
    let paper = record(
        "paper.rrd",
        &common::frames(FRAMES, DT),
        RecordOptions::default(),
    );
    let onboard = record(
        "onboard_off.rrd",
        &onboard_frames(),
        RecordOptions::default(),
    );
    let keys = |c: &common::Contents| c.entities.keys().cloned().collect::<Vec<_>>();
    assert_eq!(keys(&paper), keys(&onboard));
    for (path, e) in &paper.entities {
        let o = &onboard.entities[path];
        assert_eq!((e.rows, e.has_static), (o.rows, o.has_static), "{path}");
        assert_eq!(e.times, o.times, "{path}");
    }
    assert!(
        paper
            .entities
            .keys()
            .all(|k| !k.contains("estimate") && !k.contains("rotor_speeds")),
        "{:?}",
        paper.entities.keys()
    );
}

/// Frames with a true disturbance from the second on (the first has no period behind it), as
/// the engine measures it with `[outputs] disturbance = true`.
fn disturbance_frames() -> Vec<uam_model::record::Frame> {
    common::frames(FRAMES, DT)
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let mut f = *f;
            f.disturbance_true = (i > 0).then(|| f.disturbance * 0.5);
            f
        })
        .collect()
}

#[test]
fn the_true_disturbance_is_recorded_when_asked_and_only_then() {
    let on = record(
        "disturbance_on.rrd",
        &disturbance_frames(),
        RecordOptions {
            disturbance_true: true,
            ..RecordOptions::default()
        },
    );
    for n in Q_NAMES {
        let p = slash(&plot_path(DISTURBANCE_TRUE_GROUP, n));
        let e = on
            .entities
            .get(&p)
            .unwrap_or_else(|| panic!("{p} missing: {:?}", on.entities.keys()));
        // From the first frame that has it (the second), at the scalar rate (every frame).
        assert_eq!(e.points(SIM_TIME), FRAMES - 1, "{p}");
        assert!(e.has_static, "{p}: its legend");
    }
    let off = record(
        "disturbance_off.rrd",
        &disturbance_frames(),
        RecordOptions::default(),
    );
    assert!(
        off.entities
            .keys()
            .all(|k| !k.contains(DISTURBANCE_TRUE_GROUP)),
        "{:?}",
        off.entities.keys()
    );
}
