//! Scene-parser robustness: thousands of seeded random mutations of the shipped scenes (bytes
//! changed, numbers replaced by edge values, lines deleted, duplicated or swapped) never panic
//! anywhere from parsing to the end of a short run, and always end as the CLI would exit:
//! 0 (completed), 2 (refused before running, or an error) or 3 (diverged).

use std::panic::{AssertUnwindSafe, catch_unwind};

use uam_model::rng::Rng;
use uam_run::simulate::{Overrides, prepare, simulate};
use uam_sim::run_types::{NoObserver, StopKind};

mod common;

/// Mutants per shipped scene.
const MUTANTS: usize = 700;

const EDGE_VALUES: &[&str] = &[
    "0",
    "-0.0",
    "-1",
    "1",
    "1e308",
    "-1e308",
    "1e-300",
    "nan",
    "inf",
    "-inf",
    "1e9",
    "1e-9",
    "3.34",
    "1e12",
    "18446744073709551615",
    "-9223372036854775808",
    "\"x\"",
    "[]",
    "[1, 2]",
    "true",
    "0.5",
    "2",
    "64",
    "65",
    "1e6",
];

fn mutate(text: &str, rng: &mut Rng) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let pick = |rng: &mut Rng, n: usize| (rng.next_u64() % n.max(1) as u64) as usize;
    for _ in 0..1 + pick(rng, 3) {
        let n = lines.len();
        if n == 0 {
            break;
        }
        let i = pick(rng, n);
        match pick(rng, 6) {
            // a number replaced by an edge value
            0 | 1 => {
                let l = &lines[i];
                let spans: Vec<(usize, usize)> = {
                    let b = l.as_bytes();
                    let mut v = Vec::new();
                    let mut k = 0;
                    while k < b.len() {
                        if b[k].is_ascii_digit() || b[k] == b'-' {
                            let s = k;
                            while k < b.len()
                                && (b[k].is_ascii_alphanumeric() || b"-+.".contains(&b[k]))
                            {
                                k += 1;
                            }
                            v.push((s, k));
                        } else {
                            k += 1;
                        }
                    }
                    v
                };
                if !spans.is_empty() {
                    let (s, e) = spans[pick(rng, spans.len())];
                    let v = EDGE_VALUES[pick(rng, EDGE_VALUES.len())];
                    lines[i] = format!("{}{v}{}", &l[..s], &l[e..]);
                }
            }
            // a byte replaced
            2 => {
                let mut b = lines[i].clone().into_bytes();
                if !b.is_empty() {
                    let k = pick(rng, b.len());
                    let alphabet = b" =[],.\"#0123456789abcxyz-\n";
                    b[k] = alphabet[pick(rng, alphabet.len())];
                }
                lines[i] = String::from_utf8_lossy(&b).to_string();
            }
            3 => {
                lines.remove(i);
            }
            4 => {
                let l = lines[i].clone();
                lines.insert(i, l);
            }
            _ => {
                let j = pick(rng, n);
                lines.swap(i, j);
            }
        }
    }
    lines.join("\n")
}

/// What `uam run` would exit with.
fn exit_code(path: &std::path::Path) -> i32 {
    let robot = common::root().join("robot/aerial_manipulator.urdf");
    let o = Overrides {
        duration: Some(0.02),
        engine: None,
        ..Overrides::default()
    };
    let p = match prepare(path, Some(&robot), &o) {
        Ok(p) => p,
        Err(_) => return 2,
    };
    match simulate(&p, &mut NoObserver) {
        Err(_) => 2,
        Ok(out) => match out.stop.kind {
            StopKind::Completed => 0,
            StopKind::Diverged => 3,
            StopKind::Error => 2,
            StopKind::Interrupted => 130,
        },
    }
}

#[test]
fn mutated_scenes_never_panic_and_end_in_exit_0_2_or_3() {
    let dir = std::env::temp_dir().join(format!("uam-mutants-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut counts = [0usize; 3];
    let mut failures = Vec::new();
    for (k, scene) in ["hover.toml", "paper.toml", "pick_and_place_calm.toml"]
        .iter()
        .enumerate()
    {
        let text = std::fs::read_to_string(common::root().join("scenes").join(scene)).unwrap();
        let mut rng = Rng::stream(2026, k as u64);
        for m in 0..MUTANTS {
            let mutant = mutate(&text, &mut rng);
            let path = dir.join(format!("{scene}.{m}.toml"));
            std::fs::write(&path, &mutant).unwrap();
            match catch_unwind(AssertUnwindSafe(|| exit_code(&path))) {
                Ok(0) => counts[0] += 1,
                Ok(2) => counts[1] += 1,
                Ok(3) => counts[2] += 1,
                Ok(c) => failures.push(format!("{scene} mutant {m}: exit {c}\n{mutant}")),
                Err(_) => failures.push(format!("{scene} mutant {m}: panicked\n{mutant}")),
            }
            let _ = std::fs::remove_file(&path);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    eprintln!(
        "mutants: {} ran to the end, {} refused, {} diverged",
        counts[0], counts[1], counts[2]
    );
    assert!(
        failures.is_empty(),
        "{} of {} mutants failed:\n{}",
        failures.len(),
        3 * MUTANTS,
        failures.join("\n---\n")
    );
    // The generator must exercise both sides: some mutants still run, most are refused.
    assert!(counts[0] > 50 && counts[1] > 500, "{counts:?}");
}
