//! uam's frames to PX4's, in one place: the adapter every EKF2 input and output goes through.
//!
//! - **World.** uam's world is z up (docs/modelling-choices.md); the magnetometer's reference
//!   field names x east and y north (ENU, Gazebo's convention), and this adapter takes the
//!   same reading of the axes. PX4's local frame is NED. A world vector `(e, n, u)` is the NED
//!   vector `(n, e, -u)`: a permutation and a sign flip, its own inverse up to the order
//!   ([`enu_to_ned`], [`ned_to_enu`]), exact in floating point.
//! - **Body.** uam's body frame is x forward, y left, z up (FLU: thrust along +z); PX4's is
//!   FRD. A body vector `(x, y, z)` is the FRD vector `(x, -y, -z)` ([`flu_to_frd`], its own
//!   inverse), for body rates, delta angles, specific forces and the magnetometer's field.
//! - **Attitude.** uam's `R_b` maps body to world (`R_b = Rz(psi) Ry(theta) Rx(phi)`); PX4's
//!   quaternion maps FRD to NED. `R_ned = T R_b F`, with `T` the ENU -> NED matrix and `F` the
//!   FRD -> FLU matrix (`F = F^T = F^-1`); in quaternions `q_ned = q_T q_b q_F` with `q_T =
//!   (0, 1/sqrt 2, 1/sqrt 2, 0)` (half a turn about the north-east diagonal) and `q_F = (0, 1,
//!   0, 0)` (half a turn about x). A uam yaw `psi` (from east, counterclockwise seen from
//!   above) is the PX4 heading `pi/2 - psi` (from north, clockwise): yaw +90 deg (the nose
//!   north) is heading 0, yaw 0 (the nose east) heading +90 deg.
//! - **Heights.** uam's height is world z (up); PX4's barometer and GNSS take an altitude
//!   above mean sea level: the origin's altitude plus z ([`super::ekf2`]).
//! - **Variances.** A per-axis variance maps with the axes' permutation only (signs square
//!   away): [`ned_variance_to_enu`]; a body-axis variance is the same in FLU and FRD.
//! - **Precision.** uam is f64, EKF2 f32: every input is rounded to f32 after the frame map
//!   (in f64), every output widened to f64 before it; so a round trip through EKF2's types
//!   loses what f32 loses (about 6e-8 relative), and the maps themselves lose nothing.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// A world (ENU) vector in NED: `(e, n, u) -> (n, e, -u)`.
pub fn enu_to_ned(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.y, v.x, -v.z)
}

/// A NED vector in uam's world (ENU): `(n, e, d) -> (e, n, -d)`.
pub fn ned_to_enu(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.y, v.x, -v.z)
}

/// A body (FLU) vector in FRD: `(x, y, z) -> (x, -y, -z)` (its own inverse).
pub fn flu_to_frd(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.x, -v.y, -v.z)
}

/// An FRD vector in uam's body frame (FLU): `(x, y, z) -> (x, -y, -z)`.
pub fn frd_to_flu(v: &Vector3<f64>) -> Vector3<f64> {
    flu_to_frd(v)
}

/// Per-axis variances in NED as per-axis variances in ENU (the axes swapped: north, east,
/// down to east, north, up).
pub fn ned_variance_to_enu(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.y, v.x, v.z)
}

/// The ENU -> NED matrix `T`.
fn t_matrix() -> Matrix3<f64> {
    Matrix3::new(0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0)
}

/// The FRD -> FLU matrix `F` (`F = F^T`).
fn f_matrix() -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0))
}

/// uam's `R_b` (FLU body to ENU world) as PX4's rotation (FRD body to NED): `T R_b F`, exact
/// (entries permuted and negated only).
pub fn rotation_to_ned(r: &Matrix3<f64>) -> Matrix3<f64> {
    t_matrix() * r * f_matrix()
}

/// PX4's rotation (FRD to NED) as uam's `R_b`: `T^T R F`, exact.
pub fn rotation_from_ned(r: &Matrix3<f64>) -> Matrix3<f64> {
    t_matrix().transpose() * r * f_matrix()
}

/// uam's attitude `R_b` as PX4's quaternion FRD -> NED, `[w, x, y, z]`: `-q_T q_b q_F` in
/// closed form, `(1/sqrt 2) (w + z, x + y, x - y, w - z)` for `q_b = (w, x, y, z)` (the sign
/// chosen so that the identity maps to `w > 0`: heading +90 deg about down).
pub fn quaternion_to_ned(q: &UnitQuaternion<f64>) -> [f64; 4] {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let s = std::f64::consts::FRAC_1_SQRT_2;
    [(w + z) * s, (x + y) * s, (x - y) * s, (w - z) * s]
}

/// PX4's quaternion FRD -> NED (`[w, x, y, z]`, normalised here) as uam's `R_b`: the inverse
/// of [`quaternion_to_ned`], computed as `conj(q_T) q conj(q_F)` (up to the sign, which a
/// unit quaternion's rotation does not see).
pub fn quaternion_from_ned(q: [f64; 4]) -> UnitQuaternion<f64> {
    let [w, x, y, z] = q;
    let s = std::f64::consts::FRAC_1_SQRT_2;
    // conj(q_T) = (0, -s, -s, 0); conj(q_F) = (0, -1, 0, 0).
    let qt = Quaternion::new(0.0, -s, -s, 0.0);
    let qf = Quaternion::new(0.0, -1.0, 0.0, 0.0);
    UnitQuaternion::from_quaternion(qt * Quaternion::new(w, x, y, z) * qf)
}

/// A uam yaw `psi` (rad, from east, counterclockwise from above) as PX4's heading (rad, from
/// north, clockwise), wrapped to `(-pi, pi]`.
pub fn heading_from_yaw(psi: f64) -> f64 {
    wrap(std::f64::consts::FRAC_PI_2 - psi)
}

fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let w = a - t * (a / t).round();
    if w <= -std::f64::consts::PI { w + t } else { w }
}

/// A vector of f64 as EKF2's f32 (rounded to nearest).
pub fn to_f32(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// EKF2's f32 vector as f64 (exact).
pub fn from_f32(v: [f32; 3]) -> Vector3<f64> {
    Vector3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn some_vectors() -> Vec<Vector3<f64>> {
        vec![
            Vector3::new(0.1, -2.5, 3.7),
            Vector3::new(1e-300, 1e300, -0.0),
            Vector3::new(-7.25, 0.333_333_333_333_333_3, 9.81),
        ]
    }

    #[test]
    fn vector_maps_round_trip_bit_exactly() {
        for v in some_vectors() {
            assert_eq!(ned_to_enu(&enu_to_ned(&v)), v);
            assert_eq!(frd_to_flu(&flu_to_frd(&v)), v);
            let r = UnitQuaternion::from_euler_angles(0.3, -0.4, 1.1).to_rotation_matrix();
            let m = *r.matrix();
            assert_eq!(rotation_from_ned(&rotation_to_ned(&m)), m);
        }
    }

    #[test]
    fn the_world_axes_are_east_north_up() {
        // East is NED's second axis, north its first, up its negative third.
        assert_eq!(enu_to_ned(&Vector3::x()), Vector3::y());
        assert_eq!(enu_to_ned(&Vector3::y()), Vector3::x());
        assert_eq!(enu_to_ned(&Vector3::z()), -Vector3::z());
        // Body: forward stays, left is -right, up is -down.
        assert_eq!(flu_to_frd(&Vector3::y()), -Vector3::y());
        assert_eq!(flu_to_frd(&Vector3::z()), -Vector3::z());
    }

    #[test]
    fn the_quaternion_map_is_the_matrix_map() {
        for (r, p, y) in [(0.0, 0.0, 0.0), (0.3, -0.4, 1.1), (-2.0, 1.2, -3.0)] {
            let q = UnitQuaternion::from_euler_angles(r, p, y);
            let [w, x, yy, z] = quaternion_to_ned(&q);
            let qn = UnitQuaternion::from_quaternion(Quaternion::new(w, x, yy, z));
            let want = rotation_to_ned(q.to_rotation_matrix().matrix());
            assert!((qn.to_rotation_matrix().matrix() - want).abs().max() < 1e-15);
            // Back again, up to the quaternion's sign.
            let back = quaternion_from_ned([w, x, yy, z]);
            assert!(back.angle_to(&q) < 1e-15, "{}", back.angle_to(&q));
        }
    }

    #[test]
    fn a_uam_yaw_of_90_degrees_is_heading_north() {
        // Nose along uam's +y (north): PX4's heading 0 and its quaternion a pure... identity
        // up to the body flip: FRD x (forward) maps to NED north, FRD z (down) to down.
        let q = UnitQuaternion::from_euler_angles(0.0, 0.0, FRAC_PI_2);
        let [w, x, y, z] = quaternion_to_ned(&q);
        let qn = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
        let (roll, pitch, heading) = qn.euler_angles();
        assert!(roll.abs() < 1e-15 && pitch.abs() < 1e-15, "{roll} {pitch}");
        assert!(heading.abs() < 1e-15, "{heading}");
        assert_eq!(heading_from_yaw(FRAC_PI_2), 0.0);
        // Yaw 0 (nose east) is heading +90 deg; yaw 180 deg (nose west) heading -90 deg.
        let (_, _, h0) = UnitQuaternion::from_quaternion({
            let [w, x, y, z] = quaternion_to_ned(&UnitQuaternion::identity());
            Quaternion::new(w, x, y, z)
        })
        .euler_angles();
        assert!((h0 - FRAC_PI_2).abs() < 1e-15, "{h0}");
        assert!((heading_from_yaw(PI) + FRAC_PI_2).abs() < 1e-15);
        // A pitch of +0.2 rad about uam's body y (left) turns the nose down; in PX4's frames
        // (about FRD y, right) that is a pitch of -0.2 rad, nose down too.
        let q = UnitQuaternion::from_euler_angles(0.0, 0.2, 0.0);
        let [w, x, y, z] = quaternion_to_ned(&q);
        let (r, p, _) = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)).euler_angles();
        assert!(r.abs() < 1e-15 && (p + 0.2).abs() < 1e-15, "{r} {p}");
        let m = *q.to_rotation_matrix().matrix();
        assert_eq!(
            rotation_to_ned(&m) * Vector3::x(),
            enu_to_ned(&(m * Vector3::x()))
        );
    }

    #[test]
    fn f32_rounding_is_the_only_loss() {
        let v = Vector3::new(0.1, -2.5, 3.7);
        let back = from_f32(to_f32(&v));
        for k in 0..3 {
            assert!((back[k] - v[k]).abs() <= v[k].abs() * f64::from(f32::EPSILON));
        }
        assert_eq!(
            from_f32(to_f32(&Vector3::new(0.5, -2.5, 8.0))),
            Vector3::new(0.5, -2.5, 8.0)
        );
    }
}
