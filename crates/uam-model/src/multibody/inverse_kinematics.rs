//! Numerical inverse kinematics of a frame's pose on any robot: damped least squares
//! (Levenberg-Marquardt) on the frame Jacobian, joint limits enforced by projection, several
//! starting points, the solution nearest a given posture preferred.
//!
//! The unknowns are the coordinates that are not held ([`IkOptions::held`]: an under-actuated
//! multirotor hovers level, so its roll and pitch are held at the posture's values, as in the
//! paper's closed form, whose `theta = phi = 0`). The error of a configuration is the frame's
//! pose error in world axes, `e = [p* - p, log(R* R^T)]` (m, rad), and one iteration solves
//! `(J_f^T J_f + lambda I) dq = J_f^T e` over the free columns `J_f` of the frame Jacobian
//! ([`super::frame_jacobian`], world-aligned), accepts the step when it lowers `|e|` (then
//! `lambda / 3`) and otherwise raises `lambda` five-fold (the classic Levenberg-Marquardt
//! schedule); a step that leaves a joint's URDF limits is projected back onto them. The
//! coordinates are uam's (Euler angles for the base), so a converged solution reproduces the
//! pose through [`super::frame_placement`] exactly as the forward kinematics computes it.
//!
//! On the paper's robot with roll and pitch held, this finds the closed form's solutions
//! ([`crate::inverse_kinematics`], the test oracle); on a redundant robot (more free
//! coordinates than the six of a pose) the damped step keeps the solution near its start.

use nalgebra::{DMatrix, DVector, Vector3};

use super::data::Data;
use super::forward_kinematics::{forward_kinematics, frame_placement};
use super::jacobian::frame_jacobian;
use super::model::Model;
use crate::math::Transform;

/// How the solver runs.
#[derive(Debug, Clone, PartialEq)]
pub struct IkOptions {
    /// Coordinates held at the posture's values (indices into the coordinates).
    pub held: Vec<usize>,
    /// Iterations per start.
    pub max_iterations: usize,
    /// Converged when `|e|` (position m and rotation rad together) is below this.
    pub tolerance: f64,
    /// The damping `lambda` a start begins with.
    pub damping: f64,
    /// Starts besides the posture itself (spread deterministically over the joint limits).
    pub extra_starts: usize,
}

impl Default for IkOptions {
    /// Nothing held, 200 iterations, 1e-10, `lambda = 1e-3`, 16 extra starts.
    fn default() -> Self {
        Self {
            held: Vec::new(),
            max_iterations: 200,
            tolerance: 1e-10,
            damping: 1e-3,
            extra_starts: 16,
        }
    }
}

/// One solution found.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// The configuration (every coordinate).
    pub q: Vec<f64>,
    /// Its remaining pose error `|e|`.
    pub error: f64,
    /// Whether `error` is below the tolerance.
    pub converged: bool,
    /// The distance to the posture over the free coordinates (Euclidean, m and rad mixed).
    pub distance: f64,
}

/// The pose error `[p* - p, log(R* R^T)]` of frame `frame` at `q` (world axes).
fn pose_error(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
    target: &Transform,
) -> DVector<f64> {
    forward_kinematics(model, data, q);
    let t = frame_placement(model, data, frame);
    let dp: Vector3<f64> = target.p - t.p;
    let w = crate::math::rotation_log(&(target.r * t.r.transpose()));
    DVector::from_iterator(6, dp.iter().chain(w.iter()).copied())
}

/// Projects the free coordinates of `q` onto their joints' URDF limits.
fn clamp(model: &Model, q: &mut [f64]) {
    for (v, l) in q.iter_mut().zip(model.limits()) {
        if let Some(l) = l {
            *v = v.clamp(l.lower, l.upper);
        }
    }
}

/// One Levenberg-Marquardt descent from `start` (angles not wrapped).
fn descend(
    model: &Model,
    data: &mut Data,
    frame: usize,
    target: &Transform,
    start: &[f64],
    free: &[usize],
    options: &IkOptions,
) -> (Vec<f64>, f64) {
    let mut q = start.to_vec();
    clamp(model, &mut q);
    let mut e = pose_error(model, data, &q, frame, target);
    let mut lambda = options.damping;
    let m = free.len();
    for _ in 0..options.max_iterations {
        if e.norm() < options.tolerance {
            break;
        }
        let j = frame_jacobian(model, data, &q, frame);
        let jf = DMatrix::from_fn(6, m, |r, c| j[(r, free[c])]);
        let jt = jf.transpose();
        let mut a = &jt * &jf;
        for k in 0..m {
            a[(k, k)] += lambda;
        }
        let g = &jt * &e;
        let Some(dq) = a.cholesky().map(|c| c.solve(&g)) else {
            lambda *= 5.0;
            continue;
        };
        let mut trial = q.clone();
        for (k, &i) in free.iter().enumerate() {
            trial[i] += dq[k];
        }
        clamp(model, &mut trial);
        let e_trial = pose_error(model, data, &trial, frame, target);
        if e_trial.norm() < e.norm() {
            q = trial;
            e = e_trial;
            lambda = (lambda / 3.0).max(1e-12);
        } else {
            lambda *= 5.0;
            if lambda > 1e9 {
                break;
            }
        }
    }
    (q, e.norm())
}

/// One Levenberg-Marquardt descent for frame `frame` to the world pose `target` from `start`
/// (every coordinate; those of [`IkOptions::held`] keep its values, the rest within their
/// URDF limits): the configuration reached and its remaining pose error `|e|`. Unlike
/// [`inverse_kinematics`] it tries no other start and wraps no angle, so a trajectory
/// generator warm-started from its last sample's solution gets the nearby, continuous one
/// (yaw and continuous joints are not brought back into `(-pi, pi]`).
pub fn refine(
    model: &Model,
    data: &mut Data,
    frame: usize,
    target: &Transform,
    start: &[f64],
    options: &IkOptions,
) -> (Vec<f64>, f64) {
    assert_eq!(start.len(), model.nv(), "start: one value per coordinate");
    let free: Vec<usize> = (0..model.nv())
        .filter(|i| !options.held.contains(i))
        .collect();
    descend(model, data, frame, target, start, &free, options)
}

/// Brings the base yaw and every joint without limits (continuous) into `(-pi, pi]`, so that
/// starts reaching the same configuration a turn apart give one solution.
fn wrap_angles(model: &Model, q: &mut [f64]) {
    use std::f64::consts::{PI, TAU};
    for (i, v) in q.iter_mut().enumerate() {
        // Only continuous joints lack limits (a prismatic joint has them in a URDF).
        if i == 3 || (i >= 6 && model.limits()[i].is_none()) {
            *v = PI - (PI - *v).rem_euclid(TAU);
        }
    }
}

/// A deterministic spread of starts: the posture's free joints moved to the points of a
/// Halton sequence over their limits (or over `[-pi, pi]` without limits); the base keeps the
/// posture's values.
fn start(model: &Model, posture: &[f64], free: &[usize], k: usize) -> Vec<f64> {
    const PRIMES: [u64; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];
    let halton = |mut i: u64, b: u64| {
        let (mut f, mut r) = (1.0, 0.0);
        while i > 0 {
            f /= b as f64;
            r += f * (i % b) as f64;
            i /= b;
        }
        r
    };
    let mut q = posture.to_vec();
    for (n, &i) in free.iter().filter(|&&i| i >= 6).enumerate() {
        let u = halton(k as u64 + 1, PRIMES[n % PRIMES.len()]);
        let (lo, hi) = match model.limits()[i] {
            Some(l) => (l.lower, l.upper),
            None => (-std::f64::consts::PI, std::f64::consts::PI),
        };
        q[i] = lo + u * (hi - lo);
    }
    q
}

/// Every distinct converged solution for frame `frame` at the world pose `target`, from the
/// `posture` (every coordinate; the held ones keep its values) and
/// [`IkOptions::extra_starts`] more starts, nearest the posture first (solutions within 1e-6
/// of one already listed dropped): the first is the answer. Where no start converged, the one
/// attempt with the smallest error, `converged` false (an unreachable pose).
pub fn inverse_kinematics(
    model: &Model,
    data: &mut Data,
    frame: usize,
    target: &Transform,
    posture: &[f64],
    options: &IkOptions,
) -> Vec<IkSolution> {
    assert_eq!(
        posture.len(),
        model.nv(),
        "posture: one value per coordinate"
    );
    let free: Vec<usize> = (0..model.nv())
        .filter(|i| !options.held.contains(i))
        .collect();
    let mut found: Vec<IkSolution> = Vec::new();
    for k in 0..=options.extra_starts {
        let s = if k == 0 {
            posture.to_vec()
        } else {
            start(model, posture, &free, k)
        };
        let (mut q, error) = descend(model, data, frame, target, &s, &free, options);
        wrap_angles(model, &mut q);
        let distance = free
            .iter()
            .map(|&i| (q[i] - posture[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        let same = |o: &IkSolution| {
            o.q.iter()
                .zip(&q)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
                < 1e-6
        };
        if found.iter().any(same) {
            continue;
        }
        found.push(IkSolution {
            q,
            error,
            converged: error < options.tolerance,
            distance,
        });
    }
    if found.iter().any(|s| s.converged) {
        found.retain(|s| s.converged);
        found.sort_by(|a, b| a.distance.total_cmp(&b.distance));
    } else {
        // None converged: the best attempt alone, for its error.
        found.sort_by(|a, b| a.error.total_cmp(&b.error));
        found.truncate(1);
    }
    found
}
