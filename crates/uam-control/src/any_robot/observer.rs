//! The disturbance observer of [`super::AnyRobotController`]: the velocity loop of the
//! paper's observer ([`crate::observer`], Eq. 38-40) on every one of the nv coordinates,
//! `tau_dis_hat = Q [tau + g M_n q_dot] - g M_n q_dot`, `Q = g / (s + g)` by Tustin at the
//! control period, `M_n` the diagonal of the multibody mass matrix at the start state (as the
//! paper's observer takes the diagonal of its `M` at hover). The paper's acceleration loop on
//! x, y, z needs the IMU; with the true state measured here the velocity loop serves every
//! coordinate and nothing is differentiated. The estimate holds everything the nominal
//! `M_n q_dd` does not: gravity, Coriolis terms, the off-diagonal inertia (the arm's reaction
//! on the base), the rotors' gyroscopic torque and external forces. It is fed the generalized
//! force actually applied (after allocation and clamping), so it cannot wind up.
//!
//! With the full model in the inner loop ([`super::config::Nominal::Full`]) the same filters
//! run on the model's residual: the input is the applied force less `C(q, q_dot) q_dot + G(q)`
//! and the momentum `g M_n q_dot` becomes `g (M(q) q_dot)_i` per row
//! ([`AnyObserver::update_momentum`]), so `tau_dis_hat = Q [tau - C q_dot - G - d/dt (M q_dot)]`:
//! the external and unmodelled forces (the rotors' gyroscopic torque), less `Q [M_dot q_dot]`
//! (`d/dt (M q_dot) = M q_dd + M_dot q_dot`; quadratic in the rates, 0 at rest, not
//! compensated: it would take `C^T q_dot` each step). The momentum form keeps the filter
//! proper (nothing differentiated) and, where `M` is constant, is the velocity loop above
//! with the whole matrix: a diagonal nominal beside a full model would count the coupling
//! twice, once in `M(q) a` and again in the estimate.

use nalgebra::DVector;

/// One first-order filter per coordinate (dim nv), preallocated.
#[derive(Debug, Clone)]
pub struct AnyObserver {
    bandwidth: DVector<f64>,
    nominal: DVector<f64>,
    a: DVector<f64>,
    b: DVector<f64>,
    filter: DVector<f64>,
    last_input: DVector<f64>,
    estimate: DVector<f64>,
}

impl AnyObserver {
    /// An observer with bandwidths `g_i` (rad/s), nominal inertias `M_n,i` (kg, kg m^2; dim
    /// nv each) and period `dt` (s), at a zero estimate until [`Self::preset`].
    pub fn new(bandwidth: DVector<f64>, nominal: DVector<f64>, dt: f64) -> Self {
        let n = bandwidth.len();
        Self {
            a: bandwidth.map(|g| (2.0 - g * dt) / (2.0 + g * dt)),
            b: bandwidth.map(|g| g * dt / (2.0 + g * dt)),
            bandwidth,
            nominal,
            filter: DVector::zeros(n),
            last_input: DVector::zeros(n),
            estimate: DVector::zeros(n),
        }
    }

    /// Starts the filters at a known disturbance `d0` (generalized force, dim nv: gravity at
    /// the start) held with velocities `qd0`, so the first steps see no transient.
    pub fn preset(&mut self, d0: &[f64], qd0: &[f64]) {
        for i in 0..self.filter.len() {
            self.filter[i] = d0[i] + self.bandwidth[i] * self.nominal[i] * qd0[i];
            self.estimate[i] = d0[i];
        }
        self.last_input.copy_from(&self.filter);
    }

    /// Starts the filters at the residual `d0` (dim nv) with momentum `p0 = M(q0) q_dot0`
    /// (dim nv), the [`Self::update_momentum`] form of [`Self::preset`].
    pub fn preset_momentum(&mut self, d0: &[f64], p0: &[f64]) {
        for i in 0..self.filter.len() {
            self.filter[i] = d0[i] + self.bandwidth[i] * p0[i];
            self.estimate[i] = d0[i];
        }
        self.last_input.copy_from(&self.filter);
    }

    /// One update of the full model's residual: `input` the generalized force applied over
    /// the last period less `C(q, q_dot) q_dot + G(q)`, `momentum` `M(q) q_dot`, at the
    /// measured state (dim nv each; N, N m and kg m/s, kg m^2/s); the new estimate.
    pub fn update_momentum(
        &mut self,
        input: &DVector<f64>,
        momentum: &DVector<f64>,
    ) -> &DVector<f64> {
        for i in 0..self.filter.len() {
            self.filter_row(i, input[i], self.bandwidth[i] * momentum[i]);
        }
        &self.estimate
    }

    /// Row `i`'s filter on `force + gm` (`gm` its `g` times its momentum), the estimate that
    /// less `gm`.
    fn filter_row(&mut self, i: usize, force: f64, gm: f64) {
        let input = force + gm;
        self.filter[i] = self.a[i] * self.filter[i] + self.b[i] * (input + self.last_input[i]);
        self.last_input[i] = input;
        self.estimate[i] = self.filter[i] - gm;
    }

    /// The nominal inertias `M_n` (dim nv).
    pub fn nominal(&self) -> &DVector<f64> {
        &self.nominal
    }

    /// The filters' bandwidths `g_i` (rad/s; dim nv).
    pub fn bandwidth(&self) -> &DVector<f64> {
        &self.bandwidth
    }

    /// The current estimate `tau_dis_hat` (N, N m; dim nv).
    pub fn estimate(&self) -> &DVector<f64> {
        &self.estimate
    }

    /// One update with the generalized force applied over the last period `applied` and the
    /// measured velocities `qd` (dim nv each); the new estimate.
    pub fn update(&mut self, applied: &DVector<f64>, qd: &[f64]) -> &DVector<f64> {
        for i in 0..self.filter.len() {
            // As ever: `g M_n q_dot` in this order, so the default's numbers stay the same.
            self.filter_row(i, applied[i], self.bandwidth[i] * self.nominal[i] * qd[i]);
        }
        &self.estimate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_disturbance_is_estimated_exactly_in_steady_state() {
        // M q_dd = tau - d, d constant, on five coordinates of different inertia.
        let nominal = DVector::from_vec(vec![2.0, 0.5, 1.0, 0.02, 3.0]);
        let mut obs = AnyObserver::new(DVector::repeat(5, 40.0), nominal.clone(), 1e-3);
        obs.preset(&[0.0; 5], &[0.0; 5]);
        let d = DVector::from_vec(vec![0.3, -0.2, 19.6, 0.01, -1.0]);
        let tau = DVector::from_vec(vec![1.0, 0.0, 20.0, 0.0, -0.5]);
        let mut qd = DVector::zeros(5);
        for _ in 0..3000 {
            qd += (&tau - &d).component_div(&nominal) * 1e-3;
            obs.update(&tau, qd.as_slice());
        }
        assert!((obs.estimate() - &d).norm() < 1e-6, "{}", obs.estimate());
    }

    #[test]
    fn the_momentum_form_estimates_a_constant_residual_of_a_coupled_inertia() {
        // M q_dd = u - d with a full, constant, positive definite M (the diagonal nominal
        // would not do): the estimate from u and p = M q_dot converges to d.
        let m = nalgebra::DMatrix::from_row_slice(
            3,
            3,
            &[2.0, 0.3, -0.2, 0.3, 0.5, 0.1, -0.2, 0.1, 0.8],
        );
        let mut obs = AnyObserver::new(DVector::repeat(3, 40.0), DVector::repeat(3, 1.0), 1e-3);
        obs.preset_momentum(&[0.0; 3], &[0.0; 3]);
        let d = DVector::from_vec(vec![0.4, -0.3, 1.5]);
        let u = DVector::from_vec(vec![1.0, 0.2, 0.5]);
        let qdd = m.clone().cholesky().unwrap().solve(&(&u - &d));
        let mut diagonal = AnyObserver::new(DVector::repeat(3, 40.0), m.diagonal(), 1e-3);
        diagonal.preset(&[0.0; 3], &[0.0; 3]);
        let mut qd = DVector::zeros(3);
        for _ in 0..3000 {
            qd += &qdd * 1e-3;
            let p = &m * &qd;
            obs.update_momentum(&u, &p);
            diagonal.update(&u, qd.as_slice());
        }
        assert!((obs.estimate() - &d).norm() < 1e-6, "{}", obs.estimate());
        // The diagonal's estimate holds the off-diagonal inertia's forces as well.
        assert!(
            (diagonal.estimate() - &d).norm() > 0.01,
            "{}",
            diagonal.estimate()
        );
    }
}
