//! Small rotation and frame utilities shared by every algorithm of the model.
//!
//! Conventions (see `docs/conventions.md`): world frame z up; ZYX Euler angles
//! `[psi, theta, phi]` (yaw, pitch, roll) with `R = Rz(psi) Ry(theta) Rx(phi)` (paper Eq. 1).

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// Generalized coordinates, velocities or forces, dim 8: `[x, y, z, psi, theta, phi, theta1, theta2]`.
pub type Vector8 = SVector<f64, 8>;
/// Actuator inputs, dim 6: `[F1, F2, F3, F4, tau_m1, tau_m2]` (N, N, N, N, N m, N m).
pub type Vector6 = SVector<f64, 6>;
/// 8x8 matrix in generalized coordinates (mass matrix, Coriolis matrix).
pub type Matrix8 = SMatrix<f64, 8, 8>;
/// 8x6 input matrix `B = H N` (paper Eq. 30-32).
pub type Matrix8x6 = SMatrix<f64, 8, 6>;

/// Rotation about x by `a` rad.
pub fn rot_x(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Rotation about y by `a` rad.
pub fn rot_y(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Rotation about z by `a` rad.
pub fn rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Sines and cosines of the ZYX Euler angles `[psi, theta, phi]` of one attitude, evaluated
/// once and shared by everything built from them (`R`, `W`, `W_dot`): the home of those formulas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerTrig {
    /// `sin(psi)`, `cos(psi)`.
    pub psi: (f64, f64),
    /// `sin(theta)`, `cos(theta)`.
    pub theta: (f64, f64),
    /// `sin(phi)`, `cos(phi)`.
    pub phi: (f64, f64),
}

impl EulerTrig {
    /// The sines and cosines of `(psi, theta, phi)` (rad).
    pub fn new(psi: f64, theta: f64, phi: f64) -> Self {
        Self {
            psi: psi.sin_cos(),
            theta: theta.sin_cos(),
            phi: phi.sin_cos(),
        }
    }

    /// Pitch and roll only (`psi = 0`): enough for `W` and `W_dot`, which do not depend on yaw.
    pub fn attitude(theta: f64, phi: f64) -> Self {
        Self {
            psi: (0.0, 1.0),
            theta: theta.sin_cos(),
            phi: phi.sin_cos(),
        }
    }

    /// `R = Rz(psi) Ry(theta) Rx(phi)` written out as paper Eq. 1.
    pub fn rotation(&self) -> Matrix3<f64> {
        let (sps, cps) = self.psi;
        let (sth, cth) = self.theta;
        let (sph, cph) = self.phi;
        Matrix3::new(
            cps * cth,
            sph * sth * cps - sps * cph,
            sps * sph + cps * sth * cph,
            sps * cth,
            cps * cph + sps * sth * sph,
            sps * sth * cph - cps * sph,
            -sth,
            cth * sph,
            cth * cph,
        )
    }

    /// `W(theta, phi)`: ZYX Euler rates to the body angular velocity (see
    /// [`euler_rates_to_body`]).
    pub fn rates_to_body(&self) -> Matrix3<f64> {
        let (sth, cth) = self.theta;
        let (sph, cph) = self.phi;
        Matrix3::new(-sth, 0.0, 1.0, sph * cth, cph, 0.0, cph * cth, -sph, 0.0)
    }

    /// `W^-1`: ZYX Euler rates `[psi_dot, theta_dot, phi_dot]` (rad/s) of the body angular
    /// velocity `omega_b` (rad/s) (see [`body_to_euler_rates`]).
    pub fn body_to_rates(&self, omega_b: &Vector3<f64>) -> Vector3<f64> {
        let (sth, cth) = self.theta;
        let (sph, cph) = self.phi;
        let (p, q, r) = (omega_b.x, omega_b.y, omega_b.z);
        let yaw_rate = (sph * q + cph * r) / cth;
        Vector3::new(yaw_rate, cph * q - sph * r, p + yaw_rate * sth)
    }

    /// `W_dot` at Euler rates `(theta_dot, phi_dot)` (rad/s) (see [`euler_rates_to_body_dot`]).
    pub fn rates_to_body_dot(&self, theta_dot: f64, phi_dot: f64) -> Matrix3<f64> {
        let (sth, cth) = self.theta;
        let (sph, cph) = self.phi;
        Matrix3::new(
            -cth * theta_dot,
            0.0,
            0.0,
            cph * cth * phi_dot - sph * sth * theta_dot,
            -sph * phi_dot,
            0.0,
            -sph * cth * phi_dot - cph * sth * theta_dot,
            -cph * phi_dot,
            0.0,
        )
    }
}

/// `R = Rz(psi) Ry(theta) Rx(phi)` written out as paper Eq. 1 (angles in rad).
pub fn rotation_zyx(psi: f64, theta: f64, phi: f64) -> Matrix3<f64> {
    EulerTrig::new(psi, theta, phi).rotation()
}

/// The unit vector along `v`, or `None` where `v` has no representable direction (a
/// non-finite component, or zero). The norm is scaled: where `|v|` itself would overflow or
/// underflow (`[1e308, 1e308, 1e308]`, `[1e-320, 0, 0]`), `v` is divided by its largest
/// component first, so every finite non-zero `v` has its direction. Where `|v|` is a normal
/// number the result is `v / |v|`, bit for bit what `normalize` gives.
pub fn unit_direction(v: &Vector3<f64>) -> Option<Vector3<f64>> {
    if !v.iter().all(|x| x.is_finite()) {
        return None;
    }
    let n = v.norm();
    let u = if n.is_normal() && n.is_finite() {
        v / n
    } else {
        let m = v.amax();
        if m == 0.0 {
            return None;
        }
        let s = v / m;
        s / s.norm()
    };
    (u.iter().all(|x| x.is_finite()) && (u.norm() - 1.0).abs() < 1e-12).then_some(u)
}

/// ZYX Euler angles `[psi, theta, phi]` (rad) of a rotation matrix.
///
/// `theta` is in `[-pi/2, pi/2]`, `psi` and `phi` in `(-pi, pi]`. At gimbal lock
/// (`|r31| = 1`) `phi` is set to 0 and the whole rotation about z goes to `psi`.
pub fn euler_zyx(r: &Matrix3<f64>) -> [f64; 3] {
    let r31 = r[(2, 0)].clamp(-1.0, 1.0);
    let theta = (-r31).asin();
    let cos_theta = (r[(0, 0)] * r[(0, 0)] + r[(1, 0)] * r[(1, 0)]).sqrt();
    if cos_theta < 1e-12 {
        // Gimbal lock: with phi = 0, R = Rz(psi) Ry(+-pi/2) has r12 = -sin(psi), r22 = cos(psi).
        let psi = (-r[(0, 1)]).atan2(r[(1, 1)]);
        return [psi, theta.signum() * std::f64::consts::FRAC_PI_2, 0.0];
    }
    let psi = r[(1, 0)].atan2(r[(0, 0)]);
    let phi = r[(2, 1)].atan2(r[(2, 2)]);
    [psi, theta, phi]
}

/// Skew-symmetric cross-product matrix: `skew(a) * b = a x b`.
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Matrix `W(theta, phi)` mapping ZYX Euler rates `[psi_dot, theta_dot, phi_dot]` (rad/s) to the
/// body-frame angular velocity `omega_b` (rad/s): `omega_b = W * Phi_dot`.
///
/// The paper's `T_b^T R_b` of Eq. 32 equals `W^T` with this convention (`T_b = R_b W`).
pub fn euler_rates_to_body(theta: f64, phi: f64) -> Matrix3<f64> {
    EulerTrig::attitude(theta, phi).rates_to_body()
}

/// Time derivative of [`euler_rates_to_body`] at Euler rates `(theta_dot, phi_dot)` (rad/s).
pub fn euler_rates_to_body_dot(theta: f64, phi: f64, theta_dot: f64, phi_dot: f64) -> Matrix3<f64> {
    EulerTrig::attitude(theta, phi).rates_to_body_dot(theta_dot, phi_dot)
}

/// Inverse of [`euler_rates_to_body`]: ZYX Euler rates `[psi_dot, theta_dot, phi_dot]` (rad/s)
/// from the body angular velocity `omega_b` (rad/s). Singular at `cos(theta) = 0`.
pub fn body_to_euler_rates(theta: f64, phi: f64, omega_b: &Vector3<f64>) -> Vector3<f64> {
    EulerTrig::attitude(theta, phi).body_to_rates(omega_b)
}

/// Rotation by `angle` (rad) about the unit vector `axis` (Rodrigues, written out).
pub fn axis_angle(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    let (x, y, z) = (axis.x, axis.y, axis.z);
    Matrix3::new(
        c + x * x * t,
        x * y * t - z * s,
        x * z * t + y * s,
        y * x * t + z * s,
        c + y * y * t,
        y * z * t - x * s,
        z * x * t - y * s,
        z * y * t + x * s,
        c + z * z * t,
    )
}

/// The rotation vector of the rotation matrix `r` (axis times angle, the angle in [0, pi]):
/// `Log(r)`. The angle is `atan2(|s|, c)` from `s = vee(r - r^T) / 2` (the sine times the
/// axis) and `c = (tr r - 1) / 2`, never `acos` of the trace, so a matrix off orthonormal by
/// rounding (a product of rotations with `|c|` a hair above 1) still gives a finite answer,
/// and small angles are resolved to rounding (nalgebra's `Rotation3::scaled_axis` takes `acos`
/// of the trace: NaN where rounding puts `c` above 1, nothing resolved below about 2e-8 rad).
/// Up to a right angle the axis is `s / |s|`; beyond it, where the sine fades, the axis comes
/// from the symmetric part `(r + r^T) / 2 - c I = (1 - c) a a^T` (its largest column), its sign
/// that of `s`.
pub fn rotation_log(r: &Matrix3<f64>) -> Vector3<f64> {
    let s = 0.5
        * Vector3::new(
            r[(2, 1)] - r[(1, 2)],
            r[(0, 2)] - r[(2, 0)],
            r[(1, 0)] - r[(0, 1)],
        );
    let c = 0.5 * (r.trace() - 1.0);
    let sn = s.norm();
    let angle = sn.atan2(c);
    if c > 0.0 {
        if sn < 1e-300 {
            return s;
        }
        return s * (angle / sn);
    }
    let b = 0.5 * (r + r.transpose()) - Matrix3::identity() * c;
    let k = (0..3)
        .max_by(|&i, &j| b[(i, i)].total_cmp(&b[(j, j)]))
        .expect("three columns");
    let norm = (b[(k, k)].max(0.0) * (1.0 - c)).sqrt();
    if norm.is_nan() || norm <= 0.0 {
        return Vector3::zeros();
    }
    let mut axis: Vector3<f64> = b.column(k) / norm;
    axis /= axis.norm();
    if axis.dot(&s) < 0.0 {
        axis = -axis;
    }
    axis * angle
}

/// Rotation of URDF roll-pitch-yaw angles: `Rz(yaw) Ry(pitch) Rx(roll)`.
pub fn rotation_rpy(rpy: [f64; 3]) -> Matrix3<f64> {
    rotation_zyx(rpy[2], rpy[1], rpy[0])
}

/// Wraps an angle (rad) into `(-pi, pi]`.
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::PI;
    let mut w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w <= -PI {
        w += 2.0 * PI;
    }
    w
}

/// A rigid transform: rotation `r` then translation `p` (`x_parent = r * x_child + p`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// Rotation of the child frame in the parent frame.
    pub r: Matrix3<f64>,
    /// Origin of the child frame in the parent frame (m).
    pub p: Vector3<f64>,
}

impl Transform {
    /// The identity transform.
    pub fn identity() -> Self {
        Self {
            r: Matrix3::identity(),
            p: Vector3::zeros(),
        }
    }

    /// A transform from a rotation and a translation (m).
    pub fn new(r: Matrix3<f64>, p: Vector3<f64>) -> Self {
        Self { r, p }
    }

    /// URDF `<origin xyz rpy>`.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Self {
            r: rotation_rpy(rpy),
            p: Vector3::from(xyz),
        }
    }

    /// `self * other`: `other` expressed in `self`'s parent frame.
    pub fn compose(&self, other: &Transform) -> Transform {
        Transform {
            r: self.r * other.r,
            p: self.r * other.p + self.p,
        }
    }

    /// Maps a point of the child frame into the parent frame.
    pub fn apply(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.r * x + self.p
    }

    /// The inverse transform.
    pub fn inverse(&self) -> Transform {
        let rt = self.r.transpose();
        Transform {
            r: rt,
            p: -(rt * self.p),
        }
    }
}

/// Minimum-jerk blend `s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5` and its first two derivatives
/// with respect to `tau` in `[0, 1]` (rest to rest: zero rate and acceleration at both ends).
pub fn min_jerk(tau: f64) -> (f64, f64, f64) {
    let t2 = tau * tau;
    let t3 = t2 * tau;
    (
        t3 * (10.0 - 15.0 * tau + 6.0 * t2),
        30.0 * t2 * (1.0 - 2.0 * tau + t2),
        60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rotation_log_inverts_rodrigues_at_every_angle_and_stays_finite_off_orthonormal() {
        // Axes in every octant, angles from 1e-12 rad to a hair under half a turn: exp(log R)
        // is R, the log's angle the angle, its axis the axis.
        let axes = [
            Vector3::new(1.0, 2.0, 3.0),
            Vector3::new(-0.3, 0.1, -0.9),
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::new(-1.0, -1.0, 0.2),
        ];
        for a in axes {
            let a = a.normalize();
            for angle in [
                1e-12,
                1e-7,
                0.3,
                1.5,
                1.6,
                2.5,
                3.0,
                std::f64::consts::PI - 1e-5,
                std::f64::consts::PI - 1e-9,
            ] {
                let r = axis_angle(&a, angle);
                let w = rotation_log(&r);
                assert!(
                    (w.norm() - angle).abs() < 1e-12,
                    "{a} {angle}: |w| {}",
                    w.norm()
                );
                assert!((w - a * angle).norm() < 1e-10, "{a} {angle}: {w}");
                assert!(
                    (axis_angle(&(w / w.norm()), w.norm()) - r).norm() < 1e-12,
                    "{a} {angle}"
                );
            }
        }
        // A product of rotations whose trace rounding puts a hair above 3 (nalgebra's
        // `Rotation3::scaled_axis` gives NaN there): a finite, zero-length answer.
        let r = Matrix3::identity() * (1.0 + 2.0 * f64::EPSILON);
        assert!(0.5 * (r.trace() - 1.0) > 1.0);
        let w = rotation_log(&r);
        assert!(w.iter().all(|x| x.is_finite()) && w.norm() < 1e-15, "{w}");
        let tilted = r + Matrix3::new(0.0, -1e-17, 0.0, 1e-17, 0.0, 0.0, 0.0, 0.0, 0.0);
        let w = rotation_log(&tilted);
        assert!(
            w.iter().all(|x| x.is_finite()) && (w.z - 1e-17).abs() < 1e-30,
            "{w}"
        );
        // Exactly half a turn: the axis from the symmetric part, either sign.
        let r = axis_angle(&Vector3::new(0.0, 0.6, 0.8), std::f64::consts::PI);
        let w = rotation_log(&r);
        assert!((w.norm() - std::f64::consts::PI).abs() < 1e-12);
        assert!((w.normalize().dot(&Vector3::new(0.0, 0.6, 0.8)).abs() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_direction_survives_a_norm_that_overflows_or_underflows() {
        let s = 1.0 / 3f64.sqrt();
        for scale in [1e308, 1e-320, 1.0, 5e-324] {
            let u = unit_direction(&Vector3::new(scale, scale, scale)).unwrap();
            assert!((u - Vector3::new(s, s, s)).norm() < 1e-15, "{scale}: {u}");
        }
        // Opposite components of the largest size: the sign is kept.
        let u = unit_direction(&Vector3::new(-f64::MAX, 0.0, f64::MAX)).unwrap();
        assert!((u - Vector3::new(-1.0, 0.0, 1.0) / 2f64.sqrt()).norm() < 1e-15);
        // Where the plain norm is fine, the result is normalize's, bit for bit.
        let v = Vector3::new(0.3, -1.7, 2.2);
        assert_eq!(unit_direction(&v), Some(v.normalize()));
        for bad in [[0.0; 3], [f64::NAN, 1.0, 0.0], [f64::INFINITY, 0.0, 0.0]] {
            assert_eq!(unit_direction(&Vector3::from(bad)), None, "{bad:?}");
        }
    }

    #[test]
    fn eq1_matches_product_of_elementary_rotations() {
        let (psi, theta, phi) = (0.3, -0.7, 1.1);
        let a = rotation_zyx(psi, theta, phi);
        let b = rot_z(psi) * rot_y(theta) * rot_x(phi);
        assert!((a - b).norm() < 1e-15);
    }

    #[test]
    fn euler_zyx_round_trips_away_from_gimbal_lock() {
        for &(psi, theta, phi) in &[(0.3, -0.7, 1.1), (-3.0, 1.2, -2.9), (2.0, 0.0, 0.0)] {
            let e = euler_zyx(&rotation_zyx(psi, theta, phi));
            assert!((e[0] - psi).abs() < 1e-12 && (e[1] - theta).abs() < 1e-12);
            assert!((e[2] - phi).abs() < 1e-12);
        }
    }

    #[test]
    fn euler_zyx_at_gimbal_lock_reproduces_the_rotation() {
        for &theta in &[std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2] {
            let r = rotation_zyx(0.4, theta, -0.3);
            let e = euler_zyx(&r);
            assert!((rotation_zyx(e[0], e[1], e[2]) - r).norm() < 1e-9);
        }
    }

    #[test]
    fn body_rate_matrix_matches_finite_difference_of_rotation() {
        let (psi, theta, phi) = (0.3, -0.4, 0.9);
        let rates = Vector3::new(0.7, -1.3, 0.5);
        let h = 1e-6;
        let r0 = rotation_zyx(psi, theta, phi);
        let r1 = rotation_zyx(psi + h * rates.x, theta + h * rates.y, phi + h * rates.z);
        let rm = rotation_zyx(psi - h * rates.x, theta - h * rates.y, phi - h * rates.z);
        // R^T R_dot = skew(omega_b)
        let w = r0.transpose() * (r1 - rm) / (2.0 * h);
        let omega = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
        let expected = euler_rates_to_body(theta, phi) * rates;
        assert!((omega - expected).norm() < 1e-8);
        let back = body_to_euler_rates(theta, phi, &expected);
        assert!((back - rates).norm() < 1e-12);
    }

    #[test]
    fn axis_angle_matches_elementary_rotations() {
        let a = 0.83;
        assert!((axis_angle(&Vector3::x(), a) - rot_x(a)).norm() < 1e-15);
        assert!((axis_angle(&Vector3::y(), a) - rot_y(a)).norm() < 1e-15);
        assert!((axis_angle(&Vector3::z(), a) - rot_z(a)).norm() < 1e-15);
        let k = Vector3::new(1.0, -2.0, 0.5).normalize();
        let r = axis_angle(&k, a);
        assert!((r * k - k).norm() < 1e-15 && (r.determinant() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn wrap_angle_stays_in_half_open_interval() {
        use std::f64::consts::PI;
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(0.5) - 0.5).abs() < 1e-15);
    }
}
