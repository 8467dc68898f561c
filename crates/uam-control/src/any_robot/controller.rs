//! [`AnyRobotController`]: DOb-PD, DOb-FLC or DOb-Task for any [`AerialRobot`], sized by its model (nv = 6 +
//! joints, n rotors), its outer loop chosen from the rotor set's effectiveness matrix. See the
//! module docs of [`super`].

use std::sync::Arc;

use nalgebra::{DMatrix, DVector, Vector3, Vector6};
use uam_model::aerial_robot::AerialRobot;
use uam_model::interface::{AerialCommand, AerialController, AerialReference};
use uam_model::math::{EulerTrig, wrap_angle};
use uam_model::multibody::{Data, Model, crba, crba_and_nonlinear_effects, gravity_forces};

use super::config::{AnyRobotConfig, Nominal, OuterLaw};
use super::fuzzy_loops::FuzzyLoops;
use super::observer::AnyObserver;
use super::task_space::{TaskReport, TaskSpaceLaw};
use super::wrench_map::{base_wrench, generalized_of_wrench};
use crate::allocation_wls::{WlsAllocator, WlsReport};
use crate::attitude::{CommandFilter, desired_attitude};
use crate::error::ControlError;

/// The outer loop, chosen from the effectiveness matrix ([`AnyRobotController::new`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OuterLoop {
    /// Under-actuated (force along the body z only): the paper's cascade, the desired
    /// horizontal force to a desired roll and pitch (Eq. 33-34), then the attitude loops and the
    /// thrust along the body z.
    Cascade,
    /// Fully actuated ([`uam_model::rotor_set::RotorSet::fully_actuated`]): the body wrench
    /// directly, position and attitude tracked independently, the force along all three axes.
    Wrench,
}

/// A reference in the model's coordinates (dim nv each: `[x, y, z, psi, theta, phi,
/// joints...]`, m and rad, then each joint's rad or m): the position, yaw and joints are
/// tracked; roll and pitch only by a fully actuated robot ([`OuterLoop::Wrench`]; the cascade
/// makes its own).
#[derive(Debug, Clone, PartialEq)]
pub struct AnyReference {
    /// Coordinates.
    pub q: DVector<f64>,
    /// Their rates (feedforward of the derivative term).
    pub qd: DVector<f64>,
    /// Their accelerations (feedforward).
    pub qdd: DVector<f64>,
}

impl AnyReference {
    /// Hold `q` (dim nv) at rest.
    pub fn hold(q: &[f64]) -> Self {
        let n = q.len();
        Self {
            q: DVector::from_column_slice(q),
            qd: DVector::zeros(n),
            qdd: DVector::zeros(n),
        }
    }
}

/// The full model of the inner loop ([`Nominal::Full`]): the multibody model and its
/// preallocated workspace, and the observer's input and momentum at the measured state.
#[derive(Debug, Clone)]
struct FullModel {
    model: Arc<Model>,
    data: Data,
    /// `M(q)` at the measured state (nv x nv).
    mass: DMatrix<f64>,
    /// `C(q, q_dot) q_dot + G(q)` at the measured state (dim nv).
    nle: DVector<f64>,
    /// The applied generalized force less `C q_dot + G` (dim nv).
    input: DVector<f64>,
    /// `M(q) q_dot` (dim nv).
    momentum: DVector<f64>,
}

/// DOb-PD, DOb-FLC or DOb-Task for any aerial robot (see [`super`]; which, by
/// [`AnyRobotConfig::outer`]). Every buffer is sized at construction; a step allocates nothing.
#[derive(Debug, Clone)]
pub struct AnyRobotController {
    /// `dob-pd`, `dob-flc` or `dob-task`.
    name: &'static str,
    outer: OuterLoop,
    gravity: f64,
    /// The PD loops' bandwidths `w` (rad/s; dim nv).
    bandwidth: DVector<f64>,
    kp: DVector<f64>,
    kd: DVector<f64>,
    observer: AnyObserver,
    /// `G(q0)`: the observer's start.
    start_disturbance: DVector<f64>,
    filters: [CommandFilter; 2],
    max_tilt: f64,
    allocator: WlsAllocator,
    /// Each joint's effort limit (N m or N), where its URDF gives one.
    effort_limits: Vec<Option<f64>>,
    home: Vec<f64>,
    a: DVector<f64>,
    tau: DVector<f64>,
    applied: DVector<f64>,
    efforts: Vec<f64>,
    attitude_reference: (f64, f64),
    started: bool,
    /// The task-space outer law, where [`OuterLaw::Task`] chose it.
    task: Option<TaskSpaceLaw>,
    /// The fuzzy loops in place of the PD's, where [`OuterLaw::Fuzzy`] chose them.
    fuzzy: Option<FuzzyLoops>,
    /// The full model, where [`Nominal::Full`] chose it.
    full: Option<FullModel>,
}

impl AnyRobotController {
    /// The controller of `robot` at period `dt` (s), its nominal inertia the diagonal of the
    /// multibody mass matrix at the start state `q0` (dim nv) and its observer started at the
    /// gravity there, `G(q0)` (with [`Nominal::Full`]: the full model at each measured state,
    /// the observer's residual started at 0 at the first). The outer loop is [`OuterLoop::Wrench`] where the rotor set is
    /// fully actuated, else [`OuterLoop::Cascade`], which needs the force along the body z and
    /// the roll and pitch torques (refused, naming the axis, otherwise).
    pub fn new(
        robot: &AerialRobot,
        q0: &[f64],
        config: &AnyRobotConfig,
        dt: f64,
    ) -> Result<Self, ControlError> {
        config.check()?;
        let model = &robot.model;
        let nv = model.nv();
        if !(dt.is_finite() && dt > 0.0) {
            return Err(ControlError::InvalidConfig {
                field: "dt".into(),
                detail: format!("{dt} must be a positive finite period (s)"),
            });
        }
        if q0.len() != nv || q0.iter().any(|x| !x.is_finite()) {
            return Err(ControlError::InvalidConfig {
                field: "q0".into(),
                detail: format!(
                    "the start state must be {nv} finite coordinates (robot `{}`), got {:?}",
                    model.name(),
                    q0
                ),
            });
        }
        let rotors = &robot.rotors;
        let outer = if rotors.fully_actuated() {
            OuterLoop::Wrench
        } else {
            let reach = rotors.controllable();
            for (k, axis) in [(2, "force z"), (3, "torque x"), (4, "torque y")] {
                if !reach[k] {
                    return Err(ControlError::InvalidConfig {
                        field: "rotors".into(),
                        detail: format!(
                            "robot `{}` is under-actuated and its rotors cannot produce {axis}: no cascade flies it",
                            model.name()
                        ),
                    });
                }
            }
            OuterLoop::Cascade
        };
        let mut data = model.data();
        let m = crba(model, &mut data, q0);
        let nominal = DVector::from_fn(nv, |i, _| m[(i, i)]);
        let start_disturbance = gravity_forces(model, &mut data, q0).clone();
        let names = model.coordinates().names();
        let w = config.loop_by_name.resolve(
            "loop_bandwidth",
            &config.loop_bandwidth,
            names,
            model.name(),
        )?;
        let g = config.observer_by_name.resolve(
            "observer_bandwidth",
            &config.observer_bandwidth,
            names,
            model.name(),
        )?;
        let home = model.limits()[6..]
            .iter()
            .map(|l| l.as_ref().map_or(0.0, |l| 0.5 * (l.lower + l.upper)))
            .collect();
        let effort_limits = model.limits()[6..]
            .iter()
            .map(|l| l.as_ref().map(|l| l.effort))
            .collect();
        let kp = w.map(|w| w * w);
        let kd = w.map(|w| 2.0 * config.damping * w);
        let fuzzy = match config.outer {
            OuterLaw::Fuzzy => {
                let a_max = config.max_acceleration_by_name.resolve(
                    "max_acceleration",
                    &config.max_acceleration,
                    names,
                    model.name(),
                )?;
                Some(FuzzyLoops::design(&w, config.damping, &a_max))
            }
            OuterLaw::Joint | OuterLaw::Task(_) => None,
        };
        let name = match config.outer {
            OuterLaw::Joint => "dob-pd",
            OuterLaw::Fuzzy => "dob-flc",
            OuterLaw::Task(_) => "dob-task",
        };
        let task = match &config.outer {
            OuterLaw::Joint | OuterLaw::Fuzzy => None,
            OuterLaw::Task(options) => Some(TaskSpaceLaw::new(
                model,
                options,
                outer,
                &kp,
                &kd,
                config.damping,
            )?),
        };
        Ok(Self {
            name,
            outer,
            gravity: model.gravity(),
            bandwidth: w,
            kp,
            kd,
            observer: AnyObserver::new(g, nominal, dt),
            start_disturbance,
            filters: [CommandFilter::new(config.filter_frequency, dt); 2],
            max_tilt: config.max_tilt,
            allocator: WlsAllocator::new(rotors, &config.allocation)?,
            effort_limits,
            home,
            a: DVector::zeros(nv),
            tau: DVector::zeros(nv),
            applied: DVector::zeros(nv),
            efforts: vec![0.0; nv - 6],
            attitude_reference: (0.0, 0.0),
            started: false,
            task,
            fuzzy,
            full: (config.inertia == Nominal::Full).then(|| FullModel {
                model: Arc::new(model.clone()),
                data,
                mass: DMatrix::zeros(nv, nv),
                nle: DVector::zeros(nv),
                input: DVector::zeros(nv),
                momentum: DVector::zeros(nv),
            }),
        })
    }

    /// The outer loop chosen.
    pub fn outer_loop(&self) -> OuterLoop {
        self.outer
    }

    /// Its kind's name: `dob-pd`, `dob-flc` or `dob-task`.
    pub fn kind(&self) -> &'static str {
        self.name
    }

    /// DOb-FLC's loops, where [`OuterLaw::Fuzzy`] chose them.
    pub fn fuzzy_loops(&self) -> Option<&FuzzyLoops> {
        self.fuzzy.as_ref()
    }

    /// The task-space law, where [`OuterLaw::Task`] chose it.
    pub fn task_law(&self) -> Option<&TaskSpaceLaw> {
        self.task.as_ref()
    }

    /// What the task-space law found in the last step (its frame's pose error, rank, clamped
    /// joints), where [`OuterLaw::Task`] chose it.
    pub fn task_report(&self) -> Option<&TaskReport> {
        self.task.as_ref().map(TaskSpaceLaw::report)
    }

    /// The reference accelerations the last step gave the inner loop (`a` in `tau = M_n a +
    /// d_hat`, or `M(q) a + C q_dot + G + d_hat` with [`Nominal::Full`]; m/s^2, rad/s^2; dim nv): the outer law's, the cascade's roll and pitch loops'
    /// in their slots.
    pub fn reference_acceleration(&self) -> &DVector<f64> {
        &self.a
    }

    /// The nominal inertias `M_n` (diagonal of `M(q0)`; kg on x, y, z, kg m^2 on the angles,
    /// each joint's kg m^2 or kg; dim nv). With [`Nominal::Full`] the inner loop uses `M(q)`
    /// instead; these still size [`Self::gains`].
    pub fn nominal_inertia(&self) -> &DVector<f64> {
        self.observer.nominal()
    }

    /// The PD gains in force units, `(M_n w^2, 2 zeta M_n w)` per coordinate (N/m, N s/m on the
    /// position; N m/rad, N m s/rad on the angles and revolute joints; dim nv each).
    pub fn gains(&self) -> (DVector<f64>, DVector<f64>) {
        let m = self.observer.nominal();
        (self.kp.component_mul(m), self.kd.component_mul(m))
    }

    /// The bandwidths per coordinate (rad/s; dim nv each): the PD loops' `w` and the
    /// observer's `g`, as the defaults and the gains by name ([`super::gains`]) set them.
    pub fn bandwidths(&self) -> (&DVector<f64>, &DVector<f64>) {
        (&self.bandwidth, self.observer.bandwidth())
    }

    /// The arm's home (one value per joint coordinate, rad or m): the midpoint of each joint's
    /// limits, 0 for a joint without limits (a continuous one).
    pub fn home(&self) -> &[f64] {
        &self.home
    }

    /// The reference that hovers at `position` (m, world) with yaw `psi` (rad), level, the arm
    /// at its [`Self::home`].
    pub fn hover_reference(&self, position: Vector3<f64>, psi: f64) -> AnyReference {
        let mut q = vec![0.0; 6 + self.home.len()];
        q[..3].copy_from_slice(position.as_slice());
        q[3] = psi;
        q[6..].copy_from_slice(&self.home);
        AnyReference::hold(&q)
    }

    /// Stops rotor `rotor` in the allocation ([`WlsAllocator::stop_rotor`]).
    pub fn stop_rotor(&mut self, rotor: usize) -> Result<(), ControlError> {
        self.allocator.stop_rotor(rotor)
    }

    /// The allocator (its limits, lost axes and last thrusts).
    pub fn allocator(&self) -> &WlsAllocator {
        &self.allocator
    }

    /// The rotor thrusts of the last step (N, one per rotor, within their limits).
    pub fn thrusts(&self) -> &[f64] {
        self.allocator.thrusts()
    }

    /// The joint efforts of the last step (N m or N, one per joint coordinate, within their
    /// effort limits).
    pub fn joint_efforts(&self) -> &[f64] {
        &self.efforts
    }

    /// The observer's estimate after the last step (N, N m; dim nv): everything `M_n q_dd`
    /// leaves, or with [`Nominal::Full`] the full model's residual.
    pub fn disturbance(&self) -> &DVector<f64> {
        self.observer.estimate()
    }

    /// The generalized force the last step's outputs apply (what the observer reads next; dim
    /// nv).
    pub fn applied(&self) -> &DVector<f64> {
        &self.applied
    }

    /// The filtered `(phi, theta)` reference of the cascade's last step (rad; the reference's
    /// own roll and pitch for [`OuterLoop::Wrench`]).
    pub fn attitude_reference(&self) -> (f64, f64) {
        self.attitude_reference
    }

    /// One control period at the measured state `q`, `qd` (dim nv each; the true state for
    /// now) toward `r`: the thrusts ([`Self::thrusts`]) and joint efforts
    /// ([`Self::joint_efforts`]) to apply over the next period, and what the allocation did.
    ///
    /// # Panics
    /// If `q`, `qd` or the reference do not have nv values.
    pub fn step(&mut self, q: &[f64], qd: &[f64], r: &AnyReference) -> WlsReport {
        self.step_toward(
            q,
            qd,
            &AerialReference {
                q: r.q.as_slice(),
                qd: r.qd.as_slice(),
                qdd: r.qdd.as_slice(),
            },
        )
    }

    /// The loop of coordinate `i`: the feedforward `ff` plus the PD's `w^2 e + 2 zeta w e_dot`
    /// or, with [`OuterLaw::Fuzzy`], the fuzzy loop's feedback of the error `e` and its rate
    /// `de`.
    #[inline]
    fn loop_acceleration(&self, i: usize, ff: f64, e: f64, de: f64) -> f64 {
        match self.fuzzy.as_ref() {
            None => ff + self.kp[i] * e + self.kd[i] * de,
            Some(f) => ff + f.feedback(i, e, de),
        }
    }

    /// [`Self::step`] toward a borrowed reference (what [`AerialController::step`] runs).
    ///
    /// # Panics
    /// If `q`, `qd` or the reference do not have nv values.
    pub fn step_toward(&mut self, q: &[f64], qd: &[f64], r: &AerialReference<'_>) -> WlsReport {
        let nv = self.a.len();
        assert!(
            q.len() == nv
                && qd.len() == nv
                && r.q.len() == nv
                && r.qd.len() == nv
                && r.qdd.len() == nv,
            "one value per coordinate"
        );
        if let Some(full) = self.full.as_mut() {
            // The full model at the measured state; the observer on its residual.
            let (m, nle) = crba_and_nonlinear_effects(&full.model, &mut full.data, q, qd);
            full.mass.copy_from(m);
            full.nle.copy_from(nle);
            for i in 0..nv {
                full.momentum[i] = (0..nv).map(|j| full.mass[(i, j)] * qd[j]).sum();
            }
            if !self.started {
                // As if the model had been exact until now: no residual.
                full.input.fill(0.0);
                self.observer
                    .preset_momentum(full.input.as_slice(), full.momentum.as_slice());
                self.applied.copy_from(&full.nle);
            }
            full.input.copy_from(&self.applied);
            full.input -= &full.nle;
        }
        if !self.started {
            if self.full.is_none() {
                // As if the robot had been held at the start: the observer holds its gravity.
                self.observer.preset(self.start_disturbance.as_slice(), qd);
                self.applied.copy_from(&self.start_disturbance);
            }
            for f in &mut self.filters {
                f.reset();
            }
            self.started = true;
        }
        match self.full.as_ref() {
            Some(full) => self.observer.update_momentum(&full.input, &full.momentum),
            None => self.observer.update(&self.applied, qd),
        };
        let d = self.observer.estimate();
        let nominal = self.observer.nominal();

        // The outer law on every tracked coordinate (roll and pitch only when fully
        // actuated): the task-space law, or a PD per coordinate.
        let cascade = self.outer == OuterLoop::Cascade;
        if let Some(task) = self.task.as_mut() {
            task.command(q, qd, r, &mut self.a);
        } else {
            for i in 0..nv {
                if cascade && (i == 4 || i == 5) {
                    continue;
                }
                let mut e = r.q[i] - q[i];
                if (3..6).contains(&i) {
                    e = wrap_angle(e);
                }
                self.a[i] = self.loop_acceleration(i, r.qdd[i], e, r.qd[i] - qd[i]);
            }
        }
        if cascade {
            // The desired force (world) to a desired roll and pitch (Eq. 33-34), filtered; with
            // the full model its position rows without the roll and pitch accelerations (the
            // cascade makes them next).
            let force = match self.full.as_ref() {
                None => Vector3::new(
                    nominal[0] * self.a[0] + d[0],
                    nominal[1] * self.a[1] + d[1],
                    nominal[2] * self.a[2] + d[2],
                ),
                Some(full) => Vector3::from_fn(|i, _| {
                    let inertial: f64 = (0..nv)
                        .filter(|&j| j != 4 && j != 5)
                        .map(|j| full.mass[(i, j)] * self.a[j])
                        .sum();
                    inertial + full.nle[i] + d[i]
                }),
            };
            let min_up = 0.1 * nominal[2] * self.gravity;
            let (phi_raw, theta_raw) = desired_attitude(&force, q[3], self.max_tilt, min_up);
            let (theta_r, theta_rd, theta_rdd) = self.filters[0].update(theta_raw);
            let (phi_r, phi_rd, phi_rdd) = self.filters[1].update(phi_raw);
            self.a[4] = self.loop_acceleration(4, theta_rdd, theta_r - q[4], theta_rd - qd[4]);
            self.a[5] = self.loop_acceleration(5, phi_rdd, phi_r - q[5], phi_rd - qd[5]);
            self.attitude_reference = (phi_r, theta_r);
        } else {
            self.attitude_reference = (r.q[5], r.q[4]);
        }

        // tau = M_n a + d_hat (or M(q) a + C q_dot + G + d_hat); the base rows to a base
        // wrench, the joints' directly.
        match self.full.as_ref() {
            None => {
                for i in 0..nv {
                    self.tau[i] = nominal[i] * self.a[i] + d[i];
                }
            }
            Some(full) => {
                for i in 0..nv {
                    let inertial: f64 = (0..nv).map(|j| full.mass[(i, j)] * self.a[j]).sum();
                    self.tau[i] = inertial + full.nle[i] + d[i];
                }
            }
        }
        let trig = EulerTrig::new(q[3], q[4], q[5]);
        let rot = trig.rotation();
        let mut wrench: Vector6<f64> = base_wrench(&trig, &rot, self.tau.as_slice());
        if cascade {
            // Thrust along the body z that meets the world z force (the paper's).
            wrench[0] = 0.0;
            wrench[1] = 0.0;
            wrench[2] = self.tau[2] / rot[(2, 2)].max(0.2);
        }
        let report = self.allocator.allocate(&wrench);
        for (j, (e, limit)) in self.efforts.iter_mut().zip(&self.effort_limits).enumerate() {
            let t = self.tau[6 + j];
            *e = limit.map_or(t, |l| t.clamp(-l, l));
        }
        let base = generalized_of_wrench(&trig, &rot, &report.achieved);
        self.applied.as_mut_slice()[..6].copy_from_slice(&base);
        self.applied.as_mut_slice()[6..].copy_from_slice(&self.efforts);
        report
    }
}

/// The engine's loop of any robot runs it (`uam_sim::aerial_run`).
impl AerialController for AnyRobotController {
    fn name(&self) -> &str {
        self.name
    }

    fn home(&self) -> &[f64] {
        &self.home
    }

    fn step(
        &mut self,
        q: &[f64],
        qd: &[f64],
        reference: &AerialReference<'_>,
    ) -> AerialCommand<'_> {
        let report = self.step_toward(q, qd, reference);
        AerialCommand {
            thrusts: self.allocator.thrusts(),
            efforts: &self.efforts,
            saturated: report.saturated(),
        }
    }
}
