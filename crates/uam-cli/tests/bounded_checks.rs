//! Checks before a run are bounded by the run: the tool path's reachability is sampled only
//! over the part of the path the run flies, so a path far longer than the run (a circle of
//! 10^8 laps, a line at 1e-12 m/s^2, an arc of 10^6 rad) costs no more than the run; a check
//! that does take long shows its progress and stops at the first signal with exit 130, before
//! the output folder is made; a path of more segments than the plan limit is refused at once.

mod common;

use std::io::{BufRead, BufReader};
use std::process::Stdio;
use std::time::{Duration, Instant};

use common::{edited_scene, error_line, fresh, tmp, uam, uam_command};

/// The circle scene on the analytic engine with `edits`, written into a fresh folder.
fn circle(name: &str, edits: &[(&str, Option<&str>)]) -> std::path::PathBuf {
    let mut all = vec![("engine", Some("\"analytic\""))];
    all.extend_from_slice(edits);
    let d = tmp(name);
    let p = d.join("scene.toml");
    std::fs::write(&p, edited_scene("scenes/circle.toml", &all)).unwrap();
    p
}

/// Runs `args`, failing the test (instead of hanging it) if it has not ended in `limit`.
fn run_within(args: &[&str], limit: Duration) -> std::process::Output {
    let mut child = uam_command(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("{args:?} did not end within {limit:?}: the check is not bounded by the run");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    child.wait_with_output().unwrap()
}

#[test]
fn a_path_far_longer_than_the_run_is_checked_only_as_far_as_the_run_flies() {
    for (what, edits) in [
        ("laps", vec![("path.segment[0].laps", Some("100000000"))]),
        (
            "arc",
            vec![
                ("path.segment[0].type", Some("\"arc\"")),
                ("path.segment[0].start", Some("[0.0, 0.0, 0.8]")),
                ("path.segment[0].angle", Some("1e6")),
                ("path.segment[0].max_speed", Some("0.3")),
                ("path.segment[0].max_acceleration", Some("0.5")),
                ("path.segment[0].radius", None),
                ("path.segment[0].start_direction", None),
                ("path.segment[0].period", None),
                ("path.segment[0].laps", None),
                ("path.segment[0].ramp", None),
            ],
        ),
    ] {
        let scene = circle(&format!("long-{what}"), &edits);
        let out = fresh(&format!("long-{what}-out"));
        // 9.5 s: the path (from 9 s) is flown for half a second.
        let o = run_within(
            &[
                "run",
                scene.to_str().unwrap(),
                "--duration",
                "9.5",
                "--out",
                out.to_str().unwrap(),
            ],
            Duration::from_secs(300),
        );
        assert!(
            o.status.success(),
            "{what}: exit {:?}: {}",
            o.status.code(),
            String::from_utf8_lossy(&o.stderr)
        );
    }
}

#[test]
fn a_long_check_shows_progress_and_stops_at_the_first_signal_before_any_output() {
    let scene = circle("signal", &[("path.segment[0].laps", Some("100000000"))]);
    let out = fresh("signal-out");
    // 5e5 s of path to check (5e7 samples): far more than a second of work.
    let mut child = uam_command(&[
        "run",
        scene.to_str().unwrap(),
        "--duration",
        "5e5",
        "--out",
        out.to_str().unwrap(),
    ])
    .stdout(Stdio::piped())
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    let stderr = child.stderr.take().unwrap();
    let mut lines = BufReader::new(stderr).lines();
    // The progress line, shown once the check has taken a second.
    let first = lines
        .next()
        .expect("a progress line")
        .expect("stderr is text");
    assert!(
        first.contains("the tool path's reachability check") && first.contains("% done"),
        "{first}"
    );
    let pid = child.id().to_string();
    let sent = Instant::now();
    assert!(
        std::process::Command::new("kill")
            .args(["-INT", &pid])
            .status()
            .unwrap()
            .success()
    );
    let rest: Vec<String> = lines.map_while(Result::ok).collect();
    let status = child.wait().unwrap();
    let waited = sent.elapsed();
    assert_eq!(status.code(), Some(130), "{rest:?}");
    let last = rest.last().cloned().unwrap_or_default();
    assert!(
        last.starts_with("interrupted:") && last.contains("interrupted by SIGINT"),
        "{rest:?}"
    );
    // One signal was enough (a second would end the process at once with no message), and
    // no work started: the output folder was never made.
    assert!(waited < Duration::from_secs(60), "took {waited:?} to stop");
    assert!(
        !out.exists(),
        "the output folder was made before the check ended"
    );
}

#[test]
fn a_path_of_more_segments_than_the_limit_is_refused_at_once() {
    let mut text = std::fs::read_to_string(common::root().join("scenes/circle.toml")).unwrap();
    // 10,001 tiny holds after the circle.
    text.push('\n');
    for _ in 0..10_001 {
        text.push_str(
            "[[path.segment]]\ntype = \"line\"\nstart = [0.0, 0.0, 0.8]\nend = [0.0, 0.0, 0.8]\nmax_speed = 0.1\nmax_acceleration = 1.0\norientation = { mode = \"fixed\", euler_zyx = [-1.5707963267948966, 1.2708, 0.0] }\n",
        );
    }
    let d = tmp("segments");
    let p = d.join("scene.toml");
    std::fs::write(&p, text).unwrap();
    let o = uam(&[
        "run",
        p.to_str().unwrap(),
        "--out",
        d.join("out").to_str().unwrap(),
    ]);
    let line = error_line(&o);
    assert_eq!(o.status.code(), Some(2), "{line}");
    assert!(
        line.contains("path.segment") && line.contains("more than the limit of 10000"),
        "{line}"
    );
}
