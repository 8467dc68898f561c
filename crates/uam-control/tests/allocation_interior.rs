//! The allocator's interior path (the prioritised solution without limits, precomputed, where
//! it leaves every running rotor strictly inside its limits) and its warm path (the working
//! sets of earlier calls, factorised, where they pass the optimality conditions) give the
//! active set's thrusts: over many seeded random wrenches inside the limits and beyond them,
//! and along seeded random walks of wrenches at the limits, on rotor sets whole, with rotors
//! stopped and with priorities of their own.

mod common;

use common::rotor_sets::{hexarotor, paper_set};
use nalgebra::{DMatrix, DVector, Vector6};
use uam_control::allocation_wls::{WlsAllocator, WlsConfig};
use uam_model::rng::Rng;
use uam_model::rotor_set::RotorSet;

/// The allocators compared: the paper's quadrotor, the flat and the tilted hexarotor (whole,
/// one rotor stopped, two opposite stopped, one rotor's limits narrowed), and the tilted one
/// with yaw first and uneven weights.
fn cases() -> Vec<(&'static str, WlsAllocator)> {
    let default = WlsConfig::default();
    let new = |set: &RotorSet, config: &WlsConfig| WlsAllocator::new(set, config).unwrap();
    let tilted = hexarotor(30f64.to_radians());
    let mut out = vec![
        ("paper", new(&paper_set(), &default)),
        ("flat", new(&hexarotor(0.0), &default)),
        ("tilted", new(&tilted, &default)),
    ];
    let mut flat_one = new(&hexarotor(0.0), &default);
    flat_one.stop_rotor(2).unwrap();
    let mut flat_two = new(&hexarotor(0.0), &default);
    flat_two.stop_rotor(0).unwrap();
    flat_two.stop_rotor(3).unwrap();
    let mut tilted_one = new(&tilted, &default);
    tilted_one.stop_rotor(1).unwrap();
    let mut narrow = new(&tilted, &default);
    narrow.set_limits(4, 2.0, 6.5).unwrap();
    // Mid-range off the row space of the flat set's matrix: the last stage (smallest thrusts)
    // moves the thrusts.
    let mut flat_narrow = new(&hexarotor(0.0), &default);
    flat_narrow.set_limits(4, 2.0, 6.5).unwrap();
    let yaw_first = new(
        &tilted,
        &WlsConfig {
            priority: [1, 1, 2, 0, 0, 0],
            weights: [1.0, 2.0, 0.5, 3.0, 1.0, 10.0],
        },
    );
    out.extend([
        ("flat, rotor 3 stopped", flat_one),
        ("flat, rotors 1 and 4 stopped", flat_two),
        ("tilted, rotor 2 stopped", tilted_one),
        ("tilted, rotor 5 narrowed", narrow),
        ("flat, rotor 5 narrowed", flat_narrow),
        ("tilted, yaw first", yaw_first),
    ]);
    out
}

/// A random wrench: with `spread` small, near what the set gives at mid-range (inside the
/// limits); with it large, far beyond them too.
fn wrench(rng: &mut Rng, hover: f64, spread: f64) -> Vector6<f64> {
    Vector6::new(
        spread * rng.uniform_in(-2.0, 2.0),
        spread * rng.uniform_in(-2.0, 2.0),
        hover * (1.0 + spread * rng.uniform_in(-1.0, 1.0)),
        spread * rng.uniform_in(-0.8, 0.8),
        spread * rng.uniform_in(-0.8, 0.8),
        spread * rng.uniform_in(-0.2, 0.2),
    )
}

/// 20,000 seeded wrenches per case, from near hover to far beyond the limits: the thrusts of
/// `allocate` are those of the active set in every stage to 1e-12 N, within their limits, and
/// so is everything else the report says; both paths are taken, and where the interior one
/// serves the active set leaves no rotor at a limit.
#[test]
fn the_interior_path_gives_the_active_set_thrusts() {
    let mut rng = Rng::new(3025);
    for (label, mut fast) in cases() {
        let mut slow = fast.clone();
        let n = fast.len();
        let hover = (0..n)
            .map(|j| {
                let (lo, hi) = fast.limits(j);
                0.5 * (lo + hi)
            })
            .sum::<f64>();
        let (mut interior, mut limited) = (0, 0);
        for i in 0..20_000 {
            let spread = [0.02, 0.1, 0.3, 1.0, 3.0][i % 5];
            let v = wrench(&mut rng, hover, spread);
            let a = fast.allocate(&v);
            let b = slow.allocate_by_active_set(&v);
            for j in 0..n {
                let (f, g) = (fast.thrusts()[j], slow.thrusts()[j]);
                let (lo, hi) = fast.limits(j);
                assert!(
                    (f - g).abs() <= 1e-12,
                    "{label}, {v:?}: {:?} vs {:?}",
                    fast.thrusts(),
                    slow.thrusts()
                );
                assert!(lo <= f && f <= hi, "{label}: {:?}", fast.thrusts());
            }
            assert!(b.converged && !b.interior, "{label}: {b:?}");
            assert_eq!(
                (a.unmet, a.lost, a.rotors_at_limit),
                (b.unmet, b.lost, b.rotors_at_limit),
                "{label}, {v:?}"
            );
            assert!((a.achieved - b.achieved).amax() <= 1e-11, "{label}");
            if a.interior {
                assert_eq!((a.iterations, b.rotors_at_limit), (0, 0), "{label}");
                interior += 1;
            } else {
                // The working sets of earlier calls may serve (no iterations then): everything
                // else is the reference's.
                assert!(a.converged, "{label}, {v:?}: {a:?}");
                if !a.warm {
                    assert!(a.iterations > 0, "{label}, {v:?}: {a:?}");
                }
                limited += 1;
            }
        }
        assert!(
            interior > 2_000 && limited > 2_000,
            "{label}: {interior} interior, {limited} at a limit"
        );
    }
}

/// On the tilted hexarotor (six independent rows) an interior answer is `E^-1 v`, by
/// nalgebra's LU beside the allocator's SVDs.
#[test]
fn an_interior_answer_of_a_square_set_is_the_inverse() {
    let set = hexarotor(30f64.to_radians());
    let e = set.effectiveness();
    let e = DMatrix::from_fn(6, 6, |k, j| e[(k, j)]);
    let inv = e.clone().try_inverse().unwrap();
    let mut a = WlsAllocator::new(&set, &WlsConfig::default()).unwrap();
    let mut rng = Rng::new(6);
    let mut compared = 0;
    for _ in 0..2_000 {
        let v = wrench(&mut rng, 30.0, 0.3);
        let rep = a.allocate(&v);
        if !rep.interior {
            continue;
        }
        let f = &inv * DVector::from_column_slice(v.as_slice());
        for j in 0..6 {
            assert!(
                (a.thrusts()[j] - f[j]).abs() < 1e-11,
                "{:?} vs {f}",
                a.thrusts()
            );
        }
        compared += 1;
    }
    assert!(compared > 500, "{compared}");
}

/// Stopping a rotor refactorises the interior path, and restarting it restores the first:
/// the thrusts before the stop and after the restart are the same, and the stopped rotor gives
/// none while it is stopped.
#[test]
fn a_stop_and_a_restart_refactorise_the_interior_path() {
    let mut a = WlsAllocator::new(&hexarotor(30f64.to_radians()), &WlsConfig::default()).unwrap();
    let v = Vector6::new(0.5, -0.3, 30.0, 0.1, -0.05, 0.02);
    assert!(a.allocate(&v).interior);
    let before = a.thrusts().to_vec();
    a.stop_rotor(3).unwrap();
    let rep = a.allocate(&v);
    assert_eq!(a.thrusts()[3], 0.0);
    let mut slow = a.clone();
    slow.allocate_by_active_set(&v);
    for j in 0..6 {
        assert!(
            (a.thrusts()[j] - slow.thrusts()[j]).abs() <= 1e-12,
            "{rep:?}"
        );
    }
    a.set_limits(3, 0.0, 10.0).unwrap();
    assert!(a.allocate(&v).interior);
    for j in 0..6 {
        assert!((a.thrusts()[j] - before[j]).abs() <= 1e-12);
    }
}

/// Along seeded random walks of wrenches, mostly beyond the limits (small steps, now and then
/// a jump to a fresh wrench), 20,000 a case: `allocate`, whose working sets of earlier calls
/// serve most of the steps at the limits, gives the thrusts of the active set in every stage
/// from mid-range (the solver as it was before the warm path, the reference) to 1e-12 N,
/// within their limits, and the same report but for the iterations; stopping a rotor and
/// restarting it mid-walk forgets the working sets and the walk goes on matching.
#[test]
fn the_working_sets_of_earlier_calls_give_the_active_set_thrusts() {
    let mut rng = Rng::new(3026);
    for (label, mut fast) in cases() {
        let mut slow = fast.clone();
        let n = fast.len();
        let hover = (0..n)
            .map(|j| {
                let (lo, hi) = fast.limits(j);
                0.5 * (lo + hi)
            })
            .sum::<f64>();
        let (mut warm, mut limited, mut jumps) = (0, 0, 0);
        let mut spread = 1.0;
        let mut v = wrench(&mut rng, hover, spread);
        for i in 0..20_000 {
            if rng.uniform_in(0.0, 1.0) < 0.02 {
                spread = [0.3, 1.0, 3.0][jumps % 3];
                v = wrench(&mut rng, hover, spread);
                jumps += 1;
            } else {
                v += 0.003 * wrench(&mut rng, 0.0, spread);
                v[2] += 0.003 * hover * rng.uniform_in(-1.0, 1.0);
            }
            if i == 10_000 {
                // A stop and a restart of the same rotor: the limits change twice.
                let (lo, hi) = fast.limits(n - 1);
                for a in [&mut fast, &mut slow] {
                    a.stop_rotor(n - 1).unwrap();
                    a.set_limits(n - 1, lo, hi).unwrap();
                }
            }
            let a = fast.allocate(&v);
            let b = slow.allocate_by_active_set(&v);
            for j in 0..n {
                let (f, g) = (fast.thrusts()[j], slow.thrusts()[j]);
                let (lo, hi) = fast.limits(j);
                assert!(
                    (f - g).abs() <= 1e-12,
                    "{label}, step {i}, {v:?}: {:?} vs {:?} ({a:?})",
                    fast.thrusts(),
                    slow.thrusts()
                );
                assert!(lo <= f && f <= hi, "{label}: {:?}", fast.thrusts());
            }
            assert!(a.converged && b.converged, "{label}: {a:?} {b:?}");
            assert_eq!(
                (a.unmet, a.lost, a.rotors_at_limit),
                (b.unmet, b.lost, b.rotors_at_limit),
                "{label}, {v:?}: {:?} vs {:?}, {a:?}, {b:?}",
                fast.thrusts(),
                slow.thrusts()
            );
            assert!((a.achieved - b.achieved).amax() <= 1e-11, "{label}");
            assert!(!(a.warm && a.interior), "{label}: {a:?}");
            if a.warm {
                assert_eq!(a.iterations, 0, "{label}");
                warm += 1;
            }
            if !a.interior {
                limited += 1;
            }
        }
        eprintln!("{label}: {limited} at a limit, {warm} of them warm, {jumps} jumps");
        assert!(
            limited > 5_000 && warm > limited / 2,
            "{label}: {limited} at a limit, {warm} of them warm"
        );
    }
}
