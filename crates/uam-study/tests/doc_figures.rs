//! The figures that `README.md` and `docs/*.md` quote from the committed study outputs
//! (`docs/studies/*.md`: the reports of `uam study` and `uam tune`) agree with those files, so
//! that prose cannot drift from results.
//!
//! [`FIGURES`] holds one row per figure: the document, the text that quotes it (as it appears,
//! up to line breaks), the figure in that text, the study file and the place in it the figure
//! comes from, the scale from the file's unit to the document's and the rounding. The test
//! reads both files (no runs) and fails, naming the document and the figure, when the text is
//! missing from the document or the figure disagrees with the file.
//!
//! Figures the documents quote that no committed file holds (from `runs.csv` or `study.json`
//! files that are not committed, from logs, or derived from two figures) are not in the table.

use std::path::{Path, PathBuf};

/// Where in a study file a figure comes from.
#[derive(Debug, Clone, Copy)]
enum At {
    /// A table's cell: in the first table after the first line containing `after` (`""`: from
    /// the top) with a column headed `column` (backticks ignored), the row whose first cell is
    /// `row`; the cell's `nth` number (0: the first, the mean of `mean ± std [CI]` or the value
    /// of `value % [CI]`).
    Cell {
        after: &'static str,
        row: &'static str,
        column: &'static str,
        nth: usize,
    },
    /// The `nth` number after the first occurrence of `text` in the file (0: the first).
    After { text: &'static str, nth: usize },
}

impl std::fmt::Display for At {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            At::Cell {
                after,
                row,
                column,
                nth,
            } => {
                write!(f, "row {row:?}, column {column:?}, number {nth}")?;
                if !after.is_empty() {
                    write!(f, " (below {after:?})")?;
                }
                Ok(())
            }
            At::After { text, nth } => write!(f, "number {nth} after {text:?}"),
        }
    }
}

/// How the document's figure is rounded from the file's value.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Round {
    /// Rounded to the digits the document prints: the document's figure, give or take half
    /// its last digit, and the file's value, give or take half of the file's last digit, meet.
    Digits,
    /// The document gives an upper bound (`p < 1e-11`): the file's value lies below it.
    Below,
}

/// One quoted figure and its source.
#[derive(Debug, Clone, Copy)]
struct Figure {
    /// The document, from the workspace root.
    doc: &'static str,
    /// The text that quotes the figure, as it appears in the document (any run of white space
    /// matches any other, so a quote may span a line break).
    quote: &'static str,
    /// The figure, as it appears in `quote`.
    figure: &'static str,
    /// The study file, from the workspace root.
    file: &'static str,
    /// Where in `file`.
    at: At,
    /// The document's figure is the file's value times this (1000: m to mm or rad to mrad; -1:
    /// a "lower by" of a negative relative difference).
    scale: f64,
    /// The rounding.
    round: Round,
}

/// The workspace root.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `s` with every run of white space one space.
fn squeeze(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A number as printed: its value and half of its last digit's unit.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Printed {
    value: f64,
    half_unit: f64,
}

/// Parses a number as printed (`12.2`, `-4.6`, `7.453e-4`, `3.9e-18`, `1e-11`).
fn printed(s: &str) -> Option<Printed> {
    let value: f64 = s.parse().ok()?;
    let (mantissa, exp) = match s.split_once(['e', 'E']) {
        Some((m, e)) => (m, e.parse::<i32>().ok()?),
        None => (s, 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    Some(Printed {
        value,
        half_unit: 0.5 * 10f64.powi(exp - decimals),
    })
}

/// The numbers printed in `s`, in order. A `-` is a sign only where no digit precedes it
/// (`2.1-6.1` is two numbers, 2.1 and 6.1).
fn numbers(s: &str) -> Vec<Printed> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let sign = b[i] == b'-'
            && b.get(i + 1).is_some_and(u8::is_ascii_digit)
            && (i == 0 || !b[i - 1].is_ascii_alphanumeric());
        let starts = b[i].is_ascii_digit() && (i == 0 || !b[i - 1].is_ascii_alphabetic());
        if !(sign || starts) {
            i += 1;
            continue;
        }
        let start = i;
        i += 1;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i + 1 < b.len() && b[i] == b'.' && b[i + 1].is_ascii_digit() {
            i += 1;
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
        }
        if i + 1 < b.len() && (b[i] == b'e' || b[i] == b'E') {
            let mut j = i + 1;
            if b.get(j) == Some(&b'-') || b.get(j) == Some(&b'+') {
                j += 1;
            }
            if b.get(j).is_some_and(u8::is_ascii_digit) {
                while j < b.len() && b[j].is_ascii_digit() {
                    j += 1;
                }
                i = j;
            }
        }
        if let Some(p) = printed(&s[start..i]) {
            out.push(p);
        }
    }
    out
}

/// A markdown table row's cells, trimmed, without the outer pipes.
fn cells(line: &str) -> Vec<String> {
    let t = line.trim();
    let t = t.strip_prefix('|').unwrap_or(t);
    let t = t.strip_suffix('|').unwrap_or(t);
    t.split('|')
        .map(|c| c.trim().trim_matches('`').trim().to_string())
        .collect()
}

/// The text at `at` in `text` (a study file), or why there is none.
fn locate(text: &str, at: At) -> Result<String, String> {
    match at {
        At::Cell {
            after,
            row,
            column,
            nth,
        } => {
            let lines: Vec<&str> = text.lines().collect();
            let from = lines
                .iter()
                .position(|l| l.contains(after))
                .ok_or_else(|| format!("no line containing {after:?}"))?;
            // The first table below `from` with the column.
            let mut i = from;
            while i < lines.len() {
                let is_header = lines[i].trim_start().starts_with('|')
                    && lines
                        .get(i + 1)
                        .is_some_and(|l| l.trim_start().starts_with("|---"));
                if !is_header {
                    i += 1;
                    continue;
                }
                let header = cells(lines[i]);
                let Some(col) = header.iter().position(|h| h == column) else {
                    i += 2;
                    continue;
                };
                let mut j = i + 2;
                while j < lines.len() && lines[j].trim_start().starts_with('|') {
                    let c = cells(lines[j]);
                    if c.first().is_some_and(|f| f == row) {
                        let cell = c
                            .get(col)
                            .ok_or_else(|| format!("row {row:?} has no column {column:?}"))?;
                        return numbers(cell)
                            .get(nth)
                            .map(|_| cell.clone())
                            .ok_or_else(|| format!("cell {cell:?} has no number {nth}"));
                    }
                    j += 1;
                }
                return Err(format!(
                    "the table with column {column:?} has no row {row:?}"
                ));
            }
            Err(format!("no table with column {column:?} after {after:?}"))
        }
        At::After { text: t, .. } => text
            .find(t)
            .map(|k| text[k + t.len()..].to_string())
            .ok_or_else(|| format!("no text {t:?}")),
    }
}

/// The number at `at` in `text` (a study file) and the text it was read from.
fn value_at(text: &str, at: At) -> Result<(Printed, String), String> {
    let found = locate(text, at)?;
    let nth = match at {
        At::Cell { nth, .. } | At::After { nth, .. } => nth,
    };
    let n = numbers(&found)
        .get(nth)
        .copied()
        .ok_or_else(|| format!("no number {nth} in {found:?}"))?;
    let shown: String = found.chars().take(60).collect();
    Ok((n, shown))
}

/// Whether the document's figure `d` agrees with the file's value `f` times `scale`.
fn agrees(d: Printed, f: Printed, scale: f64, round: Round) -> bool {
    let v = f.value * scale;
    match round {
        Round::Digits => {
            let slack = d.half_unit + f.half_unit * scale.abs();
            (d.value - v).abs() <= slack * (1.0 + 1e-9)
        }
        Round::Below => v < d.value,
    }
}

/// Checks one figure against its document and its file: `Err` names the document, the figure
/// and what is wrong.
fn check(fig: &Figure, doc: &str, file: &str) -> Result<(), String> {
    let name = format!("{}: {:?} (figure {})", fig.doc, fig.quote, fig.figure);
    if !squeeze(doc).contains(&squeeze(fig.quote)) {
        return Err(format!("{name}: the text is not in {}", fig.doc));
    }
    if !numbers(fig.quote)
        .iter()
        .any(|n| Some(*n) == printed(fig.figure))
    {
        return Err(format!("{name}: the figure is not a number of the quote"));
    }
    let d = printed(fig.figure).ok_or_else(|| format!("{name}: not a number"))?;
    let (f, shown) = value_at(file, fig.at).map_err(|e| format!("{name}: {}: {e}", fig.file))?;
    if agrees(d, f, fig.scale, fig.round) {
        Ok(())
    } else {
        Err(format!(
            "{name}: disagrees with {} ({}: {} x {} = {}{})",
            fig.file,
            fig.at,
            f.value,
            fig.scale,
            f.value * fig.scale,
            if shown.is_empty() {
                String::new()
            } else {
                format!(", read from {shown:?}")
            }
        ))
    }
}

#[test]
fn every_quoted_figure_agrees_with_its_study_file() {
    let root = root();
    let read = |p: &str| {
        std::fs::read_to_string(root.join(p)).unwrap_or_else(|e| panic!("cannot read {p}: {e}"))
    };
    let mut failures = Vec::new();
    for fig in FIGURES {
        if let Err(e) = check(fig, &read(fig.doc), &read(fig.file)) {
            failures.push(e);
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} quoted figures fail:\n{}",
        failures.len(),
        FIGURES.len(),
        failures.join("\n")
    );
}

/// The checker itself: a figure off by more than its rounding, a quote the document lacks and
/// a bound the value exceeds each fail, naming the document and the figure.
#[test]
fn the_checker_refuses_a_drifted_figure() {
    let file = "| metric | n | dob-flc | dob-pd | relative |\n|---|---|---|---|---|\n\
                | task_rms_x_e | 100 | 0.0059 ± 9.880e-5 [0.0059, 0.0059] | 5.16e-3 ± 1e-4 [5.1e-3, 5.2e-3] | 14.4 % [14.2, 14.6] |\n\n\
                DOb-FLC lower in 5 metrics, DOb-PD lower in 13, p = 3.9e-18.\n";
    let doc = "x_e 5.16 against\n5.90 mm RMS, 14 % higher, 13 of 23, p < 1e-11";
    let fig = |quote, figure, at, scale, round| Figure {
        doc: "README.md",
        quote,
        figure,
        file: "f.md",
        at,
        scale,
        round,
    };
    let cell = |column, nth| At::Cell {
        after: "",
        row: "task_rms_x_e",
        column,
        nth,
    };
    let good = [
        fig(
            "x_e 5.16 against 5.90 mm",
            "5.16",
            cell("dob-pd", 0),
            1000.0,
            Round::Digits,
        ),
        fig(
            "x_e 5.16 against 5.90 mm",
            "5.90",
            cell("dob-flc", 0),
            1000.0,
            Round::Digits,
        ),
        fig("14 % higher", "14", cell("relative", 0), 1.0, Round::Digits),
        fig(
            "13 of 23",
            "13",
            At::After {
                text: "DOb-PD lower in",
                nth: 0,
            },
            1.0,
            Round::Digits,
        ),
        fig(
            "p < 1e-11",
            "1e-11",
            At::After {
                text: "p = ",
                nth: 0,
            },
            1.0,
            Round::Below,
        ),
    ];
    for f in &good {
        assert_eq!(check(f, doc, file), Ok(()), "{f:?}");
    }
    let bad = [
        // The wrong column (5.9), the wrong number of the cell (the CI's 14.2), a figure more
        // than half a digit from the file's 5.16e-3, a count from the wrong sentence, a bound
        // the value exceeds, a column the file lacks.
        fig(
            "x_e 5.16 against 5.90 mm",
            "5.16",
            cell("dob-flc", 0),
            1000.0,
            Round::Digits,
        ),
        fig("14 % higher", "14", cell("relative", 2), 1.0, Round::Digits),
        fig(
            "x_e 5.17 against",
            "5.17",
            cell("dob-pd", 0),
            1000.0,
            Round::Digits,
        ),
        fig(
            "13 of 23",
            "23",
            At::After {
                text: "DOb-PD lower in",
                nth: 0,
            },
            1.0,
            Round::Digits,
        ),
        fig("p < 1e-11", "1e-11", cell("relative", 0), 1.0, Round::Below),
        fig(
            "x_e 5.16 against",
            "5.16",
            cell("no such column", 0),
            1000.0,
            Round::Digits,
        ),
    ];
    for f in &bad {
        let e = check(f, doc, file).expect_err(&format!("{f:?} passes"));
        assert!(e.starts_with("README.md: ") && e.contains(f.figure), "{e}");
    }
}

/// The numbers of a cell, with their printed precision.
#[test]
fn numbers_are_read_as_printed() {
    let n: Vec<f64> = numbers("-4.6 % [-4.7, -4.5] (x4, kp.z 2.1-6.1, 7.453e-4, 1e-11)")
        .iter()
        .map(|p| p.value)
        .collect();
    assert_eq!(n, [-4.6, -4.7, -4.5, 2.1, 6.1, 7.453e-4, 1e-11]);
    let half = |s| printed(s).map_or(f64::NAN, |p| p.half_unit);
    assert!((half("5.16") - 0.005).abs() < 1e-15);
    assert!((half("3.9e-18") / 0.5e-19 - 1.0).abs() < 1e-12);
    assert!((half("12") - 0.5).abs() < 1e-15);
}

/// Shorthands of the table below: the first number of a cell.
const fn cell(after: &'static str, row: &'static str, column: &'static str) -> At {
    At::Cell {
        after,
        row,
        column,
        nth: 0,
    }
}

/// The `nth` number of a cell (1 and 2: a `value [low, high]`'s bounds; in a
/// `mean ± std [low, high]` 1 is the std).
const fn nth(after: &'static str, row: &'static str, column: &'static str, nth: usize) -> At {
    At::Cell {
        after,
        row,
        column,
        nth,
    }
}

/// The `nth` number after `text`.
const fn after(text: &'static str, nth: usize) -> At {
    At::After { text, nth }
}

/// A figure rounded to the digits it shows ([`Round::Digits`]).
const fn fig(
    doc: &'static str,
    quote: &'static str,
    figure: &'static str,
    file: &'static str,
    at: At,
    scale: f64,
) -> Figure {
    Figure {
        doc,
        quote,
        figure,
        file,
        at,
        scale,
        round: Round::Digits,
    }
}

/// An upper bound ([`Round::Below`]).
const fn below(f: Figure) -> Figure {
    Figure {
        round: Round::Below,
        ..f
    }
}

const README: &str = "README.md";
const STUDIES: &str = "docs/studies.md";
const CONTROL: &str = "docs/control.md";
const PAPER_DEFAULT: &str = "docs/studies/paper-default.md";
const PAPER_TUNED: &str = "docs/studies/paper-tuned.md";
const TUNING_FLC: &str = "docs/studies/tuning-dob-flc.md";
const TUNING_PD: &str = "docs/studies/tuning-dob-pd.md";
const WIND: &str = "docs/studies/condition-wind.md";
const WIND_TUNED: &str = "docs/studies/condition-wind-tuned.md";
const PAYLOAD: &str = "docs/studies/condition-payload.md";
const NOISE: &str = "docs/studies/condition-noise.md";
const ONBOARD_DEFAULT: &str = "docs/studies/onboard-default.md";
const ONBOARD_RETUNED: &str = "docs/studies/onboard-retuned.md";
const CIRCLE_DEFAULT: &str = "docs/studies/circle-default.md";
const CIRCLE_TUNED: &str = "docs/studies/circle-tuned.md";
const CIRCLE_BODY: &str = "docs/studies/circle-body-only.md";
const CIRCLE_TUNED_BODY: &str = "docs/studies/circle-tuned-body-only.md";
const PUSH: &str = "docs/studies/push.md";
const PUSH_BODY: &str = "docs/studies/push-body-only.md";
const PUSH_FRICTION: &str = "docs/studies/push-friction.md";
const PUSH_FRICTION_OLD: &str = "docs/studies/push-friction-old-law.md";
const ANY_HEXARM: &str = "docs/studies/any-hexarm-circle-controllers/study.md";
const ANY_TILTED: &str = "docs/studies/any-hexarm-tilted-circle-controllers/study.md";
const ANY_PLATFORMS_TASK: &str = "docs/studies/any-hexarm-circle-platforms-dob-task/study.md";
const ANY_PLATFORMS_PD: &str = "docs/studies/any-hexarm-circle-platforms-dob-pd/study.md";
const ANY_TASK_GAINS: &str = "docs/studies/any-hexarm-tilted-circle-task-gains/study.md";
const ANY_FLC: &str = "docs/studies/any-hexarm-circle-flc-pd/study.md";
const ANY_FLC_TILTED: &str = "docs/studies/any-hexarm-tilted-circle-flc-pd/study.md";
const ANY_FLC_TUNED: &str = "docs/studies/any-hexarm-circle-flc-pd-tuned/study.md";
const ANY_FLC_TUNED_TILTED: &str = "docs/studies/any-hexarm_tilted-circle-flc-pd-tuned/study.md";
const ANY_TUNE_PD: &str = "docs/studies/any-tune-hexarm-circle-dob-pd/report.md";
const ANY_TUNE_FLC: &str = "docs/studies/any-tune-hexarm-circle-dob-flc/report.md";
const ANY_TUNE_PD_TILTED: &str = "docs/studies/any-tune-hexarm_tilted-circle-dob-pd/report.md";
const ANY_TUNE_FLC_TILTED: &str = "docs/studies/any-tune-hexarm_tilted-circle-dob-flc/report.md";
/// The cost table of an any-robot tuning's report, below its restarts' table.
const ANY_COSTS: &str = "| cost | untuned | tuned |";
/// The rows of the studies of any robot.
const TOOL_RMS: &str = "tool_position_rms (mm)";
const TOOL_ORIENTATION: &str = "tool_orientation_rms (mrad)";
const BASE_RMS: &str = "base_position_rms (mm)";

/// The spread line of a tuning report: training (0) and held-out (1).
const SPREAD: &str = "Spread of the restarts' best costs ((max - min) / min): training";
/// A paired study's closing count.
const FLC_LOWER: &str = "DOb-FLC lower in";
const PD_LOWER: &str = "DOb-PD lower in";

/// Every quoted figure traced to a study file (scale 1000: m to mm, rad to mrad; -1: a
/// "lower by" of a negative relative difference).
#[rustfmt::skip]
const FIGURES: &[Figure] = &[
    // README, "Does DOb-FLC beat DOb-PD?": the default gains.
    fig(README, "It is lower in 13 of 23 metrics", "13", PAPER_DEFAULT, after(PD_LOWER, 0), 1.0),
    fig(README, "and DOb-FLC in 5 (slip", "5", PAPER_DEFAULT, after(FLC_LOWER, 0), 1.0),
    fig(README, "all six task-space errors by 2 to 54 %", "2", PAPER_DEFAULT, cell("", "task_rms_phi_e", "relative"), 1.0),
    fig(README, "all six task-space errors by 2 to 54 %", "54", PAPER_DEFAULT, cell("", "task_rms_y_e", "relative"), 1.0),
    fig(README, "x_e 5.16 against 5.90 mm RMS", "5.16", PAPER_DEFAULT, cell("", "task_rms_x_e", "dob-pd"), 1000.0),
    fig(README, "x_e 5.16 against 5.90 mm RMS", "5.90", PAPER_DEFAULT, cell("", "task_rms_x_e", "dob-flc"), 1000.0),
    fig(README, "5.90 mm RMS (Wilcoxon p = 3.9e-18)", "3.9e-18", PAPER_DEFAULT, cell("", "task_rms_x_e", "p"), 1.0),
    // ... both tuned alike.
    fig(README, "DOb-FLC is then lower in 10 metrics", "10", PAPER_TUNED, after(FLC_LOWER, 0), 1.0),
    fig(README, "and DOb-PD in 9.", "9", PAPER_TUNED, after(PD_LOWER, 0), 1.0),
    fig(README, "end-effector position errors are 3 to 5 % lower", "3", PAPER_TUNED, cell("", "task_rms_y_e", "relative"), -1.0),
    fig(README, "end-effector position errors are 3 to 5 % lower", "5", PAPER_TUNED, cell("", "task_rms_x_e", "relative"), -1.0),
    below(fig(README, "3 to 5 % lower (p < 1e-11)", "1e-11", PAPER_TUNED, cell("", "task_rms_y_e", "p"), 1.0)),
    fig(README, "using 8.6 % more peak thrust", "8.6", PAPER_TUNED, cell("", "max_rotor_thrust_n", "relative"), 1.0),
    // ... tuned to convergence.
    fig(README, "the tuned objective on held-out seeds is 1.2065 for DOb-FLC", "1.2065", TUNING_FLC, cell("", "0", "held-out cost"), 1.0),
    fig(README, "and 1.2056 for DOb-PD", "1.2056", TUNING_PD, cell("", "2", "held-out cost"), 1.0),
    fig(README, "the PD's restarts agree within 0.5 %", "0.5", TUNING_PD, after(SPREAD, 1), 1.0),
    // README, "Under which conditions?".
    fig(README, "Holm p <= 4.7e-7 for each", "4.7e-7", WIND, nth("", "6", "task_rms_x_e", 3), 1.0),
    fig(README, "x_e error 14.7 % higher in still air", "14.7", WIND, cell("", "0", "task_rms_x_e"), 1.0),
    fig(README, "10.7 % at 8 m/s", "10.7", WIND, cell("", "8", "task_rms_x_e"), 1.0),
    fig(README, "z_e 7.7 % higher at 0.05 kg", "7.7", PAYLOAD, cell("", "0.05", "task_rms_z_e"), 1.0),
    fig(README, "35.2 % at 0.30 kg", "35.2", PAYLOAD, cell("", "0.3", "task_rms_z_e"), 1.0),
    fig(README, "in x_e (5.1 % without noise", "5.1", NOISE, cell("", "0", "task_rms_x_e"), 1.0),
    fig(README, "22.4 % at 4x", "22.4", NOISE, cell("", "0.02", "task_rms_x_e"), 1.0),
    fig(README, "payload slip (Holm p = 0.025)", "0.025", NOISE, nth("", "0.02", "max_slip_mm", 3), 1.0),
    fig(README, "(by 4.9 % and 4.3 % in still air", "4.9", WIND_TUNED, cell("", "0", "task_rms_x_e"), -1.0),
    fig(README, "(by 4.9 % and 4.3 % in still air", "4.3", WIND_TUNED, cell("", "0", "task_rms_z_e"), -1.0),
    fig(README, "2.8 % and 2.9 % at 8 m/s", "2.8", WIND_TUNED, cell("", "8", "task_rms_x_e"), -1.0),
    fig(README, "2.8 % and 2.9 % at 8 m/s", "2.9", WIND_TUNED, cell("", "8", "task_rms_z_e"), -1.0),
    fig(README, "at 8 m/s, Holm p = 1.9e-7)", "1.9e-7", WIND_TUNED, nth("", "8", "task_rms_x_e", 3), 1.0),
    fig(README, "tool's pitch from 4 m/s (by 2.1-6.1 %)", "2.1", WIND_TUNED, cell("", "8", "task_rms_theta_e"), 1.0),
    fig(README, "tool's pitch from 4 m/s (by 2.1-6.1 %)", "6.1", WIND_TUNED, cell("", "4", "task_rms_theta_e"), 1.0),
    // README, "On a real aircraft?".
    fig(README, "body y RMS 32.6 vs 50.0 mm", "32.6", ONBOARD_DEFAULT, cell("", "rms_y", "dob-flc"), 1000.0),
    fig(README, "body y RMS 32.6 vs 50.0 mm", "50.0", ONBOARD_DEFAULT, cell("", "rms_y", "dob-pd"), 1000.0),
    fig(README, "DOb-FLC places the payload in 97 and DOb-PD in 98", "97", ONBOARD_RETUNED, cell("", "placed", "dob-flc"), 100.0),
    fig(README, "DOb-FLC places the payload in 97 and DOb-PD in 98", "98", ONBOARD_RETUNED, cell("", "placed", "dob-pd"), 100.0),
    fig(README, "x / y / z of 1.9 / 2.0 / 1.8 mm", "1.9", ONBOARD_RETUNED, cell("", "rms_x", "dob-flc"), 1000.0),
    fig(README, "x / y / z of 1.9 / 2.0 / 1.8 mm", "2.0", ONBOARD_RETUNED, cell("", "rms_y", "dob-flc"), 1000.0),
    fig(README, "x / y / z of 1.9 / 2.0 / 1.8 mm", "1.8", ONBOARD_RETUNED, cell("", "rms_z", "dob-flc"), 1000.0),
    fig(README, "1.8 mm and 2.6 / 1.8 / 1.6 mm", "2.6", ONBOARD_RETUNED, cell("", "rms_x", "dob-pd"), 1000.0),
    fig(README, "1.8 mm and 2.6 / 1.8 / 1.6 mm", "1.8", ONBOARD_RETUNED, cell("", "rms_y", "dob-pd"), 1000.0),
    fig(README, "1.8 mm and 2.6 / 1.8 / 1.6 mm", "1.6", ONBOARD_RETUNED, cell("", "rms_z", "dob-pd"), 1000.0),
    fig(README, "DOb-FLC is better on x (28 %)", "28", ONBOARD_RETUNED, cell("", "rms_x", "relative"), -1.0),
    fig(README, "on y, z and the angles (10-111 %)", "10", ONBOARD_RETUNED, cell("", "rms_z", "relative"), 1.0),
    fig(README, "on y, z and the angles (10-111 %)", "111", ONBOARD_RETUNED, cell("", "rms_theta", "relative"), 1.0),
    fig(README, "neither places more often (p = 0.32)", "0.32", ONBOARD_RETUNED, cell("", "placed", "p"), 1.0),
    // README, "Joint space or task space?".
    fig(README, "tool position RMS is 12.6 mm against DOb-FLC's 15.9 mm", "12.6", CIRCLE_DEFAULT, cell("", "tool_rms_position", "dob-task"), 1000.0),
    fig(README, "tool position RMS is 12.6 mm against DOb-FLC's 15.9 mm", "15.9", CIRCLE_DEFAULT, cell("", "tool_rms_position", "dob-flc"), 1000.0),
    fig(README, "gains (-20.9 %)", "-20.9", CIRCLE_DEFAULT, cell("", "tool_rms_position", "relative"), 1.0),
    fig(README, "and 6.8 mm against 7.5 mm", "6.8", CIRCLE_TUNED, cell("", "tool_rms_position", "dob-task"), 1000.0),
    fig(README, "and 6.8 mm against 7.5 mm", "7.5", CIRCLE_TUNED, cell("", "tool_rms_position", "dob-flc"), 1000.0),
    fig(README, "(-9.7 %); its tool orientation", "-9.7", CIRCLE_TUNED, cell("", "tool_rms_position", "relative"), 1.0),
    fig(README, "orientation RMS is 19.0 against 37.4 mrad (-49.3 %)", "19.0", CIRCLE_DEFAULT, cell("", "tool_rms_orientation", "dob-task"), 1000.0),
    fig(README, "orientation RMS is 19.0 against 37.4 mrad (-49.3 %)", "37.4", CIRCLE_DEFAULT, cell("", "tool_rms_orientation", "dob-flc"), 1000.0),
    fig(README, "orientation RMS is 19.0 against 37.4 mrad (-49.3 %)", "-49.3", CIRCLE_DEFAULT, cell("", "tool_rms_orientation", "relative"), 1.0),
    fig(README, "and 10.6 against 36.1 mrad (-70.6 %", "10.6", CIRCLE_TUNED, cell("", "tool_rms_orientation", "dob-task"), 1000.0),
    fig(README, "and 10.6 against 36.1 mrad (-70.6 %", "36.1", CIRCLE_TUNED, cell("", "tool_rms_orientation", "dob-flc"), 1000.0),
    fig(README, "and 10.6 against 36.1 mrad (-70.6 %", "-70.6", CIRCLE_TUNED, cell("", "tool_rms_orientation", "relative"), 1.0),
    below(fig(README, "Holm p < 1e-15 for each", "1e-15", CIRCLE_DEFAULT, cell("", "tool_rms_position", "Holm"), 1.0)),
    below(fig(README, "Holm p < 1e-15 for each", "1e-15", CIRCLE_DEFAULT, cell("", "tool_rms_orientation", "Holm"), 1.0)),
    below(fig(README, "Holm p < 1e-15 for each", "1e-15", CIRCLE_TUNED, cell("", "tool_rms_position", "Holm"), 1.0)),
    below(fig(README, "Holm p < 1e-15 for each", "1e-15", CIRCLE_TUNED, cell("", "tool_rms_orientation", "Holm"), 1.0)),
    fig(README, "DOb-Task then reaches 7.7 mm with the default gains (-51.6 %)", "7.7", CIRCLE_BODY, cell("", "tool_rms_position", "dob-task"), 1000.0),
    fig(README, "DOb-Task then reaches 7.7 mm with the default gains (-51.6 %)", "-51.6", CIRCLE_BODY, cell("", "tool_rms_position", "relative"), 1.0),
    fig(README, "and 5.35 mm tuned (-28.9 %", "5.35", CIRCLE_TUNED_BODY, cell("", "tool_rms_position", "dob-task"), 1000.0),
    fig(README, "(-28.9 % [-29.5, -28.3] against DOb-FLC's 7.52 mm)", "-28.9", CIRCLE_TUNED_BODY, cell("", "tool_rms_position", "relative"), 1.0),
    fig(README, "(-28.9 % [-29.5, -28.3] against DOb-FLC's 7.52 mm)", "-29.5", CIRCLE_TUNED_BODY, nth("", "tool_rms_position", "relative", 1), 1.0),
    fig(README, "(-28.9 % [-29.5, -28.3] against DOb-FLC's 7.52 mm)", "-28.3", CIRCLE_TUNED_BODY, nth("", "tool_rms_position", "relative", 2), 1.0),
    fig(README, "(-28.9 % [-29.5, -28.3] against DOb-FLC's 7.52 mm)", "7.52", CIRCLE_TUNED_BODY, cell("", "tool_rms_position", "dob-flc"), 1000.0),
    fig(README, "with tool orientation 6.8 mrad tuned (-81 %)", "6.8", CIRCLE_TUNED_BODY, cell("", "tool_rms_orientation", "dob-task"), 1000.0),
    fig(README, "with tool orientation 6.8 mrad tuned (-81 %)", "-81", CIRCLE_TUNED_BODY, cell("", "tool_rms_orientation", "relative"), 1.0),
    // README, "Pushing on a surface" (frictionless) and "... with friction".
    fig(README, "RMS error is 0.034 N with DOb-Task under the loop (0.032 N with DOb-FLC)", "0.034", PUSH, cell("", "force_rms_error_n", "dob-task"), 1.0),
    fig(README, "RMS error is 0.034 N with DOb-Task under the loop (0.032 N with DOb-FLC)", "0.032", PUSH, cell("", "force_rms_error_n", "dob-flc"), 1.0),
    fig(README, "its largest error 0.16 N (0.12 N;", "0.16", PUSH, cell("", "force_max_error_n", "dob-task"), 1.0),
    fig(README, "its largest error 0.16 N (0.12 N;", "0.12", PUSH, cell("", "force_max_error_n", "dob-flc"), 1.0),
    fig(README, "1.2 mm tangential slip", "1.2", PUSH, cell("", "force_slip_mm", "dob-task"), 1.0),
    fig(README, "it slides up to 25.3 mm sideways, against 3.7 mm", "25.3", PUSH, cell("", "force_contact_slip_mm", "dob-task"), 1.0),
    fig(README, "it slides up to 25.3 mm sideways, against 3.7 mm", "3.7", PUSH, cell("", "force_contact_slip_mm", "dob-flc"), 1.0),
    fig(README, "With `body_cancels_arm = false` the slide is 7.3 mm", "7.3", PUSH_BODY, cell("", "force_contact_slip_mm", "dob-task"), 1.0),
    fig(README, "and the force RMS error, 0.0318 N, is", "0.0318", PUSH_BODY, cell("", "force_rms_error_n", "dob-task"), 1.0),
    fig(README, "the force's RMS error is 1.69 N, with 255 contact losses and 32 mm", "1.69", PUSH_FRICTION, cell("", "force_rms_error_n", "dob-flc"), 1.0),
    fig(README, "the force's RMS error is 1.69 N, with 255 contact losses and 32 mm", "255", PUSH_FRICTION, cell("", "force_contact_losses", "dob-flc"), 1.0),
    fig(README, "the force's RMS error is 1.69 N, with 255 contact losses and 32 mm", "32", PUSH_FRICTION, cell("", "force_slip_mm", "dob-flc"), 1.0),
    fig(README, "(DOb-Task: 2.72 N, 422, 39 mm;", "2.72", PUSH_FRICTION, cell("", "force_rms_error_n", "dob-task"), 1.0),
    fig(README, "(DOb-Task: 2.72 N, 422, 39 mm;", "422", PUSH_FRICTION, cell("", "force_contact_losses", "dob-task"), 1.0),
    fig(README, "(DOb-Task: 2.72 N, 422, 39 mm;", "39", PUSH_FRICTION, cell("", "force_slip_mm", "dob-task"), 1.0),
    // docs/studies.md, "Untuned gains: DOb-PD is better".
    fig(STUDIES, "DOb-PD is lower in 13 of 23 metrics, DOb-FLC in 5, no difference in 5", "13", PAPER_DEFAULT, after(PD_LOWER, 0), 1.0),
    fig(STUDIES, "DOb-PD is lower in 13 of 23 metrics, DOb-FLC in 5, no difference in 5", "5", PAPER_DEFAULT, after(FLC_LOWER, 0), 1.0),
    fig(STUDIES, "| task_rms_x_e (mm) | 5.90 [5.88, 5.92] | 5.16 [5.14, 5.17] | 0.00 | 3.9e-18 |", "5.90", PAPER_DEFAULT, cell("", "task_rms_x_e", "dob-flc"), 1000.0),
    fig(STUDIES, "| task_rms_x_e (mm) | 5.90 [5.88, 5.92] | 5.16 [5.14, 5.17] | 0.00 | 3.9e-18 |", "5.16", PAPER_DEFAULT, cell("", "task_rms_x_e", "dob-pd"), 1000.0),
    fig(STUDIES, "| task_rms_x_e (mm) | 5.90 [5.88, 5.92] | 5.16 [5.14, 5.17] | 0.00 | 3.9e-18 |", "3.9e-18", PAPER_DEFAULT, cell("", "task_rms_x_e", "p"), 1.0),
    fig(STUDIES, "| task_rms_y_e (mm) | 1.85 [1.82, 1.88] | 1.20 [1.18, 1.23] |", "1.85", PAPER_DEFAULT, cell("", "task_rms_y_e", "dob-flc"), 1000.0),
    fig(STUDIES, "| task_rms_y_e (mm) | 1.85 [1.82, 1.88] | 1.20 [1.18, 1.23] |", "1.20", PAPER_DEFAULT, cell("", "task_rms_y_e", "dob-pd"), 1000.0),
    fig(STUDIES, "| task_rms_z_e (mm) | 2.65 [2.64, 2.66] | 2.21 [2.21, 2.22] |", "2.65", PAPER_DEFAULT, cell("", "task_rms_z_e", "dob-flc"), 1000.0),
    fig(STUDIES, "| task_rms_z_e (mm) | 2.65 [2.64, 2.66] | 2.21 [2.21, 2.22] |", "2.21", PAPER_DEFAULT, cell("", "task_rms_z_e", "dob-pd"), 1000.0),
    fig(STUDIES, "| task_rms_psi_e (mrad) | 6.53 [6.42, 6.64] | 5.58 [5.47, 5.68] | 0.05 | 2.2e-17 |", "6.53", PAPER_DEFAULT, cell("", "task_rms_psi_e", "dob-flc"), 1000.0),
    fig(STUDIES, "| task_rms_psi_e (mrad) | 6.53 [6.42, 6.64] | 5.58 [5.47, 5.68] | 0.05 | 2.2e-17 |", "5.58", PAPER_DEFAULT, cell("", "task_rms_psi_e", "dob-pd"), 1000.0),
    fig(STUDIES, "| task_rms_psi_e (mrad) | 6.53 [6.42, 6.64] | 5.58 [5.47, 5.68] | 0.05 | 2.2e-17 |", "2.2e-17", PAPER_DEFAULT, cell("", "task_rms_psi_e", "p"), 1.0),
    fig(STUDIES, "| task_rms_theta_e (mrad) | 3.66 [3.59, 3.74] | 3.07 [2.99, 3.16] |", "3.66", PAPER_DEFAULT, cell("", "task_rms_theta_e", "dob-flc"), 1000.0),
    fig(STUDIES, "| task_rms_theta_e (mrad) | 3.66 [3.59, 3.74] | 3.07 [2.99, 3.16] |", "3.07", PAPER_DEFAULT, cell("", "task_rms_theta_e", "dob-pd"), 1000.0),
    fig(STUDIES, "| task_rms_phi_e (mrad) | 2.53 [2.49, 2.57] | 2.49 [2.44, 2.53] | 0.40 | 0.0031 |", "2.53", PAPER_DEFAULT, cell("", "task_rms_phi_e", "dob-flc"), 1000.0),
    fig(STUDIES, "| task_rms_phi_e (mrad) | 2.53 [2.49, 2.57] | 2.49 [2.44, 2.53] | 0.40 | 0.0031 |", "2.49", PAPER_DEFAULT, cell("", "task_rms_phi_e", "dob-pd"), 1000.0),
    fig(STUDIES, "| task_rms_phi_e (mrad) | 2.53 [2.49, 2.57] | 2.49 [2.44, 2.53] | 0.40 | 0.0031 |", "0.0031", PAPER_DEFAULT, cell("", "task_rms_phi_e", "p"), 1.0),
    fig(STUDIES, "| placement_error_mm | 6.17 [6.06, 6.28] | 5.50 [5.40, 5.59] |", "6.17", PAPER_DEFAULT, cell("", "placement_error_mm", "dob-flc"), 1.0),
    fig(STUDIES, "| placement_error_mm | 6.17 [6.06, 6.28] | 5.50 [5.40, 5.59] |", "5.50", PAPER_DEFAULT, cell("", "placement_error_mm", "dob-pd"), 1.0),
    fig(STUDIES, "| max_rotor_thrust_n | 4.91 [4.88, 4.93] | 5.00 [4.98, 5.03] | 0.84 | 2.4e-10 |", "4.91", PAPER_DEFAULT, cell("", "max_rotor_thrust_n", "dob-flc"), 1.0),
    fig(STUDIES, "| max_rotor_thrust_n | 4.91 [4.88, 4.93] | 5.00 [4.98, 5.03] | 0.84 | 2.4e-10 |", "5.00", PAPER_DEFAULT, cell("", "max_rotor_thrust_n", "dob-pd"), 1.0),
    fig(STUDIES, "| max_abs_tau2_nm | 0.238 [0.234, 0.241] | 0.276 [0.272, 0.280] | 1.00 |", "0.238", PAPER_DEFAULT, cell("", "max_abs_tau2_nm", "dob-flc"), 1.0),
    fig(STUDIES, "| max_abs_tau2_nm | 0.238 [0.234, 0.241] | 0.276 [0.272, 0.280] | 1.00 |", "0.276", PAPER_DEFAULT, cell("", "max_abs_tau2_nm", "dob-pd"), 1.0),
    // ... "Both controllers tuned alike".
    fig(STUDIES, "DOb-FLC is lower in 10 metrics, DOb-PD in 9, no difference in 4", "10", PAPER_TUNED, after(FLC_LOWER, 0), 1.0),
    fig(STUDIES, "DOb-FLC is lower in 10 metrics, DOb-PD in 9, no difference in 4", "9", PAPER_TUNED, after(PD_LOWER, 0), 1.0),
    fig(STUDIES, "| task_rms_x_e (mm) | 2.268 [2.255, 2.281] | 2.376 [2.363, 2.390] | 1.00 | 3.9e-18 |", "2.268", PAPER_TUNED, cell("", "task_rms_x_e", "dob-flc"), 1000.0),
    fig(STUDIES, "| task_rms_x_e (mm) | 2.268 [2.255, 2.281] | 2.376 [2.363, 2.390] | 1.00 | 3.9e-18 |", "2.376", PAPER_TUNED, cell("", "task_rms_x_e", "dob-pd"), 1000.0),
    fig(STUDIES, "| task_rms_y_e (mm) | 0.785 [0.766, 0.804] | 0.808 [0.787, 0.829] | 0.83 | 4.9e-12 |", "0.785", PAPER_TUNED, cell("", "task_rms_y_e", "dob-flc"), 1000.0),
    fig(STUDIES, "| task_rms_y_e (mm) | 0.785 [0.766, 0.804] | 0.808 [0.787, 0.829] | 0.83 | 4.9e-12 |", "0.808", PAPER_TUNED, cell("", "task_rms_y_e", "dob-pd"), 1000.0),
    fig(STUDIES, "| task_rms_y_e (mm) | 0.785 [0.766, 0.804] | 0.808 [0.787, 0.829] | 0.83 | 4.9e-12 |", "4.9e-12", PAPER_TUNED, cell("", "task_rms_y_e", "p"), 1.0),
    fig(STUDIES, "| task_rms_z_e (mm) | 1.351 [1.344, 1.358] | 1.406 [1.401, 1.412] |", "1.351", PAPER_TUNED, cell("", "task_rms_z_e", "dob-flc"), 1000.0),
    fig(STUDIES, "| task_rms_z_e (mm) | 1.351 [1.344, 1.358] | 1.406 [1.401, 1.412] |", "1.406", PAPER_TUNED, cell("", "task_rms_z_e", "dob-pd"), 1000.0),
    fig(STUDIES, "| placement_error_mm | 2.67 [2.56, 2.79] | 2.71 [2.58, 2.84] | 0.48 | 0.57 |", "2.67", PAPER_TUNED, cell("", "placement_error_mm", "dob-flc"), 1.0),
    fig(STUDIES, "| placement_error_mm | 2.67 [2.56, 2.79] | 2.71 [2.58, 2.84] | 0.48 | 0.57 |", "2.71", PAPER_TUNED, cell("", "placement_error_mm", "dob-pd"), 1.0),
    fig(STUDIES, "| placement_error_mm | 2.67 [2.56, 2.79] | 2.71 [2.58, 2.84] | 0.48 | 0.57 |", "0.57", PAPER_TUNED, cell("", "placement_error_mm", "p"), 1.0),
    fig(STUDIES, "| max_rotor_thrust_n | 5.94 [5.93, 5.96] | 5.47 [5.45, 5.49] |", "5.94", PAPER_TUNED, cell("", "max_rotor_thrust_n", "dob-flc"), 1.0),
    fig(STUDIES, "| max_rotor_thrust_n | 5.94 [5.93, 5.96] | 5.47 [5.45, 5.49] |", "5.47", PAPER_TUNED, cell("", "max_rotor_thrust_n", "dob-pd"), 1.0),
    fig(STUDIES, "| max_abs_tau1_nm | 0.2474 [0.2465, 0.2485] | 0.2076 [0.2072, 0.2080] |", "0.2474", PAPER_TUNED, cell("", "max_abs_tau1_nm", "dob-flc"), 1.0),
    fig(STUDIES, "| max_abs_tau1_nm | 0.2474 [0.2465, 0.2485] | 0.2076 [0.2072, 0.2080] |", "0.2076", PAPER_TUNED, cell("", "max_abs_tau1_nm", "dob-pd"), 1.0),
    fig(STUDIES, "DOb-FLC gets there with 8.6 % more peak rotor thrust", "8.6", PAPER_TUNED, cell("", "max_rotor_thrust_n", "relative"), 1.0),
    // ... "Tuning to convergence": the restarts' table and the Rapier costs.
    fig(STUDIES, "| DOb-FLC | 0 (1) | converged | 55 | 896 | 1.1373 | **1.2065** |", "1.1373", TUNING_FLC, cell("", "0", "training cost"), 1.0),
    fig(STUDIES, "| DOb-FLC | 0 (1) | converged | 55 | 896 | 1.1373 | **1.2065** |", "1.2065", TUNING_FLC, cell("", "0", "held-out cost"), 1.0),
    fig(STUDIES, "| DOb-FLC | 0 (1) | converged | 55 | 896 | 1.1373 | **1.2065** |", "55", TUNING_FLC, cell("", "0", "at generation"), 1.0),
    fig(STUDIES, "| DOb-FLC | 0 (1) | converged | 55 | 896 | 1.1373 | **1.2065** |", "896", TUNING_FLC, cell("", "0", "evaluations"), 1.0),
    fig(STUDIES, "| | 1 (2) | converged | 50 | 816 | 1.1438 | 1.2080 |", "1.1438", TUNING_FLC, cell("", "1", "training cost"), 1.0),
    fig(STUDIES, "| | 1 (2) | converged | 50 | 816 | 1.1438 | 1.2080 |", "1.2080", TUNING_FLC, cell("", "1", "held-out cost"), 1.0),
    fig(STUDIES, "| | 2 (3) | converged | 50 | 816 | 1.1782 | 1.2587 | 4.33 %: **not converged** |", "1.1782", TUNING_FLC, cell("", "2", "training cost"), 1.0),
    fig(STUDIES, "| | 2 (3) | converged | 50 | 816 | 1.1782 | 1.2587 | 4.33 %: **not converged** |", "1.2587", TUNING_FLC, cell("", "2", "held-out cost"), 1.0),
    fig(STUDIES, "| | 2 (3) | converged | 50 | 816 | 1.1782 | 1.2587 | 4.33 %: **not converged** |", "4.33", TUNING_FLC, after(SPREAD, 1), 1.0),
    fig(STUDIES, "| | untuned | | | | 1.9165 | 1.9899 | |", "1.9165", TUNING_FLC, cell("", "untuned", "training cost"), 1.0),
    fig(STUDIES, "| | untuned | | | | 1.9165 | 1.9899 | |", "1.9899", TUNING_FLC, cell("", "untuned", "held-out cost"), 1.0),
    fig(STUDIES, "| DOb-PD | 0 (1) | converged | 45 | 736 | 1.1472 | 1.2113 |", "1.1472", TUNING_PD, cell("", "0", "training cost"), 1.0),
    fig(STUDIES, "| DOb-PD | 0 (1) | converged | 45 | 736 | 1.1472 | 1.2113 |", "1.2113", TUNING_PD, cell("", "0", "held-out cost"), 1.0),
    fig(STUDIES, "| DOb-PD | 0 (1) | converged | 45 | 736 | 1.1472 | 1.2113 |", "45", TUNING_PD, cell("", "0", "at generation"), 1.0),
    fig(STUDIES, "| DOb-PD | 0 (1) | converged | 45 | 736 | 1.1472 | 1.2113 |", "736", TUNING_PD, cell("", "0", "evaluations"), 1.0),
    fig(STUDIES, "| | 1 (2) | budget | 59 | 960 | 1.1418 | 1.2095 |", "1.1418", TUNING_PD, cell("", "1", "training cost"), 1.0),
    fig(STUDIES, "| | 1 (2) | budget | 59 | 960 | 1.1418 | 1.2095 |", "1.2095", TUNING_PD, cell("", "1", "held-out cost"), 1.0),
    fig(STUDIES, "| | 2 (3) | budget | 59 | 960 | 1.1385 | **1.2056** | 0.47 %: **converged** |", "1.1385", TUNING_PD, cell("", "2", "training cost"), 1.0),
    fig(STUDIES, "| | 2 (3) | budget | 59 | 960 | 1.1385 | **1.2056** | 0.47 %: **converged** |", "1.2056", TUNING_PD, cell("", "2", "held-out cost"), 1.0),
    fig(STUDIES, "| | 2 (3) | budget | 59 | 960 | 1.1385 | **1.2056** | 0.47 %: **converged** |", "0.47", TUNING_PD, after(SPREAD, 1), 1.0),
    fig(STUDIES, "| | untuned | | | | 1.6907 | 1.7647 | |", "1.6907", TUNING_PD, cell("", "untuned", "training cost"), 1.0),
    fig(STUDIES, "| | untuned | | | | 1.6907 | 1.7647 | |", "1.7647", TUNING_PD, cell("", "untuned", "held-out cost"), 1.0),
    fig(STUDIES, "the chosen gains cost 1.1535 (DOb-FLC, restart 0; untuned 2.2418)", "1.1535", TUNING_FLC, after("On Rapier, seeds 2000..2003: untuned", 1), 1.0),
    fig(STUDIES, "the chosen gains cost 1.1535 (DOb-FLC, restart 0; untuned 2.2418)", "2.2418", TUNING_FLC, after("On Rapier, seeds 2000..2003: untuned", 0), 1.0),
    fig(STUDIES, "and 1.1554 (DOb-PD, restart 2; untuned 1.8742)", "1.1554", TUNING_PD, after("On Rapier, seeds 2000..2003: untuned", 1), 1.0),
    fig(STUDIES, "and 1.1554 (DOb-PD, restart 2; untuned 1.8742)", "1.8742", TUNING_PD, after("On Rapier, seeds 2000..2003: untuned", 0), 1.0),
    fig(STUDIES, "**The DOb-PD restarts agree within 0.47 %**", "0.47", TUNING_PD, after(SPREAD, 1), 1.0),
    fig(STUDIES, "and also 3.6 % higher on the training seeds", "3.6", TUNING_FLC, after(SPREAD, 0), 1.0),
    // ... "The answer".
    fig(STUDIES, "are lower by 4.6 % [4.5, 4.7] (x_e)", "4.6", PAPER_TUNED, cell("", "task_rms_x_e", "relative"), -1.0),
    fig(STUDIES, "are lower by 4.6 % [4.5, 4.7] (x_e)", "4.5", PAPER_TUNED, nth("", "task_rms_x_e", "relative", 2), -1.0),
    fig(STUDIES, "are lower by 4.6 % [4.5, 4.7] (x_e)", "4.7", PAPER_TUNED, nth("", "task_rms_x_e", "relative", 1), -1.0),
    fig(STUDIES, "2.8 % [2.2, 3.4] (y_e)", "2.8", PAPER_TUNED, cell("", "task_rms_y_e", "relative"), -1.0),
    fig(STUDIES, "2.8 % [2.2, 3.4] (y_e)", "2.2", PAPER_TUNED, nth("", "task_rms_y_e", "relative", 2), -1.0),
    fig(STUDIES, "2.8 % [2.2, 3.4] (y_e)", "3.4", PAPER_TUNED, nth("", "task_rms_y_e", "relative", 1), -1.0),
    fig(STUDIES, "and 3.9 % [3.7, 4.2] (z_e)", "3.9", PAPER_TUNED, cell("", "task_rms_z_e", "relative"), -1.0),
    fig(STUDIES, "and 3.9 % [3.7, 4.2] (z_e)", "3.7", PAPER_TUNED, nth("", "task_rms_z_e", "relative", 2), -1.0),
    fig(STUDIES, "and 3.9 % [3.7, 4.2] (z_e)", "4.2", PAPER_TUNED, nth("", "task_rms_z_e", "relative", 1), -1.0),
    fig(STUDIES, "the tool's roll error differs by 1.0 % [0.5, 1.5]", "1.0", PAPER_TUNED, cell("", "task_rms_phi_e", "relative"), 1.0),
    fig(STUDIES, "the tool's roll error differs by 1.0 % [0.5, 1.5]", "0.5", PAPER_TUNED, nth("", "task_rms_phi_e", "relative", 1), 1.0),
    fig(STUDIES, "the tool's roll error differs by 1.0 % [0.5, 1.5]", "1.5", PAPER_TUNED, nth("", "task_rms_phi_e", "relative", 2), 1.0),
    fig(STUDIES, "(Wilcoxon p = 0.57, TOST p = 0.38)", "0.57", PAPER_TUNED, cell("", "placement_error_mm", "p"), 1.0),
    fig(STUDIES, "(Wilcoxon p = 0.57, TOST p = 0.38)", "0.38", PAPER_TUNED, cell("", "placement_error_mm", "TOST p"), 1.0),
    fig(STUDIES, "Untuned, DOb-PD's task-space errors are lower by 1.8 % [0.7, 2.8]", "1.8", PAPER_DEFAULT, cell("", "task_rms_phi_e", "relative"), 1.0),
    fig(STUDIES, "Untuned, DOb-PD's task-space errors are lower by 1.8 % [0.7, 2.8]", "0.7", PAPER_DEFAULT, nth("", "task_rms_phi_e", "relative", 1), 1.0),
    fig(STUDIES, "Untuned, DOb-PD's task-space errors are lower by 1.8 % [0.7, 2.8]", "2.8", PAPER_DEFAULT, nth("", "task_rms_phi_e", "relative", 2), 1.0),
    fig(STUDIES, "to 53.5 % (y_e)", "53.5", PAPER_DEFAULT, cell("", "task_rms_y_e", "relative"), 1.0),
    fig(STUDIES, "DOb-FLC is significantly better on the end-effector position (by 3 % to 5 % per axis", "3", PAPER_TUNED, cell("", "task_rms_y_e", "relative"), -1.0),
    fig(STUDIES, "DOb-FLC is significantly better on the end-effector position (by 3 % to 5 % per axis", "5", PAPER_TUNED, cell("", "task_rms_x_e", "relative"), -1.0),
    fig(STUDIES, "FLC lower in 83 % to 100 % of the seeds", "83", PAPER_TUNED, cell("", "task_rms_y_e", "FLC win rate"), 100.0),
    fig(STUDIES, "FLC lower in 83 % to 100 % of the seeds", "100", PAPER_TUNED, cell("", "task_rms_x_e", "FLC win rate"), 100.0),
    fig(STUDIES, "and its yaw (3 %)", "3", PAPER_TUNED, cell("", "task_rms_psi_e", "relative"), -1.0),
    fig(STUDIES, "the tool's pitch and roll (by 1 % to 5 %)", "1", PAPER_TUNED, cell("", "task_rms_phi_e", "relative"), 1.0),
    fig(STUDIES, "the tool's pitch and roll (by 1 % to 5 %)", "5", PAPER_TUNED, cell("", "task_rms_theta_e", "relative"), 1.0),
    fig(STUDIES, "(by 2 % to 54 %, p < 0.01 on all six)", "2", PAPER_DEFAULT, cell("", "task_rms_phi_e", "relative"), 1.0),
    fig(STUDIES, "(by 2 % to 54 %, p < 0.01 on all six)", "54", PAPER_DEFAULT, cell("", "task_rms_y_e", "relative"), 1.0),
    below(fig(STUDIES, "(by 2 % to 54 %, p < 0.01 on all six)", "0.01", PAPER_DEFAULT, cell("", "task_rms_phi_e", "p"), 1.0)),
    fig(STUDIES, "held-out 1.2065 (DOb-FLC) against 1.2056 (DOb-PD), Rapier 1.1535", "1.2065", TUNING_FLC, cell("", "0", "held-out cost"), 1.0),
    fig(STUDIES, "held-out 1.2065 (DOb-FLC) against 1.2056 (DOb-PD), Rapier 1.1535", "1.2056", TUNING_PD, cell("", "2", "held-out cost"), 1.0),
    fig(STUDIES, "held-out 1.2065 (DOb-FLC) against 1.2056 (DOb-PD), Rapier 1.1535", "1.1535", TUNING_FLC, after("On Rapier, seeds 2000..2003: untuned", 1), 1.0),
    fig(STUDIES, "against 1.1554; the PD's restarts agree within 0.5 %", "1.1554", TUNING_PD, after("On Rapier, seeds 2000..2003: untuned", 1), 1.0),
    fig(STUDIES, "against 1.1554; the PD's restarts agree within 0.5 %", "0.5", TUNING_PD, after(SPREAD, 1), 1.0),
    // docs/studies.md, "Under which conditions?" (condition-*.md, main table).
    fig(STUDIES, "by 14.7 % [14.4, 15.0] (x_e)", "14.7", WIND, cell("", "0", "task_rms_x_e"), 1.0),
    fig(STUDIES, "by 14.7 % [14.4, 15.0] (x_e)", "14.4", WIND, nth("", "0", "task_rms_x_e", 1), 1.0),
    fig(STUDIES, "by 14.7 % [14.4, 15.0] (x_e)", "15.0", WIND, nth("", "0", "task_rms_x_e", 2), 1.0),
    fig(STUDIES, "67.5 % [65.5, 69.4] (y_e)", "67.5", WIND, cell("", "0", "task_rms_y_e"), 1.0),
    fig(STUDIES, "21.0 % [20.6, 21.4] (z_e) in still air", "21.0", WIND, cell("", "0", "task_rms_z_e"), 1.0),
    fig(STUDIES, "10.7 % [9.5, 11.6], 17.0 % [16.3, 17.7] and 14.6 % [14.3, 15.0] at 8 m/s", "10.7", WIND, cell("", "8", "task_rms_x_e"), 1.0),
    fig(STUDIES, "10.7 % [9.5, 11.6], 17.0 % [16.3, 17.7] and 14.6 % [14.3, 15.0] at 8 m/s", "17.0", WIND, cell("", "8", "task_rms_y_e"), 1.0),
    fig(STUDIES, "10.7 % [9.5, 11.6], 17.0 % [16.3, 17.7] and 14.6 % [14.3, 15.0] at 8 m/s", "14.6", WIND, cell("", "8", "task_rms_z_e"), 1.0),
    fig(STUDIES, "(Holm p <= 4.7e-7 for all fifteen)", "4.7e-7", WIND, nth("", "6", "task_rms_x_e", 3), 1.0),
    fig(STUDIES, "Its orientation errors are 30 % (yaw) and 32 % (pitch) higher", "30", WIND, cell("", "0", "task_rms_psi_e"), 1.0),
    fig(STUDIES, "Its orientation errors are 30 % (yaw) and 32 % (pitch) higher", "32", WIND, cell("", "0", "task_rms_theta_e"), 1.0),
    fig(STUDIES, "0.4 % [-0.8, 1.2] and 0.7 % [0.6, 0.8] at 8 m/s", "0.4", WIND, cell("", "8", "task_rms_psi_e"), 1.0),
    fig(STUDIES, "0.4 % [-0.8, 1.2] and 0.7 % [0.6, 0.8] at 8 m/s", "-0.8", WIND, nth("", "8", "task_rms_psi_e", 1), 1.0),
    fig(STUDIES, "0.4 % [-0.8, 1.2] and 0.7 % [0.6, 0.8] at 8 m/s", "0.7", WIND, cell("", "8", "task_rms_theta_e"), 1.0),
    fig(STUDIES, "is 5.4 % [2.6, 8.1] higher in still air (Holm p = 0.031)", "5.4", WIND, cell("", "0", "task_rms_phi_e"), 1.0),
    fig(STUDIES, "is 5.4 % [2.6, 8.1] higher in still air (Holm p = 0.031)", "0.031", WIND, nth("", "0", "task_rms_phi_e", 3), 1.0),
    fig(STUDIES, "placement error is 12.6 % to 13.6 % higher for DOb-FLC up to 4 m/s", "12.6", WIND, cell("", "4", "placement_error_mm"), 1.0),
    fig(STUDIES, "placement error is 12.6 % to 13.6 % higher for DOb-FLC up to 4 m/s", "13.6", WIND, cell("", "0", "placement_error_mm"), 1.0),
    fig(STUDIES, "its z_e error is 7.7 % [7.2, 8.1] higher at 0.05 kg", "7.7", PAYLOAD, cell("", "0.05", "task_rms_z_e"), 1.0),
    fig(STUDIES, "its z_e error is 7.7 % [7.2, 8.1] higher at 0.05 kg", "7.2", PAYLOAD, nth("", "0.05", "task_rms_z_e", 1), 1.0),
    fig(STUDIES, "35.2 % [34.8, 35.7] at 0.30 kg", "35.2", PAYLOAD, cell("", "0.3", "task_rms_z_e"), 1.0),
    fig(STUDIES, "its pitch error 9.7 % [8.1, 11.6] and 39.9 % [38.0, 41.8]", "9.7", PAYLOAD, cell("", "0.05", "task_rms_theta_e"), 1.0),
    fig(STUDIES, "its pitch error 9.7 % [8.1, 11.6] and 39.9 % [38.0, 41.8]", "39.9", PAYLOAD, cell("", "0.3", "task_rms_theta_e"), 1.0),
    fig(STUDIES, "(4.1 % [2.0, 6.2], Holm p = 0.024)", "4.1", PAYLOAD, cell("", "0.15000000000000002", "task_rms_phi_e"), 1.0),
    fig(STUDIES, "(4.1 % [2.0, 6.2], Holm p = 0.024)", "0.024", PAYLOAD, nth("", "0.15000000000000002", "task_rms_phi_e", 3), 1.0),
    fig(STUDIES, "DOb-FLC at 0.05 kg (-33.5 %, p = 0.0058)", "-33.5", PAYLOAD, cell("", "0.05", "max_slip_mm"), 1.0),
    fig(STUDIES, "0.20 kg (-26.2 %, p = 0.0026)", "-26.2", PAYLOAD, cell("", "0.2", "max_slip_mm"), 1.0),
    fig(STUDIES, "0.30 kg (+40.8 %, p = 0.035)", "40.8", PAYLOAD, cell("", "0.3", "max_slip_mm"), 1.0),
    fig(STUDIES, "none of them after Holm (0.14, 0.072, 0.76)", "0.14", PAYLOAD, nth("", "0.05", "max_slip_mm", 3), 1.0),
    fig(STUDIES, "none of them after Holm (0.14, 0.072, 0.76)", "0.072", PAYLOAD, nth("", "0.2", "max_slip_mm", 3), 1.0),
    fig(STUDIES, "none of them after Holm (0.14, 0.072, 0.76)", "0.76", PAYLOAD, nth("", "0.3", "max_slip_mm", 3), 1.0),
    fig(STUDIES, "higher by 5.1 % [4.6, 5.6] (x_e), 87.5 % [83.9, 91.3] (y_e), 24.7 % [24.3, 25.1] (z_e), 11.9 % (yaw) and 21.6 % (pitch)", "5.1", NOISE, cell("", "0", "task_rms_x_e"), 1.0),
    fig(STUDIES, "higher by 5.1 % [4.6, 5.6] (x_e), 87.5 % [83.9, 91.3] (y_e), 24.7 % [24.3, 25.1] (z_e), 11.9 % (yaw) and 21.6 % (pitch)", "87.5", NOISE, cell("", "0", "task_rms_y_e"), 1.0),
    fig(STUDIES, "higher by 5.1 % [4.6, 5.6] (x_e), 87.5 % [83.9, 91.3] (y_e), 24.7 % [24.3, 25.1] (z_e), 11.9 % (yaw) and 21.6 % (pitch)", "24.7", NOISE, cell("", "0", "task_rms_z_e"), 1.0),
    fig(STUDIES, "higher by 5.1 % [4.6, 5.6] (x_e), 87.5 % [83.9, 91.3] (y_e), 24.7 % [24.3, 25.1] (z_e), 11.9 % (yaw) and 21.6 % (pitch)", "11.9", NOISE, cell("", "0", "task_rms_psi_e"), 1.0),
    fig(STUDIES, "higher by 5.1 % [4.6, 5.6] (x_e), 87.5 % [83.9, 91.3] (y_e), 24.7 % [24.3, 25.1] (z_e), 11.9 % (yaw) and 21.6 % (pitch)", "21.6", NOISE, cell("", "0", "task_rms_theta_e"), 1.0),
    fig(STUDIES, "by 22.4 % [21.4, 23.9], 45.5 % [43.9, 47.1], 19.0 % [17.9, 20.1], 27.4 % and 21.0 %", "22.4", NOISE, cell("", "0.02", "task_rms_x_e"), 1.0),
    fig(STUDIES, "by 22.4 % [21.4, 23.9], 45.5 % [43.9, 47.1], 19.0 % [17.9, 20.1], 27.4 % and 21.0 %", "45.5", NOISE, cell("", "0.02", "task_rms_y_e"), 1.0),
    fig(STUDIES, "by 22.4 % [21.4, 23.9], 45.5 % [43.9, 47.1], 19.0 % [17.9, 20.1], 27.4 % and 21.0 %", "19.0", NOISE, cell("", "0.02", "task_rms_z_e"), 1.0),
    fig(STUDIES, "by 22.4 % [21.4, 23.9], 45.5 % [43.9, 47.1], 19.0 % [17.9, 20.1], 27.4 % and 21.0 %", "27.4", NOISE, cell("", "0.02", "task_rms_psi_e"), 1.0),
    fig(STUDIES, "by 22.4 % [21.4, 23.9], 45.5 % [43.9, 47.1], 19.0 % [17.9, 20.1], 27.4 % and 21.0 %", "21.0", NOISE, cell("", "0.02", "task_rms_theta_e"), 1.0),
    fig(STUDIES, "error is 2.0 % [1.0, 3.1] higher for DOb-FLC without noise (Holm p = 0.017)", "2.0", NOISE, cell("", "0", "placement_error_mm"), 1.0),
    fig(STUDIES, "error is 2.0 % [1.0, 3.1] higher for DOb-FLC without noise (Holm p = 0.017)", "0.017", NOISE, nth("", "0", "placement_error_mm", 3), 1.0),
    fig(STUDIES, "(+133.8 % [65.3, 212.5], Holm p = 0.025)", "133.8", NOISE, cell("", "0.02", "max_slip_mm"), 1.0),
    fig(STUDIES, "(+133.8 % [65.3, 212.5], Holm p = 0.025)", "212.5", NOISE, nth("", "0.02", "max_slip_mm", 2), 1.0),
    fig(STUDIES, "(+133.8 % [65.3, 212.5], Holm p = 0.025)", "0.025", NOISE, nth("", "0.02", "max_slip_mm", 3), 1.0),
    fig(STUDIES, "by 4.9 % [4.8, 5.1] and 4.3 % [3.9, 4.7] in still air", "4.9", WIND_TUNED, cell("", "0", "task_rms_x_e"), -1.0),
    fig(STUDIES, "by 4.9 % [4.8, 5.1] and 4.3 % [3.9, 4.7] in still air", "4.8", WIND_TUNED, nth("", "0", "task_rms_x_e", 2), -1.0),
    fig(STUDIES, "by 4.9 % [4.8, 5.1] and 4.3 % [3.9, 4.7] in still air", "5.1", WIND_TUNED, nth("", "0", "task_rms_x_e", 1), -1.0),
    fig(STUDIES, "by 4.9 % [4.8, 5.1] and 4.3 % [3.9, 4.7] in still air", "4.3", WIND_TUNED, cell("", "0", "task_rms_z_e"), -1.0),
    fig(STUDIES, "2.8 % [2.3, 3.6] and 2.9 % [2.6, 3.1] at 8 m/s", "2.8", WIND_TUNED, cell("", "8", "task_rms_x_e"), -1.0),
    fig(STUDIES, "2.8 % [2.3, 3.6] and 2.9 % [2.6, 3.1] at 8 m/s", "3.6", WIND_TUNED, nth("", "8", "task_rms_x_e", 1), -1.0),
    fig(STUDIES, "2.8 % [2.3, 3.6] and 2.9 % [2.6, 3.1] at 8 m/s", "2.9", WIND_TUNED, cell("", "8", "task_rms_z_e"), -1.0),
    fig(STUDIES, "(3.4 % [2.5, 4.2] lower at 4 m/s", "3.4", WIND_TUNED, cell("", "4", "task_rms_y_e"), -1.0),
    fig(STUDIES, "(DOb-FLC 6.1 % [5.4, 6.8] higher at 4 m/s, 2.1 % [2.0, 2.2] at 8 m/s", "6.1", WIND_TUNED, cell("", "4", "task_rms_theta_e"), 1.0),
    fig(STUDIES, "(DOb-FLC 6.1 % [5.4, 6.8] higher at 4 m/s, 2.1 % [2.0, 2.2] at 8 m/s", "2.1", WIND_TUNED, cell("", "8", "task_rms_theta_e"), 1.0),
    fig(STUDIES, "(18.9 % [17.5, 20.2] lower)", "18.9", WIND_TUNED, cell("", "0", "task_rms_theta_e"), -1.0),
    fig(STUDIES, "and at 2 m/s (6.8 %)", "6.8", WIND_TUNED, cell("", "2", "task_rms_theta_e"), -1.0),
    fig(STUDIES, "(+14.5 %, Holm p = 0.0028)", "14.5", WIND_TUNED, cell("", "8", "max_slip_mm"), 1.0),
    fig(STUDIES, "(+14.5 %, Holm p = 0.0028)", "0.0028", WIND_TUNED, nth("", "8", "max_slip_mm", 3), 1.0),
    // docs/studies.md, "Joint space or task space?": the table (circle-*.md).
    fig(STUDIES, "| default | 15.93 / 12.59 | -20.9 % [-21.1, -20.7] | 7.8e-17 | 37.44 / 18.99 | -49.3 % [-49.7, -48.8] | 7.8e-17 | 0.02 / 43.7 | `circle-default.md` |", "15.93", CIRCLE_DEFAULT, cell("", "tool_rms_position", "dob-flc"), 1000.0),
    fig(STUDIES, "| default | 15.93 / 12.59 | -20.9 % [-21.1, -20.7] | 7.8e-17 | 37.44 / 18.99 | -49.3 % [-49.7, -48.8] | 7.8e-17 | 0.02 / 43.7 | `circle-default.md` |", "12.59", CIRCLE_DEFAULT, cell("", "tool_rms_position", "dob-task"), 1000.0),
    fig(STUDIES, "| default | 15.93 / 12.59 | -20.9 % [-21.1, -20.7] | 7.8e-17 | 37.44 / 18.99 | -49.3 % [-49.7, -48.8] | 7.8e-17 | 0.02 / 43.7 | `circle-default.md` |", "-20.9", CIRCLE_DEFAULT, cell("", "tool_rms_position", "relative"), 1.0),
    fig(STUDIES, "| default | 15.93 / 12.59 | -20.9 % [-21.1, -20.7] | 7.8e-17 | 37.44 / 18.99 | -49.3 % [-49.7, -48.8] | 7.8e-17 | 0.02 / 43.7 | `circle-default.md` |", "-21.1", CIRCLE_DEFAULT, nth("", "tool_rms_position", "relative", 1), 1.0),
    fig(STUDIES, "| default | 15.93 / 12.59 | -20.9 % [-21.1, -20.7] | 7.8e-17 | 37.44 / 18.99 | -49.3 % [-49.7, -48.8] | 7.8e-17 | 0.02 / 43.7 | `circle-default.md` |", "-20.7", CIRCLE_DEFAULT, nth("", "tool_rms_position", "relative", 2), 1.0),
    fig(STUDIES, "| default | 15.93 / 12.59 | -20.9 % [-21.1, -20.7] | 7.8e-17 | 37.44 / 18.99 | -49.3 % [-49.7, -48.8] | 7.8e-17 | 0.02 / 43.7 | `circle-default.md` |", "7.8e-17", CIRCLE_DEFAULT, cell("", "tool_rms_position", "Holm"), 1.0),
    fig(STUDIES, "| default | 15.93 / 12.59 | -20.9 % [-21.1, -20.7] | 7.8e-17 | 37.44 / 18.99 | -49.3 % [-49.7, -48.8] | 7.8e-17 | 0.02 / 43.7 | `circle-default.md` |", "37.44", CIRCLE_DEFAULT, cell("", "tool_rms_orientation", "dob-flc"), 1000.0),
    fig(STUDIES, "| default | 15.93 / 12.59 | -20.9 % [-21.1, -20.7] | 7.8e-17 | 37.44 / 18.99 | -49.3 % [-49.7, -48.8] | 7.8e-17 | 0.02 / 43.7 | `circle-default.md` |", "18.99", CIRCLE_DEFAULT, cell("", "tool_rms_orientation", "dob-task"), 1000.0),
    fig(STUDIES, "| default | 15.93 / 12.59 | -20.9 % [-21.1, -20.7] | 7.8e-17 | 37.44 / 18.99 | -49.3 % [-49.7, -48.8] | 7.8e-17 | 0.02 / 43.7 | `circle-default.md` |", "-49.3", CIRCLE_DEFAULT, cell("", "tool_rms_orientation", "relative"), 1.0),
    fig(STUDIES, "| default | 15.93 / 12.59 | -20.9 % [-21.1, -20.7] | 7.8e-17 | 37.44 / 18.99 | -49.3 % [-49.7, -48.8] | 7.8e-17 | 0.02 / 43.7 | `circle-default.md` |", "-49.7", CIRCLE_DEFAULT, nth("", "tool_rms_orientation", "relative", 1), 1.0),
    fig(STUDIES, "| default | 15.93 / 12.59 | -20.9 % [-21.1, -20.7] | 7.8e-17 | 37.44 / 18.99 | -49.3 % [-49.7, -48.8] | 7.8e-17 | 0.02 / 43.7 | `circle-default.md` |", "-48.8", CIRCLE_DEFAULT, nth("", "tool_rms_orientation", "relative", 2), 1.0),
    fig(STUDIES, "| default | 15.93 / 12.59 | -20.9 % [-21.1, -20.7] | 7.8e-17 | 37.44 / 18.99 | -49.3 % [-49.7, -48.8] | 7.8e-17 | 0.02 / 43.7 | `circle-default.md` |", "7.8e-17", CIRCLE_DEFAULT, cell("", "tool_rms_orientation", "Holm"), 1.0),
    fig(STUDIES, "| default | 15.93 / 12.59 | -20.9 % [-21.1, -20.7] | 7.8e-17 | 37.44 / 18.99 | -49.3 % [-49.7, -48.8] | 7.8e-17 | 0.02 / 43.7 | `circle-default.md` |", "0.02", CIRCLE_DEFAULT, cell("", "saturated_steps", "dob-flc"), 1.0),
    fig(STUDIES, "| default | 15.93 / 12.59 | -20.9 % [-21.1, -20.7] | 7.8e-17 | 37.44 / 18.99 | -49.3 % [-49.7, -48.8] | 7.8e-17 | 0.02 / 43.7 | `circle-default.md` |", "43.7", CIRCLE_DEFAULT, cell("", "saturated_steps", "dob-task"), 1.0),
    fig(STUDIES, "| each tuned by `uam tune` (same budget) | 7.52 / 6.79 | -9.7 % [-10.7, -8.7] | 1.3e-16 | 36.08 / 10.60 | -70.6 % [-71.2, -70.0] | 8.2e-17 | 4.3 / 11.8 | `circle-tuned.md` |", "7.52", CIRCLE_TUNED, cell("", "tool_rms_position", "dob-flc"), 1000.0),
    fig(STUDIES, "| each tuned by `uam tune` (same budget) | 7.52 / 6.79 | -9.7 % [-10.7, -8.7] | 1.3e-16 | 36.08 / 10.60 | -70.6 % [-71.2, -70.0] | 8.2e-17 | 4.3 / 11.8 | `circle-tuned.md` |", "6.79", CIRCLE_TUNED, cell("", "tool_rms_position", "dob-task"), 1000.0),
    fig(STUDIES, "| each tuned by `uam tune` (same budget) | 7.52 / 6.79 | -9.7 % [-10.7, -8.7] | 1.3e-16 | 36.08 / 10.60 | -70.6 % [-71.2, -70.0] | 8.2e-17 | 4.3 / 11.8 | `circle-tuned.md` |", "-9.7", CIRCLE_TUNED, cell("", "tool_rms_position", "relative"), 1.0),
    fig(STUDIES, "| each tuned by `uam tune` (same budget) | 7.52 / 6.79 | -9.7 % [-10.7, -8.7] | 1.3e-16 | 36.08 / 10.60 | -70.6 % [-71.2, -70.0] | 8.2e-17 | 4.3 / 11.8 | `circle-tuned.md` |", "-10.7", CIRCLE_TUNED, nth("", "tool_rms_position", "relative", 1), 1.0),
    fig(STUDIES, "| each tuned by `uam tune` (same budget) | 7.52 / 6.79 | -9.7 % [-10.7, -8.7] | 1.3e-16 | 36.08 / 10.60 | -70.6 % [-71.2, -70.0] | 8.2e-17 | 4.3 / 11.8 | `circle-tuned.md` |", "-8.7", CIRCLE_TUNED, nth("", "tool_rms_position", "relative", 2), 1.0),
    fig(STUDIES, "| each tuned by `uam tune` (same budget) | 7.52 / 6.79 | -9.7 % [-10.7, -8.7] | 1.3e-16 | 36.08 / 10.60 | -70.6 % [-71.2, -70.0] | 8.2e-17 | 4.3 / 11.8 | `circle-tuned.md` |", "1.3e-16", CIRCLE_TUNED, cell("", "tool_rms_position", "Holm"), 1.0),
    fig(STUDIES, "| each tuned by `uam tune` (same budget) | 7.52 / 6.79 | -9.7 % [-10.7, -8.7] | 1.3e-16 | 36.08 / 10.60 | -70.6 % [-71.2, -70.0] | 8.2e-17 | 4.3 / 11.8 | `circle-tuned.md` |", "36.08", CIRCLE_TUNED, cell("", "tool_rms_orientation", "dob-flc"), 1000.0),
    fig(STUDIES, "| each tuned by `uam tune` (same budget) | 7.52 / 6.79 | -9.7 % [-10.7, -8.7] | 1.3e-16 | 36.08 / 10.60 | -70.6 % [-71.2, -70.0] | 8.2e-17 | 4.3 / 11.8 | `circle-tuned.md` |", "10.60", CIRCLE_TUNED, cell("", "tool_rms_orientation", "dob-task"), 1000.0),
    fig(STUDIES, "| each tuned by `uam tune` (same budget) | 7.52 / 6.79 | -9.7 % [-10.7, -8.7] | 1.3e-16 | 36.08 / 10.60 | -70.6 % [-71.2, -70.0] | 8.2e-17 | 4.3 / 11.8 | `circle-tuned.md` |", "-70.6", CIRCLE_TUNED, cell("", "tool_rms_orientation", "relative"), 1.0),
    fig(STUDIES, "| each tuned by `uam tune` (same budget) | 7.52 / 6.79 | -9.7 % [-10.7, -8.7] | 1.3e-16 | 36.08 / 10.60 | -70.6 % [-71.2, -70.0] | 8.2e-17 | 4.3 / 11.8 | `circle-tuned.md` |", "-71.2", CIRCLE_TUNED, nth("", "tool_rms_orientation", "relative", 1), 1.0),
    fig(STUDIES, "| each tuned by `uam tune` (same budget) | 7.52 / 6.79 | -9.7 % [-10.7, -8.7] | 1.3e-16 | 36.08 / 10.60 | -70.6 % [-71.2, -70.0] | 8.2e-17 | 4.3 / 11.8 | `circle-tuned.md` |", "-70.0", CIRCLE_TUNED, nth("", "tool_rms_orientation", "relative", 2), 1.0),
    fig(STUDIES, "| each tuned by `uam tune` (same budget) | 7.52 / 6.79 | -9.7 % [-10.7, -8.7] | 1.3e-16 | 36.08 / 10.60 | -70.6 % [-71.2, -70.0] | 8.2e-17 | 4.3 / 11.8 | `circle-tuned.md` |", "8.2e-17", CIRCLE_TUNED, cell("", "tool_rms_orientation", "Holm"), 1.0),
    fig(STUDIES, "| each tuned by `uam tune` (same budget) | 7.52 / 6.79 | -9.7 % [-10.7, -8.7] | 1.3e-16 | 36.08 / 10.60 | -70.6 % [-71.2, -70.0] | 8.2e-17 | 4.3 / 11.8 | `circle-tuned.md` |", "4.3", CIRCLE_TUNED, cell("", "saturated_steps", "dob-flc"), 1.0),
    fig(STUDIES, "| each tuned by `uam tune` (same budget) | 7.52 / 6.79 | -9.7 % [-10.7, -8.7] | 1.3e-16 | 36.08 / 10.60 | -70.6 % [-71.2, -70.0] | 8.2e-17 | 4.3 / 11.8 | `circle-tuned.md` |", "11.8", CIRCLE_TUNED, cell("", "saturated_steps", "dob-task"), 1.0),
    fig(STUDIES, "| default, DOb-Task with `body_cancels_arm = false` | 15.93 / 7.71 | -51.6 % [-51.7, -51.4] | 7.8e-17 | 37.44 / 23.49 | -37.2 % [-39.1, -35.3] | 7.8e-17 | 0.02 / 14.0 | `circle-body-only.md` |", "15.93", CIRCLE_BODY, cell("", "tool_rms_position", "dob-flc"), 1000.0),
    fig(STUDIES, "| default, DOb-Task with `body_cancels_arm = false` | 15.93 / 7.71 | -51.6 % [-51.7, -51.4] | 7.8e-17 | 37.44 / 23.49 | -37.2 % [-39.1, -35.3] | 7.8e-17 | 0.02 / 14.0 | `circle-body-only.md` |", "7.71", CIRCLE_BODY, cell("", "tool_rms_position", "dob-task"), 1000.0),
    fig(STUDIES, "| default, DOb-Task with `body_cancels_arm = false` | 15.93 / 7.71 | -51.6 % [-51.7, -51.4] | 7.8e-17 | 37.44 / 23.49 | -37.2 % [-39.1, -35.3] | 7.8e-17 | 0.02 / 14.0 | `circle-body-only.md` |", "-51.6", CIRCLE_BODY, cell("", "tool_rms_position", "relative"), 1.0),
    fig(STUDIES, "| default, DOb-Task with `body_cancels_arm = false` | 15.93 / 7.71 | -51.6 % [-51.7, -51.4] | 7.8e-17 | 37.44 / 23.49 | -37.2 % [-39.1, -35.3] | 7.8e-17 | 0.02 / 14.0 | `circle-body-only.md` |", "-51.7", CIRCLE_BODY, nth("", "tool_rms_position", "relative", 1), 1.0),
    fig(STUDIES, "| default, DOb-Task with `body_cancels_arm = false` | 15.93 / 7.71 | -51.6 % [-51.7, -51.4] | 7.8e-17 | 37.44 / 23.49 | -37.2 % [-39.1, -35.3] | 7.8e-17 | 0.02 / 14.0 | `circle-body-only.md` |", "-51.4", CIRCLE_BODY, nth("", "tool_rms_position", "relative", 2), 1.0),
    fig(STUDIES, "| default, DOb-Task with `body_cancels_arm = false` | 15.93 / 7.71 | -51.6 % [-51.7, -51.4] | 7.8e-17 | 37.44 / 23.49 | -37.2 % [-39.1, -35.3] | 7.8e-17 | 0.02 / 14.0 | `circle-body-only.md` |", "7.8e-17", CIRCLE_BODY, cell("", "tool_rms_position", "Holm"), 1.0),
    fig(STUDIES, "| default, DOb-Task with `body_cancels_arm = false` | 15.93 / 7.71 | -51.6 % [-51.7, -51.4] | 7.8e-17 | 37.44 / 23.49 | -37.2 % [-39.1, -35.3] | 7.8e-17 | 0.02 / 14.0 | `circle-body-only.md` |", "37.44", CIRCLE_BODY, cell("", "tool_rms_orientation", "dob-flc"), 1000.0),
    fig(STUDIES, "| default, DOb-Task with `body_cancels_arm = false` | 15.93 / 7.71 | -51.6 % [-51.7, -51.4] | 7.8e-17 | 37.44 / 23.49 | -37.2 % [-39.1, -35.3] | 7.8e-17 | 0.02 / 14.0 | `circle-body-only.md` |", "23.49", CIRCLE_BODY, cell("", "tool_rms_orientation", "dob-task"), 1000.0),
    fig(STUDIES, "| default, DOb-Task with `body_cancels_arm = false` | 15.93 / 7.71 | -51.6 % [-51.7, -51.4] | 7.8e-17 | 37.44 / 23.49 | -37.2 % [-39.1, -35.3] | 7.8e-17 | 0.02 / 14.0 | `circle-body-only.md` |", "-37.2", CIRCLE_BODY, cell("", "tool_rms_orientation", "relative"), 1.0),
    fig(STUDIES, "| default, DOb-Task with `body_cancels_arm = false` | 15.93 / 7.71 | -51.6 % [-51.7, -51.4] | 7.8e-17 | 37.44 / 23.49 | -37.2 % [-39.1, -35.3] | 7.8e-17 | 0.02 / 14.0 | `circle-body-only.md` |", "-39.1", CIRCLE_BODY, nth("", "tool_rms_orientation", "relative", 1), 1.0),
    fig(STUDIES, "| default, DOb-Task with `body_cancels_arm = false` | 15.93 / 7.71 | -51.6 % [-51.7, -51.4] | 7.8e-17 | 37.44 / 23.49 | -37.2 % [-39.1, -35.3] | 7.8e-17 | 0.02 / 14.0 | `circle-body-only.md` |", "-35.3", CIRCLE_BODY, nth("", "tool_rms_orientation", "relative", 2), 1.0),
    fig(STUDIES, "| default, DOb-Task with `body_cancels_arm = false` | 15.93 / 7.71 | -51.6 % [-51.7, -51.4] | 7.8e-17 | 37.44 / 23.49 | -37.2 % [-39.1, -35.3] | 7.8e-17 | 0.02 / 14.0 | `circle-body-only.md` |", "7.8e-17", CIRCLE_BODY, cell("", "tool_rms_orientation", "Holm"), 1.0),
    fig(STUDIES, "| default, DOb-Task with `body_cancels_arm = false` | 15.93 / 7.71 | -51.6 % [-51.7, -51.4] | 7.8e-17 | 37.44 / 23.49 | -37.2 % [-39.1, -35.3] | 7.8e-17 | 0.02 / 14.0 | `circle-body-only.md` |", "0.02", CIRCLE_BODY, cell("", "saturated_steps", "dob-flc"), 1.0),
    fig(STUDIES, "| default, DOb-Task with `body_cancels_arm = false` | 15.93 / 7.71 | -51.6 % [-51.7, -51.4] | 7.8e-17 | 37.44 / 23.49 | -37.2 % [-39.1, -35.3] | 7.8e-17 | 0.02 / 14.0 | `circle-body-only.md` |", "14.0", CIRCLE_BODY, cell("", "saturated_steps", "dob-task"), 1.0),
    fig(STUDIES, "| each tuned, DOb-Task with `body_cancels_arm = false` | 7.52 / 5.35 | -28.9 % [-29.5, -28.3] | 8.2e-17 | 36.08 / 6.83 | -81.1 % [-81.6, -80.6] | 8.2e-17 | 4.3 / 2.6 | `circle-tuned-body-only.md` |", "7.52", CIRCLE_TUNED_BODY, cell("", "tool_rms_position", "dob-flc"), 1000.0),
    fig(STUDIES, "| each tuned, DOb-Task with `body_cancels_arm = false` | 7.52 / 5.35 | -28.9 % [-29.5, -28.3] | 8.2e-17 | 36.08 / 6.83 | -81.1 % [-81.6, -80.6] | 8.2e-17 | 4.3 / 2.6 | `circle-tuned-body-only.md` |", "5.35", CIRCLE_TUNED_BODY, cell("", "tool_rms_position", "dob-task"), 1000.0),
    fig(STUDIES, "| each tuned, DOb-Task with `body_cancels_arm = false` | 7.52 / 5.35 | -28.9 % [-29.5, -28.3] | 8.2e-17 | 36.08 / 6.83 | -81.1 % [-81.6, -80.6] | 8.2e-17 | 4.3 / 2.6 | `circle-tuned-body-only.md` |", "-28.9", CIRCLE_TUNED_BODY, cell("", "tool_rms_position", "relative"), 1.0),
    fig(STUDIES, "| each tuned, DOb-Task with `body_cancels_arm = false` | 7.52 / 5.35 | -28.9 % [-29.5, -28.3] | 8.2e-17 | 36.08 / 6.83 | -81.1 % [-81.6, -80.6] | 8.2e-17 | 4.3 / 2.6 | `circle-tuned-body-only.md` |", "-29.5", CIRCLE_TUNED_BODY, nth("", "tool_rms_position", "relative", 1), 1.0),
    fig(STUDIES, "| each tuned, DOb-Task with `body_cancels_arm = false` | 7.52 / 5.35 | -28.9 % [-29.5, -28.3] | 8.2e-17 | 36.08 / 6.83 | -81.1 % [-81.6, -80.6] | 8.2e-17 | 4.3 / 2.6 | `circle-tuned-body-only.md` |", "-28.3", CIRCLE_TUNED_BODY, nth("", "tool_rms_position", "relative", 2), 1.0),
    fig(STUDIES, "| each tuned, DOb-Task with `body_cancels_arm = false` | 7.52 / 5.35 | -28.9 % [-29.5, -28.3] | 8.2e-17 | 36.08 / 6.83 | -81.1 % [-81.6, -80.6] | 8.2e-17 | 4.3 / 2.6 | `circle-tuned-body-only.md` |", "8.2e-17", CIRCLE_TUNED_BODY, cell("", "tool_rms_position", "Holm"), 1.0),
    fig(STUDIES, "| each tuned, DOb-Task with `body_cancels_arm = false` | 7.52 / 5.35 | -28.9 % [-29.5, -28.3] | 8.2e-17 | 36.08 / 6.83 | -81.1 % [-81.6, -80.6] | 8.2e-17 | 4.3 / 2.6 | `circle-tuned-body-only.md` |", "36.08", CIRCLE_TUNED_BODY, cell("", "tool_rms_orientation", "dob-flc"), 1000.0),
    fig(STUDIES, "| each tuned, DOb-Task with `body_cancels_arm = false` | 7.52 / 5.35 | -28.9 % [-29.5, -28.3] | 8.2e-17 | 36.08 / 6.83 | -81.1 % [-81.6, -80.6] | 8.2e-17 | 4.3 / 2.6 | `circle-tuned-body-only.md` |", "6.83", CIRCLE_TUNED_BODY, cell("", "tool_rms_orientation", "dob-task"), 1000.0),
    fig(STUDIES, "| each tuned, DOb-Task with `body_cancels_arm = false` | 7.52 / 5.35 | -28.9 % [-29.5, -28.3] | 8.2e-17 | 36.08 / 6.83 | -81.1 % [-81.6, -80.6] | 8.2e-17 | 4.3 / 2.6 | `circle-tuned-body-only.md` |", "-81.1", CIRCLE_TUNED_BODY, cell("", "tool_rms_orientation", "relative"), 1.0),
    fig(STUDIES, "| each tuned, DOb-Task with `body_cancels_arm = false` | 7.52 / 5.35 | -28.9 % [-29.5, -28.3] | 8.2e-17 | 36.08 / 6.83 | -81.1 % [-81.6, -80.6] | 8.2e-17 | 4.3 / 2.6 | `circle-tuned-body-only.md` |", "-81.6", CIRCLE_TUNED_BODY, nth("", "tool_rms_orientation", "relative", 1), 1.0),
    fig(STUDIES, "| each tuned, DOb-Task with `body_cancels_arm = false` | 7.52 / 5.35 | -28.9 % [-29.5, -28.3] | 8.2e-17 | 36.08 / 6.83 | -81.1 % [-81.6, -80.6] | 8.2e-17 | 4.3 / 2.6 | `circle-tuned-body-only.md` |", "-80.6", CIRCLE_TUNED_BODY, nth("", "tool_rms_orientation", "relative", 2), 1.0),
    fig(STUDIES, "| each tuned, DOb-Task with `body_cancels_arm = false` | 7.52 / 5.35 | -28.9 % [-29.5, -28.3] | 8.2e-17 | 36.08 / 6.83 | -81.1 % [-81.6, -80.6] | 8.2e-17 | 4.3 / 2.6 | `circle-tuned-body-only.md` |", "8.2e-17", CIRCLE_TUNED_BODY, cell("", "tool_rms_orientation", "Holm"), 1.0),
    fig(STUDIES, "| each tuned, DOb-Task with `body_cancels_arm = false` | 7.52 / 5.35 | -28.9 % [-29.5, -28.3] | 8.2e-17 | 36.08 / 6.83 | -81.1 % [-81.6, -80.6] | 8.2e-17 | 4.3 / 2.6 | `circle-tuned-body-only.md` |", "4.3", CIRCLE_TUNED_BODY, cell("", "saturated_steps", "dob-flc"), 1.0),
    fig(STUDIES, "| each tuned, DOb-Task with `body_cancels_arm = false` | 7.52 / 5.35 | -28.9 % [-29.5, -28.3] | 8.2e-17 | 36.08 / 6.83 | -81.1 % [-81.6, -80.6] | 8.2e-17 | 4.3 / 2.6 | `circle-tuned-body-only.md` |", "2.6", CIRCLE_TUNED_BODY, cell("", "saturated_steps", "dob-task"), 1.0),
    // ... "On a real aircraft?": the table's rows of onboard-default.md and onboard-retuned.md.
    fig(STUDIES, "| onboard, 30 ms motors (`scenes/onboard.toml`), default gains | 100 | 0 / 0 | 7.1 / 32.6 / 2.4 | 10.8 / 50.0 / 1.8 | 16156 / 36156 | `onboard-default.md` |", "0", ONBOARD_DEFAULT, cell("", "placed", "dob-flc"), 100.0),
    fig(STUDIES, "| onboard, 30 ms motors (`scenes/onboard.toml`), default gains | 100 | 0 / 0 | 7.1 / 32.6 / 2.4 | 10.8 / 50.0 / 1.8 | 16156 / 36156 | `onboard-default.md` |", "0", ONBOARD_DEFAULT, cell("", "placed", "dob-pd"), 100.0),
    fig(STUDIES, "| onboard, 30 ms motors (`scenes/onboard.toml`), default gains | 100 | 0 / 0 | 7.1 / 32.6 / 2.4 | 10.8 / 50.0 / 1.8 | 16156 / 36156 | `onboard-default.md` |", "7.1", ONBOARD_DEFAULT, cell("", "rms_x", "dob-flc"), 1000.0),
    fig(STUDIES, "| onboard, 30 ms motors (`scenes/onboard.toml`), default gains | 100 | 0 / 0 | 7.1 / 32.6 / 2.4 | 10.8 / 50.0 / 1.8 | 16156 / 36156 | `onboard-default.md` |", "10.8", ONBOARD_DEFAULT, cell("", "rms_x", "dob-pd"), 1000.0),
    fig(STUDIES, "| onboard, 30 ms motors (`scenes/onboard.toml`), default gains | 100 | 0 / 0 | 7.1 / 32.6 / 2.4 | 10.8 / 50.0 / 1.8 | 16156 / 36156 | `onboard-default.md` |", "32.6", ONBOARD_DEFAULT, cell("", "rms_y", "dob-flc"), 1000.0),
    fig(STUDIES, "| onboard, 30 ms motors (`scenes/onboard.toml`), default gains | 100 | 0 / 0 | 7.1 / 32.6 / 2.4 | 10.8 / 50.0 / 1.8 | 16156 / 36156 | `onboard-default.md` |", "50.0", ONBOARD_DEFAULT, cell("", "rms_y", "dob-pd"), 1000.0),
    fig(STUDIES, "| onboard, 30 ms motors (`scenes/onboard.toml`), default gains | 100 | 0 / 0 | 7.1 / 32.6 / 2.4 | 10.8 / 50.0 / 1.8 | 16156 / 36156 | `onboard-default.md` |", "2.4", ONBOARD_DEFAULT, cell("", "rms_z", "dob-flc"), 1000.0),
    fig(STUDIES, "| onboard, 30 ms motors (`scenes/onboard.toml`), default gains | 100 | 0 / 0 | 7.1 / 32.6 / 2.4 | 10.8 / 50.0 / 1.8 | 16156 / 36156 | `onboard-default.md` |", "1.8", ONBOARD_DEFAULT, cell("", "rms_z", "dob-pd"), 1000.0),
    fig(STUDIES, "| onboard, 30 ms motors (`scenes/onboard.toml`), default gains | 100 | 0 / 0 | 7.1 / 32.6 / 2.4 | 10.8 / 50.0 / 1.8 | 16156 / 36156 | `onboard-default.md` |", "16156", ONBOARD_DEFAULT, cell("", "saturated_steps", "dob-flc"), 1.0),
    fig(STUDIES, "| onboard, 30 ms motors (`scenes/onboard.toml`), default gains | 100 | 0 / 0 | 7.1 / 32.6 / 2.4 | 10.8 / 50.0 / 1.8 | 16156 / 36156 | `onboard-default.md` |", "36156", ONBOARD_DEFAULT, cell("", "saturated_steps", "dob-pd"), 1.0),
    fig(STUDIES, "| the same, gains retuned on `scenes/onboard.toml` (`gains-onboard-dob-*.toml`) | 100 | 97 / 98 | 1.9 / 2.0 / 1.8 | 2.6 / 1.8 / 1.6 | 453 / 478 | `onboard-retuned.md` |", "97", ONBOARD_RETUNED, cell("", "placed", "dob-flc"), 100.0),
    fig(STUDIES, "| the same, gains retuned on `scenes/onboard.toml` (`gains-onboard-dob-*.toml`) | 100 | 97 / 98 | 1.9 / 2.0 / 1.8 | 2.6 / 1.8 / 1.6 | 453 / 478 | `onboard-retuned.md` |", "98", ONBOARD_RETUNED, cell("", "placed", "dob-pd"), 100.0),
    fig(STUDIES, "| the same, gains retuned on `scenes/onboard.toml` (`gains-onboard-dob-*.toml`) | 100 | 97 / 98 | 1.9 / 2.0 / 1.8 | 2.6 / 1.8 / 1.6 | 453 / 478 | `onboard-retuned.md` |", "1.9", ONBOARD_RETUNED, cell("", "rms_x", "dob-flc"), 1000.0),
    fig(STUDIES, "| the same, gains retuned on `scenes/onboard.toml` (`gains-onboard-dob-*.toml`) | 100 | 97 / 98 | 1.9 / 2.0 / 1.8 | 2.6 / 1.8 / 1.6 | 453 / 478 | `onboard-retuned.md` |", "2.6", ONBOARD_RETUNED, cell("", "rms_x", "dob-pd"), 1000.0),
    fig(STUDIES, "| the same, gains retuned on `scenes/onboard.toml` (`gains-onboard-dob-*.toml`) | 100 | 97 / 98 | 1.9 / 2.0 / 1.8 | 2.6 / 1.8 / 1.6 | 453 / 478 | `onboard-retuned.md` |", "2.0", ONBOARD_RETUNED, cell("", "rms_y", "dob-flc"), 1000.0),
    fig(STUDIES, "| the same, gains retuned on `scenes/onboard.toml` (`gains-onboard-dob-*.toml`) | 100 | 97 / 98 | 1.9 / 2.0 / 1.8 | 2.6 / 1.8 / 1.6 | 453 / 478 | `onboard-retuned.md` |", "1.8", ONBOARD_RETUNED, cell("", "rms_y", "dob-pd"), 1000.0),
    fig(STUDIES, "| the same, gains retuned on `scenes/onboard.toml` (`gains-onboard-dob-*.toml`) | 100 | 97 / 98 | 1.9 / 2.0 / 1.8 | 2.6 / 1.8 / 1.6 | 453 / 478 | `onboard-retuned.md` |", "1.8", ONBOARD_RETUNED, cell("", "rms_z", "dob-flc"), 1000.0),
    fig(STUDIES, "| the same, gains retuned on `scenes/onboard.toml` (`gains-onboard-dob-*.toml`) | 100 | 97 / 98 | 1.9 / 2.0 / 1.8 | 2.6 / 1.8 / 1.6 | 453 / 478 | `onboard-retuned.md` |", "1.6", ONBOARD_RETUNED, cell("", "rms_z", "dob-pd"), 1000.0),
    fig(STUDIES, "| the same, gains retuned on `scenes/onboard.toml` (`gains-onboard-dob-*.toml`) | 100 | 97 / 98 | 1.9 / 2.0 / 1.8 | 2.6 / 1.8 / 1.6 | 453 / 478 | `onboard-retuned.md` |", "453", ONBOARD_RETUNED, cell("", "saturated_steps", "dob-flc"), 1.0),
    fig(STUDIES, "| the same, gains retuned on `scenes/onboard.toml` (`gains-onboard-dob-*.toml`) | 100 | 97 / 98 | 1.9 / 2.0 / 1.8 | 2.6 / 1.8 / 1.6 | 453 / 478 | `onboard-retuned.md` |", "478", ONBOARD_RETUNED, cell("", "saturated_steps", "dob-pd"), 1.0),
    fig(README, "touch-down peaks at 8.1 N", "8.1", PUSH_FRICTION, cell("", "force_touchdown_peak_n", "dob-flc"), 1.0),
    // docs/studies.md, "Pushing on a surface": the table of push.md.
    fig(STUDIES, "| DOb-FLC | 0.0317 | 0.124 (worst 0.45) | 98 / 100 | 20.1 (13.6-27.2) | 0 | 1.15 | 3.69 |", "0.0317", PUSH, cell("", "force_rms_error_n", "dob-flc"), 1.0),
    fig(STUDIES, "| DOb-FLC | 0.0317 | 0.124 (worst 0.45) | 98 / 100 | 20.1 (13.6-27.2) | 0 | 1.15 | 3.69 |", "0.124", PUSH, cell("", "force_max_error_n", "dob-flc"), 1.0),
    fig(STUDIES, "| DOb-FLC | 0.0317 | 0.124 (worst 0.45) | 98 / 100 | 20.1 (13.6-27.2) | 0 | 1.15 | 3.69 |", "20.1", PUSH, cell("", "force_peak_n", "dob-flc"), 1.0),
    fig(STUDIES, "| DOb-FLC | 0.0317 | 0.124 (worst 0.45) | 98 / 100 | 20.1 (13.6-27.2) | 0 | 1.15 | 3.69 |", "0", PUSH, cell("", "force_contact_losses", "dob-flc"), 1.0),
    fig(STUDIES, "| DOb-FLC | 0.0317 | 0.124 (worst 0.45) | 98 / 100 | 20.1 (13.6-27.2) | 0 | 1.15 | 3.69 |", "1.15", PUSH, cell("", "force_slip_mm", "dob-flc"), 1.0),
    fig(STUDIES, "| DOb-FLC | 0.0317 | 0.124 (worst 0.45) | 98 / 100 | 20.1 (13.6-27.2) | 0 | 1.15 | 3.69 |", "3.69", PUSH, cell("", "force_contact_slip_mm", "dob-flc"), 1.0),
    fig(STUDIES, "| DOb-Task | 0.0343 | 0.164 (worst 0.39) | 81 / 100 | 20.7 (13.4-27.7) | 0 | 1.16 | 25.29 |", "0.0343", PUSH, cell("", "force_rms_error_n", "dob-task"), 1.0),
    fig(STUDIES, "| DOb-Task | 0.0343 | 0.164 (worst 0.39) | 81 / 100 | 20.7 (13.4-27.7) | 0 | 1.16 | 25.29 |", "0.164", PUSH, cell("", "force_max_error_n", "dob-task"), 1.0),
    fig(STUDIES, "| DOb-Task | 0.0343 | 0.164 (worst 0.39) | 81 / 100 | 20.7 (13.4-27.7) | 0 | 1.16 | 25.29 |", "20.7", PUSH, cell("", "force_peak_n", "dob-task"), 1.0),
    fig(STUDIES, "| DOb-Task | 0.0343 | 0.164 (worst 0.39) | 81 / 100 | 20.7 (13.4-27.7) | 0 | 1.16 | 25.29 |", "0", PUSH, cell("", "force_contact_losses", "dob-task"), 1.0),
    fig(STUDIES, "| DOb-Task | 0.0343 | 0.164 (worst 0.39) | 81 / 100 | 20.7 (13.4-27.7) | 0 | 1.16 | 25.29 |", "1.16", PUSH, cell("", "force_slip_mm", "dob-task"), 1.0),
    fig(STUDIES, "| DOb-Task | 0.0343 | 0.164 (worst 0.39) | 81 / 100 | 20.7 (13.4-27.7) | 0 | 1.16 | 25.29 |", "25.29", PUSH, cell("", "force_contact_slip_mm", "dob-task"), 1.0),
    // ... "with friction": the table of push-friction.md and push-friction-old-law.md.
    fig(STUDIES, "| this loop, DOb-FLC | 1.69 | 255 | 32.0 | 8.1 | `docs/studies/push-friction.md` |", "1.69", PUSH_FRICTION, cell("", "force_rms_error_n", "dob-flc"), 1.0),
    fig(STUDIES, "| this loop, DOb-FLC | 1.69 | 255 | 32.0 | 8.1 | `docs/studies/push-friction.md` |", "255", PUSH_FRICTION, cell("", "force_contact_losses", "dob-flc"), 1.0),
    fig(STUDIES, "| this loop, DOb-FLC | 1.69 | 255 | 32.0 | 8.1 | `docs/studies/push-friction.md` |", "32.0", PUSH_FRICTION, cell("", "force_slip_mm", "dob-flc"), 1.0),
    fig(STUDIES, "| this loop, DOb-FLC | 1.69 | 255 | 32.0 | 8.1 | `docs/studies/push-friction.md` |", "8.1", PUSH_FRICTION, cell("", "force_touchdown_peak_n", "dob-flc"), 1.0),
    fig(STUDIES, "| this loop, DOb-Task | 2.72 | 422 | 39.3 | 9.8 | same |", "2.72", PUSH_FRICTION, cell("", "force_rms_error_n", "dob-task"), 1.0),
    fig(STUDIES, "| this loop, DOb-Task | 2.72 | 422 | 39.3 | 9.8 | same |", "422", PUSH_FRICTION, cell("", "force_contact_losses", "dob-task"), 1.0),
    fig(STUDIES, "| this loop, DOb-Task | 2.72 | 422 | 39.3 | 9.8 | same |", "39.3", PUSH_FRICTION, cell("", "force_slip_mm", "dob-task"), 1.0),
    fig(STUDIES, "| this loop, DOb-Task | 2.72 | 422 | 39.3 | 9.8 | same |", "9.8", PUSH_FRICTION, cell("", "force_touchdown_peak_n", "dob-task"), 1.0),
    fig(STUDIES, "| the loop as first built, DOb-Task | 3.24 | 366 | 148 | 31.9 | `docs/studies/push-friction-old-law.md` |", "3.24", PUSH_FRICTION_OLD, cell("", "force_rms_error_n", "dob-task"), 1.0),
    fig(STUDIES, "| the loop as first built, DOb-Task | 3.24 | 366 | 148 | 31.9 | `docs/studies/push-friction-old-law.md` |", "366", PUSH_FRICTION_OLD, cell("", "force_contact_losses", "dob-task"), 1.0),
    fig(STUDIES, "| the loop as first built, DOb-Task | 3.24 | 366 | 148 | 31.9 | `docs/studies/push-friction-old-law.md` |", "148", PUSH_FRICTION_OLD, cell("", "force_slip_mm", "dob-task"), 1.0),
    fig(STUDIES, "| the loop as first built, DOb-Task | 3.24 | 366 | 148 | 31.9 | `docs/studies/push-friction-old-law.md` |", "31.9", PUSH_FRICTION_OLD, cell("", "force_touchdown_peak_n", "dob-task"), 1.0),
    fig(STUDIES, "| the loop as first built, DOb-FLC | 4.13 | 158 | 775 | 31.7 | same (1 run diverged) |", "4.13", PUSH_FRICTION_OLD, cell("", "force_rms_error_n", "dob-flc"), 1.0),
    fig(STUDIES, "| the loop as first built, DOb-FLC | 4.13 | 158 | 775 | 31.7 | same (1 run diverged) |", "158", PUSH_FRICTION_OLD, cell("", "force_contact_losses", "dob-flc"), 1.0),
    fig(STUDIES, "| the loop as first built, DOb-FLC | 4.13 | 158 | 775 | 31.7 | same (1 run diverged) |", "775", PUSH_FRICTION_OLD, cell("", "force_slip_mm", "dob-flc"), 1.0),
    fig(STUDIES, "| the loop as first built, DOb-FLC | 4.13 | 158 | 775 | 31.7 | same (1 run diverged) |", "31.7", PUSH_FRICTION_OLD, cell("", "force_touchdown_peak_n", "dob-flc"), 1.0),
    // README, "Which controller on which platform? (any robot)".
    fig(README, "keeps its tool 0.673 mm RMS", "0.673", ANY_TILTED, cell("", TOOL_RMS, "dob-task"), 1.0),
    fig(README, "DOb-Task and 0.319 mm with DOb-PD", "0.319", ANY_TILTED, cell("", TOOL_RMS, "dob-pd"), 1.0),
    fig(README, "against 10.15 and 9.44 mm", "10.15", ANY_HEXARM, cell("", TOOL_RMS, "dob-task"), 1.0),
    fig(README, "against 10.15 and 9.44 mm", "9.44", ANY_HEXARM, cell("", TOOL_RMS, "dob-pd"), 1.0),
    fig(README, "(-93.4 % and -96.6 %, every seed)", "-93.4", ANY_PLATFORMS_TASK, cell("", TOOL_RMS, "relative"), 1.0),
    fig(README, "(-93.4 % and -96.6 %, every seed)", "-96.6", ANY_PLATFORMS_PD, cell("", TOOL_RMS, "relative"), 1.0),
    fig(README, "tool position is 7.6 % worse", "7.6", ANY_HEXARM, cell("", TOOL_RMS, "relative"), 1.0),
    fig(README, "the tilted twin's tool is 0.218 mm RMS", "0.218", ANY_TASK_GAINS, cell("", TOOL_RMS, "dob-task"), 1.0),
    fig(README, "31.8 % better than DOb-PD's", "31.8", ANY_TASK_GAINS, cell("", TOOL_RMS, "relative"), -1.0),
    fig(STUDIES, "| DOb-Task / DOb-PD | 0.218 / 0.319 | -31.8 % [-32.3, -31.3] | 0.190 / 0.242 | -21.6 %", "0.190", ANY_TASK_GAINS, cell("", TOOL_ORIENTATION, "dob-task"), 1.0),
    fig(STUDIES, "| DOb-Task / DOb-PD | 0.218 / 0.319 | -31.8 % [-32.3, -31.3] | 0.190 / 0.242 | -21.6 %", "-21.6", ANY_TASK_GAINS, cell("", TOOL_ORIENTATION, "relative"), 1.0),
    fig(STUDIES, "| DOb-Task / DOb-PD | 0.218 / 0.319 | -31.8 % [-32.3, -31.3] | 0.190 / 0.242 | -21.6 %", "-32.3", ANY_TASK_GAINS, nth("", TOOL_RMS, "relative", 1), 1.0),
    fig(README, "(its orientation 29.2 % better)", "29.2", ANY_HEXARM, cell("", TOOL_ORIENTATION, "relative"), -1.0),
    // docs/studies.md, "Any robot: joint or task space, under- or fully actuated?".
    fig(STUDIES, "| DOb-Task / DOb-PD | 10.15 / 9.44 | +7.6 % [+7.4, +7.8] | 13.71 / 19.37 | -29.2 %", "7.4", ANY_HEXARM, nth("", TOOL_RMS, "relative", 1), 1.0),
    fig(STUDIES, "| DOb-Task / DOb-PD | 10.15 / 9.44 | +7.6 % [+7.4, +7.8] | 13.71 / 19.37 | -29.2 %", "7.8", ANY_HEXARM, nth("", TOOL_RMS, "relative", 2), 1.0),
    fig(STUDIES, "| DOb-Task / DOb-PD | 10.15 / 9.44 | +7.6 % [+7.4, +7.8] | 13.71 / 19.37 | -29.2 %", "13.71", ANY_HEXARM, cell("", TOOL_ORIENTATION, "dob-task"), 1.0),
    fig(STUDIES, "| DOb-Task / DOb-PD | 10.15 / 9.44 | +7.6 % [+7.4, +7.8] | 13.71 / 19.37 | -29.2 %", "19.37", ANY_HEXARM, cell("", TOOL_ORIENTATION, "dob-pd"), 1.0),
    fig(STUDIES, "| DOb-Task / DOb-PD | 0.673 / 0.319 | +110.8 % [+109.1, +112.3] | 1.256 / 0.242 | +419.5 %", "110.8", ANY_TILTED, cell("", TOOL_RMS, "relative"), 1.0),
    fig(STUDIES, "| DOb-Task / DOb-PD | 0.673 / 0.319 | +110.8 % [+109.1, +112.3] | 1.256 / 0.242 | +419.5 %", "1.256", ANY_TILTED, cell("", TOOL_ORIENTATION, "dob-task"), 1.0),
    fig(STUDIES, "| DOb-Task / DOb-PD | 0.673 / 0.319 | +110.8 % [+109.1, +112.3] | 1.256 / 0.242 | +419.5 %", "0.242", ANY_TILTED, cell("", TOOL_ORIENTATION, "dob-pd"), 1.0),
    fig(STUDIES, "| DOb-Task / DOb-PD | 0.673 / 0.319 | +110.8 % [+109.1, +112.3] | 1.256 / 0.242 | +419.5 %", "419.5", ANY_TILTED, cell("", TOOL_ORIENTATION, "relative"), 1.0),
    fig(STUDIES, "| tilted / plain | 0.673 / 10.15 | -93.4 % [-93.4, -93.3] | 1.256 / 13.71 | -90.8 %", "-90.8", ANY_PLATFORMS_TASK, cell("", TOOL_ORIENTATION, "relative"), 1.0),
    fig(STUDIES, "| tilted / plain | 0.319 / 9.44 | -96.6 % [-96.6, -96.6] | 0.242 / 19.37 | -98.8 %", "-98.8", ANY_PLATFORMS_PD, cell("", TOOL_ORIENTATION, "relative"), 1.0),
    fig(STUDIES, "6.15 saturated periods a run", "6.15", ANY_HEXARM, cell("", "saturated_periods (periods)", "dob-task"), 1.0),
    // README and docs/studies.md, "Any robot: DOb-FLC against DOb-PD".
    fig(README, "its tool 9.87 against 9.44 mm on the hexarm (+4.6 %)", "9.87", ANY_FLC, cell("", TOOL_RMS, "dob-flc"), 1.0),
    fig(README, "against 9.44 mm on the hexarm (+4.6 %)", "4.6", ANY_FLC, cell("", TOOL_RMS, "relative"), 1.0),
    fig(README, "0.402 against 0.319 mm on the tilted twin", "0.402", ANY_FLC_TILTED, cell("", TOOL_RMS, "dob-flc"), 1.0),
    fig(README, "(+26.0 %), because the rule base", "26.0", ANY_FLC_TILTED, cell("", TOOL_RMS, "relative"), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 9.87 / 9.44 | +4.6 % [+4.5, +4.7] | 19.36 / 19.37 | -0.0 % | 1.72 / 1.18 |", "9.87", ANY_FLC, cell("", TOOL_RMS, "dob-flc"), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 9.87 / 9.44 | +4.6 % [+4.5, +4.7] | 19.36 / 19.37 | -0.0 % | 1.72 / 1.18 |", "9.44", ANY_FLC, cell("", TOOL_RMS, "dob-pd"), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 9.87 / 9.44 | +4.6 % [+4.5, +4.7] | 19.36 / 19.37 | -0.0 % | 1.72 / 1.18 |", "4.6", ANY_FLC, cell("", TOOL_RMS, "relative"), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 9.87 / 9.44 | +4.6 % [+4.5, +4.7] | 19.36 / 19.37 | -0.0 % | 1.72 / 1.18 |", "4.5", ANY_FLC, nth("", TOOL_RMS, "relative", 1), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 9.87 / 9.44 | +4.6 % [+4.5, +4.7] | 19.36 / 19.37 | -0.0 % | 1.72 / 1.18 |", "4.7", ANY_FLC, nth("", TOOL_RMS, "relative", 2), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 9.87 / 9.44 | +4.6 % [+4.5, +4.7] | 19.36 / 19.37 | -0.0 % | 1.72 / 1.18 |", "19.36", ANY_FLC, cell("", TOOL_ORIENTATION, "dob-flc"), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 9.87 / 9.44 | +4.6 % [+4.5, +4.7] | 19.36 / 19.37 | -0.0 % | 1.72 / 1.18 |", "19.37", ANY_FLC, cell("", TOOL_ORIENTATION, "dob-pd"), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 9.87 / 9.44 | +4.6 % [+4.5, +4.7] | 19.36 / 19.37 | -0.0 % | 1.72 / 1.18 |", "-0.0", ANY_FLC, cell("", TOOL_ORIENTATION, "relative"), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 9.87 / 9.44 | +4.6 % [+4.5, +4.7] | 19.36 / 19.37 | -0.0 % | 1.72 / 1.18 |", "1.72", ANY_FLC, cell("", BASE_RMS, "dob-flc"), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 9.87 / 9.44 | +4.6 % [+4.5, +4.7] | 19.36 / 19.37 | -0.0 % | 1.72 / 1.18 |", "1.18", ANY_FLC, cell("", BASE_RMS, "dob-pd"), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 0.402 / 0.319 | +26.0 % [+25.8, +26.2] | 0.293 / 0.242 | +21.1 % | 0.424 / 0.332 |", "0.402", ANY_FLC_TILTED, cell("", TOOL_RMS, "dob-flc"), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 0.402 / 0.319 | +26.0 % [+25.8, +26.2] | 0.293 / 0.242 | +21.1 % | 0.424 / 0.332 |", "0.319", ANY_FLC_TILTED, cell("", TOOL_RMS, "dob-pd"), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 0.402 / 0.319 | +26.0 % [+25.8, +26.2] | 0.293 / 0.242 | +21.1 % | 0.424 / 0.332 |", "26.0", ANY_FLC_TILTED, cell("", TOOL_RMS, "relative"), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 0.402 / 0.319 | +26.0 % [+25.8, +26.2] | 0.293 / 0.242 | +21.1 % | 0.424 / 0.332 |", "25.8", ANY_FLC_TILTED, nth("", TOOL_RMS, "relative", 1), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 0.402 / 0.319 | +26.0 % [+25.8, +26.2] | 0.293 / 0.242 | +21.1 % | 0.424 / 0.332 |", "26.2", ANY_FLC_TILTED, nth("", TOOL_RMS, "relative", 2), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 0.402 / 0.319 | +26.0 % [+25.8, +26.2] | 0.293 / 0.242 | +21.1 % | 0.424 / 0.332 |", "0.293", ANY_FLC_TILTED, cell("", TOOL_ORIENTATION, "dob-flc"), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 0.402 / 0.319 | +26.0 % [+25.8, +26.2] | 0.293 / 0.242 | +21.1 % | 0.424 / 0.332 |", "0.242", ANY_FLC_TILTED, cell("", TOOL_ORIENTATION, "dob-pd"), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 0.402 / 0.319 | +26.0 % [+25.8, +26.2] | 0.293 / 0.242 | +21.1 % | 0.424 / 0.332 |", "21.1", ANY_FLC_TILTED, cell("", TOOL_ORIENTATION, "relative"), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 0.402 / 0.319 | +26.0 % [+25.8, +26.2] | 0.293 / 0.242 | +21.1 % | 0.424 / 0.332 |", "0.424", ANY_FLC_TILTED, cell("", BASE_RMS, "dob-flc"), 1.0),
    fig(STUDIES, "| DOb-FLC / DOb-PD | 0.402 / 0.319 | +26.0 % [+25.8, +26.2] | 0.293 / 0.242 | +21.1 % | 0.424 / 0.332 |", "0.332", ANY_FLC_TILTED, cell("", BASE_RMS, "dob-pd"), 1.0),
    fig(STUDIES, "by 4.6 % on the hexarm", "4.6", ANY_FLC, cell("", TOOL_RMS, "relative"), 1.0),
    fig(STUDIES, "and by 26 % on the tilted twin", "26", ANY_FLC_TILTED, cell("", TOOL_RMS, "relative"), 1.0),
    fig(STUDIES, "| hexarm, both tuned | DOb-FLC / DOb-PD | 7.73 / 7.81 | -1.0 % [-1.1, -0.9] | 16.51 / 16.55 | -0.2 % | 0.448 / 0.647 |", "7.73", ANY_FLC_TUNED, cell("", TOOL_RMS, "dob-flc"), 1.0),
    fig(STUDIES, "| hexarm, both tuned | DOb-FLC / DOb-PD | 7.73 / 7.81 | -1.0 % [-1.1, -0.9] | 16.51 / 16.55 | -0.2 % | 0.448 / 0.647 |", "7.81", ANY_FLC_TUNED, cell("", TOOL_RMS, "dob-pd"), 1.0),
    fig(STUDIES, "| hexarm, both tuned | DOb-FLC / DOb-PD | 7.73 / 7.81 | -1.0 % [-1.1, -0.9] | 16.51 / 16.55 | -0.2 % | 0.448 / 0.647 |", "-1.0", ANY_FLC_TUNED, cell("", TOOL_RMS, "relative"), 1.0),
    fig(STUDIES, "| hexarm, both tuned | DOb-FLC / DOb-PD | 7.73 / 7.81 | -1.0 % [-1.1, -0.9] | 16.51 / 16.55 | -0.2 % | 0.448 / 0.647 |", "-1.1", ANY_FLC_TUNED, nth("", TOOL_RMS, "relative", 1), 1.0),
    fig(STUDIES, "| hexarm, both tuned | DOb-FLC / DOb-PD | 7.73 / 7.81 | -1.0 % [-1.1, -0.9] | 16.51 / 16.55 | -0.2 % | 0.448 / 0.647 |", "-0.9", ANY_FLC_TUNED, nth("", TOOL_RMS, "relative", 2), 1.0),
    fig(STUDIES, "| hexarm, both tuned | DOb-FLC / DOb-PD | 7.73 / 7.81 | -1.0 % [-1.1, -0.9] | 16.51 / 16.55 | -0.2 % | 0.448 / 0.647 |", "16.51", ANY_FLC_TUNED, cell("", TOOL_ORIENTATION, "dob-flc"), 1.0),
    fig(STUDIES, "| hexarm, both tuned | DOb-FLC / DOb-PD | 7.73 / 7.81 | -1.0 % [-1.1, -0.9] | 16.51 / 16.55 | -0.2 % | 0.448 / 0.647 |", "16.55", ANY_FLC_TUNED, cell("", TOOL_ORIENTATION, "dob-pd"), 1.0),
    fig(STUDIES, "| hexarm, both tuned | DOb-FLC / DOb-PD | 7.73 / 7.81 | -1.0 % [-1.1, -0.9] | 16.51 / 16.55 | -0.2 % | 0.448 / 0.647 |", "-0.2", ANY_FLC_TUNED, cell("", TOOL_ORIENTATION, "relative"), 1.0),
    fig(STUDIES, "| hexarm, both tuned | DOb-FLC / DOb-PD | 7.73 / 7.81 | -1.0 % [-1.1, -0.9] | 16.51 / 16.55 | -0.2 % | 0.448 / 0.647 |", "0.448", ANY_FLC_TUNED, cell("", BASE_RMS, "dob-flc"), 1.0),
    fig(STUDIES, "| hexarm, both tuned | DOb-FLC / DOb-PD | 7.73 / 7.81 | -1.0 % [-1.1, -0.9] | 16.51 / 16.55 | -0.2 % | 0.448 / 0.647 |", "0.647", ANY_FLC_TUNED, cell("", BASE_RMS, "dob-pd"), 1.0),
    fig(STUDIES, "| tilted hexarm, both tuned (not converged) | DOb-FLC / DOb-PD | 0.0578 / 0.0759 | -23.8 % [-28.0, -19.1] | 0.151 / 0.189 | -20.2 % | 0.0433 / 0.0314 |", "0.0578", ANY_FLC_TUNED_TILTED, cell("", TOOL_RMS, "dob-flc"), 1.0),
    fig(STUDIES, "| tilted hexarm, both tuned (not converged) | DOb-FLC / DOb-PD | 0.0578 / 0.0759 | -23.8 % [-28.0, -19.1] | 0.151 / 0.189 | -20.2 % | 0.0433 / 0.0314 |", "0.0759", ANY_FLC_TUNED_TILTED, cell("", TOOL_RMS, "dob-pd"), 1.0),
    fig(STUDIES, "| tilted hexarm, both tuned (not converged) | DOb-FLC / DOb-PD | 0.0578 / 0.0759 | -23.8 % [-28.0, -19.1] | 0.151 / 0.189 | -20.2 % | 0.0433 / 0.0314 |", "-23.8", ANY_FLC_TUNED_TILTED, cell("", TOOL_RMS, "relative"), 1.0),
    fig(STUDIES, "| tilted hexarm, both tuned (not converged) | DOb-FLC / DOb-PD | 0.0578 / 0.0759 | -23.8 % [-28.0, -19.1] | 0.151 / 0.189 | -20.2 % | 0.0433 / 0.0314 |", "-28.0", ANY_FLC_TUNED_TILTED, nth("", TOOL_RMS, "relative", 1), 1.0),
    fig(STUDIES, "| tilted hexarm, both tuned (not converged) | DOb-FLC / DOb-PD | 0.0578 / 0.0759 | -23.8 % [-28.0, -19.1] | 0.151 / 0.189 | -20.2 % | 0.0433 / 0.0314 |", "-19.1", ANY_FLC_TUNED_TILTED, nth("", TOOL_RMS, "relative", 2), 1.0),
    fig(STUDIES, "| tilted hexarm, both tuned (not converged) | DOb-FLC / DOb-PD | 0.0578 / 0.0759 | -23.8 % [-28.0, -19.1] | 0.151 / 0.189 | -20.2 % | 0.0433 / 0.0314 |", "0.151", ANY_FLC_TUNED_TILTED, cell("", TOOL_ORIENTATION, "dob-flc"), 1.0),
    fig(STUDIES, "| tilted hexarm, both tuned (not converged) | DOb-FLC / DOb-PD | 0.0578 / 0.0759 | -23.8 % [-28.0, -19.1] | 0.151 / 0.189 | -20.2 % | 0.0433 / 0.0314 |", "0.189", ANY_FLC_TUNED_TILTED, cell("", TOOL_ORIENTATION, "dob-pd"), 1.0),
    fig(STUDIES, "| tilted hexarm, both tuned (not converged) | DOb-FLC / DOb-PD | 0.0578 / 0.0759 | -23.8 % [-28.0, -19.1] | 0.151 / 0.189 | -20.2 % | 0.0433 / 0.0314 |", "-20.2", ANY_FLC_TUNED_TILTED, cell("", TOOL_ORIENTATION, "relative"), 1.0),
    fig(STUDIES, "| tilted hexarm, both tuned (not converged) | DOb-FLC / DOb-PD | 0.0578 / 0.0759 | -23.8 % [-28.0, -19.1] | 0.151 / 0.189 | -20.2 % | 0.0433 / 0.0314 |", "0.0433", ANY_FLC_TUNED_TILTED, cell("", BASE_RMS, "dob-flc"), 1.0),
    fig(STUDIES, "| tilted hexarm, both tuned (not converged) | DOb-FLC / DOb-PD | 0.0578 / 0.0759 | -23.8 % [-28.0, -19.1] | 0.151 / 0.189 | -20.2 % | 0.0433 / 0.0314 |", "0.0314", ANY_FLC_TUNED_TILTED, cell("", BASE_RMS, "dob-pd"), 1.0),
    fig(STUDIES, "| hexarm | DOb-PD | 2.8842 -> 2.4453 | 2.8772 -> 2.4063 | 1.27 % |", "2.8842", ANY_TUNE_PD, cell(ANY_COSTS, "held-out", "untuned"), 1.0),
    fig(STUDIES, "| hexarm | DOb-PD | 2.8842 -> 2.4453 | 2.8772 -> 2.4063 | 1.27 % |", "2.4453", ANY_TUNE_PD, cell(ANY_COSTS, "held-out", "tuned"), 1.0),
    fig(STUDIES, "| hexarm | DOb-PD | 2.8842 -> 2.4453 | 2.8772 -> 2.4063 | 1.27 % |", "2.4063", ANY_TUNE_PD, cell(ANY_COSTS, "Rapier, seeds 2000..2003", "tuned"), 1.0),
    fig(STUDIES, "| hexarm | DOb-PD | 2.8842 -> 2.4453 | 2.8772 -> 2.4063 | 1.27 % |", "2.8772", ANY_TUNE_PD, cell(ANY_COSTS, "Rapier, seeds 2000..2003", "untuned"), 1.0),
    fig(STUDIES, "| hexarm | DOb-PD | 2.8842 -> 2.4453 | 2.8772 -> 2.4063 | 1.27 % |", "1.27", ANY_TUNE_PD, after("Restarts' held-out spread: ", 0), 1.0),
    fig(STUDIES, "| hexarm | DOb-FLC | 2.9281 -> 2.4351 | 2.9204 -> 2.4011 | 0.15 % |", "2.9281", ANY_TUNE_FLC, cell(ANY_COSTS, "held-out", "untuned"), 1.0),
    fig(STUDIES, "| hexarm | DOb-FLC | 2.9281 -> 2.4351 | 2.9204 -> 2.4011 | 0.15 % |", "2.4351", ANY_TUNE_FLC, cell(ANY_COSTS, "held-out", "tuned"), 1.0),
    fig(STUDIES, "| hexarm | DOb-FLC | 2.9281 -> 2.4351 | 2.9204 -> 2.4011 | 0.15 % |", "2.4011", ANY_TUNE_FLC, cell(ANY_COSTS, "Rapier, seeds 2000..2003", "tuned"), 1.0),
    fig(STUDIES, "| hexarm | DOb-FLC | 2.9281 -> 2.4351 | 2.9204 -> 2.4011 | 0.15 % |", "2.9204", ANY_TUNE_FLC, cell(ANY_COSTS, "Rapier, seeds 2000..2003", "untuned"), 1.0),
    fig(STUDIES, "| hexarm | DOb-FLC | 2.9281 -> 2.4351 | 2.9204 -> 2.4011 | 0.15 % |", "0.15", ANY_TUNE_FLC, after("Restarts' held-out spread: ", 0), 1.0),
    fig(STUDIES, "| tilted hexarm | DOb-PD | 0.0555 -> 0.0076 | 0.0559 -> 0.0288 | 21.86 % |", "0.0555", ANY_TUNE_PD_TILTED, cell(ANY_COSTS, "held-out", "untuned"), 1.0),
    fig(STUDIES, "| tilted hexarm | DOb-PD | 0.0555 -> 0.0076 | 0.0559 -> 0.0288 | 21.86 % |", "0.0076", ANY_TUNE_PD_TILTED, cell(ANY_COSTS, "held-out", "tuned"), 1.0),
    fig(STUDIES, "| tilted hexarm | DOb-PD | 0.0555 -> 0.0076 | 0.0559 -> 0.0288 | 21.86 % |", "0.0288", ANY_TUNE_PD_TILTED, cell(ANY_COSTS, "Rapier, seeds 2000..2003", "tuned"), 1.0),
    fig(STUDIES, "| tilted hexarm | DOb-PD | 0.0555 -> 0.0076 | 0.0559 -> 0.0288 | 21.86 % |", "0.0559", ANY_TUNE_PD_TILTED, cell(ANY_COSTS, "Rapier, seeds 2000..2003", "untuned"), 1.0),
    fig(STUDIES, "| tilted hexarm | DOb-PD | 0.0555 -> 0.0076 | 0.0559 -> 0.0288 | 21.86 % |", "21.86", ANY_TUNE_PD_TILTED, after("Restarts' held-out spread: ", 0), 1.0),
    fig(STUDIES, "| tilted hexarm | DOb-FLC | 0.0696 -> 0.0113 | 0.0690 -> 0.0208 | 21.48 % |", "0.0696", ANY_TUNE_FLC_TILTED, cell(ANY_COSTS, "held-out", "untuned"), 1.0),
    fig(STUDIES, "| tilted hexarm | DOb-FLC | 0.0696 -> 0.0113 | 0.0690 -> 0.0208 | 21.48 % |", "0.0113", ANY_TUNE_FLC_TILTED, cell(ANY_COSTS, "held-out", "tuned"), 1.0),
    fig(STUDIES, "| tilted hexarm | DOb-FLC | 0.0696 -> 0.0113 | 0.0690 -> 0.0208 | 21.48 % |", "0.0208", ANY_TUNE_FLC_TILTED, cell(ANY_COSTS, "Rapier, seeds 2000..2003", "tuned"), 1.0),
    fig(STUDIES, "| tilted hexarm | DOb-FLC | 0.0696 -> 0.0113 | 0.0690 -> 0.0208 | 21.48 % |", "0.0690", ANY_TUNE_FLC_TILTED, cell(ANY_COSTS, "Rapier, seeds 2000..2003", "untuned"), 1.0),
    fig(STUDIES, "| tilted hexarm | DOb-FLC | 0.0696 -> 0.0113 | 0.0690 -> 0.0208 | 21.48 % |", "21.48", ANY_TUNE_FLC_TILTED, after("Restarts' held-out spread: ", 0), 1.0),
    fig(README, "7.73 against 7.81 mm on the hexarm (-1.0 %", "7.73", ANY_FLC_TUNED, cell("", TOOL_RMS, "dob-flc"), 1.0),
    fig(README, "7.73 against 7.81 mm on the hexarm (-1.0 %", "7.81", ANY_FLC_TUNED, cell("", TOOL_RMS, "dob-pd"), 1.0),
    fig(README, "7.73 against 7.81 mm on the hexarm (-1.0 %", "-1.0", ANY_FLC_TUNED, cell("", TOOL_RMS, "relative"), 1.0),
    fig(README, "0.0578 against 0.0759 mm on the tilted twin (-23.8 %", "0.0578", ANY_FLC_TUNED_TILTED, cell("", TOOL_RMS, "dob-flc"), 1.0),
    fig(README, "0.0578 against 0.0759 mm on the tilted twin (-23.8 %", "0.0759", ANY_FLC_TUNED_TILTED, cell("", TOOL_RMS, "dob-pd"), 1.0),
    fig(README, "0.0578 against 0.0759 mm on the tilted twin (-23.8 %", "-23.8", ANY_FLC_TUNED_TILTED, cell("", TOOL_RMS, "relative"), 1.0),
    fig(STUDIES, "by 23.8 % on the tilted twin, where it did not", "23.8", ANY_FLC_TUNED_TILTED, cell("", TOOL_RMS, "relative"), -1.0),
    fig(STUDIES, "by\n1.0 % in tool position on the hexarm", "1.0", ANY_FLC_TUNED, cell("", TOOL_RMS, "relative"), -1.0),
    fig(CONTROL, "DOb-FLC's tool is 4.6 % worse than DOb-PD's", "4.6", ANY_FLC, cell("", TOOL_RMS, "relative"), 1.0),
    fig(CONTROL, "and 26.0 % worse on the tilted twin", "26.0", ANY_FLC_TILTED, cell("", TOOL_RMS, "relative"), 1.0),
];
