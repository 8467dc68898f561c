//! The digest that seals each row of resumable state (`rows/<run_id>.csv` of a sweep, each
//! line of `tune.csv`): the first 128 bits of SHA-256 over the work's identity (its *seal*: a
//! sweep's spec, a tuning's spec without its budget) and the row's cells as written, in hex in
//! a last `digest` column. A row whose cells were edited, or that another sweep or tuning
//! wrote, does not match and is refused before it is trusted (`docs/studies.md`).

use serde::Serialize;
use sha2::{Digest, Sha256};

/// The name of the digest column.
pub const DIGEST_COLUMN: &str = "digest";

/// The seal of the work that `identity` identifies: the SHA-256 of its JSON, in hex.
pub fn seal<T: Serialize>(identity: &T) -> String {
    let json = serde_json::to_string(identity).expect("specs serialize");
    hex(&Sha256::digest(json.as_bytes()))
}

/// The digest of the row `cells` (the line without its digest cell) under `seal`.
pub fn digest(seal: &str, cells: &str) -> String {
    let mut h = Sha256::new();
    h.update(seal.as_bytes());
    h.update(b"\n");
    h.update(cells.as_bytes());
    hex(&h.finalize()[..16])
}

/// `cells` with its digest appended as a last cell.
pub fn sealed(seal: &str, cells: &str) -> String {
    format!("{cells},{}", digest(seal, cells))
}

/// Splits a sealed line into its cells and checks its digest: the cells, or why not.
pub fn open<'a>(seal: &str, line: &'a str) -> Result<&'a str, String> {
    let Some((cells, found)) = line.rsplit_once(',') else {
        return Err("no digest cell".into());
    };
    if digest(seal, cells) != found {
        return Err(format!(
            "its {DIGEST_COLUMN} `{found}` does not match its cells: the row was edited, damaged, or written by another sweep or tuning"
        ));
    }
    Ok(cells)
}

fn hex(bytes: &[u8]) -> String {
    use std::fmt::Write as _;
    let mut s = String::with_capacity(bytes.len() * 2);
    for b in bytes {
        let _ = write!(s, "{b:02x}");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sealed_row_opens_under_its_seal_only_and_not_once_edited() {
        let a = seal(&("sweep", 1));
        let b = seal(&("sweep", 2));
        let line = sealed(&a, "s0-dob-pd,0,dob-pd,0.25");
        assert_eq!(open(&a, &line), Ok("s0-dob-pd,0,dob-pd,0.25"));
        assert!(open(&b, &line).is_err(), "another sweep's row");
        let edited = line.replacen("0.25", "0.26", 1);
        assert!(open(&a, &edited).unwrap_err().contains("does not match"));
        assert!(open(&a, "no-digest").is_err());
        // 128 bits in hex.
        assert_eq!(line.rsplit_once(',').unwrap().1.len(), 32);
    }
}
