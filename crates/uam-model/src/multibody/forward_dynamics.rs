//! Forward dynamics: `q_ddot = M^-1 (tau - C q_dot - G)` by a Cholesky factorisation
//! `M = U^T U` of the CRBA's `M` (in the workspace, no allocation), the RNEA giving `C q_dot + G`.

use nalgebra::{DMatrix, DVector};

use super::crba::crba_and_nonlinear_effects;
use super::data::Data;
use super::error::MultibodyError;
use super::model::Model;

/// `q_ddot` (dim nv) at `(q, q_dot)` under generalized forces `tau` (dim nv; N, N m).
pub fn forward_dynamics<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'a DVector<f64>, MultibodyError> {
    model.check_len(tau, "tau");
    crba_and_nonlinear_effects(model, data, q, qd);
    data.cholesky
        .as_mut_slice()
        .copy_from_slice(data.mass_matrix.as_slice());
    if !factorise(&mut data.cholesky, &mut data.inv_diagonal) {
        return Err(MultibodyError::SingularMassMatrix);
    }
    for (i, x) in data.ddq.iter_mut().enumerate() {
        *x = tau[i] - data.nonlinear[i];
    }
    solve(&data.cholesky, &data.inv_diagonal, &mut data.ddq);
    Ok(&data.ddq)
}

/// [`forward_dynamics`] again at the state of the last call on `data`, under new generalized
/// forces `tau` (dim nv): the factorised `M` and `C q_dot + G` that call left are reused, so
/// only the two triangular solves run. The caller guarantees that the last [`forward_dynamics`]
/// on `data` succeeded at the state meant and that nothing has overwritten its `M` factor and
/// nonlinear effects since (kinematic passes and Jacobians do not).
pub(crate) fn forward_dynamics_again<'a>(data: &'a mut Data, tau: &[f64]) -> &'a DVector<f64> {
    for (i, x) in data.ddq.iter_mut().enumerate() {
        *x = tau[i] - data.nonlinear[i];
    }
    solve(&data.cholesky, &data.inv_diagonal, &mut data.ddq);
    &data.ddq
}

/// `a = U^T U` in place, `U` upper triangular in `a`'s upper triangle (the strictly lower one is
/// left as it was), column by column so every sum runs down contiguous columns; `inv` gets
/// `1 / U_ii`. False unless `a` (symmetric) is positive definite.
fn factorise(a: &mut DMatrix<f64>, inv: &mut DVector<f64>) -> bool {
    let n = a.nrows();
    let inv = inv.as_mut_slice();
    let s = a.as_mut_slice();
    for j in 0..n {
        let (done, rest) = s.split_at_mut(j * n);
        let col = &mut rest[..=j];
        for i in 0..j {
            let (head, tail) = col.split_at_mut(i);
            tail[0] = (tail[0] - dot(&done[i * n..i * n + i], head)) * inv[i];
        }
        let (head, tail) = col.split_at_mut(j);
        let d = tail[0] - dot(head, head);
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        tail[0] = d.sqrt();
        inv[j] = 1.0 / tail[0];
    }
    true
}

/// `a . b` (the same length), summed in order.
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut sum = 0.0;
    for (x, y) in a.iter().zip(b) {
        sum += x * y;
    }
    sum
}

/// `x = (U^T U)^-1 b` in place, `U` the upper triangle of `u`, `inv` its `1 / U_ii`.
fn solve(u: &DMatrix<f64>, inv: &DVector<f64>, x: &mut DVector<f64>) {
    let n = u.nrows();
    let (s, inv) = (u.as_slice(), inv.as_slice());
    let x = x.as_mut_slice();
    for i in 0..n {
        let (head, tail) = x.split_at_mut(i);
        tail[0] = (tail[0] - dot(&s[i * n..i * n + i], head)) * inv[i];
    }
    for i in (0..n).rev() {
        let (head, tail) = x.split_at_mut(i);
        tail[0] *= inv[i];
        let xi = tail[0];
        for (xk, uk) in head.iter_mut().zip(&s[i * n..i * n + i]) {
            *xk -= uk * xi;
        }
    }
}
