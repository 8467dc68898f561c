//! Resumable state is checked before it is trusted: a `tune.csv` row whose cost was edited
//! (to -1000, NaN, inf), a row that no tuning wrote, a sweep's row file edited, a `runs.csv`
//! edited between the shards and their merge, and a folder of the previous format are each
//! refused (exit 2) naming the file and line; a `runs.csv` missing a row that `rows/` holds is
//! repaired from `rows/`, and the temporary files of dead writers are removed.

mod common;

use std::path::{Path, PathBuf};

use common::{assert_ok, error_line, fresh, ok_json, uam};

/// A short tuning of DOb-PD on hover into `out` (`budget` evaluations of 4 particles).
fn tune(out: &Path, budget: &str) -> std::process::Output {
    uam(&[
        "tune",
        "scenes/hover.toml",
        "--controller",
        "dob-pd",
        "--out",
        out.to_str().unwrap(),
        "--engine",
        "analytic",
        "--duration",
        "0.2",
        "--seeds",
        "1",
        "--particles",
        "4",
        "--budget",
        budget,
        "--no-rapier",
        "--holdout",
        "1000..1001",
    ])
}

/// `path` with its line `n` (from 1) given to `edit`.
fn edit_line(path: &Path, n: usize, edit: impl Fn(&str) -> String) {
    let text = std::fs::read_to_string(path).unwrap();
    let lines: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, l)| if i + 1 == n { edit(l) } else { l.to_string() })
        .collect();
    std::fs::write(path, lines.join("\n") + "\n").unwrap();
}

/// A line's cells with cell `k` replaced.
fn with_cell(line: &str, k: usize, value: &str) -> String {
    let mut cells: Vec<&str> = line.split(',').collect();
    cells[k] = value;
    cells.join(",")
}

/// Asserts exit 2 with an error line containing each of `parts`.
fn refused(o: &std::process::Output, parts: &[&str]) {
    let line = error_line(o);
    assert_eq!(o.status.code(), Some(2), "{line}");
    for p in parts {
        assert!(line.contains(p), "`{p}` not in: {line}");
    }
}

#[test]
fn an_edited_or_foreign_row_of_tune_csv_is_refused_naming_its_line() {
    let base = fresh("tampered-tune");
    ok_json(&tune(&base, "8"));
    let csv = base.join("tune.csv");
    let original = std::fs::read_to_string(&csv).unwrap();
    // A cost made the best by hand, NaN or inf: the same command (a larger budget resumes)
    // refuses the row instead of choosing it.
    for cost in ["-1000", "NaN", "inf"] {
        std::fs::write(&csv, &original).unwrap();
        edit_line(&csv, 4, |l| with_cell(l, 3, cost));
        refused(
            &tune(&base, "12"),
            &[&format!("{}:4:", csv.display()), "digest"],
        );
    }
    // A row no tuning of this folder wrote: one of a tuning of other seeds.
    let other = fresh("tampered-tune-other");
    let o = uam(&[
        "tune",
        "scenes/hover.toml",
        "--controller",
        "dob-pd",
        "--out",
        other.to_str().unwrap(),
        "--engine",
        "analytic",
        "--duration",
        "0.2",
        "--seeds",
        "2..3",
        "--particles",
        "4",
        "--budget",
        "8",
        "--no-rapier",
        "--holdout",
        "1000..1001",
    ]);
    ok_json(&o);
    let foreign = std::fs::read_to_string(other.join("tune.csv")).unwrap();
    // Its header names other runs (cost_s2): the same columns under this folder's names.
    let row = foreign.lines().nth(3).unwrap();
    std::fs::write(&csv, format!("{original}{row}\n")).unwrap();
    let n = original.lines().count() + 1;
    refused(
        &tune(&base, "12"),
        &[&format!("{}:{n}:", csv.display()), "does not match"],
    );
    // A row twice.
    let second = original.lines().nth(2).unwrap();
    std::fs::write(&csv, format!("{original}{second}\n")).unwrap();
    refused(
        &tune(&base, "12"),
        &[&format!("{}:{n}:", csv.display()), "again (line 3"],
    );
    // Untouched, it resumes, and a dead writer's temporary file is removed.
    std::fs::write(&csv, &original).unwrap();
    let stale = base.join(".tune.json.4194000.tmp");
    std::fs::write(&stale, "{").unwrap();
    ok_json(&tune(&base, "12"));
    assert!(!stale.exists(), "a dead writer's temporary file is kept");
    // A folder of the previous format is refused with what to do.
    let json = base.join("tune.json");
    let text = std::fs::read_to_string(&json).unwrap();
    std::fs::write(&json, text.replace("uam-tune/3", "uam-tune/2")).unwrap();
    refused(&tune(&base, "12"), &["earlier uam version", "start afresh"]);
}

/// A short hover sweep into `out` with extra arguments.
fn sweep(out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "sweep",
        "scenes/hover.toml",
        "--out",
        out.to_str().unwrap(),
        "--engine",
        "analytic",
        "--duration",
        "0.2",
        "--seeds",
        "0..4",
    ];
    args.extend_from_slice(extra);
    uam(&args)
}

fn merge(out: &Path, shards: &[PathBuf]) -> std::process::Output {
    let mut args = vec!["sweep-merge", "--out", out.to_str().unwrap()];
    args.extend(shards.iter().map(|d| d.to_str().unwrap()));
    uam(&args)
}

#[test]
fn a_merge_reads_rows_and_refuses_a_table_edited_after_the_shards_ran() {
    let whole = fresh("tampered-whole");
    assert_ok(&sweep(&whole, &[]));
    let shards: Vec<PathBuf> = (0..2)
        .map(|k| {
            let d = fresh(&format!("tampered-shard{k}"));
            assert_ok(&sweep(&d, &["--shard", &format!("{k}/2")]));
            d
        })
        .collect();
    let table = shards[0].join("runs.csv");
    let original = std::fs::read_to_string(&table).unwrap();
    // A metric edited in a shard's runs.csv: refused, naming the line.
    edit_line(&table, 2, |l| with_cell(l, 7, "0.000001"));
    refused(
        &merge(&fresh("tampered-m1"), &shards),
        &[&format!("{}:2:", table.display()), "differs from rows/"],
    );
    // runs.csv missing a row (a crash before it was rebuilt): the row comes from rows/, and
    // the merge is the unsharded sweep; a dead writer's temporary file in rows/ is ignored.
    let mut lines: Vec<&str> = original.lines().collect();
    lines.remove(1);
    std::fs::write(&table, lines.join("\n") + "\n").unwrap();
    std::fs::write(shards[1].join("rows/.s0-dob-pd.csv.4194000.tmp"), "run_id").unwrap();
    let merged = fresh("tampered-m2");
    ok_json(&merge(&merged, &shards));
    let timing_free = |d: &Path| -> Vec<String> {
        std::fs::read_to_string(d.join("runs.csv"))
            .unwrap()
            .lines()
            .map(|l| l.rsplit_once(',').unwrap().0.to_string())
            .collect()
    };
    assert_eq!(timing_free(&merged), timing_free(&whole));
    // A row file edited: refused by its digest, naming the file and line, both by the merge
    // and by the sweep resuming.
    std::fs::write(&table, &original).unwrap();
    let id = original.lines().nth(1).unwrap().split(',').next().unwrap();
    let row = shards[0].join("rows").join(format!("{id}.csv"));
    let row_text = std::fs::read_to_string(&row).unwrap();
    edit_line(&row, 2, |l| with_cell(l, 7, "0.000001"));
    refused(
        &merge(&fresh("tampered-m3"), &shards),
        &[&format!("{}:2:", row.display()), "digest"],
    );
    refused(
        &sweep(&shards[0], &["--shard", "0/2"]),
        &[&format!("{}:2:", row.display()), "digest"],
    );
    // The sweep resuming removes a dead writer's temporary row.
    std::fs::write(&row, &row_text).unwrap();
    let stale = shards[0]
        .join("rows")
        .join(format!(".{id}.csv.4194000.tmp"));
    std::fs::write(&stale, "run_id").unwrap();
    assert_ok(&sweep(&shards[0], &["--shard", "0/2"]));
    assert!(!stale.exists(), "a dead writer's temporary row is kept");
    // A folder of the previous format is refused with what to do.
    let json = shards[0].join("sweep.json");
    let text = std::fs::read_to_string(&json).unwrap();
    std::fs::write(&json, text.replace("uam-sweep/2", "uam-sweep/1")).unwrap();
    refused(
        &sweep(&shards[0], &["--shard", "0/2"]),
        &["earlier uam version", "start the sweep afresh"],
    );
}
