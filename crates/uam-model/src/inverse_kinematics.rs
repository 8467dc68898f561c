//! Inverse kinematics (paper Eq. 7-14) at the reset attitude `phi = theta = 0`.
//!
//! Orientation first: `R_e = Rz(psi) Rx(theta1) Rz(theta2 - pi/2)` (a ZXZ decomposition, so
//! every proper rotation is reachable), then the base position from Eq. 12-14. Case 1 has two
//! branches (the sign of `sin(theta1)`); cases 2 and 3 (`r33 = +1 / -1`) have a one-parameter
//! family of which the paper's `psi = 0` member is returned. Solutions are flagged against the
//! URDF's joint limits, never dropped; an angle outside `(-pi, pi]` is used where only its
//! `2 pi`-shifted copy lies within a joint's limits.

use std::f64::consts::{PI, TAU};

use nalgebra::{Matrix3, Vector3};

use crate::error::ModelError;
use crate::math::Vector8;
use crate::robot::{JointLimit, RobotModel};

/// Below this `sqrt(r13^2 + r23^2)` the pose is treated as case 2 or 3.
pub const SINGULAR_TOLERANCE: f64 = 1e-10;

/// Which of the paper's cases the orientation falls in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IkCase {
    /// Case 1: `r13`, `r23` not both zero; two solutions.
    General = 1,
    /// Case 2: `r33 = 1` (`theta1 = 0`), `psi` set to 0.
    ThetaOneZero = 2,
    /// Case 3: `r33 = -1` (`theta1 = pi`), `psi` set to 0.
    ThetaOnePi = 3,
}

/// One analytic solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution {
    /// `q = [x, y, z, psi, 0, 0, theta1, theta2]`.
    pub q: Vector8,
    /// Whether theta1 and theta2 lie within the URDF joint limits.
    pub within_limits: bool,
}

/// All analytic solutions of one pose (no allocation: at most two).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolutions {
    /// The case.
    pub case: IkCase,
    solutions: [IkSolution; 2],
    count: usize,
}

impl IkSolutions {
    /// The solutions, branch `sin(theta1) >= 0` first in case 1.
    pub fn as_slice(&self) -> &[IkSolution] {
        &self.solutions[..self.count]
    }
}

/// Maps `angle` into the joint's limits by a multiple of 2 pi where possible.
fn fit_to_limits(angle: f64, limit: &JointLimit) -> (f64, bool) {
    for candidate in [angle, angle + TAU, angle - TAU] {
        if limit.contains(candidate, 1e-12) {
            return (candidate, true);
        }
    }
    (angle, false)
}

fn check_rotation(r: &Matrix3<f64>) -> Result<(), ModelError> {
    let orthogonality_error = (r.transpose() * r - Matrix3::identity()).norm();
    let det = r.determinant();
    if orthogonality_error > 1e-6 || (det - 1.0).abs() > 1e-6 {
        return Err(ModelError::NotOrthonormal {
            orthogonality_error,
            det,
        });
    }
    Ok(())
}

/// Solves Eq. 7-14 for the end-effector pose `(position, rotation)` in the world frame.
pub fn inverse_kinematics(
    model: &RobotModel,
    position: &Vector3<f64>,
    rotation: &Matrix3<f64>,
) -> Result<IkSolutions, ModelError> {
    if position
        .iter()
        .chain(rotation.iter())
        .any(|x| !x.is_finite())
    {
        return Err(ModelError::NonFinite {
            what: "end-effector pose".into(),
        });
    }
    check_rotation(rotation)?;
    let r = rotation;
    let (r13, r23, r33) = (r[(0, 2)], r[(1, 2)], r[(2, 2)]);
    let mut angles = [(0.0, 0.0, 0.0); 2]; // (psi, theta1, theta2)
    let (case, count) = if r13.hypot(r23) > SINGULAR_TOLERANCE {
        let s = (1.0 - r33 * r33).max(0.0).sqrt();
        for (k, sign) in [1.0, -1.0].into_iter().enumerate() {
            let theta1 = (sign * s).atan2(r33); // Eq. 7
            let psi = (sign * r13).atan2(-sign * r23); // Eq. 8
            let theta2 = (sign * r[(2, 1)]).atan2(-sign * r[(2, 0)]); // Eq. 9
            angles[k] = (psi, theta1, theta2);
        }
        (IkCase::General, 2)
    } else if r33 > 0.0 {
        angles[0] = (0.0, 0.0, r[(0, 0)].atan2(r[(0, 1)])); // Eq. 10 with psi = 0
        (IkCase::ThetaOneZero, 1)
    } else {
        angles[0] = (0.0, PI, r[(0, 0)].atan2(r[(0, 1)])); // Eq. 11 with psi = 0
        (IkCase::ThetaOnePi, 1)
    };

    let l = &model.lengths;
    let [lim1, lim2] = model.arm_limits();
    let mut solutions = [IkSolution {
        q: Vector8::zeros(),
        within_limits: false,
    }; 2];
    for k in 0..count {
        let (psi, t1, t2) = angles[k];
        let (t1, ok1) = fit_to_limits(t1, &lim1);
        let (t2, ok2) = fit_to_limits(t2, &lim2);
        let (sp, cp) = psi.sin_cos();
        let (s1, c1) = t1.sin_cos();
        let (s2, c2) = t2.sin_cos();
        let x = position.x - (l.l1 * c1 * sp + l.l2 * cp * s2 + l.l2 * c1 * c2 * sp); // Eq. 12
        let y = position.y - (-l.l1 * cp * c1 + l.l2 * sp * s2 - l.l2 * cp * c1 * c2); // Eq. 13
        let z = position.z - (-l.l0 - l.l1 * s1 - l.l2 * c2 * s1); // Eq. 14
        solutions[k] = IkSolution {
            q: Vector8::from_column_slice(&[x, y, z, psi, 0.0, 0.0, t1, t2]),
            within_limits: ok1 && ok2,
        };
    }
    Ok(IkSolutions {
        case,
        solutions,
        count,
    })
}
