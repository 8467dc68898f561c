//! The hybrid-DOB controller (paper Fig. 4) with a fuzzy (DOb-FLC) or PD (DOb-PD) outer loop.
//!
//! One step, in order:
//! 1. the observer updates from the force applied over the last period and the new
//!    measurements (Eq. 40);
//! 2. the outer loops of x, y, z, psi, theta1, theta2 give commanded accelerations;
//! 3. x and y become `phi_des`, `theta_des` through Eq. 33-34, smoothed by a command filter,
//!    and the roll and pitch outer loops track them;
//! 4. `tau = M_n a_cmd + tau_dis_hat` (Eq. 39) on the six actuated coordinates is mapped to
//!    `u` through `B = H N` at the measured attitude, with saturation (see [`crate::allocation`]);
//! 5. the generalized force those `u` actually apply is kept for the next observer update.
//!
//! The controller never reads ground truth: only the [`Measurement`].

use nalgebra::Vector3;
use uam_model::actuation::generalized_forces_in;
use uam_model::math::wrap_angle;
use uam_model::{
    ControlOutput, Controller, Diagnostics, Measurement, Reference, SharedRobot, Vector8,
};

use crate::allocation::Allocator;
use crate::attitude::{CommandFilter, desired_attitude};
use crate::config::{ControllerConfig, ControllerKind, FuzzyGains, PdGains};
use crate::error::ControlError;
use crate::force_control::Admittance;
use crate::fuzzy;
use crate::observer::Observer;
use crate::task_space::{self, TaskSpaceLaw};

/// The outer loop of one coordinate set.
#[derive(Debug, Clone)]
enum OuterLoop {
    Fuzzy(FuzzyGains),
    Pd(PdGains),
}

impl OuterLoop {
    /// Feedback acceleration (m/s^2 or rad/s^2) of coordinate `i` for error `e` and rate `de`.
    fn feedback(&self, i: usize, e: f64, de: f64) -> f64 {
        match self {
            OuterLoop::Fuzzy(g) => g.k_u[i] * fuzzy::evaluate(g.k_e[i] * e, g.k_de[i] * de),
            OuterLoop::Pd(g) => g.kp[i] * e + g.kd[i] * de,
        }
    }
}

/// DOb-FLC, DOb-PD or DOb-Task (whose x, y, z, psi, theta1, theta2 loops are the task-space
/// law of [`crate::task_space`], its attitude loops DOb-PD's).
#[derive(Debug, Clone)]
pub struct DobController {
    kind: ControllerKind,
    outer: OuterLoop,
    task: Option<TaskSpaceLaw>,
    /// The force loop of a contact task ([`DobController::with_force`]).
    force: Option<Admittance>,
    observer: Observer,
    allocator: Allocator,
    nominal: Vector8,
    gravity: f64,
    max_tilt: f64,
    filters: [CommandFilter; 2],
    applied: Vector8,
    started: bool,
}

impl DobController {
    /// Builds the controller for `robot` at control period `dt` (s); the controller keeps no
    /// copy of the robot.
    pub fn new(
        robot: impl SharedRobot,
        config: &ControllerConfig,
        dt: f64,
    ) -> Result<Self, ControlError> {
        config.validate()?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(ControlError::InvalidConfig {
                field: "control period".into(),
                detail: format!("{dt} s must be positive"),
            });
        }
        let robot = robot.shared();
        let nominal = config.observer.nominal_for(&robot);
        let bandwidth = Vector8::from_column_slice(&config.observer.bandwidth);
        let outer = match config.kind {
            ControllerKind::DobFlc => OuterLoop::Fuzzy(config.fuzzy.clone()),
            ControllerKind::DobPd | ControllerKind::DobTask => OuterLoop::Pd(config.pd_gains()),
            #[cfg(feature = "test-controllers")]
            ControllerKind::DobPdSlow => {
                OuterLoop::Pd(crate::test_controllers::slow(&config.pd_gains()))
            }
        };
        let task = (config.kind == ControllerKind::DobTask).then(|| {
            TaskSpaceLaw::new(
                &robot,
                task_space::gains(&config.pd_gains()),
                task_space::acceleration_limits(&config.fuzzy),
            )
            .with_options(&config.task)
        });
        let filter = CommandFilter::new(config.attitude.filter_frequency, dt);
        Ok(Self {
            kind: config.kind,
            outer,
            task,
            force: None,
            observer: Observer::new(config.observer.q_filter, bandwidth, nominal, dt),
            allocator: Allocator::new(&robot),
            nominal,
            gravity: robot.gravity,
            max_tilt: config.attitude.max_tilt,
            filters: [filter; 2],
            applied: Vector8::zeros(),
            started: false,
        })
    }

    /// The controller with the force loop `force` on top of its outer loops
    /// ([`crate::force_control`]): the reference shifted along the task's normal by the
    /// admittance, from the measurement's wrist force.
    pub fn with_force(mut self, force: Admittance) -> Self {
        self.force = Some(force);
        self
    }

    /// Nominal inertias M_n.
    pub fn nominal_inertia(&self) -> &Vector8 {
        &self.nominal
    }
}

impl Controller for DobController {
    fn name(&self) -> &str {
        self.kind.name()
    }

    fn reset(&mut self) {
        self.observer.reset();
        for f in &mut self.filters {
            f.reset();
        }
        self.applied = Vector8::zeros();
        self.started = false;
        if let Some(f) = &mut self.force {
            f.reset();
        }
    }

    fn step(&mut self, m: &Measurement, r: &Reference) -> ControlOutput {
        // A contact task's force loop shifts the reference along its normal.
        let shifted = self.force.as_mut().map(|f| f.shift(m, r));
        let r = shifted.as_ref().unwrap_or(r);
        // The measured attitude's trigonometry, evaluated once for everything below.
        let attitude = m.attitude();
        let rb = attitude.rotation();
        let q = m.q();
        let qd = m.qd_in(&attitude);
        let acc = m.world_acceleration_in(&rb, self.gravity);
        if !self.started {
            // Start as if hovering: the observer holds the nominal weight on z.
            let mut d0 = Vector8::zeros();
            d0[2] = self.nominal[2] * self.gravity;
            self.observer.preset(&d0, &qd);
            self.applied = d0;
            self.started = true;
        }
        let mut qdd_meas = Vector8::zeros();
        qdd_meas.fixed_rows_mut::<3>(0).copy_from(&acc);
        let d = *self.observer.update(&self.applied, &qdd_meas, &qd);

        // Outer loops of the directly tracked coordinates, or the task-space law in their place.
        let mut a = Vector8::zeros();
        if let Some(task) = &self.task {
            a = task.command(&q, &qd, r).acceleration;
        } else {
            for i in [0, 1, 2, 3, 6, 7] {
                let mut e = r.q[i] - q[i];
                if i == 3 {
                    e = wrap_angle(e);
                }
                a[i] = r.qdd[i] + self.outer.feedback(i, e, r.qd[i] - qd[i]);
            }
        }
        // x, y -> phi_des, theta_des (Eq. 33-34).
        let force = Vector3::new(
            self.nominal[0] * a[0] + d[0],
            self.nominal[1] * a[1] + d[1],
            self.nominal[2] * a[2] + d[2],
        );
        let min_up = 0.1 * self.nominal[2] * self.gravity;
        let (phi_raw, theta_raw) = desired_attitude(&force, q[3], self.max_tilt, min_up);
        let (theta_r, theta_rd, theta_rdd) = self.filters[0].update(theta_raw);
        let (phi_r, phi_rd, phi_rdd) = self.filters[1].update(phi_raw);
        a[4] = theta_rdd + self.outer.feedback(4, theta_r - q[4], theta_rd - qd[4]);
        a[5] = phi_rdd + self.outer.feedback(5, phi_r - q[5], phi_rd - qd[5]);

        // Eq. 39 on the actuated coordinates, mapped through B(q) at the measured attitude.
        let tau = self.nominal.component_mul(&a) + d;
        let thrust = tau[2] / rb[(2, 2)].max(0.2);
        let (sth, cth) = attitude.theta;
        let (sph, cph) = attitude.phi;
        // Solve W^T tau_b = [tau_psi, tau_theta, tau_phi] for the body torque.
        let tau_bx = tau[5];
        let k = (tau[3] + sth * tau_bx) / cth;
        let tau_b = Vector3::new(tau_bx, cph * tau[4] + sph * k, -sph * tau[4] + cph * k);
        let alloc = self.allocator.allocate(thrust, &tau_b, [tau[6], tau[7]]);
        self.applied = generalized_forces_in(
            self.allocator.rotors(),
            &rb,
            &attitude.rates_to_body(),
            &alloc.u,
            1.0,
        );

        ControlOutput {
            u: alloc.u,
            diagnostics: Diagnostics {
                disturbance: d,
                applied: self.applied,
                acceleration: a,
                phi_des: phi_r,
                theta_des: theta_r,
                saturated: alloc.saturated,
            },
        }
    }
}
