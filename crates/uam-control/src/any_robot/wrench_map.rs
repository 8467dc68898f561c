//! Generalized forces on the base coordinates to the base wrench and back: the inverse of the
//! map [`uam_model::aerial_plant`] applies. A wrench `[F; T]` on the base (base frame, about
//! the base origin) gives the generalized forces `J_b^T [R F; R T] = [R F; W^T T]` on
//! `[x, y, z, psi, theta, phi]`, `J_b` the base frame's Jacobian (world axes), `R` the base's
//! rotation and `W` the Euler-rate map (`omega_b = W Phi_dot`,
//! [`uam_model::math::EulerTrig::rates_to_body`]). So the wrench that gives the generalized
//! forces `tau` is `F = R^T tau_xyz`, `T = W^-T tau_Phi`, defined wherever `cos(theta) != 0`
//! (`W` is singular at pitch +-pi/2, where ZYX Euler angles are).

use nalgebra::{Matrix3, Vector3, Vector6};
use uam_model::math::EulerTrig;

/// The base wrench `[F; T]` (N, N m; base frame, about the base origin) whose generalized
/// forces are `tau` (the first six: N on x, y, z, N m on psi, theta, phi), at the attitude
/// `trig` with rotation `r`. `W^T T = tau_Phi` is solved in closed form: its last row is
/// `T_x = tau_phi`.
pub fn base_wrench(trig: &EulerTrig, r: &Matrix3<f64>, tau: &[f64]) -> Vector6<f64> {
    let f = r.transpose() * Vector3::new(tau[0], tau[1], tau[2]);
    let (sth, cth) = trig.theta;
    let (sph, cph) = trig.phi;
    let tx = tau[5];
    let k = (tau[3] + sth * tx) / cth;
    Vector6::new(
        f.x,
        f.y,
        f.z,
        tx,
        cph * tau[4] + sph * k,
        -sph * tau[4] + cph * k,
    )
}

/// The generalized forces on the six base coordinates of the base wrench `w` (N, N m; base
/// frame, about the base origin) at the attitude `trig` with rotation `r`: `[R F; W^T T]`.
pub fn generalized_of_wrench(trig: &EulerTrig, r: &Matrix3<f64>, w: &Vector6<f64>) -> [f64; 6] {
    let f = r * Vector3::new(w[0], w[1], w[2]);
    let t = trig.rates_to_body().transpose() * Vector3::new(w[3], w[4], w[5]);
    [f.x, f.y, f.z, t.x, t.y, t.z]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_base_wrench_is_the_inverse_of_its_generalized_forces() {
        for &(psi, theta, phi) in &[(0.3, 0.2, -0.1), (-2.0, -1.2, 0.9), (0.0, 0.0, 0.0)] {
            let trig = EulerTrig::new(psi, theta, phi);
            let r = trig.rotation();
            let w = Vector6::new(0.5, -1.0, 20.0, 0.1, -0.3, 0.05);
            let tau = generalized_of_wrench(&trig, &r, &w);
            assert!((base_wrench(&trig, &r, &tau) - w).norm() < 1e-12);
        }
    }
}
