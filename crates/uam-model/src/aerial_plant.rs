//! The generic analytic plant (issue 29, item 5): fourth-order Runge-Kutta on the multibody
//! model's forward dynamics ([`multibody::forward_dynamics`]) for any [`AerialRobot`], any
//! tree and any rotor layout. The paper's [`crate::plant::AnalyticPlant`] is the same plant
//! for the paper robot in closed form; on the bundled robot the two agree (its oracle,
//! `tests/aerial_plant.rs`).
//!
//! `M(q) q_dd + C(q, q_d) q_d + G(q) = tau`, with `q = [x, y, z, psi, theta, phi, joints...]`
//! (the model's [`multibody::Coordinates`]) and, for the inputs held over a step (zero-order
//! hold),
//!
//! ```text
//! tau = J_b(q)^T [R (F_rot + F_ext,b) ; R (T_rot + T_ext,b + T_gyro)] + [0_6 ; tau_joints] + f_ext
//! ```
//!
//! - `[F_rot ; T_rot] = E f`, the rotor wrench of the thrusts `f` (N, one per rotor, clamped to
//!   each rotor's limits) through the rotor set's effectiveness matrix
//!   ([`RotorSet::effectiveness`]): each thrust along its rotor's axis at its hub, and its drag
//!   torque `-s_j (k_m,j / k_f,j) f_j a_j` about its axis, in the base frame about the base
//!   origin (uam's spin sign: `s = +1` counter-clockwise about the axis);
//! - `[F_ext,b ; T_ext,b]`, an optional wrench on the base (base frame, about the base origin);
//! - `T_gyro = -omega_b x h`, the rotors' gyroscopic torque (base frame), `omega_b` the base's
//!   angular velocity in its own frame and `h = I_r sum_j s_j Omega_j a_j` the rotors' angular
//!   momentum, `Omega_j = sqrt(f_j / k_f,j)` the speed of the commanded (clamped) thrust and
//!   `I_r` the robot data's `[rotors] inertia` ([`AerialRobot::rotor_inertia`]; 0 gives none).
//!   On four rotors along +z this is the paper's `-omega_b x (I_r Omega_bar z_b)` (Eq. 20-21,
//!   [`crate::rotor::RotorSet::gyroscopic_torque`]);
//! - `J_b`, the Jacobian of the base frame (world axes, as [`multibody::add_frame_wrench`]
//!   takes it at the root link's frame), so the base wrench is rotated into the world by the
//!   base's rotation `R` first; written out, `J_b^T [R F; R T] = [R F; W^T T]` with `W` the
//!   Euler-rate map (`omega_b = W Phi_dot`), which needs no kinematic pass (a test holds it to
//!   `add_frame_wrench`'s on every test robot);
//! - `tau_joints`, one effort per moving joint's coordinate (N m, or N for a prismatic joint),
//!   clamped to the URDF's effort limits where the joint has one;
//! - `f_ext`, an external generalized force (dim nv; wind, contact).
//!
//! Gravity is the model's. There is no actuator-effectiveness scale (the paper plant's
//! `set_actuator_scale`) and no payload here.
//!
//! Cost: four forward dynamics per step (CRBA and RNEA on one kinematic pass, a Cholesky
//! factorisation) and the forces above; the evaluation at the end
//! state, which gives [`AerialPlant::qdd`], is kept and its factorised `M` and `C q_d + G`
//! serve the next step's first stage (same state; only the inputs change). Nothing is allocated
//! in a step: the stages and the [`Data`] workspace are preallocated.

use std::sync::Arc;

use nalgebra::{DVector, Vector3, Vector6};

use crate::aerial_robot::AerialRobot;
use crate::math::EulerTrig;
use crate::multibody::forward_dynamics::forward_dynamics_again;
use crate::multibody::{self, Data};
use crate::rotor_set::{RotorSet, WRENCH_AXES};

/// Why [`AerialPlant::new`] or [`AerialPlant::step`] refused, or a step failed. A refused step
/// leaves the plant as it was.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AerialPlantError {
    /// An input or a state has the wrong number of values.
    #[error("{what} has {len} values, the robot takes {expected}")]
    InputLength {
        /// The input (`thrusts`, `joint efforts`, `external generalized force`, `q`, `q_dot`).
        what: &'static str,
        /// Values given.
        len: usize,
        /// Values the robot takes (rotors, moving coordinates, or nv).
        expected: usize,
    },
    /// An input or a state value is not a finite number.
    #[error("{what} is {value}, not a finite number")]
    NonFiniteInput {
        /// Which value: the rotor, the joint, the coordinate or the wrench axis by name.
        what: String,
        /// The value given.
        value: f64,
    },
    /// The time step is not a positive finite number of seconds.
    #[error("time step must be a positive finite number of seconds, got {dt}")]
    TimeStep {
        /// The step given (s).
        dt: f64,
    },
    /// The mass matrix is not positive definite at a stage of the step.
    #[error(
        "the mass matrix is not positive definite in the step from t = {time:.6} s (forward dynamics has no answer)"
    )]
    SingularMassMatrix {
        /// The time at the start of the step (s).
        time: f64,
    },
    /// The state became non-finite in a step: at a Runge-Kutta stage, at its end, or its
    /// acceleration there.
    #[error(
        "the plant's state became non-finite in the step from t = {time:.6} s: {what} of `{coordinate}`"
    )]
    NonFiniteState {
        /// `q`, `q_dot` or `q_ddot`.
        what: &'static str,
        /// The first coordinate that is not finite.
        coordinate: String,
        /// The time at the start of the step (s).
        time: f64,
    },
}

/// The inputs of one step of an [`AerialPlant`], held constant over it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AerialInput<'a> {
    /// Rotor thrusts (N, one per rotor in the rotor set's order); clamped to each rotor's
    /// limits ([`AerialPlant::clamp`]).
    pub thrusts: &'a [f64],
    /// Joint efforts (N m, or N for a prismatic joint; one per moving coordinate, nv - 6, in
    /// the coordinates' order); clamped to the URDF's effort limits where given.
    pub joints: &'a [f64],
    /// External generalized force (dim nv; N on the position rows, N m conjugate to the Euler
    /// angles, N m or N on the joints); `None` for none.
    pub external: Option<&'a [f64]>,
    /// A wrench on the base `[force; torque]` (N, N m; base frame, about the base origin);
    /// `None` for none.
    pub base_wrench: Option<&'a Vector6<f64>>,
}

/// What the held inputs give at any state of the step.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Held {
    /// Rotor wrench plus the base wrench (N, N m; base frame, about the base origin).
    wrench: Vector6<f64>,

    /// The rotors' angular momentum (kg m^2/s, base frame).
    momentum: Vector3<f64>,
}

/// RK4 integration of the multibody model's forward dynamics for any [`AerialRobot`] (see
/// the module docs). State `q`, `q_dot` (dim nv).
#[derive(Debug, Clone)]
pub struct AerialPlant {
    robot: Arc<AerialRobot>,
    data: Data,
    time: f64,
    q: DVector<f64>,
    qd: DVector<f64>,
    qdd: DVector<f64>,
    /// Whether `data` holds `M` factorised and `C q_d + G` at `(q, qd)`.
    end_valid: bool,
    /// The last step's inputs after the clamp.
    thrusts: Vec<f64>,
    joints: Vec<f64>,
    external: DVector<f64>,
    /// RK4 scratch: a stage's state, its acceleration, the weighted sums, the forces.
    q_stage: DVector<f64>,
    qd_stage: DVector<f64>,
    k: DVector<f64>,
    sum_q: DVector<f64>,
    sum_qd: DVector<f64>,
    tau: DVector<f64>,
}

impl AerialPlant {
    /// A plant at rest at `q0` (dim nv, finite). Until the first step its acceleration is zero,
    /// as for a robot held still.
    pub fn new(robot: Arc<AerialRobot>, q0: &[f64]) -> Result<Self, AerialPlantError> {
        let model = &robot.model;
        let nv = model.nv();
        check("q", q0, nv, |i| {
            format!("q of `{}`", model.coordinates().names()[i])
        })?;
        let n = robot.rotors.len();
        let zeros = || DVector::zeros(nv);
        Ok(Self {
            data: model.data(),
            time: 0.0,
            q: DVector::from_column_slice(q0),
            qd: zeros(),
            qdd: zeros(),
            end_valid: false,
            thrusts: vec![0.0; n],
            joints: vec![0.0; nv - 6],
            external: zeros(),
            q_stage: zeros(),
            qd_stage: zeros(),
            k: zeros(),
            sum_q: zeros(),
            sum_qd: zeros(),
            tau: zeros(),
            robot,
        })
    }

    /// The robot integrated.
    pub fn robot(&self) -> &AerialRobot {
        &self.robot
    }

    /// Sets the state (`q`, `q_dot`, dim nv each, finite); the acceleration is zero until the
    /// next step.
    pub fn set_state(&mut self, q: &[f64], qd: &[f64]) -> Result<(), AerialPlantError> {
        let model = &self.robot.model;
        let (nv, names) = (model.nv(), model.coordinates().names());
        check("q", q, nv, |i| format!("q of `{}`", names[i]))?;
        check("q_dot", qd, nv, |i| format!("q_dot of `{}`", names[i]))?;
        self.q.copy_from_slice(q);
        self.qd.copy_from_slice(qd);
        self.qdd.fill(0.0);
        self.end_valid = false;
        Ok(())
    }

    /// Time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Generalized coordinates (dim nv: m, rad, then each joint's rad or m).
    pub fn q(&self) -> &DVector<f64> {
        &self.q
    }

    /// Generalized velocities (dim nv).
    pub fn qd(&self) -> &DVector<f64> {
        &self.qd
    }

    /// Generalized accelerations at the current state under the last step's inputs (dim nv;
    /// zero before the first step and after [`Self::set_state`]).
    pub fn qdd(&self) -> &DVector<f64> {
        &self.qdd
    }

    /// The thrusts the last step applied (N, clamped).
    pub fn thrusts(&self) -> &[f64] {
        &self.thrusts
    }

    /// The joint efforts the last step applied (N m or N, clamped).
    pub fn joint_efforts(&self) -> &[f64] {
        &self.joints
    }

    /// Clamps `thrusts` (N, one per rotor) to each rotor's `[thrust_min, thrust_max]` and
    /// `joints` (one per moving coordinate) to `[-effort, effort]` of its URDF limit where it
    /// has one, in place; true when any value changed. What [`Self::step`] applies.
    ///
    /// # Panics
    /// If the lengths are not the rotors' and the moving coordinates' counts.
    pub fn clamp(&self, thrusts: &mut [f64], joints: &mut [f64]) -> bool {
        let model = &self.robot.model;
        assert_eq!(
            thrusts.len(),
            self.robot.rotors.len(),
            "one thrust per rotor"
        );
        assert_eq!(joints.len(), model.nv() - 6, "one effort per joint");
        let mut changed = false;
        for (f, r) in thrusts.iter_mut().zip(self.robot.rotors.rotors()) {
            let c = f.clamp(r.thrust_min, r.thrust_max);
            changed |= c != *f;
            *f = c;
        }
        for (t, limit) in joints.iter_mut().zip(&model.limits()[6..]) {
            if let Some(l) = limit {
                let c = t.clamp(-l.effort, l.effort);
                changed |= c != *t;
                *t = c;
            }
        }
        changed
    }

    /// Advances by `dt` (s) under `input` (thrusts and joint efforts clamped, everything held
    /// over the step). Refused, the plant unchanged, when an input has the wrong length or a
    /// value that is not finite (named), or `dt` is not positive; an error too, the state as it
    /// was, when the mass matrix is singular at a stage or the new state is not finite (the
    /// coordinate named).
    pub fn step(&mut self, input: &AerialInput<'_>, dt: f64) -> Result<(), AerialPlantError> {
        self.check_input(input)?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(AerialPlantError::TimeStep { dt });
        }
        let robot = Arc::clone(&self.robot);
        let model = &robot.model;
        let nv = model.nv();
        let held = self.hold(input);
        let singular = |_| AerialPlantError::SingularMassMatrix { time: self.time };
        let mut stage = Stage {
            robot: &robot,
            data: &mut self.data,
            held: &held,
            joints: &self.joints,
            external: self.external.as_slice(),
            tau: &mut self.tau,
        };
        // k1 at the state: the last step's end evaluation when it is this state.
        let h = dt / 2.0;
        stage
            .accelerations(
                self.q.as_slice(),
                self.qd.as_slice(),
                self.end_valid,
                &mut self.k,
            )
            .map_err(singular)?;
        // The stages below overwrite the workspace's end evaluation.
        self.end_valid = false;
        for i in 0..nv {
            self.sum_q[i] = self.qd[i];
            self.sum_qd[i] = self.k[i];
            self.q_stage[i] = self.q[i] + self.qd[i] * h;
            self.qd_stage[i] = self.qd[i] + self.k[i] * h;
        }
        // k2 and k3 at the midpoints, k4 at the end.
        let names = model.coordinates().names();
        for (weight, next) in [(2.0, h), (2.0, dt), (1.0, 0.0)] {
            finite(names, &self.q_stage, &self.qd_stage, self.time)?;
            stage
                .accelerations(
                    self.q_stage.as_slice(),
                    self.qd_stage.as_slice(),
                    false,
                    &mut self.k,
                )
                .map_err(singular)?;
            for i in 0..nv {
                self.sum_q[i] += self.qd_stage[i] * weight;
                self.sum_qd[i] += self.k[i] * weight;
                if next > 0.0 {
                    self.q_stage[i] = self.q[i] + self.qd_stage[i] * next;
                    self.qd_stage[i] = self.qd[i] + self.k[i] * next;
                }
            }
        }
        // The new state, in the stage buffers until it is known finite.
        let sixth = dt / 6.0;
        for i in 0..nv {
            self.q_stage[i] = self.q[i] + self.sum_q[i] * sixth;
            self.qd_stage[i] = self.qd[i] + self.sum_qd[i] * sixth;
        }
        finite(names, &self.q_stage, &self.qd_stage, self.time)?;
        // The evaluation at the new state gives its acceleration and the next first stage.
        stage
            .accelerations(
                self.q_stage.as_slice(),
                self.qd_stage.as_slice(),
                false,
                &mut self.k,
            )
            .map_err(singular)?;
        if let Some(i) = self.k.iter().position(|x| !x.is_finite()) {
            return Err(AerialPlantError::NonFiniteState {
                what: "q_ddot",
                coordinate: names[i].clone(),
                time: self.time,
            });
        }
        let end = self.time + dt;
        std::mem::swap(&mut self.q, &mut self.q_stage);
        std::mem::swap(&mut self.qd, &mut self.qd_stage);
        std::mem::swap(&mut self.qdd, &mut self.k);
        self.end_valid = true;
        self.time = end;
        Ok(())
    }

    /// The generalized forces `tau` (dim nv, the module docs' sum) of `input` at the current
    /// state, its thrusts and efforts clamped as [`Self::step`] clamps them (and reported by
    /// [`Self::thrusts`] and [`Self::joint_efforts`] until the next step); the state is not
    /// changed. Refused as [`Self::step`] refuses an input.
    pub fn generalized_forces(
        &mut self,
        input: &AerialInput<'_>,
    ) -> Result<&DVector<f64>, AerialPlantError> {
        self.check_input(input)?;
        let held = self.hold(input);
        let robot = Arc::clone(&self.robot);
        let mut stage = Stage {
            robot: &robot,
            data: &mut self.data,
            held: &held,
            joints: &self.joints,
            external: self.external.as_slice(),
            tau: &mut self.tau,
        };
        stage.forces(self.q.as_slice(), self.qd.as_slice());
        Ok(&self.tau)
    }

    /// Holds a checked input for a step: the thrusts and efforts clamped into the plant's
    /// buffers, the external force copied, the rotor wrench and angular momentum computed.
    fn hold(&mut self, input: &AerialInput<'_>) -> Held {
        self.thrusts.copy_from_slice(input.thrusts);
        self.joints.copy_from_slice(input.joints);
        let (mut thrusts, mut joints) = (
            std::mem::take(&mut self.thrusts),
            std::mem::take(&mut self.joints),
        );
        self.clamp(&mut thrusts, &mut joints);
        (self.thrusts, self.joints) = (thrusts, joints);
        match input.external {
            Some(f) => self.external.copy_from_slice(f),
            None => self.external.fill(0.0),
        }
        let rotors = &self.robot.rotors;
        Held {
            wrench: rotors.wrench(&self.thrusts)
                + input.base_wrench.map_or_else(Vector6::zeros, |w| *w),
            momentum: angular_momentum(rotors, self.robot.rotor_inertia, &self.thrusts),
        }
    }

    /// The input's lengths and finiteness, each value named.
    fn check_input(&self, input: &AerialInput<'_>) -> Result<(), AerialPlantError> {
        let model = &self.robot.model;
        let nv = model.nv();
        let names = model.coordinates().names();
        let rotors = self.robot.rotors.rotors();
        check("thrusts", input.thrusts, rotors.len(), |j| {
            format!("thrust of rotor `{}`", rotors[j].name)
        })?;
        check("joint efforts", input.joints, nv - 6, |j| {
            format!("effort of joint `{}`", names[6 + j])
        })?;
        if let Some(f) = input.external {
            check("external generalized force", f, nv, |i| {
                format!("external generalized force on `{}`", names[i])
            })?;
        }
        if let Some(w) = input.base_wrench {
            check("base wrench", w.as_slice(), 6, |k| {
                format!("base wrench {}", WRENCH_AXES[k])
            })?;
        }
        Ok(())
    }
}

/// `values` has `expected` entries, each finite (`name(i)` names entry `i`).
fn check(
    what: &'static str,
    values: &[f64],
    expected: usize,
    name: impl Fn(usize) -> String,
) -> Result<(), AerialPlantError> {
    if values.len() != expected {
        return Err(AerialPlantError::InputLength {
            what,
            len: values.len(),
            expected,
        });
    }
    match values.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(AerialPlantError::NonFiniteInput {
            what: name(i),
            value: values[i],
        }),
        None => Ok(()),
    }
}

/// A stage's (or the new) state is finite, else the first coordinate that is not, named.
fn finite(
    names: &[String],
    q: &DVector<f64>,
    qd: &DVector<f64>,
    time: f64,
) -> Result<(), AerialPlantError> {
    for (what, v) in [("q", q), ("q_dot", qd)] {
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(AerialPlantError::NonFiniteState {
                what,
                coordinate: names[i].clone(),
                time,
            });
        }
    }
    Ok(())
}

/// The rotors' angular momentum (kg m^2/s, base frame) at thrusts `f` (N):
/// `I_r sum_j s_j Omega_j a_j`, `Omega_j = sqrt(max(f_j, 0) / k_f,j)` (the engine's world of
/// any robot applies the same gyroscopic torque, `uam_sim::aerial_world`).
pub fn angular_momentum(rotors: &RotorSet, inertia: f64, f: &[f64]) -> Vector3<f64> {
    let mut h = Vector3::zeros();
    for (r, fj) in rotors.rotors().iter().zip(f) {
        let speed = (fj.max(0.0) / r.k_f).sqrt();
        h += r.axis * (f64::from(r.spin) * speed);
    }
    h * inertia
}

/// One evaluation of the accelerations under the held inputs.
struct Stage<'a> {
    robot: &'a AerialRobot,
    data: &'a mut Data,
    held: &'a Held,
    joints: &'a [f64],
    external: &'a [f64],
    tau: &'a mut DVector<f64>,
}

impl Stage<'_> {
    /// `q_dd` at `(q, qd)` into `out`; with `reuse`, the last forward dynamics on the workspace
    /// was at this state and its factorised `M` and `C q_d + G` are reused.
    fn accelerations(
        &mut self,
        q: &[f64],
        qd: &[f64],
        reuse: bool,
        out: &mut DVector<f64>,
    ) -> Result<(), multibody::MultibodyError> {
        self.forces(q, qd);
        let model = &self.robot.model;
        let qdd = if reuse {
            forward_dynamics_again(self.data, self.tau.as_slice())
        } else {
            multibody::forward_dynamics(model, self.data, q, qd, self.tau.as_slice())?
        };
        out.copy_from(qdd);
        Ok(())
    }

    /// The generalized forces at `(q, qd)` into `tau`. The base wrench's are `J_b^T` of it
    /// written out: the base frame's Jacobian (world axes) has the world axes on the
    /// translations and the Euler axes `R W` on the rotations, so `J_b^T [R F; R T] =
    /// [R F; W^T T]` (what [`multibody::add_frame_wrench`] gives at the root link's frame,
    /// without its kinematic pass).
    fn forces(&mut self, q: &[f64], qd: &[f64]) {
        let tau = self.tau.as_mut_slice();
        tau.copy_from_slice(self.external);
        for (t, j) in tau[6..].iter_mut().zip(self.joints) {
            *t += j;
        }
        let trig = EulerTrig::new(q[3], q[4], q[5]);
        let rates_to_body = trig.rates_to_body();
        let omega_b = rates_to_body * Vector3::new(qd[3], qd[4], qd[5]);
        let w = &self.held.wrench;
        let gyro = -omega_b.cross(&self.held.momentum);
        let force = trig.rotation() * Vector3::new(w[0], w[1], w[2]);
        let torque = rates_to_body.transpose() * (Vector3::new(w[3], w[4], w[5]) + gyro);
        for k in 0..3 {
            tau[k] += force[k];
            tau[3 + k] += torque[k];
        }
    }
}
