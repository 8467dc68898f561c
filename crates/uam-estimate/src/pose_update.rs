//! The pose updates of the error-state filter: position only (GNSS), position and velocity
//! (GNSS with its velocity output) or position and attitude (motion capture), in the Joseph
//! form, with the normalised innovation squared (NIS). The velocity's model is `z_v = v + n_v`
//! (m/s, world), its innovation `z_v - v_hat`, its `H` selecting the velocity error.
//!
//! The measurement model is `z_p = p + n_p` (m, world) and
//! `R_z = R_b Exp(n_theta)` (the attitude noise a rotation about the body axes, rad), so the
//! innovation is `nu = [z_p - p_hat, Log(R_hat^T R_z)]` and the measurement Jacobian `H`
//! selects the position (and attitude) error: `H = [I 0 0 0 0]` (`[I 0 0 0 0; 0 0 I 0 0]`).
//! With `S = H P H^T + R`, `K = P H^T S^-1`, the covariance update is Joseph's
//! `P' = (I - K H) P (I - K H)^T + K R K^T`, evaluated expanded for a selecting `H` as
//! `P - K (P H^T)^T - (P H^T) K^T + K S K^T` (the same matrix for any `K`, so it keeps its
//! robustness to an inexact gain), computed as `P - (K B + (K B)^T)` with
//! `B = (P H^T)^T - S K^T / 2`, symmetric by construction. The error estimate `dx = K nu` is
//! injected into the nominal state (`q <- q Exp(dtheta)`) and the covariance reset with
//! `G = diag(I, I, I - [dtheta / 2]x, I, I)`: `P <- G P G^T`.

use nalgebra::{Matrix3, SMatrix, SVector, UnitQuaternion, Vector3};
use uam_model::math::skew;

#[cfg(test)]
use crate::eskf::Covariance;
use crate::eskf::{ATT, BA, BG, BH, DIM, FilterState, POS, VEL};

/// Why a pose update was not applied.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UpdateRejected {
    /// The innovation covariance was not positive definite (e.g. a zero measurement std with
    /// a zero prior variance) or a value was not finite.
    Singular,
}

/// Fuses a position measurement `position` (m, world) with per-axis std `std` (m).
/// Returns the NIS (dimension 3).
pub fn fuse_position(
    state: &mut FilterState,
    position: &Vector3<f64>,
    std: &Vector3<f64>,
) -> Result<f64, UpdateRejected> {
    let nu = position - state.nominal.position;
    let var = std.component_mul(std);
    fuse(state, &nu, &[POS, POS + 1, POS + 2], &var)
}

/// Fuses a position `position` (m, world, per-axis std `position_std`, m) and a velocity
/// `velocity` (m/s, world, per-axis std `velocity_std`, m/s): GNSS with its velocity output.
/// Returns the NIS (dimension 6).
pub fn fuse_position_velocity(
    state: &mut FilterState,
    position: &Vector3<f64>,
    position_std: &Vector3<f64>,
    velocity: &Vector3<f64>,
    velocity_std: &Vector3<f64>,
) -> Result<f64, UpdateRejected> {
    let dp = position - state.nominal.position;
    let dv = velocity - state.nominal.velocity;
    let nu = SVector::<f64, 6>::new(dp.x, dp.y, dp.z, dv.x, dv.y, dv.z);
    let ps = position_std.component_mul(position_std);
    let vs = velocity_std.component_mul(velocity_std);
    let var = SVector::<f64, 6>::new(ps.x, ps.y, ps.z, vs.x, vs.y, vs.z);
    let idx = [POS, POS + 1, POS + 2, VEL, VEL + 1, VEL + 2];
    fuse(state, &nu, &idx, &var)
}

/// Fuses a position `position` (m, world, per-axis std `position_std`, m) and an attitude
/// `attitude` (`R_b`, per-axis std `attitude_std`, rad about the body axes). Returns the NIS
/// (dimension 6).
pub fn fuse_pose(
    state: &mut FilterState,
    position: &Vector3<f64>,
    position_std: &Vector3<f64>,
    attitude: &UnitQuaternion<f64>,
    attitude_std: &Vector3<f64>,
) -> Result<f64, UpdateRejected> {
    let dp = position - state.nominal.position;
    let dtheta = (state.nominal.attitude.inverse() * attitude).scaled_axis();
    let nu = SVector::<f64, 6>::new(dp.x, dp.y, dp.z, dtheta.x, dtheta.y, dtheta.z);
    let ps = position_std.component_mul(position_std);
    let as_ = attitude_std.component_mul(attitude_std);
    let var = SVector::<f64, 6>::new(ps.x, ps.y, ps.z, as_.x, as_.y, as_.z);
    let idx = [POS, POS + 1, POS + 2, ATT, ATT + 1, ATT + 2];
    fuse(state, &nu, &idx, &var)
}

/// The Kalman update for a measurement of the error-state components `idx` with innovation
/// `nu` and independent noise variances `var` (see the module doc). Returns the NIS.
fn fuse<const M: usize>(
    state: &mut FilterState,
    nu: &SVector<f64, M>,
    idx: &[usize; M],
    var: &SVector<f64, M>,
) -> Result<f64, UpdateRejected> {
    let p = &state.covariance;
    // P H^T: the columns idx of P; S = H P H^T + R.
    let mut pht = SMatrix::<f64, DIM, M>::zeros();
    for (c, &k) in idx.iter().enumerate() {
        pht.set_column(c, &p.column(k));
    }
    let mut s = SMatrix::<f64, M, M>::zeros();
    for (r, &k) in idx.iter().enumerate() {
        for c in 0..M {
            s[(r, c)] = pht[(k, c)];
        }
        s[(r, r)] += var[r];
    }
    let chol = s.cholesky().ok_or(UpdateRejected::Singular)?;
    let s_inv_nu = chol.solve(nu);
    let nis = nu.dot(&s_inv_nu);
    if !nis.is_finite() {
        return Err(UpdateRejected::Singular);
    }
    // K = P H^T S^-1 = (S^-1 (P H^T)^T)^T.
    let k = chol.solve(&pht.transpose()).transpose();
    let dx = pht * s_inv_nu;
    // K (P H^T)^T + (P H^T) K^T - K S K^T = K B + (K B)^T with B = (P H^T)^T - S K^T / 2.
    let b = pht.transpose() - (s * k.transpose()) * 0.5;
    let kb = k * b;
    let p = &mut state.covariance;
    for i in 0..DIM {
        for j in i..DIM {
            let v = p[(i, j)] - (kb[(i, j)] + kb[(j, i)]);
            p[(i, j)] = v;
            p[(j, i)] = v;
        }
    }
    inject(state, &dx);
    Ok(nis)
}

/// Adds the error estimate `dx` to the nominal state and resets the covariance's attitude
/// rows and columns (see the module doc).
pub(crate) fn inject(state: &mut FilterState, dx: &SVector<f64, DIM>) {
    let n = &mut state.nominal;
    let dtheta: Vector3<f64> = dx.fixed_rows::<3>(ATT).into_owned();
    n.position += dx.fixed_rows::<3>(POS);
    n.velocity += dx.fixed_rows::<3>(VEL);
    n.attitude *= UnitQuaternion::from_scaled_axis(dtheta);
    n.gyro_bias += dx.fixed_rows::<3>(BG);
    n.accel_bias += dx.fixed_rows::<3>(BA);
    n.baro_bias += dx[BH];
    let g = Matrix3::identity() - skew(&dtheta) * 0.5;
    let p = &mut state.covariance;
    let rows = g * p.fixed_view::<3, DIM>(ATT, 0);
    p.fixed_view_mut::<3, DIM>(ATT, 0).copy_from(&rows);
    let cols = p.fixed_view::<DIM, 3>(0, ATT) * g.transpose();
    p.fixed_view_mut::<DIM, 3>(0, ATT).copy_from(&cols);
}

/// The covariance update in its textbook Joseph form with a dense `H`, for tests.
#[cfg(test)]
fn joseph_dense<const M: usize>(
    p: &Covariance,
    idx: &[usize; M],
    var: &SVector<f64, M>,
) -> Covariance {
    let mut h = SMatrix::<f64, M, DIM>::zeros();
    for (r, &k) in idx.iter().enumerate() {
        h[(r, k)] = 1.0;
    }
    let r = SMatrix::<f64, M, M>::from_diagonal(var);
    let s = h * p * h.transpose() + r;
    let k = p * h.transpose() * s.try_inverse().expect("S invertible");
    let a = Covariance::identity() - k * h;
    a * p * a.transpose() + k * r * k.transpose()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eskf::Nominal;

    fn state() -> FilterState {
        // A full, positive definite covariance: A A^T + I / 10.
        let mut a = Covariance::zeros();
        for i in 0..DIM {
            for k in 0..DIM {
                a[(i, k)] = (((i * 5 + k * 7) % 13) as f64 - 6.0) / 20.0;
            }
        }
        let nominal = Nominal {
            position: Vector3::new(1.0, 2.0, 3.0),
            velocity: Vector3::zeros(),
            attitude: UnitQuaternion::identity(),
            gyro_bias: Vector3::zeros(),
            accel_bias: Vector3::zeros(),
            baro_bias: 0.0,
        };
        FilterState::new(
            0.0,
            nominal,
            a * a.transpose() + Covariance::identity() * 0.1,
        )
    }

    #[test]
    fn the_expanded_joseph_form_equals_the_textbook_one() {
        let mut s = state();
        let p0 = s.covariance;
        let std = Vector3::new(0.1, 0.2, 0.3);
        // A zero innovation: no injection, so the covariance is Joseph's alone.
        let pos = s.nominal.position;
        fuse_position(&mut s, &pos, &std).unwrap();
        let var = std.component_mul(&std);
        let dense = joseph_dense(&p0, &[0, 1, 2], &var);
        assert!((s.covariance - dense).norm() < 1e-12 * dense.norm());
    }

    #[test]
    fn the_nis_is_the_innovation_weighted_by_s() {
        let mut s = state();
        let p0 = s.covariance;
        let nu = Vector3::new(0.3, -0.2, 0.1);
        let z = s.nominal.position + nu;
        let std = Vector3::new(0.5, 0.5, 0.5);
        let nis = fuse_position(&mut s, &z, &std).unwrap();
        let s_mat = p0.fixed_view::<3, 3>(0, 0) + Matrix3::identity() * 0.25;
        let expected = nu.dot(&(s_mat.try_inverse().unwrap() * nu));
        assert!((nis - expected).abs() < 1e-12);
    }

    #[test]
    fn an_exact_attitude_measurement_with_a_tiny_std_is_taken() {
        let mut s = state();
        let truth = UnitQuaternion::from_euler_angles(0.01, -0.02, 0.015);
        let pos = s.nominal.position;
        fuse_pose(
            &mut s,
            &pos,
            &Vector3::repeat(1e-6),
            &truth,
            &Vector3::repeat(1e-7),
        )
        .unwrap();
        assert!(s.nominal.attitude.angle_to(&truth) < 1e-6);
        assert!((s.nominal.position - pos).norm() < 1e-6);
    }

    #[test]
    fn a_singular_update_is_rejected() {
        let mut s = state();
        s.covariance = Covariance::zeros();
        let pos = s.nominal.position;
        assert_eq!(
            fuse_position(&mut s, &pos, &Vector3::zeros()),
            Err(UpdateRejected::Singular)
        );
    }
}
