//! The [`Data`] workspace: everything an evaluation writes, sized once from its model.

use nalgebra::{DMatrix, DVector};

use super::model::Model;
use super::spatial::{Force, Inertia, Motion};
use crate::math::Transform;

/// The preallocated workspace of one [`Model`]: the algorithms write their results here and
/// return references into it, so an evaluation allocates nothing. Its numbers mean nothing
/// before an algorithm has written them. One `Data` per thread.
#[derive(Debug, Clone, PartialEq)]
pub struct Data {
    /// Each body's frame in its parent body's frame.
    pub(crate) in_parent: Vec<Transform>,
    /// Each body's frame in the world.
    pub(crate) placements: Vec<Transform>,
    /// Each body's twist, body frame.
    pub(crate) velocities: Vec<Motion>,
    /// Each body's twist, world frame at the world origin.
    pub(crate) world_velocities: Vec<Motion>,
    /// Each body's spatial acceleration, body frame (gravity included in the RNEA).
    pub(crate) accelerations: Vec<Motion>,
    /// Each body's force (RNEA), body frame.
    pub(crate) forces: Vec<Force>,
    /// Composite inertias (CRBA) of the real bodies' subtrees, world axes at the root's origin.
    pub(crate) composite: Vec<Inertia>,
    /// Each real body's own inertia, world axes at the root's origin (the CRBA's frame `B`).
    pub(crate) inertias: Vec<Inertia>,
    /// Each real body's twist, spatial acceleration (gravity's lift included) and force (its
    /// subtree's, after the backward sweep), in `B` ([`super::crba_and_nonlinear_effects`]).
    pub(crate) in_b: Vec<(Motion, Motion, Force)>,
    /// Joint columns `multiplier * X_0i S_i` per body: world axes at the root's origin (CRBA;
    /// from the fourth body on), at the world origin (the Coriolis matrix).
    pub(crate) columns: Vec<Motion>,
    pub(crate) mass_matrix: DMatrix<f64>,
    pub(crate) coriolis_matrix: DMatrix<f64>,
    pub(crate) cholesky: DMatrix<f64>,
    pub(crate) tau: DVector<f64>,
    pub(crate) nonlinear: DVector<f64>,
    pub(crate) gravity: DVector<f64>,
    pub(crate) ddq: DVector<f64>,
    /// `1 / U_ii` of the factorised mass matrix.
    pub(crate) inv_diagonal: DVector<f64>,
    pub(crate) jacobian: DMatrix<f64>,
    pub(crate) jacobian_dot: DMatrix<f64>,
}

impl Data {
    /// The workspace of `model`.
    pub fn new(model: &Model) -> Self {
        let (nb, nv) = (model.bodies.len(), model.nv());
        Self {
            in_parent: vec![Transform::identity(); nb],
            placements: vec![Transform::identity(); nb],
            velocities: vec![Motion::zero(); nb],
            world_velocities: vec![Motion::zero(); nb],
            accelerations: vec![Motion::zero(); nb],
            forces: vec![Force::zero(); nb],
            composite: vec![Inertia::zero(); nb],
            inertias: vec![Inertia::zero(); nb],
            in_b: vec![(Motion::zero(), Motion::zero(), Force::zero()); nb],
            columns: vec![Motion::zero(); nb],
            mass_matrix: DMatrix::zeros(nv, nv),
            coriolis_matrix: DMatrix::zeros(nv, nv),
            cholesky: DMatrix::zeros(nv, nv),
            tau: DVector::zeros(nv),
            nonlinear: DVector::zeros(nv),
            gravity: DVector::zeros(nv),
            ddq: DVector::zeros(nv),
            inv_diagonal: DVector::zeros(nv),
            jacobian: DMatrix::zeros(6, nv),
            jacobian_dot: DMatrix::zeros(6, nv),
        }
    }

    /// Body `i`'s frame in the world, as the last kinematic pass left it.
    pub fn placement(&self, i: usize) -> &Transform {
        &self.placements[i]
    }

    /// Body `i`'s twist (body frame), as the last velocity pass left it.
    pub fn velocity(&self, i: usize) -> &Motion {
        &self.velocities[i]
    }
}

impl Model {
    /// A workspace for this model ([`Data::new`]).
    pub fn data(&self) -> Data {
        Data::new(self)
    }

    /// Panics unless `v` has one entry per coordinate: a caller's bug, not an input error.
    pub(crate) fn check_len(&self, v: &[f64], what: &str) {
        assert_eq!(
            v.len(),
            self.nv(),
            "{what} has {} entries, the model {} coordinates",
            v.len(),
            self.nv()
        );
    }
}
