//! The engine seam of any aerial robot ([`AerialRobot`]): [`AerialEngine`], one control period
//! of the robot under held thrusts and joint efforts in the scene's physics steps, its state
//! read in the model's coordinates. Two engines implement it: [`AnalyticAerial`], the generic
//! analytic plant ([`AerialPlant`], RK4), and [`RapierAerial`], the robot's Rapier multibody
//! ([`AerialWorld`]). The loop of any robot ([`crate::aerial_run`]) runs either as a trait
//! object.

use std::sync::Arc;

use nalgebra::{Vector3, Vector6};
use uam_model::aerial_plant::{AerialInput, AerialPlant, AerialPlantError};
use uam_model::aerial_robot::AerialRobot;
use uam_model::math::rotation_zyx;

use crate::aerial_world::{AerialWorld, AerialWorldOptions};
use crate::config::PhysicsConfig;
use crate::error::SimError;

/// An engine that flies any aerial robot, one control period at a time.
pub trait AerialEngine: Send {
    /// The engine's name as a scene's `engine` key writes it (`analytic`, `rapier`).
    fn name(&self) -> &'static str;
    /// Simulated time (s).
    fn time(&self) -> f64;
    /// Writes the state `q`, `q_dot` (dim nv each, the model's coordinates; `psi` as the
    /// engine keeps it) into `q` and `qd`.
    fn state(&self, q: &mut [f64], qd: &mut [f64]);
    /// Advances by `period` (s, a whole number of the engine's physics steps) with `thrusts`
    /// (N, one per rotor), `efforts` (N m or N, one per joint coordinate) and `base_force`
    /// (N, world frame, at the base origin: the wind's, as the paper robot's engines put it)
    /// held. A state that the engine cannot continue from (non-finite, a singular mass matrix)
    /// is [`SimError::Diverged`].
    fn advance(
        &mut self,
        thrusts: &[f64],
        efforts: &[f64],
        base_force: &Vector3<f64>,
        period: f64,
    ) -> Result<(), SimError>;
}

/// Physics steps of `dt` (s) in one `period` (s): refused unless a whole number.
pub fn physics_steps(period: f64, dt: f64) -> Result<usize, SimError> {
    let n = (period / dt).round();
    if !(n >= 1.0 && (n * dt - period).abs() <= 1e-9 * period) {
        return Err(SimError::InvalidConfig {
            field: "physics.dt".into(),
            detail: format!("{dt} s does not divide the control period {period} s"),
        });
    }
    Ok(n as usize)
}

/// The generic analytic plant as an engine: RK4 at the physics step.
#[derive(Debug, Clone)]
pub struct AnalyticAerial {
    plant: AerialPlant,
    dt: f64,
}

impl AnalyticAerial {
    /// `robot` at rest at `q0` (dim nv), integrated at `physics.dt`.
    pub fn new(
        robot: Arc<AerialRobot>,
        q0: &[f64],
        physics: &PhysicsConfig,
    ) -> Result<Self, SimError> {
        let plant = AerialPlant::new(robot, q0).map_err(|e| SimError::Build {
            detail: format!("the generic analytic plant: {e}"),
        })?;
        Ok(Self {
            plant,
            dt: physics.dt,
        })
    }
}

impl AerialEngine for AnalyticAerial {
    fn name(&self) -> &'static str {
        "analytic"
    }

    fn time(&self) -> f64 {
        self.plant.time()
    }

    fn state(&self, q: &mut [f64], qd: &mut [f64]) {
        q.copy_from_slice(self.plant.q().as_slice());
        qd.copy_from_slice(self.plant.qd().as_slice());
    }

    fn advance(
        &mut self,
        thrusts: &[f64],
        efforts: &[f64],
        base_force: &Vector3<f64>,
        period: f64,
    ) -> Result<(), SimError> {
        let windy = *base_force != Vector3::zeros();
        for _ in 0..physics_steps(period, self.dt)? {
            // The world force held at the base origin: in the base frame at the step's start.
            let wrench = windy.then(|| {
                let q = self.plant.q();
                let f = rotation_zyx(q[3], q[4], q[5]).transpose() * base_force;
                Vector6::new(f.x, f.y, f.z, 0.0, 0.0, 0.0)
            });
            let input = AerialInput {
                thrusts,
                joints: efforts,
                external: None,
                base_wrench: wrench.as_ref(),
            };
            self.plant.step(&input, self.dt).map_err(|e| match e {
                AerialPlantError::SingularMassMatrix { time }
                | AerialPlantError::NonFiniteState { time, .. } => SimError::Diverged {
                    time,
                    reason: e.to_string(),
                },
                other => SimError::InvalidConfig {
                    field: "inputs".into(),
                    detail: other.to_string(),
                },
            })?;
        }
        Ok(())
    }
}

/// The robot's Rapier multibody as an engine ([`AerialWorld`], colliders from the URDF where
/// asked for; there is no ground or other body in its world).
pub struct RapierAerial {
    world: AerialWorld,
    dt: f64,
    time: f64,
}

impl std::fmt::Debug for RapierAerial {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RapierAerial")
            .field("world", &self.world)
            .field("time", &self.time)
            .finish_non_exhaustive()
    }
}

impl RapierAerial {
    /// `robot` at rest at `q0` (dim nv) in its own world, stepped at `physics.dt`.
    pub fn new(
        robot: &AerialRobot,
        q0: &[f64],
        physics: &PhysicsConfig,
        colliders: bool,
    ) -> Result<Self, SimError> {
        let options = AerialWorldOptions {
            physics: physics.clone(),
            colliders,
            ..AerialWorldOptions::default()
        };
        let world = AerialWorld::new(robot, q0, &options)?;
        Ok(Self {
            world,
            dt: physics.dt,
            time: 0.0,
        })
    }
}

impl AerialEngine for RapierAerial {
    fn name(&self) -> &'static str {
        "rapier"
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn state(&self, q: &mut [f64], qd: &mut [f64]) {
        self.world.state_into(q, qd);
    }

    fn advance(
        &mut self,
        thrusts: &[f64],
        efforts: &[f64],
        base_force: &Vector3<f64>,
        period: f64,
    ) -> Result<(), SimError> {
        let steps = physics_steps(period, self.dt)?;
        let windy = *base_force != Vector3::zeros();
        for _ in 0..steps {
            self.world.apply_coordinate_inputs(thrusts, efforts);
            if windy {
                self.world.add_base_force(base_force);
            }
            self.world.step();
        }
        self.time += steps as f64 * self.dt;
        Ok(())
    }
}
