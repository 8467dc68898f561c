//! The Mamdani FLC: symmetry, monotonicity, extremes, hand-computed points, and the exact
//! centroid against a dense numerical integral.

use uam_control::fuzzy::{aggregated_membership, centroid, evaluate, infer, origin_slopes};

/// Centre of gravity by the midpoint rule with `n` samples over [-1, 1].
fn sampled_centroid(alpha: &[f64; 5], n: usize) -> f64 {
    let h = 2.0 / n as f64;
    let (mut a, mut m) = (0.0, 0.0);
    for k in 0..n {
        let u = -1.0 + (k as f64 + 0.5) * h;
        let mu = aggregated_membership(alpha, u);
        a += mu;
        m += mu * u;
    }
    m / a
}

fn grid() -> impl Iterator<Item = (f64, f64)> {
    (0..=40).flat_map(|i| (0..=40).map(move |j| (-1.0 + i as f64 * 0.05, -1.0 + j as f64 * 0.05)))
}

#[test]
fn exact_centroid_matches_a_dense_integral() {
    let mut worst: f64 = 0.0;
    for (e, de) in grid() {
        let alpha = infer(e, de);
        worst = worst.max((centroid(&alpha) - sampled_centroid(&alpha, 50_000)).abs());
    }
    assert!(worst < 1e-6, "worst deviation {worst}");
}

#[test]
fn output_is_odd_and_zero_at_the_origin() {
    assert_eq!(evaluate(0.0, 0.0), 0.0);
    for (e, de) in grid() {
        assert!(
            (evaluate(-e, -de) + evaluate(e, de)).abs() < 1e-12,
            "at ({e}, {de})"
        );
    }
}

/// Where e and de agree in sign and |e| + |de| > 0.75, Table 1 saturates: two neighbouring input
/// sets conclude the same output set (e.g. (NS, NB) and (NB, NB) -> NB), and the clipping level
/// of that set dips between them. With the centroid taken over [-1, 1] the output then moves
/// back towards zero by up to 0.046 while staying strongly on the side of the error.
fn saturated_corner(e: f64, de: f64) -> bool {
    e * de > 0.0 && e.abs() + de.abs() > 0.75
}

#[test]
fn output_is_monotonic_in_each_input_outside_the_saturated_corners() {
    let n = 400;
    for i in 0..=n {
        let fixed = -1.0 + 2.0 * i as f64 / n as f64;
        for j in 0..n {
            let (x0, x1) = (
                -1.0 + 2.0 * j as f64 / n as f64,
                -1.0 + 2.0 * (j + 1) as f64 / n as f64,
            );
            if !saturated_corner(x0, fixed) && !saturated_corner(x1, fixed) {
                assert!(
                    evaluate(x1, fixed) >= evaluate(x0, fixed) - 1e-12,
                    "in e at ({x0}, {fixed})"
                );
            }
            if !saturated_corner(fixed, x0) && !saturated_corner(fixed, x1) {
                assert!(
                    evaluate(fixed, x1) >= evaluate(fixed, x0) - 1e-12,
                    "in de at ({fixed}, {x0})"
                );
            }
        }
    }
}

#[test]
fn in_the_saturated_corners_the_output_dips_little_and_keeps_its_sign() {
    let n = 400;
    let mut largest_dip: f64 = 0.0;
    for i in 0..=n {
        let de = -1.0 + 2.0 * i as f64 / n as f64;
        let mut running_max = f64::NEG_INFINITY;
        for j in 0..=n {
            let e = -1.0 + 2.0 * j as f64 / n as f64;
            let u = evaluate(e, de);
            running_max = running_max.max(u);
            largest_dip = largest_dip.max(running_max - u);
            if saturated_corner(e, de) {
                assert!(
                    u * e > 0.0 && u.abs() > 0.4,
                    "weak action {u} at ({e}, {de})"
                );
            }
        }
    }
    assert!(
        largest_dip > 0.01 && largest_dip < 0.05,
        "dip {largest_dip}"
    );
}

#[test]
fn extremes_are_five_sixths_and_inputs_are_clamped() {
    assert!((evaluate(1.0, 1.0) - 5.0 / 6.0).abs() < 1e-15);
    assert!((evaluate(-1.0, -1.0) + 5.0 / 6.0).abs() < 1e-15);
    assert_eq!(evaluate(7.0, 3.0), evaluate(1.0, 1.0));
    assert_eq!(evaluate(-7.0, -0.2), evaluate(-1.0, -0.2));
    for (e, de) in grid() {
        assert!(evaluate(e, de).abs() <= 5.0 / 6.0 + 1e-15);
    }
}

#[test]
fn hand_computed_points() {
    // One rule: (PS, ZR) -> PS with strength 1: the unclipped PS triangle, centroid 0.5.
    assert!((evaluate(0.5, 0.0) - 0.5).abs() < 1e-15);
    assert!((evaluate(0.0, -0.5) + 0.5).abs() < 1e-15);
    // Two rules, (ZR, ZR) -> ZR and (PS, ZR) -> PS, both at 0.5: a shape symmetric about 0.25.
    assert!((evaluate(0.25, 0.0) - 0.25).abs() < 1e-15);
    // Two rules, (ZR, PS) -> PS and (PS, PS) -> PB, both at 0.5: a ramp on [0, 0.25] and a
    // plateau of 0.5 on [0.25, 1]: area 7/16, moment 47/192, centroid 47/84.
    assert!((evaluate(0.25, 0.5) - 47.0 / 84.0).abs() < 1e-15);
}

#[test]
fn small_signal_slopes_are_equal_and_positive() {
    let (se, sde) = origin_slopes();
    assert!(se > 0.5 && (se - sde).abs() < 1e-9, "{se} {sde}");
}
