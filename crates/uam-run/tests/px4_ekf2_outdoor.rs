//! PX4's EKF2 outdoors (feature `px4-ekf2`): the first 15 s of `scenes/outdoor.toml` (GNSS
//! at 10 Hz, 100 ms late, 0.5 m; magnetometer; barometer) with `[estimator] type =
//! "px4-ekf2"`, on the scene's own engine (Rapier), fly on EKF2's estimate past the grasp.
//! Two alignments: EKF2's own pre-roll (exact samples, lasting until it fuses GNSS position
//! and velocity and the barometer, so the estimate is valid from the start) and the scene's
//! ground pre-roll (`[estimator] pre_roll`: the real sensors at rest, valid before take-off).
//! Either way its position then stays within [`POSITION_BOUND`] of the
//! engine's truth on every axis at every logged period (100 Hz), and its tilt within
//! [`TILT_RMS_BOUND`] RMS. Before the fix (an 18.8 s gap in EKF2's clock after the pre-roll,
//! PX4's default gyro-bias prior and GNSS velocity floor) the run crashed at 12.3 s with a
//! tilt error of 0.12 rad RMS and a height error of 0.44 m RMS.
#![cfg(feature = "px4-ekf2")]

mod common;

use std::path::PathBuf;

use uam_run::simulate::Overrides;

/// The largest position error allowed on any axis at any period (m): GNSS's 0.5 m / 1 m
/// noise averaged by the filter (seed 2025: 0.16 m at worst, 0.03-0.06 m RMS).
const POSITION_BOUND: f64 = 0.3;

/// The largest RMS tilt error allowed per axis (rad): seed 2025 gives 0.010 and 0.018 rad
/// over these 15 s (0.12 rad before the fix).
const TILT_RMS_BOUND: f64 = 0.03;

/// `scenes/outdoor.toml` with `type = "px4-ekf2"` added to its `[estimator]` table; with
/// `scene_pre_roll` false also without the scene's ground pre-roll (EKF2 then runs its own
/// of exact samples).
fn ekf2_scene(scene_pre_roll: bool) -> PathBuf {
    let mut typed = false;
    let mut pre_roll = false;
    let path = common::scene_copy(
        "outdoor.toml",
        &format!("outdoor_px4_ekf2_{scene_pre_roll}"),
        |line, out| {
            if line.starts_with("pre_roll =") {
                pre_roll = true;
                if !scene_pre_roll {
                    return;
                }
            }
            out.push_str(line);
            out.push('\n');
            if line.starts_with("[estimator]") {
                out.push_str("type = \"px4-ekf2\"\n");
                typed = true;
            }
        },
    );
    assert!(typed, "no [estimator] table");
    assert!(pre_roll, "the scene sets no pre_roll");
    path
}

/// EKF2's own pre-roll (exact samples until it fuses GNSS and the barometer): valid from
/// the run's start.
#[test]
fn ekf2_flies_the_outdoor_scene_with_its_position_within_the_bound() {
    flies_within_the_bound(false);
}

/// The scene's ground pre-roll (the real sensors at rest, `[estimator] pre_roll = 30`):
/// EKF2 is valid before take-off and flies within the same bounds.
#[test]
fn ekf2_aligned_by_the_scenes_ground_pre_roll_flies_within_the_bound() {
    flies_within_the_bound(true);
}

fn flies_within_the_bound(scene_pre_roll: bool) {
    let duration = 15.0;
    let o = Overrides {
        duration: Some(duration),
        ..Overrides::default()
    };
    let (summary, frames) = common::run(&ekf2_scene(scene_pre_roll), &o);
    assert!(summary.complete, "{:?}", summary.stop);
    let e = summary
        .estimation
        .as_ref()
        .expect("the estimator's summary");
    assert_eq!(e.estimator, "px4-ekf2");
    if scene_pre_roll {
        // PX4's 10 s of GNSS checks, then valid: about 20 s before take-off.
        assert_eq!(e.pre_roll_s, Some(30.0));
        let from = e.valid_from_s.expect("valid");
        assert!((-25.0..-5.0).contains(&from), "valid from {from} s");
        assert_eq!(e.valid_periods, e.periods, "valid over the whole run");
    } else {
        assert_eq!(e.pre_roll_s, None);
        assert_eq!(
            e.valid_from_s,
            Some(0.0),
            "valid from the start: the pre-roll waits for GNSS fusion"
        );
    }
    let mut worst = [0.0f64; 3];
    let mut n = 0;
    for f in &frames {
        let ob = f.onboard.as_ref().expect("onboard frames");
        let truth = f.q.fixed_rows::<3>(0);
        n += 1;
        for k in 0..3 {
            worst[k] = worst[k].max((truth[k] - ob.estimate.position[k]).abs());
        }
    }
    let rms = |k: &str| e.rms_error.get(k).unwrap();
    eprintln!(
        "EKF2 on outdoor.toml (scene pre-roll {scene_pre_roll}), {duration} s, {n} periods: worst position error {worst:?} m; rms x {:.3} y {:.3} z {:.3} m, tilt {:.4} {:.4} rad",
        rms("x"),
        rms("y"),
        rms("z"),
        rms("att_x"),
        rms("att_y")
    );
    assert!(n > 1000, "{n} logged periods");
    assert!(
        worst.iter().all(|w| *w <= POSITION_BOUND),
        "worst position error {worst:?} m beyond {POSITION_BOUND} m"
    );
    assert!(
        rms("att_x") <= TILT_RMS_BOUND && rms("att_y") <= TILT_RMS_BOUND,
        "tilt rms {} {} rad beyond {TILT_RMS_BOUND} rad",
        rms("att_x"),
        rms("att_y")
    );
}

/// PX4 uses GNSS only once a fix passes its checks (`EKF2_REQ_NSATS`: at least 6
/// satellites): a receiver reporting 5 is never fused, so EKF2 is never valid; the same
/// scene with the default 16, or with the scene lowering the requirement to 4
/// (`[estimator.px4] EKF2_REQ_NSATS = 4`), is valid before take-off.
#[test]
fn ekf2_refuses_fixes_with_too_few_satellites_unless_the_scene_lowers_its_check() {
    let valid_from = |satellites: u32, required: Option<u32>| {
        let path = common::scene_copy(
            "outdoor.toml",
            &format!("outdoor_px4_ekf2_sats_{satellites}_{required:?}"),
            |line, out| {
                if line.starts_with("[estimator.initial_std]")
                    && let Some(n) = required
                {
                    out.push_str(&format!("[estimator.px4]\nEKF2_REQ_NSATS = {n}\n\n"));
                }
                out.push_str(line);
                out.push('\n');
                if line.starts_with("[estimator]") {
                    out.push_str("type = \"px4-ekf2\"\n");
                }
                if line.starts_with("[sensors.gnss]") {
                    out.push_str(&format!("satellites = {satellites}\n"));
                }
            },
        );
        let o = Overrides {
            duration: Some(0.5),
            engine: Some(uam_run::scene::EngineKind::Analytic),
            ..Overrides::default()
        };
        let (s, _) = common::run(&path, &o);
        s.estimation.expect("estimation").valid_from_s
    };
    let with_16 = valid_from(16, None);
    assert!(with_16.is_some_and(|t| t < 0.0), "{with_16:?}");
    assert_eq!(valid_from(5, None), None, "fixes of 5 satellites fused");
    let lowered = valid_from(5, Some(4));
    assert!(lowered.is_some_and(|t| t < 0.0), "{lowered:?}");
}
