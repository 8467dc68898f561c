//! Scenes with `actuators = "dynamic"` (30 ms rotor motors, 8 ms joint servos: the bundled
//! robot's `[rotors.dynamics]` and `[servos]`): the hover scene stays stable on both engines,
//! its tracking close to the ideal actuators', the frames carry the rotor speeds within their
//! limit, and a scene without the key runs exactly as before.

mod common;

use uam_run::simulate::{Overrides, prepare, simulate};
use uam_sim::run_types::{CollectFrames, RunOutput};

/// Runs `scenes/hover.toml` for `seconds` on `engine` with `extra` lines at the top.
fn hover(engine: &str, extra: &str, seconds: f64) -> (RunOutput, Vec<uam_model::record::Frame>) {
    let r = common::root();
    let text = std::fs::read_to_string(r.join("scenes/hover.toml"))
        .unwrap()
        .replace(
            "engine = \"rapier\"",
            &format!("engine = \"{engine}\"\n{extra}"),
        );
    let tmp = std::env::temp_dir().join(format!(
        "uam-actuators-{}-{engine}-{}.toml",
        std::process::id(),
        extra.len()
    ));
    std::fs::write(&tmp, text).unwrap();
    let o = Overrides {
        duration: Some(seconds),
        ..Overrides::default()
    };
    let p = prepare(&tmp, Some(&r.join("robot/aerial_manipulator.urdf")), &o).unwrap();
    let mut frames = CollectFrames::default();
    let out = simulate(&p, &mut frames).unwrap();
    std::fs::remove_file(tmp).ok();
    (out, frames.0)
}

fn position_rms(out: &RunOutput) -> f64 {
    let r = out.stats.rms();
    (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt()
}

fn check_hover(engine: &str, seconds: f64) {
    let (ideal, ideal_frames) = hover(engine, "", seconds);
    let (dynamic, frames) = hover(
        engine,
        "actuators = \"dynamic\"\ncommand_delay = 2",
        seconds,
    );
    assert!(dynamic.stop.is_complete(), "{engine}: {:?}", dynamic.stop);
    assert!(ideal_frames.iter().all(|f| f.rotor_speeds.is_none()));
    assert!(
        frames[0].rotor_speeds.is_none(),
        "no period before the first row"
    );
    let speed_max = 700.0;
    for f in &frames[1..] {
        let s = f.rotor_speeds.expect("rotor speeds after the first period");
        assert!(
            s.actual
                .iter()
                .chain(&s.commanded)
                .all(|w| (0.0..=speed_max).contains(w))
        );
    }
    let (e_ideal, e_dyn) = (position_rms(&ideal), position_rms(&dynamic));
    println!(
        "{engine} hover {seconds} s: body position RMS error ideal {e_ideal:.3e} m, dynamic (30 ms motors, 2 periods delay) {e_dyn:.3e} m"
    );
    // Stable and close: the body stays within 2 cm RMS of its reference, as the ideal run does
    // to within 1 cm more.
    assert!(
        e_dyn < 0.02 && e_dyn < e_ideal + 0.01,
        "{engine}: {e_dyn} vs {e_ideal}"
    );
    let last = frames.last().unwrap().q;
    assert!(
        last[4].abs() < 0.1 && last[5].abs() < 0.1,
        "level at the end: {last:?}"
    );
}

#[test]
fn hover_with_30_ms_motors_stays_stable_on_the_analytic_engine() {
    check_hover("analytic", 5.0);
}

#[test]
fn hover_with_30_ms_motors_stays_stable_on_rapier() {
    check_hover("rapier", 1.5);
}
