//! Factorisation of the 8x8 mass matrix for forward dynamics, fixed size and on the stack.
//!
//! In the paper's coordinates the leading 3x3 block of `M` (world-frame position) is `m I`
//! (the total mass), so `M = [[m I, B], [B^T, D]]` is factorised through the Schur complement
//! of that block: `S = D - B^T B / m` (5x5, positive definite when `M` is) by Cholesky, and
//! `M x = b` is solved as `x2 = S^-1 (b2 - B^T b1 / m)`, `x1 = (b1 - B x2) / m`. About 130
//! multiply-adds and five square roots: the RK4 plant solves with `M` four times per step, and a
//! general-purpose 8x8 decomposition spent more on loop bookkeeping than on arithmetic.

use crate::math::{Matrix8, Vector8};

/// Size of the Schur complement.
const N: usize = 5;

/// `M = [[m I, B], [B^T, D]]` factorised as `m`, `B` and the Cholesky factor of
/// `S = D - B^T B / m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassCholesky {
    /// `1 / m`.
    inv_mass: f64,
    /// `B` (rows: the three position coordinates).
    b: [[f64; N]; 3],
    /// Lower-triangular factor of `S`, row-major (`l[i][j]`, `j <= i`).
    l: [[f64; N]; N],
    /// `1 / l[i][i]`.
    inv_diag: [f64; N],
}

impl MassCholesky {
    /// A placeholder to overwrite (all zeros: not a factorisation of anything).
    pub(crate) fn unset() -> Self {
        Self {
            inv_mass: 0.0,
            b: [[0.0; N]; 3],
            l: [[0.0; N]; N],
            inv_diag: [0.0; N],
        }
    }

    /// Factorises the symmetric matrix `m` whose leading 3x3 block is a multiple of the identity
    /// (only the lower triangle of the rest is read). `None` if `m` is not positive definite.
    pub fn new(m: &Matrix8) -> Option<Self> {
        let mut c = Self::unset();
        c.factorise(m).then_some(c)
    }

    /// [`Self::new`] in place (the RK4 plant's own storage: no copy per stage); false, and
    /// `self` left partly written, if `m` is not positive definite.
    pub(crate) fn factorise(&mut self, m: &Matrix8) -> bool {
        debug_assert!(
            (0..3).all(|i| (0..3).all(|j| m[(i, j)] == if i == j { m[(0, 0)] } else { 0.0 })),
            "the leading 3x3 block of the mass matrix must be m I"
        );
        let mass = m[(0, 0)];
        if !(mass > 0.0 && mass.is_finite()) {
            return false;
        }
        let inv_mass = 1.0 / mass;
        self.inv_mass = inv_mass;
        // Column-major storage of a symmetric matrix: `a[i][j] = m[(j, i)] = m[(i, j)]`.
        let a: &[[f64; 8]; 8] = &m.data.0;
        let b = &mut self.b;
        for r in 0..3 {
            for c in 0..N {
                b[r][c] = a[3 + c][r];
            }
        }
        // S = D - B^T B / m (lower triangle).
        let mut s = [[0.0; N]; N];
        for i in 0..N {
            for j in 0..=i {
                let btb = b[0][i] * b[0][j] + b[1][i] * b[1][j] + b[2][i] * b[2][j];
                s[i][j] = a[3 + i][3 + j] - btb * inv_mass;
            }
        }
        let (l, inv_diag) = (&mut self.l, &mut self.inv_diag);
        for j in 0..N {
            let mut d = s[j][j];
            for k in 0..j {
                d -= l[j][k] * l[j][k];
            }
            if !(d > 0.0 && d.is_finite()) {
                return false;
            }
            let ljj = d.sqrt();
            let inv = 1.0 / ljj;
            l[j][j] = ljj;
            inv_diag[j] = inv;
            for i in j + 1..N {
                let mut x = s[i][j];
                for k in 0..j {
                    x -= l[i][k] * l[j][k];
                }
                l[i][j] = x * inv;
            }
        }
        true
    }

    /// Solves `M x = b`.
    pub fn solve(&self, rhs: &Vector8) -> Vector8 {
        let (b, l) = (&self.b, &self.l);
        let b1 = [
            rhs[0] * self.inv_mass,
            rhs[1] * self.inv_mass,
            rhs[2] * self.inv_mass,
        ];
        // L y = b2 - B^T b1 / m
        let mut y = [0.0; N];
        for i in 0..N {
            let mut t = rhs[3 + i] - (b[0][i] * b1[0] + b[1][i] * b1[1] + b[2][i] * b1[2]);
            for k in 0..i {
                t -= l[i][k] * y[k];
            }
            y[i] = t * self.inv_diag[i];
        }
        // L^T x2 = y
        let mut x2 = [0.0; N];
        for i in (0..N).rev() {
            let mut t = y[i];
            for k in i + 1..N {
                t -= l[k][i] * x2[k];
            }
            x2[i] = t * self.inv_diag[i];
        }
        // x1 = (b1 - B x2) / m
        let mut x = Vector8::zeros();
        for r in 0..3 {
            let mut t = 0.0;
            for c in 0..N {
                t += b[r][c] * x2[c];
            }
            x[r] = b1[r] - t * self.inv_mass;
        }
        for c in 0..N {
            x[3 + c] = x2[c];
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A symmetric positive definite matrix with the mass matrix's `m I` block.
    fn spd() -> Matrix8 {
        let a = Matrix8::from_fn(|i, j| ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.4);
        let mut m = a * a.transpose() + Matrix8::identity() * 0.5;
        m.fixed_view_mut::<3, 3>(0, 0).fill(0.0);
        m.fixed_view_mut::<3, 3>(0, 0).fill_diagonal(40.0);
        m
    }

    #[test]
    fn solve_inverts_the_matrix() {
        let m = spd();
        let b = Vector8::from_fn(|i, _| i as f64 - 3.5);
        let x = MassCholesky::new(&m).unwrap().solve(&b);
        assert!((m * x - b).norm() < 1e-12 * b.norm());
        let reference = m.cholesky().unwrap().solve(&b);
        assert!((x - reference).norm() < 1e-12 * reference.norm());
    }

    #[test]
    fn indefinite_matrices_are_refused() {
        let mut m = spd();
        m[(5, 5)] = -10.0;
        assert!(MassCholesky::new(&m).is_none());
        m[(5, 5)] = f64::NAN;
        assert!(MassCholesky::new(&m).is_none());
        let mut m = spd();
        m.fixed_view_mut::<3, 3>(0, 0).fill_diagonal(-1.0);
        assert!(MassCholesky::new(&m).is_none());
    }
}
