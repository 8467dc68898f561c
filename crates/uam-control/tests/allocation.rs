//! Allocation with saturation: exact when feasible; thrust, then roll/pitch, then yaw kept
//! when not; every output within limits.

mod common;

use nalgebra::Vector3;
use uam_control::allocation::Allocator;

#[test]
fn feasible_requests_are_met_exactly() {
    let robot = common::robot();
    let a = Allocator::new(&robot);
    let r = a.allocate(12.0, &Vector3::new(0.1, -0.2, 0.01), [0.3, -0.1]);
    assert!(!r.saturated);
    assert!((r.wrench - nalgebra::Vector4::new(12.0, 0.1, -0.2, 0.01)).norm() < 1e-12);
    assert_eq!((r.u[4], r.u[5]), (0.3, -0.1));
}

#[test]
fn yaw_gives_way_first() {
    let robot = common::robot();
    let a = Allocator::new(&robot);
    let r = a.allocate(12.0, &Vector3::new(0.2, 0.1, 5.0), [0.0, 0.0]);
    assert!(r.saturated);
    assert!((r.wrench[0] - 12.0).abs() < 1e-9);
    assert!((r.wrench[1] - 0.2).abs() < 1e-9 && (r.wrench[2] - 0.1).abs() < 1e-9);
    assert!(r.wrench[3] > 0.0 && r.wrench[3] < 5.0);
}

#[test]
fn roll_and_pitch_give_way_before_thrust() {
    let robot = common::robot();
    let a = Allocator::new(&robot);
    let r = a.allocate(12.0, &Vector3::new(3.0, 0.0, 0.0), [0.0, 0.0]);
    assert!(r.saturated);
    assert!((r.wrench[0] - 12.0).abs() < 1e-9);
    assert!(r.wrench[1] > 0.5 && r.wrench[1] < 3.0);
}

#[test]
fn every_output_stays_within_limits() {
    let robot = common::robot();
    let a = Allocator::new(&robot);
    let mut rng = uam_model::rng::Rng::new(5);
    for _ in 0..10_000 {
        let t = rng.uniform_in(-10.0, 40.0);
        let tau = Vector3::new(
            rng.uniform_in(-3.0, 3.0),
            rng.uniform_in(-3.0, 3.0),
            rng.uniform_in(-1.0, 1.0),
        );
        let r = a.allocate(
            t,
            &tau,
            [rng.uniform_in(-2.0, 2.0), rng.uniform_in(-2.0, 2.0)],
        );
        assert!(r.u.iter().take(4).all(|f| (0.0..=6.0).contains(f)));
        assert!(r.u[4].abs() <= 0.7 && r.u[5].abs() <= 0.4);
        if !r.saturated {
            assert!((r.wrench - nalgebra::Vector4::new(t, tau.x, tau.y, tau.z)).norm() < 1e-9);
        }
    }
}
