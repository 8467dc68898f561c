//! `uam run --rerun` and `uam render`: a recording and a video of a scene, also replayed from
//! a saved run. Rendering needs a graphics adapter (Mesa's CPU drivers are enough; `.ci/run`
//! installs them).

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::{ok_json, tmp, uam_command};

fn uam(args: &[&str]) -> Output {
    uam_command(args)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("uam runs")
}

#[test]
fn run_saves_a_rerun_recording() {
    let d = tmp("rerun");
    let rrd = d.join("hover.rrd");
    ok_json(&uam(&[
        "run",
        "scenes/hover.toml",
        "--out",
        d.join("out").to_str().unwrap(),
        "--duration",
        "1",
        "--rerun",
        rrd.to_str().unwrap(),
    ]));
    let bytes = std::fs::read(&rrd).unwrap();
    assert!(bytes.len() > 10_000, "{} bytes", bytes.len());
    // a folder that does not exist (outside --out) is one clear error, before the run starts
    let o = uam(&[
        "run",
        "scenes/hover.toml",
        "--out",
        d.join("out2").to_str().unwrap(),
        "--duration",
        "0.2",
        "--rerun",
        "/nonexistent/dir/x.rrd",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/dir/x.rrd"));
}

#[test]
fn render_simulates_and_replays_into_videos_and_frames() {
    let d = tmp("render");
    let mp4 = d.join("hover.mp4");
    let v = ok_json(&uam(&[
        "render",
        "scenes/hover.toml",
        "--out",
        mp4.to_str().unwrap(),
        "--duration",
        "1",
        "--size",
        "320x240",
        "--fps",
        "10",
    ]));
    assert_eq!(v["frames"], 10); // frames logged over [0, 0.99] s at 10 fps
    assert!(std::fs::metadata(&mp4).unwrap().len() > 1000);
    assert!(v["adapter"].as_str().unwrap().len() > 2);

    // replay a saved run into PNG frames, with the side camera
    let run = d.join("run");
    ok_json(&uam(&[
        "run",
        "scenes/hover.toml",
        "--out",
        run.to_str().unwrap(),
        "--duration",
        "0.5",
    ]));
    let frames = d.join("frames");
    let v = ok_json(&uam(&[
        "render",
        "scenes/hover.toml",
        "--from-run",
        run.to_str().unwrap(),
        "--frames",
        frames.to_str().unwrap(),
        "--size",
        "320x240",
        "--fps",
        "10",
        "--camera",
        "side",
    ]));
    assert_eq!(v["frames"], 5);
    assert!(frames.join("frame_00000.png").exists() && frames.join("frame_00004.png").exists());
}

#[test]
fn bad_render_arguments_are_one_line() {
    let d = tmp("badrender");
    let out = d.join("x.mp4");
    for (args, needle) in [
        (vec!["--size", "12x"], "--size"),
        (vec!["--camera", "drone"], "drone"),
        (vec!["--from-run", "/nonexistent/run"], "/nonexistent/run"),
    ] {
        let mut a = vec![
            "render",
            "scenes/hover.toml",
            "--out",
            out.to_str().unwrap(),
            "--duration",
            "0.2",
        ];
        a.extend(args);
        let o = uam(&a);
        assert_eq!(o.status.code(), Some(2), "{a:?}");
        let e = String::from_utf8_lossy(&o.stderr);
        let first = e.lines().next().unwrap_or_default();
        assert!(first.contains(needle), "{e}");
        for l in e.lines().skip(1).filter(|l| !l.trim().is_empty()) {
            assert!(
                l.starts_with("Usage:")
                    || l.starts_with("For more information")
                    || l.starts_with(' '),
                "{e}"
            );
        }
    }
}

/// A render that succeeds says nothing on stderr, also where `XDG_RUNTIME_DIR` is unset or
/// points nowhere (the Vulkan and EGL loaders complain about it otherwise).
#[test]
fn a_successful_render_prints_no_error_line_whatever_the_runtime_dir() {
    let d = tmp("quiet");
    for runtime in [None, Some("/nonexistent/runtime")] {
        let mut c = Command::new(env!("CARGO_BIN_EXE_uam"));
        c.args([
            "render",
            "scenes/hover.toml",
            "--duration",
            "0.2",
            "--size",
            "320x240",
            "--out",
        ])
        .arg(d.join("q.mp4"))
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("../.."));
        match runtime {
            None => c.env_remove("XDG_RUNTIME_DIR"),
            Some(r) => c.env("XDG_RUNTIME_DIR", r),
        };
        let o = c.output().expect("uam runs");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{err}");
        assert!(!err.contains("error"), "{runtime:?}: {err}");
    }
}
