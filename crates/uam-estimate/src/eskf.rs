//! The error-state (multiplicative) extended Kalman filter's state and its IMU propagation.
//!
//! The **nominal** state is the body's position `p` (m, world), velocity `v` (m/s, world),
//! attitude `q` (`R_b`, world <- body), gyro bias `b_g` (rad/s, body) and accelerometer bias
//! `b_a` (m/s^2, body), and the barometer's bias `b_h` (m). The **error** state, dimension
//! 16, is `[dp, dv, dtheta, db_g, db_a, db_h]` with the attitude error on the body side,
//! `R_true = R_hat Exp(dtheta)` (the convention of [`uam_model::readings::PoseSample`]'s
//! attitude noise); its covariance is [`Covariance`].
//!
//! Propagation over `dt` (s) takes the IMU's readings as constant over the interval
//! (`omega = gyro - b_g`, `f = accel - b_a`, `phi = omega dt`) and integrates the kinematics
//! exactly for them, with gravity `g_vec = [0, 0, -g]`:
//! `q' = q Exp(phi)`, `v' = v + R J(phi) f dt + g_vec dt`,
//! `p' = p + v dt + R H(phi) f dt^2 + g_vec dt^2 / 2`, where
//! `J(phi) = int_0^1 Exp(s phi) ds` (the left Jacobian of SO(3)) and
//! `H(phi) = int_0^1 (1 - s) Exp(s phi) ds`.
//! The error covariance follows `P' = F P F^T + Q` with the Jacobian `F` of that map
//! (`F_pv = I dt`, `F_ptheta = -R [H f]x dt^2`, `F_pba = -R H dt^2`, `F_vtheta = -R [J f]x dt`,
//! `F_vba = -R J dt`, `F_thetatheta = Exp(-phi)`, `F_thetabg = -J(phi)^T dt`) and the
//! discretised white noise of [`crate::ImuNoise`]: `sigma_a^2 dt` on `dv`, `sigma_g^2 dt` on
//! `dtheta`, `sigma_bg^2 dt` on `db_g`, `sigma_ba^2 dt` on `db_a` (each a density squared
//! times the step), and `sigma_bh^2 dt` on `db_h` with the barometer's bias walk
//! ([`FilterState::baro_bias_walk`], zero until a barometer sample is fused). The barometer's
//! bias is a random walk that nothing but the barometer's update couples to the rest (`F`'s
//! row and column for it are the identity's), so a run without a barometer computes every
//! other entry exactly as a 15-state filter would (no sum runs over the error state's
//! dimension).

use std::ops::Range;

use nalgebra::{Matrix3, SMatrix, UnitQuaternion, Vector3};
use uam_model::math::skew;

use crate::config::ImuNoise;

/// The error state's dimension.
pub const DIM: usize = 16;
/// The first index of the position error in the error state.
pub const POS: usize = 0;
/// The first index of the velocity error.
pub const VEL: usize = 3;
/// The first index of the attitude error.
pub const ATT: usize = 6;
/// The first index of the gyro bias error.
pub const BG: usize = 9;
/// The first index of the accelerometer bias error.
pub const BA: usize = 12;
/// The index of the barometer bias error.
pub const BH: usize = 15;

/// The error state's covariance (16x16, in the order of [`POS`], [`VEL`], [`ATT`], [`BG`],
/// [`BA`], [`BH`]; units m, m/s, rad, rad/s, m/s^2, m squared).
pub type Covariance = SMatrix<f64, DIM, DIM>;

/// The nominal state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nominal {
    /// Body position (m, world).
    pub position: Vector3<f64>,
    /// Body velocity (m/s, world).
    pub velocity: Vector3<f64>,
    /// Body attitude `R_b` (world <- body).
    pub attitude: UnitQuaternion<f64>,
    /// Gyro bias (rad/s, body).
    pub gyro_bias: Vector3<f64>,
    /// Accelerometer bias (m/s^2, body).
    pub accel_bias: Vector3<f64>,
    /// The barometer's bias (m): its reading less the true height, noise aside.
    pub baro_bias: f64,
}

/// The filter's state at one instant: the nominal state and the error covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterState {
    /// The time it refers to (s).
    pub time: f64,
    /// The nominal state.
    pub nominal: Nominal,
    /// The error state's covariance.
    pub covariance: Covariance,
    /// The barometer bias's random walk (m/sqrt(s)) that the propagation adds: the last
    /// fused barometer sample's, zero before one.
    pub baro_bias_walk: f64,
}

/// The IMU's raw readings (biases not removed) taken as constant over one propagation
/// interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuInput {
    /// Angular velocity (rad/s, body).
    pub gyro: Vector3<f64>,
    /// Specific force (m/s^2, body).
    pub accel: Vector3<f64>,
}

/// Below this rotation angle (rad) the coefficients of `Exp`, `J` and `H` come from their
/// Taylor series (the closed forms lose digits to cancellation there).
const SMALL_ANGLE: f64 = 0.02;

/// `Exp(phi)`, `J(phi)` and `H(phi)` of a rotation vector `phi` (rad): see the module doc.
pub fn rotation_integrals(phi: &Vector3<f64>) -> (Matrix3<f64>, Matrix3<f64>, Matrix3<f64>) {
    let t2 = phi.norm_squared();
    let t = t2.sqrt();
    // Exp = I + a1 K + a2 K^2, J = I + b1 K + b2 K^2, H = I/2 + c1 K + c2 K^2 with K = [phi]x.
    let (a1, a2, b2, c2) = if t < SMALL_ANGLE {
        let t4 = t2 * t2;
        (
            1.0 - t2 / 6.0 + t4 / 120.0,
            0.5 - t2 / 24.0 + t4 / 720.0,
            1.0 / 6.0 - t2 / 120.0 + t4 / 5040.0,
            1.0 / 24.0 - t2 / 720.0 + t4 / 40320.0,
        )
    } else {
        let (s, c) = t.sin_cos();
        (
            s / t,
            (1.0 - c) / t2,
            (t - s) / (t2 * t),
            (0.5 - (1.0 - c) / t2) / t2,
        )
    };
    // b1 = (1 - cos t) / t^2 = a2; c1 = (t - sin t) / t^3 = b2.
    let b1 = a2;
    let c1 = b2;
    let k = skew(phi);
    let k2 = k * k;
    let i = Matrix3::identity();
    (
        i + k * a1 + k2 * a2,
        i + k * b1 + k2 * b2,
        i * 0.5 + k * c1 + k2 * c2,
    )
}

impl FilterState {
    /// The filter at `time` with the nominal state `nominal` and the covariance `covariance`.
    pub fn new(time: f64, nominal: Nominal, covariance: Covariance) -> Self {
        Self {
            time,
            nominal,
            covariance,
            baro_bias_walk: 0.0,
        }
    }

    /// Propagates over `dt` (s, >= 0) with the IMU input `input` held constant, the noise
    /// model `noise` and gravity `gravity` (m/s^2, along -z); see the module doc.
    pub fn propagate(&mut self, input: &ImuInput, dt: f64, noise: &ImuNoise, gravity: f64) {
        if dt <= 0.0 {
            return;
        }
        let (nominal, blocks) = step(&self.nominal, input, dt, gravity);
        self.nominal = nominal;
        let p = &mut self.covariance;
        let mirrored = blocks.apply(p);
        let q = [
            (VEL, noise.accel_noise_density.powi(2) * dt),
            (ATT, noise.gyro_noise_density.powi(2) * dt),
            (BG, noise.gyro_bias_walk.powi(2) * dt),
            (BA, noise.accel_bias_walk.powi(2) * dt),
        ];
        for (first, var) in q {
            for k in first..first + 3 {
                p[(k, k)] += var;
            }
        }
        if self.baro_bias_walk > 0.0 {
            p[(BH, BH)] += self.baro_bias_walk.powi(2) * dt;
        }
        if mirrored {
            symmetrise_leading::<CHANGED>(p);
        } else {
            symmetrise_leading::<DIM>(p);
        }
        self.time += dt;
    }
}

/// `P <- (P + P^T) / 2`, in place.
pub(crate) fn symmetrise(p: &mut Covariance) {
    symmetrise_leading::<DIM>(p);
}

/// `P <- (P + P^T) / 2` on the leading `N` x `N` block of `P`, in place.
fn symmetrise_leading<const N: usize>(p: &mut Covariance) {
    let c = &mut p.data.0;
    for i in 0..N {
        for k in i + 1..N {
            let m = 0.5 * (c[k][i] + c[i][k]);
            c[k][i] = m;
            c[i][k] = m;
        }
    }
}

/// The nominal state after `dt` (s) with `input` held constant, and the error state's
/// Jacobian `F` over that step (see the module doc).
fn step(n: &Nominal, input: &ImuInput, dt: f64, gravity: f64) -> (Nominal, Jacobian) {
    let omega = input.gyro - n.gyro_bias;
    let f = input.accel - n.accel_bias;
    let phi = omega * dt;
    let (exp, j, h) = rotation_integrals(&phi);
    let r = n.attitude.to_rotation_matrix().into_inner();
    let g = Vector3::new(0.0, 0.0, -gravity);
    let jf = j * f;
    let hf = h * f;
    let dt2 = dt * dt;
    let next = Nominal {
        position: n.position + n.velocity * dt + r * hf * dt2 + g * (0.5 * dt2),
        velocity: n.velocity + r * jf * dt + g * dt,
        attitude: UnitQuaternion::new_normalize(
            n.attitude.into_inner() * UnitQuaternion::from_scaled_axis(phi).into_inner(),
        ),
        gyro_bias: n.gyro_bias,
        accel_bias: n.accel_bias,
        baro_bias: n.baro_bias,
    };
    let jacobian = Jacobian {
        dt,
        p_theta: -(r * skew(&hf)) * dt2,
        p_ba: -(r * h) * dt2,
        v_theta: -(r * skew(&jf)) * dt,
        v_ba: -(r * j) * dt,
        theta_theta: exp.transpose(),
        theta_bg: -j.transpose() * dt,
    };
    (next, jacobian)
}

/// The non-trivial 3x3 blocks of the propagation's Jacobian `F` (the diagonal blocks of
/// position, velocity and both biases are the identity, `F_pv = I dt`, the rest zero).
struct Jacobian {
    dt: f64,
    p_theta: Matrix3<f64>,
    p_ba: Matrix3<f64>,
    v_theta: Matrix3<f64>,
    v_ba: Matrix3<f64>,
    theta_theta: Matrix3<f64>,
    theta_bg: Matrix3<f64>,
}

/// The rows (and columns) of the error state that the propagation's `F` changes: position,
/// velocity and attitude (`F`'s rows for the biases are the identity's).
const CHANGED: usize = ATT + 3;

/// A 3x3 block's entry `(row, col)` (nalgebra stores columns: `data.0[col][row]`).
#[inline(always)]
fn at(b: &Matrix3<f64>, row: usize, col: usize) -> f64 {
    b.data.0[col][row]
}

/// Row `k` of a 3x3 block.
#[inline(always)]
fn block_row(b: &Matrix3<f64>, k: usize) -> [f64; 3] {
    [at(b, k, 0), at(b, k, 1), at(b, k, 2)]
}

/// `b x` for a 3x3 block `b` and the entries `x0, x1, x2`, row `i`, summed as nalgebra's
/// product sums (`b_i0 x0`, then `+ b_i1 x1`, then `+ b_i2 x2`), so that the result is
/// bit-identical to `b * x`.
#[inline(always)]
fn row_dot(b: &Matrix3<f64>, i: usize, x0: f64, x1: f64, x2: f64) -> f64 {
    at(b, i, 0) * x0 + at(b, i, 1) * x1 + at(b, i, 2) * x2
}

/// Whether the rows of the states that `F` leaves alone (the biases) mirror their columns
/// bit for bit: `P[u][n]` and `P[n][u]` the same bits for every `u >= CHANGED`, `n != u`.
/// It holds for every covariance the filter makes (each update and each propagation leaves
/// those rows mirrored; only the attitude block may differ from its transpose in the last
/// bit after an update's reset), so [`FilterState::propagate`] can take its shorter path.
fn biases_mirrored(p: &Covariance) -> bool {
    let c = &p.data.0;
    let mut differ = 0u64;
    for u in CHANGED..DIM {
        for n in 0..u {
            differ |= c[u][n].to_bits() ^ c[n][u].to_bits();
        }
    }
    differ == 0
}

impl Jacobian {
    /// `M <- F M` on the columns `cols` of a 16x16 `M`, by blocks, one column at a time (only
    /// the rows of position, velocity and attitude change). Every entry is summed in the
    /// order of the nalgebra block expression `M_p + M_v dt + F_ptheta M_theta + F_pba M_ba`
    /// (and its likes for `v` and `theta`), so the result is bit-identical to it; the
    /// products with `F`'s zero blocks are never formed.
    fn apply_left(&self, m: &mut Covariance, cols: Range<usize>) {
        let dt = self.dt;
        for col in m.data.0[cols].iter_mut() {
            let x = *col;
            let (t0, t1, t2) = (x[ATT], x[ATT + 1], x[ATT + 2]);
            let (a0, a1, a2) = (x[BA], x[BA + 1], x[BA + 2]);
            let (g0, g1, g2) = (x[BG], x[BG + 1], x[BG + 2]);
            for i in 0..3 {
                let p = x[POS + i] + x[VEL + i] * dt;
                col[POS + i] = (p + row_dot(&self.p_theta, i, t0, t1, t2))
                    + row_dot(&self.p_ba, i, a0, a1, a2);
                col[VEL + i] = (x[VEL + i] + row_dot(&self.v_theta, i, t0, t1, t2))
                    + row_dot(&self.v_ba, i, a0, a1, a2);
                col[ATT + i] = row_dot(&self.theta_theta, i, t0, t1, t2)
                    + row_dot(&self.theta_bg, i, g0, g1, g2);
            }
        }
    }

    /// `M <- M F^T` on the `ROWS` rows from `FIRST` of a 16x16 `M`, by blocks: the columns of
    /// position, velocity and attitude, each a sum of whole columns of `M` (contiguous, so the
    /// loops over the rows vectorise), in the order of the nalgebra block expression
    /// `M_p + M_v dt + M_theta F_ptheta^T + M_ba F_pba^T` (and its likes), bit-identical to
    /// it.
    fn apply_right_transposed<const FIRST: usize, const ROWS: usize>(&self, m: &mut Covariance) {
        let dt = self.dt;
        let c = &m.data.0;
        // `sum_n c[cols[n]][i] w[n]`, summed in the order of `n`, row `i`.
        let dot = |cols: usize, w: [f64; 3], i: usize| {
            c[cols][i] * w[0] + c[cols + 1][i] * w[1] + c[cols + 2][i] * w[2]
        };
        let mut out = [[0.0; ROWS]; 9];
        for k in 0..3 {
            let (pt, pb) = (block_row(&self.p_theta, k), block_row(&self.p_ba, k));
            for (r, o) in out[k].iter_mut().enumerate() {
                let i = FIRST + r;
                *o = ((c[POS + k][i] + c[VEL + k][i] * dt) + dot(ATT, pt, i)) + dot(BA, pb, i);
            }
        }
        for k in 0..3 {
            let (vt, vb) = (block_row(&self.v_theta, k), block_row(&self.v_ba, k));
            for (r, o) in out[3 + k].iter_mut().enumerate() {
                let i = FIRST + r;
                *o = (c[VEL + k][i] + dot(ATT, vt, i)) + dot(BA, vb, i);
            }
        }
        for k in 0..3 {
            let (tt, tb) = (
                block_row(&self.theta_theta, k),
                block_row(&self.theta_bg, k),
            );
            for (r, o) in out[6 + k].iter_mut().enumerate() {
                let i = FIRST + r;
                *o = dot(ATT, tt, i) + dot(BG, tb, i);
            }
        }
        for (column, new) in m.data.0.iter_mut().zip(&out) {
            column[FIRST..FIRST + ROWS].copy_from_slice(new);
        }
    }

    /// `P <- F P F^T` (before the noise and the symmetrisation); returns whether only the
    /// changed block still needs [`symmetrise_leading`] (the shorter path below was taken).
    ///
    /// In general: `F P` on every column, then `(F P) F^T` on every row. Where the bias rows
    /// mirror their columns ([`biases_mirrored`], always in the filter), the entries of `F P`
    /// in the bias columns (`(F P)[c][u]`, `c` changed, `u` a bias) are the very bits of
    /// `(F P F^T)[u][c]`: both are the same products of `P[u][n] = P[n][u]` with `F[c][n]`,
    /// summed in the same order, and a bias row of `F P` is `P`'s own. So the bias rows of
    /// the right product are formed first, from `P`, mirrored into the changed rows' bias
    /// columns, and the left product is formed on the changed columns only (7 of its 16
    /// columns saved). The result is then mirrored outside the changed block bit for bit, so
    /// the symmetrisation there would change nothing (`(a + a) / 2 = a` exactly for every
    /// finite `a` below `2^1023` in magnitude) and only the changed block is symmetrised.
    fn apply(&self, p: &mut Covariance) -> bool {
        if biases_mirrored(p) {
            self.apply_left(p, 0..CHANGED);
            self.apply_right_transposed::<CHANGED, { DIM - CHANGED }>(p);
            let c = &mut p.data.0;
            for u in CHANGED..DIM {
                for k in 0..CHANGED {
                    c[u][k] = c[k][u];
                }
            }
            self.apply_right_transposed::<0, CHANGED>(p);
            true
        } else {
            self.apply_left(p, 0..DIM);
            self.apply_right_transposed::<0, DIM>(p);
            false
        }
    }

    /// The whole Jacobian (for tests).
    #[cfg(test)]
    fn dense(&self) -> Covariance {
        let mut f = Covariance::identity();
        let mut set = |i: usize, j: usize, b: &Matrix3<f64>| {
            f.fixed_view_mut::<3, 3>(i, j).copy_from(b);
        };
        set(POS, VEL, &(Matrix3::identity() * self.dt));
        set(POS, ATT, &self.p_theta);
        set(POS, BA, &self.p_ba);
        set(VEL, ATT, &self.v_theta);
        set(VEL, BA, &self.v_ba);
        set(ATT, ATT, &self.theta_theta);
        set(ATT, BG, &self.theta_bg);
        f
    }
}

#[cfg(test)]
impl Jacobian {
    /// `M <- F M` as the nalgebra block expression that [`Jacobian::apply_left`] reproduces
    /// bit for bit (the reference of the tests).
    fn apply_left_reference(&self, m: &mut Covariance) {
        let row = |i: usize| m.fixed_view::<3, DIM>(i, 0);
        let p = row(POS) + row(VEL) * self.dt + self.p_theta * row(ATT) + self.p_ba * row(BA);
        let v = row(VEL) + self.v_theta * row(ATT) + self.v_ba * row(BA);
        let th = self.theta_theta * row(ATT) + self.theta_bg * row(BG);
        m.fixed_view_mut::<3, DIM>(POS, 0).copy_from(&p);
        m.fixed_view_mut::<3, DIM>(VEL, 0).copy_from(&v);
        m.fixed_view_mut::<3, DIM>(ATT, 0).copy_from(&th);
    }

    /// `M <- M F^T` as the nalgebra block expression that
    /// [`Jacobian::apply_right_transposed`] reproduces bit for bit (the reference of the tests).
    fn apply_right_transposed_reference(&self, m: &mut Covariance) {
        let col = |i: usize| m.fixed_view::<DIM, 3>(0, i);
        let p = col(POS)
            + col(VEL) * self.dt
            + col(ATT) * self.p_theta.transpose()
            + col(BA) * self.p_ba.transpose();
        let v = col(VEL) + col(ATT) * self.v_theta.transpose() + col(BA) * self.v_ba.transpose();
        let th = col(ATT) * self.theta_theta.transpose() + col(BG) * self.theta_bg.transpose();
        m.fixed_view_mut::<DIM, 3>(0, POS).copy_from(&p);
        m.fixed_view_mut::<DIM, 3>(0, VEL).copy_from(&v);
        m.fixed_view_mut::<DIM, 3>(0, ATT).copy_from(&th);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `J` and `H` by a fine midpoint quadrature of their defining integrals.
    fn quadrature(phi: &Vector3<f64>) -> (Matrix3<f64>, Matrix3<f64>) {
        let n = 20_000;
        let mut j = Matrix3::zeros();
        let mut h = Matrix3::zeros();
        for k in 0..n {
            let s = (k as f64 + 0.5) / n as f64;
            let e = UnitQuaternion::from_scaled_axis(phi * s)
                .to_rotation_matrix()
                .into_inner();
            j += e / n as f64;
            h += e * (1.0 - s) / n as f64;
        }
        (j, h)
    }

    #[test]
    fn the_rotation_integrals_match_their_definitions() {
        for phi in [
            Vector3::new(0.3, -0.2, 0.9),
            Vector3::new(1e-3, 2e-3, -1e-3),
            Vector3::new(0.011, 0.0, 0.0),
            Vector3::new(0.0, 0.025, 0.0),
        ] {
            let (exp, j, h) = rotation_integrals(&phi);
            let exact = UnitQuaternion::from_scaled_axis(phi)
                .to_rotation_matrix()
                .into_inner();
            assert!((exp - exact).norm() < 1e-14, "{phi}");
            let (jq, hq) = quadrature(&phi);
            assert!((j - jq).norm() < 1e-9, "{phi}: {}", (j - jq).norm());
            assert!((h - hq).norm() < 1e-9, "{phi}: {}", (h - hq).norm());
        }
    }

    #[test]
    fn the_block_product_equals_the_dense_one() {
        let mut m = Covariance::zeros();
        for i in 0..DIM {
            for k in 0..DIM {
                m[(i, k)] = ((i * 7 + k * 3) % 11) as f64 - 5.0;
            }
        }
        let b = |s: f64| Matrix3::new(s, 0.1, -0.2, 0.3, s, 0.5, -0.6, 0.7, s);
        let jac = Jacobian {
            dt: 0.01,
            p_theta: b(1.0),
            p_ba: b(2.0),
            v_theta: b(3.0),
            v_ba: b(4.0),
            theta_theta: b(5.0),
            theta_bg: b(6.0),
        };
        let mut left = m;
        jac.apply_left(&mut left, 0..DIM);
        assert!((left - jac.dense() * m).norm() < 1e-12);
        let mut right = m;
        jac.apply_right_transposed::<0, DIM>(&mut right);
        assert!((right - m * jac.dense().transpose()).norm() < 1e-12);
    }

    /// Pseudo-random values over many magnitudes and both signs (a fixed LCG).
    fn values(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let unit = (s >> 11) as f64 / (1u64 << 53) as f64;
            let exponent = ((s >> 3) % 24) as i32 - 16;
            (unit - 0.5) * 2f64.powi(exponent)
        }
    }

    /// The column-wise products give the very bits of the nalgebra block expressions they
    /// replace (the onboard scene's outputs depend on it), for Jacobians of real steps and
    /// covariances that are not symmetric.
    #[test]
    fn the_block_products_are_bit_identical_to_the_nalgebra_expressions() {
        let mut next = values(7);
        for trial in 0..50 {
            let nominal = Nominal {
                position: Vector3::new(next(), next(), next()),
                velocity: Vector3::new(next(), next(), next()) * 1e3,
                attitude: UnitQuaternion::from_euler_angles(next(), next(), next()),
                gyro_bias: Vector3::new(next(), next(), next()),
                accel_bias: Vector3::new(next(), next(), next()),
                baro_bias: next(),
            };
            let input = ImuInput {
                gyro: Vector3::new(next(), next(), next()) * 1e4,
                accel: Vector3::new(next(), next(), 9.81 + next()),
            };
            let dt = [1e-3, 2.5e-4, 0.01, 1.0][trial % 4];
            let jac = step(&nominal, &input, dt, 9.81).1;
            let mut m = Covariance::zeros();
            m.iter_mut().for_each(|x| *x = next());
            m[(3, 5)] = -0.0;
            let (mut left, mut reference) = (m, m);
            jac.apply_left(&mut left, 0..DIM);
            jac.apply_left_reference(&mut reference);
            let bits = |a: &Covariance| a.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&left), bits(&reference), "left, trial {trial}");
            let (mut right, mut reference) = (m, m);
            jac.apply_right_transposed::<0, DIM>(&mut right);
            jac.apply_right_transposed_reference(&mut reference);
            assert_eq!(bits(&right), bits(&reference), "right, trial {trial}");
        }
    }

    /// The propagation as it was written before its shorter paths: the nalgebra block
    /// expressions and the whole matrix symmetrised.
    fn propagate_reference(
        s: &mut FilterState,
        input: &ImuInput,
        dt: f64,
        noise: &ImuNoise,
        gravity: f64,
    ) {
        let (nominal, blocks) = step(&s.nominal, input, dt, gravity);
        s.nominal = nominal;
        let p = &mut s.covariance;
        blocks.apply_left_reference(p);
        blocks.apply_right_transposed_reference(p);
        let q = [
            (VEL, noise.accel_noise_density.powi(2) * dt),
            (ATT, noise.gyro_noise_density.powi(2) * dt),
            (BG, noise.gyro_bias_walk.powi(2) * dt),
            (BA, noise.accel_bias_walk.powi(2) * dt),
        ];
        for (first, var) in q {
            for k in first..first + 3 {
                p[(k, k)] += var;
            }
        }
        if s.baro_bias_walk > 0.0 {
            p[(BH, BH)] += s.baro_bias_walk.powi(2) * dt;
        }
        for i in 0..DIM {
            for k in i + 1..DIM {
                let m = 0.5 * (p[(i, k)] + p[(k, i)]);
                p[(i, k)] = m;
                p[(k, i)] = m;
            }
        }
        s.time += dt;
    }

    /// The whole propagation (the shorter path where the bias rows mirror their columns, the
    /// general one where they do not) gives the bits of the reference, over a run of IMU
    /// steps with a pose update every eight (whose attitude reset leaves the attitude block
    /// not quite symmetric, as in the filter), from a covariance with mirrored and one with
    /// unmirrored bias rows.
    #[test]
    fn the_propagation_is_bit_identical_to_the_reference() {
        let mut next = values(11);
        let noise = ImuNoise::default();
        for mirrored in [true, false] {
            let nominal = Nominal {
                position: Vector3::new(1.0, 2.0, 3.0),
                velocity: Vector3::new(0.5, -0.3, 0.2),
                attitude: UnitQuaternion::from_euler_angles(0.2, -0.1, 0.7),
                gyro_bias: Vector3::new(0.01, -0.02, 0.03),
                accel_bias: Vector3::new(0.1, 0.05, -0.2),
                baro_bias: 0.3,
            };
            let mut a = Covariance::zeros();
            a.iter_mut().for_each(|x| *x = next() * 1e-2);
            let mut p = a * a.transpose() + Covariance::identity() * 1e-3;
            if !mirrored {
                p[(BG, POS)] += 1e-9;
            }
            let mut s = FilterState::new(0.0, nominal, p);
            s.baro_bias_walk = 0.01;
            assert_eq!(biases_mirrored(&s.covariance), mirrored);
            let mut reference = s;
            // Steps that start from a mirrored covariance whose attitude block is not
            // symmetric (after an update): the case the shorter path must get right.
            let mut after_update = 0;
            for k in 0..64 {
                let p = &s.covariance;
                if biases_mirrored(p) && (0..3).any(|i| p[(ATT, ATT + i)] != p[(ATT + i, ATT)]) {
                    after_update += 1;
                }
                let input = ImuInput {
                    gyro: Vector3::new(next(), next(), next()),
                    accel: Vector3::new(next(), next(), 9.81 + next()),
                };
                s.propagate(&input, 1e-3, &noise, 9.81);
                propagate_reference(&mut reference, &input, 1e-3, &noise, 9.81);
                let bits = |f: &FilterState| f.covariance.map(|x| x.to_bits());
                assert_eq!(bits(&s), bits(&reference), "mirrored {mirrored}, step {k}");
                assert_eq!(s, reference);
                if k % 8 == 7 {
                    let z = s.nominal.position + Vector3::new(1e-3, -2e-3, 5e-4);
                    let q = s.nominal.attitude
                        * UnitQuaternion::from_scaled_axis(Vector3::new(2e-3, -1e-3, 3e-3));
                    let std = Vector3::repeat(1e-3);
                    crate::pose_update::fuse_pose(&mut s, &z, &std, &q, &std).unwrap();
                    crate::pose_update::fuse_pose(&mut reference, &z, &std, &q, &std).unwrap();
                }
            }
            assert!(after_update > 0);
        }
    }

    /// The covariance Jacobian against finite differences of the nominal map.
    #[test]
    fn the_jacobian_matches_finite_differences() {
        let nominal = Nominal {
            position: Vector3::new(1.0, 2.0, 3.0),
            velocity: Vector3::new(0.5, -0.3, 0.2),
            attitude: UnitQuaternion::from_euler_angles(0.2, -0.1, 0.7),
            gyro_bias: Vector3::new(0.01, -0.02, 0.03),
            accel_bias: Vector3::new(0.1, 0.05, -0.2),
            baro_bias: 0.3,
        };
        let input = ImuInput {
            gyro: Vector3::new(0.8, -1.1, 0.4),
            accel: Vector3::new(1.0, -0.5, 9.0),
        };
        let dt = 0.05;
        let advance = |n: Nominal| step(&n, &input, dt, 9.81).0;
        // The error between a perturbed and the reference nominal state, as a 16-vector.
        let error = |a: &Nominal, b: &Nominal| {
            let mut e = SMatrix::<f64, DIM, 1>::zeros();
            e.fixed_rows_mut::<3>(POS)
                .copy_from(&(a.position - b.position));
            e.fixed_rows_mut::<3>(VEL)
                .copy_from(&(a.velocity - b.velocity));
            e.fixed_rows_mut::<3>(ATT)
                .copy_from(&(b.attitude.inverse() * a.attitude).scaled_axis());
            e.fixed_rows_mut::<3>(BG)
                .copy_from(&(a.gyro_bias - b.gyro_bias));
            e.fixed_rows_mut::<3>(BA)
                .copy_from(&(a.accel_bias - b.accel_bias));
            e[BH] = a.baro_bias - b.baro_bias;
            e
        };
        let perturb = |n: &Nominal, k: usize, eps: f64| {
            let mut m = *n;
            let mut d = Vector3::zeros();
            d[k % 3] = eps;
            match k / 3 {
                0 => m.position += d,
                1 => m.velocity += d,
                2 => m.attitude *= UnitQuaternion::from_scaled_axis(d),
                3 => m.gyro_bias += d,
                4 => m.accel_bias += d,
                _ => m.baro_bias += eps,
            }
            m
        };
        let reference = advance(nominal);
        let mut numeric = Covariance::zeros();
        let eps = 1e-6;
        for k in 0..DIM {
            let plus = error(&advance(perturb(&nominal, k, eps)), &reference);
            let minus = error(&advance(perturb(&nominal, k, -eps)), &reference);
            numeric.set_column(k, &((plus - minus) / (2.0 * eps)));
        }
        let analytic = step(&nominal, &input, dt, 9.81).1.dense();
        let f = input.accel - nominal.accel_bias;
        // The model leaves out the gyro bias's effect on the velocity and position through
        // J and H (second and third order in dt); every other block is exact.
        let diff = analytic - numeric;
        let mut others = diff;
        others.fixed_view_mut::<3, 3>(VEL, BG).fill(0.0);
        others.fixed_view_mut::<3, 3>(POS, BG).fill(0.0);
        assert!(others.norm() < 1e-7, "{others:.2e}");
        let left_out = diff.fixed_view::<3, 3>(VEL, BG).norm();
        assert!(left_out < dt * dt * f.norm(), "{left_out:.2e}");
    }
}
