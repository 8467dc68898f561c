//! Allocation with limits for any layout: the paper's exact inverse where feasible, limits
//! held for any wrench, priorities (roll/pitch, then thrust, then yaw), and degradation with
//! stopped rotors instead of a blow-up.

mod common;

use common::rotor_sets::{hexarotor, paper_set};
use nalgebra::{DMatrix, Vector3, Vector6};
use uam_control::allocation::Allocator;
use uam_control::allocation_wls::{WlsAllocator, WlsConfig};
use uam_model::rng::Rng;

fn within_limits(a: &WlsAllocator) -> bool {
    a.thrusts().iter().enumerate().all(|(j, f)| {
        let (lo, hi) = a.limits(j);
        *f >= lo && *f <= hi
    })
}

/// Within limits the staged solve is the paper's exact 4x4 inverse, as today's allocator.
#[test]
fn paper_rotors_recover_the_exact_inverse() {
    let robot = common::robot();
    let old = Allocator::new(&robot);
    let mut new = WlsAllocator::new(&paper_set(), &WlsConfig::default()).unwrap();
    let mut rng = Rng::new(29);
    let mut compared = 0;
    while compared < 1000 {
        let t = rng.uniform_in(4.0, 20.0);
        let tau = Vector3::new(
            rng.uniform_in(-0.5, 0.5),
            rng.uniform_in(-0.5, 0.5),
            rng.uniform_in(-0.05, 0.05),
        );
        let r = old.allocate(t, &tau, [0.0, 0.0]);
        if r.saturated {
            continue;
        }
        let rep = new.allocate(&Vector6::new(0.0, 0.0, t, tau.x, tau.y, tau.z));
        assert!(rep.converged && !rep.saturated(), "{rep:?}");
        for j in 0..4 {
            assert!(
                (new.thrusts()[j] - r.u[j]).abs() < 1e-12,
                "{:?} vs {:?}",
                new.thrusts(),
                r.u
            );
        }
        compared += 1;
    }
}

/// 10,000 seeded random wrenches, far beyond what the rotors can give too, on the paper's
/// quadrotor, the hexarotor (whole, one rotor stopped, two stopped) and the tilted hexarotor:
/// every thrust within its limits, and a wrench reported met is met.
#[test]
fn limits_are_never_exceeded() {
    let mut cases = vec![
        WlsAllocator::new(&paper_set(), &WlsConfig::default()).unwrap(),
        WlsAllocator::new(&hexarotor(0.0), &WlsConfig::default()).unwrap(),
        WlsAllocator::new(&hexarotor(30f64.to_radians()), &WlsConfig::default()).unwrap(),
    ];
    let mut one = WlsAllocator::new(&hexarotor(0.0), &WlsConfig::default()).unwrap();
    one.stop_rotor(2).unwrap();
    let mut two = WlsAllocator::new(&hexarotor(0.0), &WlsConfig::default()).unwrap();
    two.stop_rotor(0).unwrap();
    two.stop_rotor(3).unwrap();
    let mut narrow = WlsAllocator::new(&hexarotor(0.0), &WlsConfig::default()).unwrap();
    narrow.set_limits(4, 2.0, 2.5).unwrap();
    cases.extend([one, two, narrow]);
    let mut rng = Rng::new(2906);
    for a in &mut cases {
        for _ in 0..10_000 {
            let v = Vector6::new(
                rng.uniform_in(-10.0, 10.0),
                rng.uniform_in(-10.0, 10.0),
                rng.uniform_in(-20.0, 80.0),
                rng.uniform_in(-4.0, 4.0),
                rng.uniform_in(-4.0, 4.0),
                rng.uniform_in(-1.0, 1.0),
            );
            let rep = a.allocate(&v);
            assert!(within_limits(a), "{:?} for {v:?}", a.thrusts());
            assert!(rep.converged, "{rep:?} for {v:?}");
            for k in 0..6 {
                if !rep.unmet[k] {
                    assert!((rep.achieved[k] - v[k]).abs() <= 1e-9 * (1.0 + v[k].abs()));
                }
            }
        }
    }
}

/// A non-finite request is served as 0 on that axis and reported unmet; the thrusts stay finite.
#[test]
fn a_non_finite_request_is_not_propagated() {
    let mut a = WlsAllocator::new(&hexarotor(0.0), &WlsConfig::default()).unwrap();
    let rep = a.allocate(&Vector6::new(0.0, 0.0, 20.0, f64::NAN, 0.0, f64::INFINITY));
    assert!(rep.unmet[3] && rep.unmet[5] && !rep.unmet[2]);
    assert!(a.thrusts().iter().all(|f| f.is_finite()) && within_limits(&a));
}

/// The hexarotor with any one rotor stopped still gives the roll and pitch torques and the
/// thrust asked near hover (yaw may give way: with alternating spins it cannot be balanced on
/// five rotors).
#[test]
fn one_rotor_stopped_holds_attitude_and_thrust() {
    let v = Vector6::new(0.0, 0.0, 20.0, 0.3, -0.2, 0.0);
    for stopped in 0..6 {
        let mut a = WlsAllocator::new(&hexarotor(0.0), &WlsConfig::default()).unwrap();
        a.stop_rotor(stopped).unwrap();
        let rep = a.allocate(&v);
        assert_eq!(a.thrusts()[stopped], 0.0);
        assert!(within_limits(&a));
        for k in [2, 3, 4] {
            assert!(!rep.unmet[k], "rotor {stopped} stopped: {rep:?}");
            assert!((rep.achieved[k] - v[k]).abs() < 1e-9);
        }
        assert!(!rep.lost[3] && !rep.lost[4] && !rep.lost[2]);
    }
}

/// Two opposite rotors stopped: pitch and yaw torque become one column pattern (the remaining
/// 4x4 matrix is singular, where a pseudo-inverse gives huge gains: PX4 #23606); the allocator
/// keeps roll, pitch and thrust, reports yaw lost, and stays bounded.
#[test]
fn two_opposite_rotors_stopped_degrade_without_blow_up() {
    let set = hexarotor(0.0);
    // The independent fact: the running rotors' [f_z, tau_x, tau_y, tau_z] matrix has rank 3.
    let e = set.effectiveness();
    let live = [1, 2, 4, 5];
    let sub = DMatrix::from_fn(4, 4, |k, j| e[(2 + k, live[j])]);
    assert_eq!(sub.clone().svd(false, false).rank(1e-9 * sub.norm()), 3);

    let mut a = WlsAllocator::new(&set, &WlsConfig::default()).unwrap();
    assert_eq!(a.lost(), [true, true, false, false, false, false]);
    a.stop_rotor(0).unwrap();
    a.stop_rotor(3).unwrap();
    assert_eq!(a.lost(), [true, true, false, false, false, true]);
    let v = Vector6::new(0.0, 0.0, 20.0, 0.2, 0.1, 0.05);
    let rep = a.allocate(&v);
    assert!(rep.lost[5] && rep.unmet[5]);
    for k in [2, 3, 4] {
        assert!((rep.achieved[k] - v[k]).abs() < 1e-9, "{rep:?}");
    }
    assert!(within_limits(&a));
    // The yaw it gives is what roll, pitch and thrust leave, not a torque bought with gains.
    assert!(a.thrusts().iter().all(|f| *f <= 10.0));
    // Restarting the rotors brings yaw back.
    a.set_limits(0, 0.0, 10.0).unwrap();
    a.set_limits(3, 0.0, 10.0).unwrap();
    assert!(!a.lost()[5]);
    let rep = a.allocate(&v);
    assert!(!rep.saturated(), "{rep:?}");
}

/// The tilted hexarotor gives a lateral force at zero torque, checked against E f.
#[test]
fn tilted_hexarotor_gives_a_lateral_force_without_torque() {
    let set = hexarotor(30f64.to_radians());
    let mut a = WlsAllocator::new(&set, &WlsConfig::default()).unwrap();
    assert_eq!(a.lost(), [false; 6]);
    for v in [
        Vector6::new(2.0, 0.0, 20.0, 0.0, 0.0, 0.0),
        Vector6::new(0.0, -1.5, 20.0, 0.0, 0.0, 0.0),
    ] {
        let rep = a.allocate(&v);
        assert!(!rep.saturated(), "{rep:?}");
        let w = set.wrench(a.thrusts());
        assert!((w - v).norm() < 1e-9, "{w:?}");
        assert!(within_limits(&a));
    }
}

/// Yaw gives way first: a yaw torque the rotors cannot give leaves roll, pitch and thrust
/// exact and gives part of the yaw.
#[test]
fn yaw_gives_way_to_attitude_and_thrust() {
    let mut a = WlsAllocator::new(&paper_set(), &WlsConfig::default()).unwrap();
    let v = Vector6::new(0.0, 0.0, 12.0, 0.2, 0.1, 5.0);
    let rep = a.allocate(&v);
    assert!(rep.unmet[5] && rep.achieved[5] > 0.0 && rep.achieved[5] < 5.0);
    for k in [2, 3, 4] {
        assert!(
            !rep.unmet[k] && (rep.achieved[k] - v[k]).abs() < 1e-9,
            "{rep:?}"
        );
    }
}

/// Thrust gives way to roll and pitch (PX4's order, unlike today's thrust-first allocator):
/// near full thrust, a roll torque is kept and the thrust cut.
#[test]
fn thrust_gives_way_to_roll_and_pitch() {
    let mut a = WlsAllocator::new(&paper_set(), &WlsConfig::default()).unwrap();
    let v = Vector6::new(0.0, 0.0, 22.0, 1.0, 0.0, 0.0);
    let rep = a.allocate(&v);
    assert!((rep.achieved[3] - 1.0).abs() < 1e-9, "{rep:?}");
    assert!(rep.unmet[2] && rep.achieved[2] < 22.0);
    assert!(rep.rotors_at_limit >= 1);
    // The best thrust given the roll: rotor 4 at 6 N, rotor 2 at 6 - 1 / d, the others'
    // thrust and pitch torque balanced within the remaining range.
    assert!(within_limits(&a));
}

#[test]
fn bad_settings_are_refused() {
    let mut cfg = WlsConfig::default();
    cfg.weights[4] = 0.0;
    let e = WlsAllocator::new(&paper_set(), &cfg).unwrap_err();
    assert_eq!(
        e.to_string(),
        "invalid controller setting `allocation.weights[4]`: 0 must be a positive finite weight (torque y)"
    );
    let mut a = WlsAllocator::new(&paper_set(), &WlsConfig::default()).unwrap();
    let e = a.set_limits(4, 0.0, 1.0).unwrap_err();
    assert!(
        e.to_string()
            .contains("rotor index 4 is out of range (the set has 4)"),
        "{e}"
    );
    let e = a.set_limits(1, 2.0, 1.0).unwrap_err();
    assert!(
        e.to_string().contains("[2, 1] must satisfy 0 <= lo <= hi"),
        "{e}"
    );
    assert!(a.set_limits(1, f64::NAN, 1.0).is_err());
}

/// The first stage is optimal: no thrusts within limits bring roll and pitch nearer their
/// request than the allocator's, checked against projected-gradient descent (slow, simple,
/// convergent from above) on 200 seeded wrenches per layout, most of them saturating.
#[test]
fn roll_and_pitch_are_as_near_as_the_limits_allow() {
    let mut rng = Rng::new(77);
    for set in [paper_set(), hexarotor(0.0), hexarotor(30f64.to_radians())] {
        let mut a = WlsAllocator::new(&set, &WlsConfig::default()).unwrap();
        let e = set.effectiveness();
        let n = set.len();
        let lo: Vec<f64> = set.thrust_min().collect();
        let hi: Vec<f64> = set.thrust_max().collect();
        let l: f64 = (0..n).map(|j| e[(3, j)].powi(2) + e[(4, j)].powi(2)).sum();
        for _ in 0..200 {
            let v = Vector6::new(
                0.0,
                0.0,
                rng.uniform_in(0.0, 40.0),
                rng.uniform_in(-4.0, 4.0),
                rng.uniform_in(-4.0, 4.0),
                rng.uniform_in(-1.0, 1.0),
            );
            let rep = a.allocate(&v);
            let ours = (rep.achieved[3] - v[3]).powi(2) + (rep.achieved[4] - v[4]).powi(2);
            let mut f: Vec<f64> = lo.iter().zip(&hi).map(|(l, h)| 0.5 * (l + h)).collect();
            let mut best = f64::INFINITY;
            for _ in 0..20_000 {
                let rx: f64 = (0..n).map(|j| e[(3, j)] * f[j]).sum::<f64>() - v[3];
                let ry: f64 = (0..n).map(|j| e[(4, j)] * f[j]).sum::<f64>() - v[4];
                best = best.min(rx * rx + ry * ry);
                for j in 0..n {
                    let g = e[(3, j)] * rx + e[(4, j)] * ry;
                    f[j] = (f[j] - g / l).clamp(lo[j], hi[j]);
                }
            }
            assert!(
                ours <= best + 1e-9,
                "ours {ours} vs descent {best} for {v:?}"
            );
        }
    }
}

/// Every rotor stopped: every axis lost, zero thrusts, nothing divided by zero.
#[test]
fn every_rotor_stopped_gives_zero_thrusts() {
    let mut a = WlsAllocator::new(&hexarotor(0.0), &WlsConfig::default()).unwrap();
    for j in 0..6 {
        a.stop_rotor(j).unwrap();
    }
    assert_eq!(a.lost(), [true; 6]);
    let rep = a.allocate(&Vector6::new(0.0, 0.0, 20.0, 0.1, 0.1, 0.1));
    assert!(a.thrusts().iter().all(|f| *f == 0.0));
    assert_eq!(rep.unmet, [false, false, true, true, true, true]);
    assert!(rep.converged);
}
