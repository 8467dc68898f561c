//! An `f64` as text, byte for byte as `{}` (`Display`) writes it, in about a third of the
//! instructions: the CSV writer's formatting ([`crate::timeseries::Writer`]).
//!
//! `{}` writes the shortest digits that read back to the same `f64` (of those, the closest to
//! the value, a tie away from zero), laid out in positional notation without an exponent:
//! `0.` and zeros before the digits when the value is below 1, zeros after them for a large
//! integer, a point inside them otherwise, no trailing `.0`; a `-` before a negative value.
//! The `zmij` crate (dtolnay's port of Zverovich's Schubfach-based algorithm, already
//! serde_json's) computes the same shortest digits, closest, but breaks a tie to an even last
//! digit, and lays them out its own way: positional between `1e-5` and `1e16` (`12.34`,
//! `0.00001`, with `.0` after an integer: `123.0`), exponent notation outside (`1e-7`,
//! `1.5e+22`). [`push_display`] copies the positional text (less an integer's `.0`), lays
//! the exponent notation out again from its digits and the point's place, and moves a tie
//! away from zero (an exact test, [`is_tie_above`]). The tests below check every kind of
//! `f64` and millions of random bit patterns against `{}`.

/// Appends `v` to `out` exactly as `write!(out, "{v}")` would.
pub(crate) fn push_display(out: &mut Vec<u8>, v: f64) {
    if v == 0.0 || !v.is_finite() {
        use std::io::Write as _;
        let _ = write!(out, "{v}");
        return;
    }
    let mut buffer = zmij::Buffer::new();
    let text = buffer.format_finite(v).as_bytes();
    let (m, e) = odd_mantissa_and_exponent(v);
    // The exponent notation (`1.234e-7`, `1e+30`) ends in `e` and at most 4 more bytes.
    // (A plain loop over those bytes, the form docs/performance.md measured: the reverse
    // iterator `rev().take(5)` cost the onboard scene 4.7 M instructions more in its first
    // 10 s, more than its margin to the 15 % goal.)
    #[allow(clippy::manual_contains)]
    let exponent_notation = text[text.len().saturating_sub(5)..]
        .iter()
        .any(|&c| c == b'e');
    if exponent_notation {
        push_from_exponent_notation(out, text, m, e);
        return;
    }
    // The positional notation, `12.34`, `0.001234` or `1234000.0`: `{}`'s but for the
    // integers' `.0`.
    let start = out.len();
    let body = text.strip_suffix(b".0").unwrap_or(text);
    out.extend_from_slice(body);
    // A tie needs an exact value of at most 18 digits, so at most 22 places after the point
    // (`e >= -22`, see `is_tie_above`); only then is the place after the last digit `q` found.
    if e >= -23 {
        let digits = &mut out[start..];
        let zeros = digits.iter().rev().take_while(|&&c| c == b'0').count();
        let q = if body.len() < text.len() {
            zeros as i32 - 1
        } else {
            let dot = digits
                .iter()
                .position(|&c| c == b'.')
                .unwrap_or(digits.len());
            -((digits.len() - dot - 1) as i32) - 1
        };
        let last = digits.len() - zeros - 1;
        if e == q && is_tie_above(m, e, &digits[..=last]) {
            digits[last] += 1;
        }
    }
}

/// `|v| = m 2^e` with `m` odd (`v` finite, not zero).
fn odd_mantissa_and_exponent(v: f64) -> (u64, i32) {
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1u64 << 52) - 1);
    let (m, e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1u64 << 52), biased - 1075)
    };
    let tz = m.trailing_zeros();
    (m >> tz, e + tz as i32)
}

/// The longest text zmij writes for the mantissa of a finite `f64` in exponent notation,
/// without its sign: 17 digits and a point.
const MANTISSA_BYTES: usize = 18;

/// Appends zmij's exponent notation `text` (`[-]d[.ddd]e(+|-)x`) of `|v| = m 2^e` laid out as
/// `{}` lays it out.
fn push_from_exponent_notation(out: &mut Vec<u8>, text: &[u8], m: u64, e: i32) {
    let (negative, text) = match text.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, text),
    };
    let (mantissa, exponent) = match text.iter().position(|&c| c == b'e') {
        Some(at) => (&text[..at], exponent_of(&text[at + 1..])),
        None => (text, 0),
    };
    // The digits without the point, and the point's place: the value is
    // 0.d1 d2 ... dn * 10^point.
    let mut digits = [0u8; MANTISSA_BYTES];
    let mut n = 0;
    let mut point = None;
    for &c in mantissa.iter().take(MANTISSA_BYTES) {
        if c == b'.' {
            point = Some(n);
        } else {
            digits[n] = c;
            n += 1;
        }
    }
    let point = point.unwrap_or(n) as i32 + exponent;
    let mut last = n;
    while last > 1 && digits[last - 1] == b'0' {
        last -= 1;
    }
    let d = &mut digits[..last];
    if e == point - d.len() as i32 - 1 && is_tie_above(m, e, d) {
        d[d.len() - 1] += 1;
    }
    if negative {
        out.push(b'-');
    }
    if point <= 0 {
        out.extend_from_slice(b"0.");
        out.resize(out.len() + (-point) as usize, b'0');
        out.extend_from_slice(d);
    } else if (point as usize) < d.len() {
        let (int, frac) = d.split_at(point as usize);
        out.extend_from_slice(int);
        out.push(b'.');
        out.extend_from_slice(frac);
    } else {
        out.extend_from_slice(d);
        out.resize(out.len() + point as usize - d.len(), b'0');
    }
}

/// Whether `m 2^e` (`m` odd) is exactly halfway between the digits `d` (ASCII, up to 17
/// significant ones ending in one not zero; a sign, a point and leading zeros are skipped) and the next ones up in their last
/// place, for `e = q`, the place after that last one (`m 2^e = (10 d + 5) 10^q`).
///
/// A tie. zmij then takes the even last digit, `{}` the one away from zero; zmij's is even, so
/// `{}`'s is one more in the last place, which carries nowhere. Both sides' odd parts and
/// powers of two must agree: `N = 10 d + 5` is odd, `N 10^q = N 5^q 2^q`, so `e = q` (the
/// caller's test) and `m = N 5^q` (`q >= 0`) or `N = m 5^-q` (`q < 0`), compared in 128-bit
/// integers (a product that overflows cannot equal a 53-bit `m` or an 18-digit `N`).
fn is_tie_above(m: u64, e: i32, d: &[u8]) -> bool {
    let n = d
        .iter()
        .filter(|c| c.is_ascii_digit())
        .fold(0u128, |acc, &c| acc * 10 + u128::from(c - b'0'))
        * 10
        + 5;
    let times_power_of_five = |x: u128, k: u32| 5u128.checked_pow(k).and_then(|p| x.checked_mul(p));
    if e >= 0 {
        times_power_of_five(n, e as u32) == Some(u128::from(m))
    } else {
        times_power_of_five(u128::from(m), (-e) as u32) == Some(n)
    }
}

/// The exponent zmij writes after its `e`: a sign, then decimal digits.
fn exponent_of(text: &[u8]) -> i32 {
    let (sign, digits) = match text.split_first() {
        Some((b'-', rest)) => (-1, rest),
        Some((b'+', rest)) => (1, rest),
        _ => (1, text),
    };
    sign * digits
        .iter()
        .fold(0i32, |e, &c| e * 10 + i32::from(c - b'0'))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(v: f64) {
        let mut ours = b"x,".to_vec();
        push_display(&mut ours, v);
        assert_eq!(
            String::from_utf8_lossy(&ours[2..]),
            format!("{v}"),
            "bits {:#018x} ({v:e})",
            v.to_bits()
        );
    }

    /// SplitMix64: a fixed, documented stream of 64-bit patterns.
    struct SplitMix(u64);
    impl SplitMix {
        fn next(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        }
    }

    #[test]
    fn edge_cases_are_written_as_display_writes_them() {
        let mut values = vec![
            0.0,
            -0.0,
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            f64::EPSILON,
            5e-324,
            -5e-324,
            1e-7,
            0.1,
            0.2,
            0.3,
            1.0 / 3.0,
            2.0 / 3.0,
            9007199254740993.0,
            123456789012345680.0,
            1.5,
            -2.5,
            0.5,
            100.0,
            1e-5,
            1e-4,
            0.001,
        ];
        // Every power of ten and its neighbours one bit either side, both signs.
        for k in -325..=309 {
            let p: f64 = format!("1e{k}").parse().unwrap();
            for b in [p.to_bits().wrapping_sub(1), p.to_bits(), p.to_bits() + 1] {
                values.push(f64::from_bits(b));
                values.push(-f64::from_bits(b));
            }
        }
        // Every power of two and its neighbours, subnormals included.
        for e in -1074..=1023 {
            let p = 2f64.powi(e);
            for b in [p.to_bits() - 1, p.to_bits(), p.to_bits() + 1] {
                values.push(f64::from_bits(b));
            }
        }
        // Integers: small ones, those around 2^53, and 10^16..10^22 with their neighbours.
        for i in -2000..2000 {
            values.push(i as f64);
        }
        for i in 0..2000u64 {
            values.push(((1u64 << 53) - 1000 + i) as f64);
        }
        for k in 16..=22 {
            let p = 10f64.powi(k);
            for i in -50..50 {
                values.push(p + i as f64 * p * f64::EPSILON);
            }
        }
        // The largest and smallest subnormals, and decimal fractions with few digits.
        values.push(f64::from_bits(0x000f_ffff_ffff_ffff));
        values.push(f64::from_bits(1));
        for i in 0..20000 {
            values.push(i as f64 / 1000.0);
            values.push(i as f64 * 1e-9);
        }
        for v in values {
            check(v);
        }
    }

    /// Values exactly halfway between two shortest candidates: zmij takes the even last
    /// digit, `{}` the one away from zero.
    #[test]
    fn ties_go_away_from_zero_as_display_breaks_them() {
        for (v, zmij_text, display) in [
            (
                2f64.powi(-25),
                "2.9802322387695312e-8",
                "0.000000029802322387695313",
            ),
            (
                // -72362770832799.125 exactly.
                f64::from_bits(0xc2d0_7411_5007_67c8),
                "-72362770832799.12",
                "-72362770832799.13",
            ),
        ] {
            assert_eq!(zmij::Buffer::new().format_finite(v), zmij_text);
            assert_eq!(format!("{v}"), display);
            check(v);
        }
    }

    /// 4 million random bit patterns (every exponent alike, subnormals, NaN and infinities
    /// included), then 1 million subnormals and 2 million values of the size a run writes.
    #[test]
    fn random_bit_patterns_are_written_as_display_writes_them() {
        let mut rng = SplitMix(0x0005_eed0_fc5f);
        for _ in 0..4_000_000 {
            check(f64::from_bits(rng.next()));
        }
        for _ in 0..1_000_000 {
            check(f64::from_bits(rng.next() & 0x800f_ffff_ffff_ffff));
        }
        for _ in 0..2_000_000 {
            let u = (rng.next() >> 11) as f64 / (1u64 << 53) as f64;
            let scale = 10f64.powi((rng.next() % 16) as i32 - 8);
            check((u - 0.5) * scale);
        }
    }
}
