//! The outdoor aiding updates of the error-state filter: the magnetometer's field vector and
//! the barometer's height, each with a dense measurement Jacobian, in the textbook Joseph
//! form, with the normalised innovation squared (NIS).
//!
//! **Magnetometer**: `z = R_b^T m_w + n` (uT, body frame; `m_w` the reference field the sample
//! carries). With `R_true = R_hat Exp(dtheta)`, `R_true^T m_w = Exp(-dtheta) R_hat^T m_w
//! ~ R_hat^T m_w + [R_hat^T m_w]x dtheta`, so `H = [0 0 [R_hat^T m_w]x 0 0 0]` and the
//! innovation is `nu = z - R_hat^T m_w`. The full vector is fused: it observes yaw about the
//! field's horizontal part and, through the dip, roll and pitch too. Hard- and soft-iron
//! errors are not modelled (the sensor is taken as calibrated).
//!
//! **Barometer**: `z = p_z + b_h + n` (m), so `H = [e_z^T 0 0 0 0 1]`, `nu = z - p_z - b_h`.
//! Fusing a sample sets the filter's bias walk ([`FilterState::baro_bias_walk`]) to the
//! sample's, which the propagation adds from then on.
//!
//! **Stationary** (the ground pre-roll's zero-velocity pseudo-measurement): `z = v + n = 0`,
//! so `H = [0 I 0 0 0 0]`, `nu = -v`.
//!
//! With `S = H P H^T + R`, `K = P H^T S^-1`, `P' = (I - K H) P (I - K H)^T + K R K^T`; the
//! estimate `dx = K nu` is injected as the pose updates do ([`crate::pose_update`]).

use nalgebra::{SMatrix, SVector, Vector3};
use uam_model::math::skew;
use uam_model::readings::{BarometerSample, MagnetometerSample, StationarySample};

use crate::eskf::{ATT, BH, Covariance, DIM, FilterState, POS, VEL};
use crate::pose_update::{UpdateRejected, inject};

/// Fuses a magnetometer sample (see the module doc). Returns the NIS (dimension 3).
pub fn fuse_magnetometer(
    state: &mut FilterState,
    sample: &MagnetometerSample,
) -> Result<f64, UpdateRejected> {
    let r = state.nominal.attitude.to_rotation_matrix().into_inner();
    let predicted = r.transpose() * sample.reference;
    let nu: Vector3<f64> = sample.field - predicted;
    let mut h = SMatrix::<f64, 3, DIM>::zeros();
    h.fixed_view_mut::<3, 3>(0, ATT)
        .copy_from(&skew(&predicted));
    let var = SVector::<f64, 3>::repeat(sample.noise_std * sample.noise_std);
    fuse_dense(state, &nu, &h, &var)
}

/// Fuses a barometer sample (see the module doc). Returns the NIS (dimension 1).
pub fn fuse_barometer(
    state: &mut FilterState,
    sample: &BarometerSample,
) -> Result<f64, UpdateRejected> {
    state.baro_bias_walk = sample.bias_walk;
    let n = &state.nominal;
    let nu = SVector::<f64, 1>::new(sample.height - n.position.z - n.baro_bias);
    let mut h = SMatrix::<f64, 1, DIM>::zeros();
    h[(0, POS + 2)] = 1.0;
    h[(0, BH)] = 1.0;
    let var = SVector::<f64, 1>::new(sample.noise_std * sample.noise_std);
    fuse_dense(state, &nu, &h, &var)
}

/// Fuses a stationary sample: zero velocity (see the module doc). Returns the NIS
/// (dimension 3).
pub fn fuse_stationary(
    state: &mut FilterState,
    sample: &StationarySample,
) -> Result<f64, UpdateRejected> {
    let nu: Vector3<f64> = -state.nominal.velocity;
    let mut h = SMatrix::<f64, 3, DIM>::zeros();
    h.fixed_view_mut::<3, 3>(0, VEL)
        .copy_from(&nalgebra::Matrix3::identity());
    let var = SVector::<f64, 3>::repeat(sample.velocity_std * sample.velocity_std);
    fuse_dense(state, &nu, &h, &var)
}

/// The Kalman update with a dense `h` (M x DIM), innovation `nu` and independent noise
/// variances `var`. Returns the NIS.
fn fuse_dense<const M: usize>(
    state: &mut FilterState,
    nu: &SVector<f64, M>,
    h: &SMatrix<f64, M, DIM>,
    var: &SVector<f64, M>,
) -> Result<f64, UpdateRejected> {
    let p = state.covariance;
    let pht = p * h.transpose();
    let r = SMatrix::<f64, M, M>::from_diagonal(var);
    let s = h * pht + r;
    let chol = s.cholesky().ok_or(UpdateRejected::Singular)?;
    let s_inv_nu = chol.solve(nu);
    let nis = nu.dot(&s_inv_nu);
    if !nis.is_finite() {
        return Err(UpdateRejected::Singular);
    }
    let k = chol.solve(&pht.transpose()).transpose();
    let a = Covariance::identity() - k * h;
    let mut updated = a * p * a.transpose() + k * r * k.transpose();
    crate::eskf::symmetrise(&mut updated);
    state.covariance = updated;
    let dx = k * nu;
    inject(state, &dx);
    Ok(nis)
}

#[cfg(test)]
mod tests {
    use nalgebra::UnitQuaternion;

    use super::*;
    use crate::eskf::Nominal;

    fn state(yaw: f64) -> FilterState {
        let nominal = Nominal {
            position: Vector3::new(1.0, 2.0, 3.0),
            velocity: Vector3::zeros(),
            attitude: UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
            gyro_bias: Vector3::zeros(),
            accel_bias: Vector3::zeros(),
            baro_bias: 0.0,
        };
        FilterState::new(0.0, nominal, Covariance::identity() * 0.01)
    }

    /// A field measured at the true attitude pulls a yaw error towards zero, and the yaw's
    /// variance falls, where roll and pitch are known (as gravity makes them in flight): the
    /// field alone cannot tell a rotation about itself, so with an isotropic prior the update
    /// takes only the part of the yaw error across the field.
    #[test]
    fn a_magnetometer_sample_corrects_yaw() {
        let truth = UnitQuaternion::from_euler_angles(0.0, 0.0, 0.1);
        let mut s = state(0.0);
        s.covariance[(ATT, ATT)] = 1e-10;
        s.covariance[(ATT + 1, ATT + 1)] = 1e-10;
        let reference = Vector3::new(5.5645, 22.8758, -42.3884);
        let sample = MagnetometerSample {
            time: 0.0,
            arrival: 0.0,
            field: truth.to_rotation_matrix().into_inner().transpose() * reference,
            reference,
            noise_std: 0.01,
        };
        let before = s.covariance[(ATT + 2, ATT + 2)];
        fuse_magnetometer(&mut s, &sample).unwrap();
        let yaw = s.nominal.attitude.euler_angles().2;
        assert!((yaw - 0.1).abs() < 0.01, "{yaw}");
        assert!(s.covariance[(ATT + 2, ATT + 2)] < 0.01 * before);
    }

    /// The barometer's innovation splits between height and bias in the ratio of their
    /// variances (equal here), and the NIS is `nu^2 / S`.
    #[test]
    fn a_barometer_sample_splits_between_height_and_bias() {
        let mut s = state(0.0);
        let sample = BarometerSample {
            time: 0.0,
            arrival: 0.0,
            height: 3.5,
            noise_std: 0.1,
            bias_walk: 0.01,
        };
        let nis = fuse_barometer(&mut s, &sample).unwrap();
        // S = 0.01 + 0.01 + 0.01; each state takes 0.01 / S of the 0.5 m innovation.
        assert!((nis - 0.25 / 0.03).abs() < 1e-9, "{nis}");
        assert!((s.nominal.position.z - (3.0 + 0.5 / 3.0)).abs() < 1e-9);
        assert!((s.nominal.baro_bias - 0.5 / 3.0).abs() < 1e-9);
        assert_eq!(s.baro_bias_walk, 0.01);
    }

    /// A stationary sample pulls the velocity towards zero by `P_v / (P_v + R)` per axis and
    /// shrinks its variance to `P_v R / (P_v + R)`; the NIS is `v^2 / (P_v + R)` summed.
    #[test]
    fn a_stationary_sample_pulls_the_velocity_to_zero() {
        let mut s = state(0.0);
        s.nominal.velocity = Vector3::new(0.1, -0.2, 0.3);
        let sample = StationarySample {
            time: 0.0,
            arrival: 0.0,
            velocity_std: 0.1,
        };
        let nis = fuse_stationary(&mut s, &sample).unwrap();
        // P_v = R = 0.01: half the velocity goes, half the variance.
        assert!((nis - (0.01 + 0.04 + 0.09) / 0.02).abs() < 1e-9, "{nis}");
        let v = s.nominal.velocity;
        assert!((v - Vector3::new(0.05, -0.1, 0.15)).norm() < 1e-12, "{v}");
        for k in VEL..VEL + 3 {
            assert!((s.covariance[(k, k)] - 0.005).abs() < 1e-12);
        }
        // The position, not correlated with the velocity here, is untouched.
        assert_eq!(s.nominal.position, Vector3::new(1.0, 2.0, 3.0));
    }
}
