//! Actuator dynamics in front of any [`Plant`]: rotor speeds and joint torques that lag their
//! commands, and a command delay of whole control periods (scene `actuators = "dynamic"`).
//!
//! Each control period, in this order:
//! 1. **delay**: the command `u = [F1..F4, tau_m1, tau_m2]` (N, N m) of `N` periods ago comes out
//!    of the delay line ([`CommandDelay`]);
//! 2. **limits**: it is clamped to the robot's actuator limits ([`RobotModel::clamp_inputs`]:
//!    the thrust range, the joints' effort limits), the same clamp the inner plant applies;
//! 3. **motors**: each rotor's speed command is the speed of its thrust
//!    ([`uam_model::rotor::Rotor::speed`]) within `[speed of thrust_min, speed_max]`; the speed
//!    follows it through the first-order lag of [`uam_model::motor`] over the period, and the
//!    rotor's thrust is `K_F Omega^2` of the speed reached at the period's end;
//! 4. **servos**: each joint torque follows its command through the lag of
//!    [`uam_model::servo`], cut where it would drive the joint (at its rate at the period's
//!    start) past its URDF speed limit;
//! 5. **inner plant**: the thrusts and torques actually produced go to the inner plant, which
//!    clamps them again (they are within the limits already) and multiplies them by its
//!    actuator effectiveness ([`Plant::set_actuator_scale`], the paper's actuator loss): the
//!    loss scales what the motors produce. The inner plant derives the drag torques and the
//!    rotors' gyroscopic torque from the thrusts it is given, so they follow the actual speeds.
//!
//! The run starts in steady state on its first command: the delay line is filled with it and
//! the motors and servos start at its speeds and torques (a robot starting in hover is already
//! spinning). Where a rotor's speed equals the speed of its command, the command's thrust
//! itself is passed on (the same number `K_F Omega^2` gives, without its rounding): with zero
//! time constants and no delay the wrapper reproduces the inner plant's run bit for bit (while
//! the joints stay below their speed limits).

use uam_model::command_delay::CommandDelay;
use uam_model::kinematics::StateFrames;
use uam_model::math::Vector6;
use uam_model::motor::{Motor, MotorParams};
use uam_model::record::RotorSpeeds;
use uam_model::servo::{Servo, ServoParams};
use uam_model::{RobotModel, RotorSet};

use crate::error::SimError;
use crate::plant::{GripperCommand, Plant, PlantInput, PlantState};

/// The most control periods a command may be delayed.
pub const MAX_COMMAND_DELAY: usize = 1000;

/// Everything the actuator dynamics need of the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorModel {
    /// The rotor motors.
    pub motors: MotorParams,
    /// The arm joints' servos.
    pub servos: ServoParams,
    /// The command delay (control periods, at most [`MAX_COMMAND_DELAY`]).
    pub command_delay: usize,
}

impl ActuatorModel {
    /// The robot's actuator dynamics (robot data `[rotors.dynamics]` and `[servos]`) with a
    /// delay of `command_delay` periods; an error naming what the robot data file lacks.
    pub fn of_robot(robot: &RobotModel, command_delay: usize) -> Result<Self, SimError> {
        let missing = |table: &str| SimError::InvalidConfig {
            field: "actuators".into(),
            detail: format!(
                "\"dynamic\" needs the robot data file's [{table}] table, which robot `{}` lacks",
                robot.name
            ),
        };
        if command_delay > MAX_COMMAND_DELAY {
            return Err(SimError::InvalidConfig {
                field: "command_delay".into(),
                detail: format!(
                    "{command_delay} periods: at most {MAX_COMMAND_DELAY} control periods"
                ),
            });
        }
        Ok(Self {
            motors: robot
                .rotors
                .dynamics
                .ok_or_else(|| missing("rotors.dynamics"))?,
            servos: robot.servos.ok_or_else(|| missing("servos"))?,
            command_delay,
        })
    }
}

/// A plant behind actuator dynamics (see the module docs).
pub struct ActuatedPlant<P> {
    inner: P,
    rotors: RotorSet,
    /// Input limits `(lower, upper)` of `u`.
    limits: [(f64, f64); 6],
    model: ActuatorModel,
    /// Joint speed limits (rad/s) of joint 1 and joint 2.
    joint_speed: [f64; 2],
    delay: CommandDelay<Vector6>,
    /// The motors and servos, from the first command on.
    actuators: Option<([Motor; 4], [Servo; 2])>,
    /// The inner plant's state now.
    state: PlantState,
    speeds: Option<RotorSpeeds>,
}

impl<P: Plant> ActuatedPlant<P> {
    /// `inner` behind the actuator dynamics `model` of `robot`.
    pub fn new(robot: &RobotModel, inner: P, model: ActuatorModel) -> Self {
        let state = inner.state();
        let [l1, l2] = robot.arm_limits();
        Self {
            inner,
            rotors: robot.rotors.clone(),
            limits: robot.input_limits(),
            joint_speed: [l1.velocity, l2.velocity],
            delay: CommandDelay::new(model.command_delay),
            model,
            actuators: None,
            state,
            speeds: None,
        }
    }

    /// The inner plant.
    pub fn inner(&self) -> &P {
        &self.inner
    }

    /// The rotor speeds of the last period (`None` before the first).
    pub fn rotor_speeds(&self) -> Option<RotorSpeeds> {
        self.speeds
    }

    fn clamp(&self, u: &Vector6) -> Vector6 {
        Vector6::from_fn(|i, _| u[i].clamp(self.limits[i].0, self.limits[i].1))
    }

    /// The motors and servos at steady state on `u` (clamped).
    fn start(&self, u: &Vector6) -> ([Motor; 4], [Servo; 2]) {
        let r = &self.rotors;
        let motors = std::array::from_fn(|j| {
            let rotor = &r.rotors[j];
            Motor::new(
                self.model.motors,
                rotor.speed(r.thrust_min),
                rotor.speed(u[j]),
            )
        });
        let servos = std::array::from_fn(|k| {
            Servo::new(
                self.model.servos,
                self.limits[4 + k].1,
                self.joint_speed[k],
                u[4 + k],
            )
        });
        (motors, servos)
    }

    fn with_speeds(&self, mut s: PlantState) -> PlantState {
        s.rotor_speeds = self.speeds;
        s
    }
}

impl<P: Plant> Plant for ActuatedPlant<P> {
    fn state(&self) -> PlantState {
        self.with_speeds(self.state)
    }

    fn set_actuator_scale(&mut self, scale: f64) {
        self.inner.set_actuator_scale(scale);
        self.state = self.inner.state();
    }

    fn command_gripper(&mut self, command: GripperCommand) {
        self.inner.command_gripper(command);
        self.state = self.inner.state();
    }

    fn step(&mut self, input: &PlantInput, dt: f64) -> Result<PlantState, SimError> {
        let delayed = self.delay.push(input.u);
        let u = self.clamp(&delayed);
        let (mut motors, mut servos) = match self.actuators.take() {
            Some(a) => a,
            None => self.start(&u),
        };
        let mut produced = u;
        let mut commanded = [0.0; 4];
        let mut actual = [0.0; 4];
        for (j, m) in motors.iter_mut().enumerate() {
            let rotor = &self.rotors.rotors[j];
            let speed = rotor.speed(u[j]);
            commanded[j] = m.limit(speed);
            actual[j] = m.step(speed, dt);
            if actual[j] != speed {
                produced[j] = rotor.thrust(actual[j]);
            }
        }
        let qd = self.state.truth.qd;
        for (k, s) in servos.iter_mut().enumerate() {
            produced[4 + k] = s.step(u[4 + k], qd[6 + k], dt);
        }
        self.actuators = Some((motors, servos));
        self.speeds = Some(RotorSpeeds { commanded, actual });
        let state = self.inner.step(
            &PlantInput {
                u: produced,
                wind: input.wind,
            },
            dt,
        )?;
        self.state = state;
        Ok(self.with_speeds(state))
    }

    fn frames(&self) -> Option<&StateFrames> {
        self.inner.frames()
    }
}
