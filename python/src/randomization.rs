//! Domain randomization of the grasp task (`randomize=` of `uam.gym.AerialGraspEnv` and
//! `uam.VecEnv`): ranges of the payload, the robot's mass properties, the rotors' thrust
//! coefficients, the motor time constant, the wind, the sensor noise and the start pose, one
//! uniform draw of each at every reset from a stream of the episode's seed, so an episode is
//! reproducible from its seed alone and each copy of a batch draws its own without Python.
//!
//! The draws change the plant only: the controller and the reference keep the scene's nominal
//! robot (`uam_run::simulate::build_with`), so a heavier robot is a model error the built-in
//! controller (or a policy) must reject.

use std::sync::Arc;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use uam_model::RobotModel;
use uam_model::kinematics::StateFrames;
use uam_model::rng::Rng;
use uam_model::robot::Body;
use uam_run::scene::SensingKind;
use uam_run::simulate::Prepared;
use uam_sim::{GripperCommand, Plant, PlantInput, PlantState, SimError};

use crate::sim::Live;

/// The stream of the episode's seed the draws come from ("RAND").
const STREAM: u64 = 0x5241_4E44;

/// A randomized quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Key {
    PayloadMass,
    PayloadSize,
    MassScale,
    ThrustScale,
    MotorTimeConstant,
    WindMeanSpeed,
    WindGustStd,
    WindDirection,
    NoiseMean,
    NoiseStd,
    StartPosition,
    StartYaw,
}

/// What a key is: its name, how many independent draws it makes, and the values it allows.
struct Spec {
    key: Key,
    name: &'static str,
    /// Independent draws from the one range (per body, per rotor, per axis).
    width: usize,
    /// The smallest value allowed, and whether it is allowed itself.
    min: f64,
    min_allowed: bool,
    max: f64,
    /// What the values mean, for messages.
    what: &'static str,
}

/// Every key, in the order of the draws (a key's draws do not depend on which others are
/// given: every key's uniform numbers are drawn at each reset).
const SPECS: [Spec; 12] = [
    Spec {
        key: Key::PayloadMass,
        name: "payload.mass",
        width: 1,
        min: 0.0,
        min_allowed: false,
        max: f64::INFINITY,
        what: "kg, > 0",
    },
    Spec {
        key: Key::PayloadSize,
        name: "payload.size",
        width: 1,
        min: 0.0,
        min_allowed: false,
        max: f64::INFINITY,
        what: "m, > 0",
    },
    Spec {
        key: Key::MassScale,
        name: "robot.mass_scale",
        width: 3,
        min: 0.0,
        min_allowed: false,
        max: f64::INFINITY,
        what: "a factor on each body's mass and inertia (base, link 1, link 2), > 0",
    },
    Spec {
        key: Key::ThrustScale,
        name: "rotors.thrust_scale",
        width: 4,
        min: 0.0,
        min_allowed: false,
        max: f64::INFINITY,
        what: "a factor on each rotor's thrust coefficient, > 0",
    },
    Spec {
        key: Key::MotorTimeConstant,
        name: "motor_time_constant",
        width: 1,
        min: 0.0,
        min_allowed: true,
        max: 1.0,
        what: "s, in [0, 1]",
    },
    Spec {
        key: Key::WindMeanSpeed,
        name: "wind.mean_speed",
        width: 1,
        min: 0.0,
        min_allowed: true,
        max: f64::INFINITY,
        what: "m/s, >= 0",
    },
    Spec {
        key: Key::WindGustStd,
        name: "wind.gust_std",
        width: 1,
        min: 0.0,
        min_allowed: true,
        max: f64::INFINITY,
        what: "m/s, >= 0",
    },
    Spec {
        key: Key::WindDirection,
        name: "wind.direction",
        width: 1,
        min: f64::NEG_INFINITY,
        min_allowed: false,
        max: f64::INFINITY,
        what: "rad added to the scene's direction profile",
    },
    Spec {
        key: Key::NoiseMean,
        name: "noise.mean",
        width: 1,
        min: f64::NEG_INFINITY,
        min_allowed: false,
        max: f64::INFINITY,
        what: "the sensor noise's mean",
    },
    Spec {
        key: Key::NoiseStd,
        name: "noise.std",
        width: 1,
        min: 0.0,
        min_allowed: true,
        max: f64::INFINITY,
        what: "the sensor noise's standard deviation, >= 0",
    },
    Spec {
        key: Key::StartPosition,
        name: "start.position",
        width: 3,
        min: f64::NEG_INFINITY,
        min_allowed: false,
        max: f64::INFINITY,
        what: "m added to each of x, y, z of the start pose",
    },
    Spec {
        key: Key::StartYaw,
        name: "start.yaw",
        width: 1,
        min: f64::NEG_INFINITY,
        min_allowed: false,
        max: f64::INFINITY,
        what: "rad added to the start pose's yaw",
    },
];

/// The draws of every key per reset.
const DRAWS: usize = {
    let mut n = 0;
    let mut i = 0;
    while i < SPECS.len() {
        n += SPECS[i].width;
        i += 1;
    }
    n
};

/// The ranges given, checked against the scene.
#[derive(Debug, Clone, Default)]
pub(crate) struct Randomization {
    /// `(index into SPECS, low, high)`, in the order of `SPECS`.
    ranges: Vec<(usize, f64, f64)>,
}

/// Every key's name, for messages.
fn key_names() -> String {
    let names: Vec<String> = SPECS.iter().map(|s| format!("`{}`", s.name)).collect();
    names.join(", ")
}

impl Randomization {
    /// Checks `ranges` (`{key: (low, high)}`) against `p`'s scene: every key known, every range
    /// two finite numbers with low <= high in the key's domain, and the scene able to take the
    /// key (a payload, a wind, dynamic actuators, the paper's sensors). Errors name the key.
    pub(crate) fn parse(ranges: &Bound<'_, PyDict>, p: &Prepared) -> PyResult<Self> {
        let mut given: Vec<(usize, f64, f64)> = Vec::new();
        for (k, v) in ranges.iter() {
            let name: String = k.extract().map_err(|_| {
                PyValueError::new_err(format!(
                    "randomize: key {}: expected a string",
                    k.repr().map_or_else(|_| "?".into(), |r| r.to_string())
                ))
            })?;
            let i = SPECS.iter().position(|s| s.name == name).ok_or_else(|| {
                PyValueError::new_err(format!(
                    "randomize: unknown key `{name}`: expected one of {}",
                    key_names()
                ))
            })?;
            let spec = &SPECS[i];
            let bad = |why: String| {
                PyValueError::new_err(format!("randomize[`{name}`]: {why} ({})", spec.what))
            };
            let pair: Vec<f64> = v
                .extract()
                .map_err(|_| bad("expected a range (low, high) of two numbers".into()))?;
            let &[lo, hi] = pair.as_slice() else {
                return Err(bad(format!(
                    "{} numbers, expected a range (low, high) of two",
                    pair.len()
                )));
            };
            if !(lo.is_finite() && hi.is_finite()) {
                return Err(bad(format!("({lo}, {hi}) must be finite")));
            }
            if lo > hi {
                return Err(bad(format!("({lo}, {hi}): low must be <= high")));
            }
            let below = if spec.min_allowed {
                lo < spec.min
            } else {
                lo <= spec.min
            };
            if below || hi > spec.max {
                return Err(bad(format!("({lo}, {hi}) is out of range")));
            }
            let s = &p.scene;
            let needs = match spec.key {
                Key::PayloadMass | Key::PayloadSize if s.payload.is_none() => {
                    Some("the scene has no payload")
                }
                Key::MotorTimeConstant if !s.actuators.is_dynamic() => {
                    Some("needs the scene's `actuators = \"dynamic\"`")
                }
                Key::WindMeanSpeed | Key::WindGustStd | Key::WindDirection if s.wind.is_none() => {
                    Some("the scene has no [wind]")
                }
                Key::NoiseMean | Key::NoiseStd if s.sensing != SensingKind::Paper => {
                    Some("needs the scene's `sensing = \"paper\"`")
                }
                _ => None,
            };
            if let Some(why) = needs {
                return Err(PyValueError::new_err(format!("randomize[`{name}`]: {why}")));
            }
            given.push((i, lo, hi));
        }
        given.sort_by_key(|g| g.0);
        Ok(Self { ranges: given })
    }

    /// Whether no key is given.
    pub(crate) fn is_empty(&self) -> bool {
        self.ranges.is_empty()
    }

    /// The recorded draws: `(name, width)` of each given key, in the order of
    /// [`Self::draw`]'s values.
    pub(crate) fn names(&self) -> Vec<(&'static str, usize)> {
        self.ranges
            .iter()
            .map(|&(i, _, _)| (SPECS[i].name, SPECS[i].width))
            .collect()
    }

    /// Numbers a reset records (the sum of the given keys' widths).
    pub(crate) fn len(&self) -> usize {
        self.ranges.iter().map(|&(i, _, _)| SPECS[i].width).sum()
    }

    /// The values of the episode with `seed`: every given key's draws, uniform in its range,
    /// in the order of [`Self::names`].
    pub(crate) fn draw(&self, seed: u64) -> Vec<f64> {
        let mut rng = Rng::stream(seed, STREAM);
        let uniform: Vec<f64> = (0..DRAWS).map(|_| rng.uniform()).collect();
        let mut out = Vec::with_capacity(self.len());
        for &(i, lo, hi) in &self.ranges {
            let offset: usize = SPECS[..i].iter().map(|s| s.width).sum();
            for u in &uniform[offset..offset + SPECS[i].width] {
                out.push(lo + (hi - lo) * u);
            }
        }
        out
    }

    /// The episode of `p` (already with its seed) with `values` ([`Self::draw`]) applied:
    /// the scene's numbers changed, the plant's robot rescaled, the thrusts scaled.
    pub(crate) fn start(
        &self,
        mut p: Prepared,
        values: &[f64],
    ) -> anyhow::Result<(Prepared, Live)> {
        let mut plant_robot: Option<RobotModel> = None;
        let mut thrust = None;
        let mut at = 0;
        for &(i, _, _) in &self.ranges {
            let spec = &SPECS[i];
            let v = &values[at..at + spec.width];
            at += spec.width;
            let s = &mut p.scene;
            match spec.key {
                Key::PayloadMass => {
                    if let Some(pl) = s.payload.as_mut() {
                        pl.mass = v[0];
                    }
                }
                Key::PayloadSize => {
                    if let Some(pl) = s.payload.as_mut() {
                        pl.size = v[0];
                    }
                }
                Key::MassScale => {
                    let r = plant_robot.get_or_insert_with(|| (*p.robot).clone());
                    scale_masses(r, [v[0], v[1], v[2]]);
                }
                Key::ThrustScale => thrust = Some([v[0], v[1], v[2], v[3]]),
                Key::MotorTimeConstant => s.motor_time_constant = Some(v[0]),
                Key::WindMeanSpeed => {
                    if let Some(w) = s.wind.as_mut() {
                        w.mean_speed = v[0];
                    }
                }
                Key::WindGustStd => {
                    if let Some(w) = s.wind.as_mut() {
                        w.gust_std = v[0];
                    }
                }
                Key::WindDirection => {
                    if let Some(w) = s.wind.as_mut() {
                        for point in &mut w.direction {
                            point[1] += v[0];
                        }
                    }
                }
                Key::NoiseMean => s.noise.mean = v[0],
                Key::NoiseStd => s.noise.std = v[0],
                Key::StartPosition => {
                    for axis in 0..3 {
                        p.q0[axis] += v[axis];
                    }
                }
                Key::StartYaw => p.q0[3] += v[0],
            }
        }
        let robot = plant_robot.map_or_else(|| Arc::clone(&p.robot), Arc::new);
        let live = Live::start_with(&p, &robot, |engine| with_thrust_scale(engine, thrust))?;
        Ok((p, live))
    }
}

/// Scales each body's mass and inertia by its factor (base, link 1, link 2), in the reduced
/// model's bodies and in every URDF link of the body alike (so both engines see it); the
/// centres of mass stay where they are.
fn scale_masses(r: &mut RobotModel, factor: [f64; 3]) {
    let index = |b: Body| match b {
        Body::Base => 0,
        Body::Link1 => 1,
        Body::Link2 => 2,
    };
    for (body, f) in r.bodies.iter_mut().zip(factor) {
        body.mass *= f;
        body.inertia *= f;
    }
    for (link, &b) in r.links.iter_mut().zip(&r.link_body) {
        if let Some(inertial) = link.inertial.as_mut() {
            let f = factor[index(b)];
            inertial.mass *= f;
            inertial.inertia *= f;
        }
    }
}

/// `engine` behind [`ThrustScaled`] where there are thrust scales.
fn with_thrust_scale(engine: Box<dyn Plant>, scale: Option<[f64; 4]>) -> Box<dyn Plant> {
    match scale {
        Some(scale) => Box::new(ThrustScaled {
            inner: engine,
            scale,
        }),
        None => engine,
    }
}

/// The engine with each rotor's thrust scaled (its thrust coefficient's draw over the
/// nominal one: the command was a speed for the nominal rotor); the engine then clamps to the
/// thrust limits as it does any command.
struct ThrustScaled {
    inner: Box<dyn Plant>,
    scale: [f64; 4],
}

impl Plant for ThrustScaled {
    fn state(&self) -> PlantState {
        self.inner.state()
    }
    fn set_actuator_scale(&mut self, scale: f64) {
        self.inner.set_actuator_scale(scale);
    }
    fn command_gripper(&mut self, command: GripperCommand) {
        self.inner.command_gripper(command);
    }
    fn step(&mut self, input: &PlantInput, dt: f64) -> Result<PlantState, SimError> {
        let mut scaled = *input;
        for (u, s) in scaled.u.iter_mut().zip(self.scale) {
            *u *= s;
        }
        self.inner.step(&scaled, dt)
    }
    fn frames(&self) -> Option<&StateFrames> {
        self.inner.frames()
    }
}
