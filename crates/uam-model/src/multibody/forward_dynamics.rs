//! Forward dynamics: `q_ddot = M^-1 (tau - C q_dot - G)` by a Cholesky factorisation of the
//! CRBA's `M` (in the workspace, no allocation), the RNEA giving `C q_dot + G`.

use nalgebra::{DMatrix, DVector};

use super::crba::crba;
use super::data::Data;
use super::error::MultibodyError;
use super::model::Model;
use super::rnea::nonlinear_effects;

/// `q_ddot` (dim nv) at `(q, q_dot)` under generalized forces `tau` (dim nv; N, N m).
pub fn forward_dynamics<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'a DVector<f64>, MultibodyError> {
    model.check_len(tau, "tau");
    crba(model, data, q);
    nonlinear_effects(model, data, q, qd);
    data.cholesky.copy_from(&data.mass_matrix);
    if !factorise(&mut data.cholesky) {
        return Err(MultibodyError::SingularMassMatrix);
    }
    for (i, x) in data.ddq.iter_mut().enumerate() {
        *x = tau[i] - data.nonlinear[i];
    }
    solve(&data.cholesky, &mut data.ddq);
    Ok(&data.ddq)
}

/// `a = L L^T` in place (the lower triangle; the upper one is left as it was). False unless
/// `a` is positive definite.
fn factorise(a: &mut DMatrix<f64>) -> bool {
    let n = a.nrows();
    for j in 0..n {
        let d = a[(j, j)] - (0..j).map(|k| a[(j, k)] * a[(j, k)]).sum::<f64>();
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        a[(j, j)] = d;
        for i in j + 1..n {
            let s = a[(i, j)] - (0..j).map(|k| a[(i, k)] * a[(j, k)]).sum::<f64>();
            a[(i, j)] = s / d;
        }
    }
    true
}

/// `x = (L L^T)^-1 b` in place, `L` the lower triangle of `l`.
fn solve(l: &DMatrix<f64>, x: &mut DVector<f64>) {
    let n = l.nrows();
    for i in 0..n {
        let s: f64 = (0..i).map(|k| l[(i, k)] * x[k]).sum();
        x[i] = (x[i] - s) / l[(i, i)];
    }
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|k| l[(k, i)] * x[k]).sum();
        x[i] = (x[i] - s) / l[(i, i)];
    }
}
