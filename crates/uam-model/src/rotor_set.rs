//! Rotors of any number, position and axis (issue 29, item 3): the 6 x n effectiveness matrix
//! derived from each rotor's position, axis, spin and coefficients (PX4's `CA_ROTOR*`), its
//! rank, the wrench axes the set can produce, and the hover thrusts within the limits.
//!
//! Column `j` of the effectiveness matrix is the base wrench of one newton of rotor `j`'s
//! thrust, in the base frame about the base origin (rows force x, y, z, then torque x, y, z):
//!
//! ```text
//! E_j = [ a_j ; r_j x a_j - s_j gamma_j a_j ],   gamma_j = k_m,j / k_f,j  (m)
//! ```
//!
//! with `r_j` the hub, `a_j` the unit thrust axis and `s_j` the spin. The sign is uam's
//! (`crate::rotor`): `s_j = +1` spins counter-clockwise about `a_j`, and its drag torque on the
//! base is `-k_m Omega^2 a_j`. For the paper's four rotors on +z the rows force z, torque x, y,
//! z are exactly [`crate::rotor::RotorSet::wrench_matrix`] (crocoddyl's `Thruster` agrees:
//! its `CCW` is `s = +1`, `scripts/check_rotor_set_crocoddyl.py`).
//!
//! This is the generic rotor model beside the paper's four-rotor one ([`crate::rotor`]); the
//! controllers and the run loop's engines do not use it yet (the engine's world of any robot,
//! `uam_sim::aerial_world`, applies it for `uam validate-dynamics`).

use nalgebra::{DMatrix, DVector, Vector3, Vector6};

use crate::box_lsq::{BoxLsq, Problem, RANK_TOLERANCE};
use crate::multibody::{self, Model};
use crate::robot_data::{RobotDataError, RotorsData, check_rotor, check_thrust_range};

/// How far the hover thrusts' wrench may miss the hover wrench, relative to the weight: a
/// residual norm above `HOVER_RESIDUAL_TOLERANCE * W` (N, N m) is refused
/// ([`RotorSetError::CannotHover`]).
pub const HOVER_RESIDUAL_TOLERANCE: f64 = 1e-9;

/// The wrench axes in the rows' order, for messages and reports.
pub const WRENCH_AXES: [&str; 6] = [
    "force x", "force y", "force z", "torque x", "torque y", "torque z",
];

/// One rotor of a [`RotorSet`].
#[derive(Debug, Clone, PartialEq)]
pub struct RotorSpec {
    /// Name, for messages.
    pub name: String,
    /// Hub position in the base frame (m).
    pub position: Vector3<f64>,
    /// Thrust direction in the base frame (unit within
    /// [`crate::robot_data::AXIS_NORM_TOLERANCE`]; normalised by [`RotorSet::new`]).
    pub axis: Vector3<f64>,
    /// +1: spins counter-clockwise about `axis` (drag torque `-k_m Omega^2 axis`); -1 clockwise.
    pub spin: i32,
    /// Thrust coefficient K_F (N s^2 rad^-2).
    pub k_f: f64,
    /// Drag-torque coefficient K_M (N m s^2 rad^-2).
    pub k_m: f64,
    /// Lowest thrust (N, >= 0).
    pub thrust_min: f64,
    /// Highest thrust (N, > `thrust_min`).
    pub thrust_max: f64,
}

/// Why a rotor set is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RotorSetError {
    /// A rotor's values (coefficients, spin, position, axis, thrust range) or an empty list.
    #[error(transparent)]
    Rotor(#[from] RobotDataError),
    /// The effectiveness matrix has rank below 4: thrust, roll, pitch and yaw cannot be
    /// controlled independently.
    #[error(
        "the rotors' effectiveness matrix has rank {rank} < 4 (they cannot control thrust, roll, pitch and yaw independently)"
    )]
    RankBelowFour {
        /// The rank ([`RANK_TOLERANCE`]).
        rank: usize,
    },
    /// All axes are parallel (yaw comes from drag alone) and a pure yaw torque asks this rotor
    /// to speed up although its drag turns the base the other way: its spin is wrong.
    #[error(
        "rotor `{rotor}`: its spin contradicts the yaw it must give (a pure yaw torque needs it to speed up while its drag turns the base the other way)"
    )]
    YawAgainstSpin {
        /// The rotor's name.
        rotor: String,
    },
    /// The yaw the spins imply is overturned: changing every rotor's thrust by one newton in
    /// the sense its spin gives positive yaw (`-s_j`: clockwise rotors up, counter-clockwise
    /// ones down) turns the base the other way, `Y = sum_j -s_j E[5, j] <= 0` (the lever arms
    /// of tilted rotors, or axes pointing down, against the drag; a spin or a tilt's sign
    /// mirrored).
    #[error(
        "the rotors' yaw contradicts their spins: speeding up the clockwise rotors and slowing the counter-clockwise ones by 1 N each gives {yaw:.4} N m of yaw, not a positive one (check the spins and the tilt signs)"
    )]
    YawAgainstSpins {
        /// `Y` (N m).
        yaw: f64,
    },
    /// The weight lies outside the force along the base z that the thrust limits can give
    /// (every rotor at its lowest, every rotor at its highest).
    #[error(
        "the rotors cannot hover {weight:.4} N: within their thrust limits they give {min:.4} to {max:.4} N along the base z"
    )]
    WeightOutOfReach {
        /// The weight (N).
        weight: f64,
        /// The least force along the base z (N).
        min: f64,
        /// The largest force along the base z (N).
        max: f64,
    },
    /// The weight of [`RotorSet::hover`] is not a positive finite force, or the centre of
    /// mass not finite.
    #[error("hover weight must be a positive finite force (N) and the centre of mass finite")]
    HoverInput {
        /// The weight asked (N).
        weight: f64,
    },
    /// No thrusts within the limits balance the weight and its moment: the residual exceeds
    /// [`HOVER_RESIDUAL_TOLERANCE`] times the weight.
    #[error(
        "the rotors cannot hover {weight} N within their thrust limits (wrench residual {residual:.3e} above 1e-9 of the weight)"
    )]
    CannotHover {
        /// The weight (N).
        weight: f64,
        /// Norm of the wrench left over by the best thrusts (N, N m).
        residual: f64,
    },
}

/// Hover thrusts ([`RotorSet::hover`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Hover {
    /// Thrust per rotor (N), within its limits.
    pub thrusts: Vec<f64>,
    /// The wrench they give minus the hover wrench (N, N m, base frame).
    pub residual: Vector6<f64>,
}

/// Rotors with their derived effectiveness matrix, checked: rank 4 or more and, when every
/// axis is parallel, spins consistent with the yaw.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorSet {
    rotors: Vec<RotorSpec>,
    effectiveness: DMatrix<f64>,
    singular_values: Vec<f64>,
    rank: usize,
    controllable: [bool; 6],
}

impl RotorSet {
    /// Builds and checks a rotor set: each rotor by the robot data file's one check
    /// ([`check_rotor`], [`check_thrust_range`]), the axes normalised; then the rank (at least
    /// 4) and the yaw signs of a set whose axes are all parallel.
    pub fn new(mut rotors: Vec<RotorSpec>) -> Result<Self, RotorSetError> {
        if rotors.is_empty() {
            return Err(RobotDataError::NoRotors.into());
        }
        for r in &mut rotors {
            let axis = check_rotor(
                &r.name,
                r.position.into(),
                Some(r.axis.into()),
                r.k_f,
                r.k_m,
                r.spin,
            )?;
            check_thrust_range(r.thrust_min, r.thrust_max)?;
            r.axis = Vector3::from(axis);
        }
        let n = rotors.len();
        let mut e = DMatrix::zeros(6, n);
        for (j, r) in rotors.iter().enumerate() {
            let gamma = r.k_m / r.k_f;
            let torque = r.position.cross(&r.axis) - r.axis * (f64::from(r.spin) * gamma);
            for k in 0..3 {
                e[(k, j)] = r.axis[k];
                e[(3 + k, j)] = torque[k];
            }
        }
        let svd = e.clone().svd(true, false);
        let tol = RANK_TOLERANCE * e.norm();
        let rank = svd.singular_values.iter().filter(|&&s| s > tol).count();
        let mut singular_values: Vec<f64> = svd.singular_values.iter().copied().collect();
        singular_values.sort_by(|a, b| b.total_cmp(a));
        // Axis k is controllable when e_k lies in the column space: |e_k - U_r U_r^T e_k| ~ 0.
        let mut controllable = [false; 6];
        if let Some(u) = &svd.u {
            for (k, c) in controllable.iter_mut().enumerate() {
                let mut off = 0.0;
                for i in 0..6 {
                    let mut x = if i == k { 1.0 } else { 0.0 };
                    for (col, s) in svd.singular_values.iter().enumerate() {
                        if *s > tol {
                            x -= u[(i, col)] * u[(k, col)];
                        }
                    }
                    off += x * x;
                }
                *c = off.sqrt() <= 1e-9;
            }
        }
        if rank < 4 {
            return Err(RotorSetError::RankBelowFour { rank });
        }
        let yaw: f64 = rotors
            .iter()
            .enumerate()
            .map(|(j, r)| -f64::from(r.spin) * e[(5, j)])
            .sum();
        if yaw <= 0.0 {
            return Err(RotorSetError::YawAgainstSpins { yaw });
        }
        let set = Self {
            rotors,
            effectiveness: e,
            singular_values,
            rank,
            controllable,
        };
        set.check_yaw_signs()?;
        Ok(set)
    }

    /// The rotor set of a robot data file's `[rotors]` of any size
    /// ([`RotorsData::check_any_count`]): each rotor's `axis` (+z when absent) or its tilt
    /// ([`RotorsData::rotor_pose`]) and the section's thrust range.
    pub fn from_data(d: &RotorsData) -> Result<Self, RotorSetError> {
        d.check_any_count()?;
        let rotors = d
            .rotor
            .iter()
            .map(|r| {
                let (position, axis) = d.rotor_pose(r)?;
                Ok(RotorSpec {
                    name: r.name.clone(),
                    position: Vector3::from(position),
                    axis: Vector3::from(axis),
                    spin: r.spin,
                    k_f: r.k_f,
                    k_m: r.k_m,
                    thrust_min: d.thrust_min,
                    thrust_max: d.thrust_max,
                })
            })
            .collect::<Result<Vec<_>, RobotDataError>>()?;
        Self::new(rotors)
    }

    /// When every axis is parallel, yaw (torque about that axis) comes from drag alone: the
    /// least-squares pure yaw torque must ask each rotor to change its thrust in the sense its
    /// spin gives (a rotor with `s = -1` speeds up for positive yaw).
    fn check_yaw_signs(&self) -> Result<(), RotorSetError> {
        let a0 = self.rotors[0].axis;
        if self.rotors.iter().any(|r| (r.axis - a0).norm() > 1e-9) {
            return Ok(());
        }
        let mut w = DVector::zeros(6);
        for k in 0..3 {
            w[3 + k] = a0[k];
        }
        let svd = self.effectiveness.clone().svd(true, true);
        let tol = RANK_TOLERANCE * self.effectiveness.norm();
        let Ok(u) = svd.solve(&w, tol) else {
            return Ok(());
        };
        let scale = u.amax();
        for (j, r) in self.rotors.iter().enumerate() {
            if u[j].abs() > 1e-9 * scale && (f64::from(-r.spin) * u[j]) < 0.0 {
                return Err(RotorSetError::YawAgainstSpin {
                    rotor: r.name.clone(),
                });
            }
        }
        Ok(())
    }

    /// Rotors.
    pub fn len(&self) -> usize {
        self.rotors.len()
    }

    /// Whether the set is empty (never: [`Self::new`] refuses it).
    pub fn is_empty(&self) -> bool {
        self.rotors.is_empty()
    }

    /// The rotors, their axes normalised.
    pub fn rotors(&self) -> &[RotorSpec] {
        &self.rotors
    }

    /// The 6 x n effectiveness matrix: base wrench (N, N m; base frame, about the base origin)
    /// per newton of each rotor's thrust.
    pub fn effectiveness(&self) -> &DMatrix<f64> {
        &self.effectiveness
    }

    /// Singular values of the effectiveness matrix, largest first.
    pub fn singular_values(&self) -> &[f64] {
        &self.singular_values
    }

    /// Rank of the effectiveness matrix: singular values above [`RANK_TOLERANCE`] times its
    /// Frobenius norm.
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// Which wrench axes ([`WRENCH_AXES`]) the rotors can produce alone, the others at zero
    /// (the unit wrench lies in the column space, within 1e-9).
    pub fn controllable(&self) -> [bool; 6] {
        self.controllable
    }

    /// Fully actuated: a force along each of x, y, z can be produced without torque.
    pub fn fully_actuated(&self) -> bool {
        self.controllable[..3].iter().all(|&c| c)
    }

    /// Lowest thrust per rotor (N).
    pub fn thrust_min(&self) -> impl ExactSizeIterator<Item = f64> + '_ {
        self.rotors.iter().map(|r| r.thrust_min)
    }

    /// Highest thrust per rotor (N).
    pub fn thrust_max(&self) -> impl ExactSizeIterator<Item = f64> + '_ {
        self.rotors.iter().map(|r| r.thrust_max)
    }

    /// Base wrench (N, N m; base frame, about the base origin) of thrusts `f` (N, one per rotor).
    ///
    /// # Panics
    /// If `f` does not have one thrust per rotor.
    pub fn wrench(&self, f: &[f64]) -> Vector6<f64> {
        assert_eq!(f.len(), self.len(), "one thrust per rotor");
        let mut w = Vector6::zeros();
        for (j, fj) in f.iter().enumerate() {
            for k in 0..6 {
                w[k] += self.effectiveness[(k, j)] * fj;
            }
        }
        w
    }

    /// Hover thrusts for a robot of weight `weight` (N) whose centre of mass sits at `com`
    /// (m, base frame) with the base level: the thrusts within the limits whose wrench is
    /// nearest (least squares) to `[0, 0, W, W com_y, -W com_x, 0]`, the smallest such
    /// thrusts where several fit. Refused when the weight lies outside the force along the
    /// base z that the limits give ([`RotorSetError::WeightOutOfReach`]), then when the
    /// residual exceeds [`HOVER_RESIDUAL_TOLERANCE`]` * W` ([`RotorSetError::CannotHover`]).
    pub fn hover(&self, weight: f64, com: &Vector3<f64>) -> Result<Hover, RotorSetError> {
        let (min, max) = self.force_z_range();
        // A weight that is no positive finite force is `best_hover`'s refusal.
        if weight.is_finite() && weight > 0.0 && !(min <= weight && weight <= max) {
            return Err(RotorSetError::WeightOutOfReach { weight, min, max });
        }
        let h = self.best_hover(weight, com)?;
        let residual = h.residual.norm();
        if residual > HOVER_RESIDUAL_TOLERANCE * weight {
            return Err(RotorSetError::CannotHover { weight, residual });
        }
        Ok(h)
    }

    /// The least and the largest force along the base z (N) within the thrust limits: each
    /// rotor at the end of its range that lowers (raises) `E[2, j] f_j`.
    pub fn force_z_range(&self) -> (f64, f64) {
        self.rotors
            .iter()
            .enumerate()
            .fold((0.0, 0.0), |(lo, hi), (j, r)| {
                let a = self.effectiveness[(2, j)] * r.thrust_min;
                let b = self.effectiveness[(2, j)] * r.thrust_max;
                (lo + a.min(b), hi + a.max(b))
            })
    }

    /// The rotor set's check against its robot, the one every loader of rotors runs (the
    /// paper's [`crate::RobotModel`] and the generic [`crate::aerial_robot::AerialRobot`]):
    /// [`Self::hover`] for the robot's weight (`model`'s total mass times its gravity) and its
    /// centre of mass at rest (every coordinate 0: the base level at the origin, the joints
    /// at zero).
    pub fn hover_at_rest(&self, model: &Model) -> Result<Hover, RotorSetError> {
        let mut data = model.data();
        let q = vec![0.0; model.nv()];
        let com = multibody::center_of_mass(model, &mut data, &q);
        self.hover(model.total_mass() * model.gravity(), &com)
    }

    /// [`Self::hover`] without the refusal: the best thrusts within the limits and what they
    /// leave over, however large (an error only for a weight or centre of mass that is not a
    /// finite number, the weight positive).
    pub fn best_hover(&self, weight: f64, com: &Vector3<f64>) -> Result<Hover, RotorSetError> {
        if !(weight.is_finite() && weight > 0.0 && com.iter().all(|x| x.is_finite())) {
            return Err(RotorSetError::HoverInput { weight });
        }
        let target = Vector6::new(0.0, 0.0, weight, weight * com.y, -weight * com.x, 0.0);
        let n = self.len();
        let mut e = vec![0.0; 6 * n];
        for k in 0..6 {
            for j in 0..n {
                e[k * n + j] = self.effectiveness[(k, j)];
            }
        }
        let lo: Vec<f64> = self.thrust_min().collect();
        let hi: Vec<f64> = self.thrust_max().collect();
        let mut solver = BoxLsq::new(n, 6.max(n));
        let mut f = lo.clone();
        solver.solve(
            &Problem {
                a: &e,
                b: target.as_slice(),
                c: &[],
                lo: &lo,
                hi: &hi,
            },
            &mut f,
        );
        // Among the best thrusts, the smallest: the wrench held, |f| minimised.
        let mut eye = vec![0.0; n * n];
        for j in 0..n {
            eye[j * n + j] = 1.0;
        }
        solver.solve(
            &Problem {
                a: &eye,
                b: &vec![0.0; n],
                c: &e,
                lo: &lo,
                hi: &hi,
            },
            &mut f,
        );
        let residual = self.wrench(&f) - target;
        Ok(Hover {
            thrusts: f,
            residual,
        })
    }
}
