//! Desired roll and pitch from the desired force (paper Eq. 33-34, with accelerations in the
//! denominators as docs/modelling-choices.md corrects them), and the command filter that gives the attitude
//! loops smooth references with rates and accelerations.
//!
//! x and y are not directly actuated. Their outer loops give a desired force
//! `F = M_n a_cmd + tau_dis_hat` (world frame, x, y and z rows); since the DOB estimate holds
//! gravity and the manipulator's reaction `-F_m`, `F / m = [x_dd_f, y_dd_f, z_dd_f]` of Eq. 33-34:
//! `sin(phi) = (F_x S_psi - F_y C_psi) / |F|`, `tan(theta) = (F_x C_psi + F_y S_psi) / F_z`.

use nalgebra::Vector3;

/// Desired `(phi, theta)` (rad) that point the thrust along `force` (N, world) at yaw `psi`,
/// each clamped to `+-max_tilt`. A downward or tiny `F_z` is raised to `min_up` (N) first,
/// since thrust cannot pull down.
pub fn desired_attitude(force: &Vector3<f64>, psi: f64, max_tilt: f64, min_up: f64) -> (f64, f64) {
    let f = Vector3::new(force.x, force.y, force.z.max(min_up));
    let (sp, cp) = psi.sin_cos();
    let phi = ((f.x * sp - f.y * cp) / f.norm()).clamp(-1.0, 1.0).asin();
    let theta = (f.x * cp + f.y * sp).atan2(f.z);
    (
        phi.clamp(-max_tilt, max_tilt),
        theta.clamp(-max_tilt, max_tilt),
    )
}

/// A critically damped second-order filter `x_dd = w^2 (u - x) - 2 w x_d`, discretised exactly
/// for a held input. Gives a reference with continuous rate and bounded acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandFilter {
    omega: f64,
    phi: [[f64; 2]; 2],
    x: f64,
    xd: f64,
    started: bool,
}

impl CommandFilter {
    /// A filter with natural frequency `omega` (rad/s) at period `dt` (s).
    pub fn new(omega: f64, dt: f64) -> Self {
        let e = (-omega * dt).exp();
        let phi = [
            [e * (1.0 + omega * dt), e * dt],
            [-e * omega * omega * dt, e * (1.0 - omega * dt)],
        ];
        Self {
            omega,
            phi,
            x: 0.0,
            xd: 0.0,
            started: false,
        }
    }

    /// Forgets the state; the next input starts the filter at rest.
    pub fn reset(&mut self) {
        self.started = false;
    }

    /// Feeds `u` and returns `(x, x_dot, x_ddot)` of the filtered reference.
    pub fn update(&mut self, u: f64) -> (f64, f64, f64) {
        if !self.started {
            self.x = u;
            self.xd = 0.0;
            self.started = true;
        } else {
            // Exact step of x_e = x - u: [x_e, x_d]' = Phi [x_e, x_d].
            let xe = self.x - u;
            let (a, b) = (
                self.phi[0][0] * xe + self.phi[0][1] * self.xd,
                self.phi[1][0] * xe + self.phi[1][1] * self.xd,
            );
            self.x = a + u;
            self.xd = b;
        }
        let w = self.omega;
        (self.x, self.xd, w * w * (u - self.x) - 2.0 * w * self.xd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq33_34_recover_the_attitude_that_produced_a_thrust_direction() {
        use uam_model::math::rotation_zyx;
        for &(psi, theta, phi) in &[(0.3, 0.2, -0.1), (-2.0, -0.3, 0.25), (1.0, 0.0, 0.0)] {
            let f = rotation_zyx(psi, theta, phi).column(2) * 12.0;
            let (p, t) = desired_attitude(&f.into_owned(), psi, 1.0, 0.1);
            assert!((p - phi).abs() < 1e-12 && (t - theta).abs() < 1e-12);
        }
    }

    #[test]
    fn tilt_is_clamped_and_downward_force_is_raised() {
        let (p, t) = desired_attitude(&Vector3::new(100.0, 0.0, -5.0), 0.0, 0.4, 1.0);
        assert_eq!((p, t), (0.0, 0.4));
    }

    #[test]
    fn filter_settles_on_a_step_without_overshoot() {
        let mut f = CommandFilter::new(40.0, 1e-3);
        f.update(0.0);
        let mut max: f64 = 0.0;
        let mut last = (0.0, 0.0, 0.0);
        for _ in 0..500 {
            last = f.update(1.0);
            max = max.max(last.0);
        }
        assert!(max <= 1.0 + 1e-12 && (last.0 - 1.0).abs() < 1e-6 && last.1.abs() < 1e-4);
    }
}
