//! A value that starts with `-` is the option's value, never taken for another option: every
//! option whose value may start with a minus sign (ranges, shards, sizes, lists, numbers)
//! refuses a bad negative value with exit 2 and a message naming that option, as clap words
//! it (`invalid value '-1..5' for '--seeds <SEEDS>'`), not "unexpected argument '-1'".

mod common;

use common::{error_line, fresh, uam};

/// `(the command before the option, the option, the command after it)`.
const OPTIONS: &[(&[&str], &str, &[&str])] = &[
    (
        &["sweep", "scenes/hover.toml"],
        "--seeds",
        &["--out", "{out}"],
    ),
    (
        &["sweep", "scenes/hover.toml"],
        "--shard",
        &["--out", "{out}"],
    ),
    (
        &["study", "scenes/hover.toml"],
        "--seeds",
        &["--out", "{out}"],
    ),
    (
        &["tune", "scenes/hover.toml", "--controller", "dob-pd"],
        "--seeds",
        &["--out", "{out}"],
    ),
    (
        &["tune", "scenes/hover.toml", "--controller", "dob-pd"],
        "--holdout",
        &["--out", "{out}"],
    ),
    (
        &["tune", "scenes/hover.toml", "--controller", "dob-pd"],
        "--rapier-seeds",
        &["--out", "{out}"],
    ),
    (
        &["render", "scenes/hover.toml"],
        "--size",
        &["--out", "{out}/v.mp4"],
    ),
    (&["fk"], "--q", &[]),
    (&["ik"], "--pose", &[]),
];

/// Negative values of every shape these options take, none of them valid.
const NEGATIVE: &[&str] = &["-1..5", "-1/3", "-64x48", "-5", "-0.5", "-1,2", "-x"];

#[test]
fn a_negative_value_is_refused_naming_its_option() {
    let out = fresh("option-values");
    let out = out.to_str().unwrap();
    let mut wrong = Vec::new();
    for (before, option, after) in OPTIONS {
        for v in NEGATIVE {
            let mut args: Vec<String> = before.iter().map(|s| s.to_string()).collect();
            args.push(option.to_string());
            args.push(v.to_string());
            args.extend(after.iter().map(|s| s.replace("{out}", out)));
            let a: Vec<&str> = args.iter().map(String::as_str).collect();
            let o = uam(&a);
            let line = error_line(&o);
            let names =
                line.contains(&format!("'{option} <")) || line.contains(&format!("{option} {v}"));
            if o.status.code() != Some(2) || !names || line.contains("unexpected argument") {
                wrong.push(format!(
                    "  {}: exit {:?}: {line}",
                    args.join(" "),
                    o.status.code()
                ));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "{} refusals do not name their option:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
}
