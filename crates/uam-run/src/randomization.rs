//! Domain randomization: ranges of the payload, the robot's mass properties, the rotors' thrust
//! coefficients, the motor time constant, the wind, the sensor noise and the start pose, given
//! in a scene's `[randomize]` table or by the Python package's `randomize=` argument. One
//! uniform draw of each key per episode from a stream of the episode's seed, so an episode is
//! reproducible from its seed alone (a `uam run`, a study's run and a Python copy with the same
//! seed draw the same values), and each key's draws do not depend on which other keys are
//! given.
//!
//! The draws change the plant only: the controller and the reference keep the scene's nominal
//! robot ([`crate::simulate::build_with`]), so a heavier robot is a model error the built-in
//! controller (or a policy) must reject.

use std::collections::BTreeMap;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use uam_model::RobotModel;
use uam_model::rng::Rng;
use uam_model::robot::Body;
use uam_sim::Plant;
use uam_sim::thrust_scaled::ThrustScaled;

use crate::scene::{FieldError, Scene, SensingKind};
use crate::simulate::Prepared;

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
/// A key of a scene value (`payload.mass`, `wind.mean_speed`, ...) has no domain here: each
/// end of its range goes through that value's own check ([`check_end`]), so the rule lives
/// in one place. The others (factors and offsets that no scene key holds) have theirs here.
struct Spec {
    key: Key,
    name: &'static str,
    /// Independent draws from the one range (per body, per rotor, per axis).
    width: usize,
    /// The smallest and largest value allowed (both allowed themselves).
    min: f64,
    max: f64,
    /// What the values mean, for messages.
    what: &'static str,
}

/// The range of a factor on a physical property of the plant (`robot.mass_scale`,
/// `rotors.thrust_scale`): a factor of two either way. Beyond, the controller's nominal model
/// is no longer a model of this robot, and a rotor would exceed the thrust its input limit
/// allows (the same upper bound as `actuator_loss.scale`).
pub const SCALE_RANGE: (f64, f64) = (0.5, 2.0);

/// Every key, in the order of the draws (every key's uniform numbers are drawn at each
/// episode, given or not).
const SPECS: [Spec; 12] = [
    Spec {
        key: Key::PayloadMass,
        name: "payload.mass",
        width: 1,
        min: f64::NEG_INFINITY,
        max: f64::INFINITY,
        what: "kg, > 0",
    },
    Spec {
        key: Key::PayloadSize,
        name: "payload.size",
        width: 1,
        min: f64::NEG_INFINITY,
        max: f64::INFINITY,
        what: "m, > 0",
    },
    Spec {
        key: Key::MassScale,
        name: "robot.mass_scale",
        width: 3,
        min: SCALE_RANGE.0,
        max: SCALE_RANGE.1,
        what: "a factor on each body's mass and inertia (base, link 1, link 2), in [0.5, 2]",
    },
    Spec {
        key: Key::ThrustScale,
        name: "rotors.thrust_scale",
        width: 4,
        min: SCALE_RANGE.0,
        max: SCALE_RANGE.1,
        what: "a factor on each rotor's thrust coefficient, in [0.5, 2]",
    },
    Spec {
        key: Key::MotorTimeConstant,
        name: "motor_time_constant",
        width: 1,
        min: f64::NEG_INFINITY,
        max: f64::INFINITY,
        what: "s, in [0, 1]",
    },
    Spec {
        key: Key::WindMeanSpeed,
        name: "wind.mean_speed",
        width: 1,
        min: f64::NEG_INFINITY,
        max: f64::INFINITY,
        what: "m/s, in [0, 35]",
    },
    Spec {
        key: Key::WindGustStd,
        name: "wind.gust_std",
        width: 1,
        min: f64::NEG_INFINITY,
        max: f64::INFINITY,
        what: "m/s, in [0, 35]",
    },
    Spec {
        key: Key::WindDirection,
        name: "wind.direction",
        width: 1,
        min: -std::f64::consts::PI,
        max: std::f64::consts::PI,
        what: "rad added to the scene's direction profile, in [-pi, pi]",
    },
    Spec {
        key: Key::NoiseMean,
        name: "noise.mean",
        width: 1,
        min: f64::NEG_INFINITY,
        max: f64::INFINITY,
        what: "the sensor noise's mean",
    },
    Spec {
        key: Key::NoiseStd,
        name: "noise.std",
        width: 1,
        min: f64::NEG_INFINITY,
        max: f64::INFINITY,
        what: "the sensor noise's standard deviation, >= 0",
    },
    Spec {
        key: Key::StartPosition,
        name: "start.position",
        width: 3,
        min: f64::NEG_INFINITY,
        max: f64::INFINITY,
        what: "m added to each of x, y, z of the start pose",
    },
    Spec {
        key: Key::StartYaw,
        name: "start.yaw",
        width: 1,
        min: -std::f64::consts::PI,
        max: std::f64::consts::PI,
        what: "rad added to the start pose's yaw",
    },
];

/// The draws of every key per episode.
const DRAWS: usize = {
    let mut n = 0;
    let mut i = 0;
    while i < SPECS.len() {
        n += SPECS[i].width;
        i += 1;
    }
    n
};

/// Every key's name, for messages: `` `payload.mass`, `payload.size`, ... ``.
pub fn key_names() -> String {
    let names: Vec<String> = SPECS.iter().map(|s| format!("`{}`", s.name)).collect();
    names.join(", ")
}

/// Why a range was refused.
#[derive(Debug, Clone, PartialEq)]
pub enum RangeError {
    /// No such key.
    Unknown {
        /// The key as given.
        key: String,
    },
    /// The range itself is wrong (`why`), for a key whose values mean `what`.
    Range {
        /// The key.
        key: String,
        /// What is wrong.
        why: String,
        /// What the key's values mean (`kg, > 0`).
        what: &'static str,
    },
    /// The scene cannot take the key (no payload, no wind, ...).
    Scene {
        /// The key.
        key: String,
        /// What the scene lacks.
        why: &'static str,
    },
}

impl RangeError {
    /// The key at fault.
    pub fn key(&self) -> &str {
        match self {
            RangeError::Unknown { key }
            | RangeError::Range { key, .. }
            | RangeError::Scene { key, .. } => key,
        }
    }

    /// What is wrong, without the key: `unknown key: expected one of ...`,
    /// `(0.2, 0.1): low must be <= high (kg, > 0)`, `the scene has no payload`.
    pub fn problem(&self) -> String {
        match self {
            RangeError::Unknown { .. } => {
                format!("unknown key: expected one of {}", key_names())
            }
            RangeError::Range { why, what, .. } => format!("{why} ({what})"),
            RangeError::Scene { why, .. } => (*why).to_string(),
        }
    }

    /// The scene file's error: field `randomize.<key>`.
    pub fn field_error(&self) -> FieldError {
        FieldError::new(format!("randomize.{}", self.key()), self.problem())
    }
}

impl std::fmt::Display for RangeError {
    /// The Python package's message: `randomize: unknown key `k`: expected one of ...`, else
    /// ``randomize[`k`]: <problem>``.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RangeError::Unknown { key } => write!(
                f,
                "randomize: unknown key `{key}`: expected one of {}",
                key_names()
            ),
            other => write!(f, "randomize[`{}`]: {}", other.key(), other.problem()),
        }
    }
}

impl std::error::Error for RangeError {}

/// Ranges of randomized keys, checked against a scene.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Randomization {
    /// `(index into SPECS, low, high)`, in the order of `SPECS`.
    ranges: Vec<(usize, f64, f64)>,
}

/// What key `name`'s values mean (`kg, > 0`), for messages; `None` for an unknown key.
pub fn what(name: &str) -> Option<&'static str> {
    SPECS.iter().find(|s| s.name == name).map(|s| s.what)
}

impl Randomization {
    /// Checks `ranges` (`(key, values)`, each a range `[low, high]`) against `scene`: every key
    /// known, every range two finite numbers with low <= high in the key's domain, and the
    /// scene able to take the key (a payload, a wind, dynamic actuators, the paper's sensors).
    /// A key given twice keeps its last range.
    pub fn new<I, S>(ranges: I, scene: &Scene) -> Result<Self, RangeError>
    where
        I: IntoIterator<Item = (S, Vec<f64>)>,
        S: Into<String>,
    {
        let mut given: Vec<(usize, f64, f64)> = Vec::new();
        for (name, pair) in ranges {
            let name: String = name.into();
            let Some(i) = SPECS.iter().position(|s| s.name == name) else {
                return Err(RangeError::Unknown { key: name });
            };
            let spec = &SPECS[i];
            let bad = |why: String| RangeError::Range {
                key: name.clone(),
                why,
                what: spec.what,
            };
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
            if lo < spec.min || hi > spec.max {
                return Err(bad(format!(
                    "({lo}, {hi}) is out of range [{}, {}]",
                    spec.min, spec.max
                )));
            }
            // Both ends through the scene value's own check (every draw lies between them).
            for (end, v) in [("low", lo), ("high", hi)] {
                check_end(spec, scene, v).map_err(|e| {
                    bad(format!(
                        "({lo}, {hi}) is out of range: at its {end} end, {e}"
                    ))
                })?;
            }
            if let Some(why) = scene_lacks(spec.key, scene) {
                return Err(RangeError::Scene { key: name, why });
            }
            given.retain(|g| g.0 != i);
            given.push((i, lo, hi));
        }
        given.sort_by_key(|g| g.0);
        Ok(Self { ranges: given })
    }

    /// The scene's own `[randomize]` table ([`Scene::randomize_ranges`]), checked against it.
    pub fn of_scene(scene: &Scene) -> Result<Self, FieldError> {
        let ranges = scene.randomize_ranges()?;
        Self::new(ranges, scene).map_err(|e| e.field_error())
    }

    /// [`Randomization::new`] for the run `p` (its scene, robot and start), with every given
    /// key's ends also checked against the robot ([`Randomization::check_against_robot`]):
    /// the Python package's `randomize=`.
    pub fn for_run<I, S>(ranges: I, p: &Prepared) -> Result<Self, RangeError>
    where
        I: IntoIterator<Item = (S, Vec<f64>)>,
        S: Into<String>,
    {
        let r = Self::new(ranges, &p.scene)?;
        r.check_against_robot(p)?;
        Ok(r)
    }

    /// Checks both ends of every range against the robot of `p`, as the scene's own values
    /// are checked ([`Scene::check_against_robot`]): each end applied alone to `p` (the other
    /// keys nominal) must give a start within the joint limits, above the ground and
    /// `limits.min_altitude` and near its reference, and a payload that fits the gripper and
    /// can be lifted. Every draw lies between the ends, and each rule is monotone in the
    /// value, so every draw passes too.
    pub fn check_against_robot(&self, p: &Prepared) -> Result<(), RangeError> {
        for &(i, lo, hi) in &self.ranges {
            let spec = &SPECS[i];
            if !matches!(
                spec.key,
                Key::PayloadMass | Key::PayloadSize | Key::StartPosition
            ) {
                continue;
            }
            for (end, v) in [("low", lo), ("high", hi)] {
                let one = Randomization {
                    ranges: vec![(i, v, v)],
                };
                let r = one.apply(p.clone(), &vec![v; spec.width]);
                let q = &r.prepared;
                q.scene
                    .check_against_robot(&q.robot, &q.q0)
                    .map_err(|e| RangeError::Range {
                        key: spec.name.to_string(),
                        why: format!("({lo}, {hi}) is out of range: at its {end} end, {e}"),
                        what: spec.what,
                    })?;
            }
        }
        Ok(())
    }

    /// These ranges with `other`'s in place of any key both give, and `other`'s other keys
    /// added (the Python package's `randomize=` over the scene's table).
    pub fn merged(&self, other: &Randomization) -> Randomization {
        let mut ranges: Vec<(usize, f64, f64)> = self
            .ranges
            .iter()
            .filter(|a| !other.ranges.iter().any(|b| b.0 == a.0))
            .copied()
            .collect();
        ranges.extend_from_slice(&other.ranges);
        ranges.sort_by_key(|g| g.0);
        Randomization { ranges }
    }

    /// Whether no key is given.
    pub fn is_empty(&self) -> bool {
        self.ranges.is_empty()
    }

    /// The recorded draws: `(name, width)` of each given key, in the order of
    /// [`Self::draw`]'s values.
    pub fn names(&self) -> Vec<(&'static str, usize)> {
        self.ranges
            .iter()
            .map(|&(i, _, _)| (SPECS[i].name, SPECS[i].width))
            .collect()
    }

    /// Numbers an episode records (the sum of the given keys' widths).
    pub fn len(&self) -> usize {
        self.ranges.iter().map(|&(i, _, _)| SPECS[i].width).sum()
    }

    /// The values of the episode with `seed`: every given key's draws, uniform in its range,
    /// in the order of [`Self::names`].
    pub fn draw(&self, seed: u64) -> Vec<f64> {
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

    /// The draws of the episode with `seed` by key, as a run's summary records them.
    pub fn record(&self, seed: u64) -> BTreeMap<String, Drawn> {
        let values = self.draw(seed);
        let mut at = 0;
        let mut out = BTreeMap::new();
        for (name, width) in self.names() {
            let v = &values[at..at + width];
            at += width;
            let d = if width == 1 {
                Drawn::One(v[0])
            } else {
                Drawn::Many(v.to_vec())
            };
            out.insert(name.to_string(), d);
        }
        out
    }

    /// The episode of `p` (already with its seed) with `values` ([`Self::draw`]) applied: the
    /// scene's numbers changed, the plant's robot rescaled, the thrusts scaled.
    pub fn apply(&self, mut p: Prepared, values: &[f64]) -> Randomized {
        let mut plant_robot: Option<RobotModel> = None;
        let mut thrust = None;
        let mut at = 0;
        for &(i, _, _) in &self.ranges {
            let spec = &SPECS[i];
            let v = &values[at..at + spec.width];
            at += spec.width;
            match spec.key {
                Key::MassScale => {
                    let r = plant_robot.get_or_insert_with(|| (*p.robot).clone());
                    scale_masses(r, [v[0], v[1], v[2]]);
                }
                Key::ThrustScale => thrust = Some([v[0], v[1], v[2], v[3]]),
                Key::StartPosition => {
                    for axis in 0..3 {
                        p.q0[axis] += v[axis];
                    }
                }
                Key::StartYaw => p.q0[3] += v[0],
                scene_key => set_scene(scene_key, &mut p.scene, v[0]),
            }
        }
        let plant_robot = plant_robot.map_or_else(|| Arc::clone(&p.robot), Arc::new);
        Randomized {
            prepared: p,
            plant_robot,
            thrust_scale: thrust,
        }
    }
}

/// Sets `target` to `v` where the scene has it (a key's table may be absent; its check
/// refuses such a key for a scene's own `[randomize]`).
fn set(target: Option<&mut f64>, v: f64) {
    if let Some(x) = target {
        *x = v;
    }
}

/// Sets the scene value of a key that has one (payload, motor, wind, noise) to the draw `v`;
/// nothing for the others.
fn set_scene(key: Key, s: &mut Scene, v: f64) {
    match key {
        Key::PayloadMass => set(s.payload.as_mut().map(|pl| &mut pl.mass), v),
        Key::PayloadSize => set(s.payload.as_mut().map(|pl| &mut pl.size), v),
        Key::MotorTimeConstant => s.motor_time_constant = Some(v),
        Key::WindMeanSpeed => set(s.wind.as_mut().map(|w| &mut w.mean_speed), v),
        Key::WindGustStd => set(s.wind.as_mut().map(|w| &mut w.gust_std), v),
        Key::WindDirection => {
            if let Some(w) = s.wind.as_mut() {
                for point in &mut w.direction {
                    point[1] += v;
                }
            }
        }
        Key::NoiseMean => s.noise.mean = v,
        Key::NoiseStd => s.noise.std = v,
        Key::MassScale | Key::ThrustScale | Key::StartPosition | Key::StartYaw => {}
    }
}

/// One end `v` of a range of `spec`'s key through the check of the scene value it sets (the
/// one the scene file's own value passes: [`uam_sim::config::PayloadConfig::validate`],
/// [`Scene::check_motor_time_constant`], [`uam_model::wind::WindConfig::validate`],
/// [`uam_model::sensors::NoiseConfig::validate`]); keys without a scene value pass (their
/// domain is in [`SPECS`], the start's checks need the robot: [`Randomization::check_against_robot`]).
fn check_end(spec: &Spec, scene: &Scene, v: f64) -> Result<(), FieldError> {
    let mut s = scene.clone();
    s.randomize = None;
    set_scene(spec.key, &mut s, v);
    match spec.key {
        Key::PayloadMass | Key::PayloadSize => match &s.payload {
            Some(p) => Ok(p.validate(s.stands.len())?),
            None => Ok(()),
        },
        // Its value's range; whether the scene takes the key at all is `scene_lacks`'s.
        Key::MotorTimeConstant => Scene::check_motor_time_constant(v),
        Key::WindMeanSpeed | Key::WindGustStd | Key::WindDirection => match &s.wind {
            Some(w) => Ok(w.validate()?),
            None => Ok(()),
        },
        Key::NoiseMean | Key::NoiseStd => Ok(s.noise.validate()?),
        Key::MassScale | Key::ThrustScale | Key::StartPosition | Key::StartYaw => Ok(()),
    }
}

/// A key's draws in a record: one number, or one per body, rotor or axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Drawn {
    /// A key with one draw.
    One(f64),
    /// A key with several (`robot.mass_scale`, `rotors.thrust_scale`, `start.position`).
    Many(Vec<f64>),
}

/// What `scene` lacks to take `key`, if anything.
fn scene_lacks(key: Key, scene: &Scene) -> Option<&'static str> {
    match key {
        Key::PayloadMass | Key::PayloadSize if scene.payload.is_none() => {
            Some("the scene has no payload")
        }
        Key::MotorTimeConstant if !scene.actuators.is_dynamic() => {
            Some("needs the scene's `actuators = \"dynamic\"`")
        }
        Key::WindMeanSpeed | Key::WindGustStd | Key::WindDirection if scene.wind.is_none() => {
            Some("the scene has no [wind]")
        }
        Key::NoiseMean | Key::NoiseStd if scene.sensing != SensingKind::Paper => {
            Some("needs the scene's `sensing = \"paper\"`")
        }
        _ => None,
    }
}

/// An episode with its draws applied ([`Randomization::apply`]).
#[derive(Debug, Clone)]
pub struct Randomized {
    /// The scene with its numbers changed (payload, motor, wind, noise) and the start pose
    /// moved; its robot (`prepared.robot`) is still the nominal one, the controller's.
    pub prepared: Prepared,
    /// The plant's robot: the nominal one, or its bodies' masses and inertias rescaled.
    pub plant_robot: Arc<RobotModel>,
    /// Each rotor's thrust factor, where drawn.
    pub thrust_scale: Option<[f64; 4]>,
}

impl Randomized {
    /// `engine` behind [`ThrustScaled`] where there are thrust factors (the wrapper
    /// [`crate::simulate::build_with`] takes).
    pub fn wrap_engine(&self, engine: Box<dyn Plant>) -> Box<dyn Plant> {
        match self.thrust_scale {
            Some(scale) => Box::new(ThrustScaled::new(engine, scale)),
            None => engine,
        }
    }

    /// The run of these draws: [`crate::simulate::build_with`] with the plant's robot and
    /// [`Randomized::wrap_engine`].
    pub fn build(
        &self,
    ) -> anyhow::Result<(
        uam_sim::episode::Episode<'static>,
        uam_control::DobController,
    )> {
        crate::simulate::build_with(&self.prepared, &self.plant_robot, |engine| {
            self.wrap_engine(engine)
        })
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

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(text: &str) -> Scene {
        Scene::parse(text, std::path::Path::new("t.toml")).unwrap()
    }

    const BASE: &str = r#"
name = "t"
duration = 1.0
seed = 1
engine = "analytic"
[controller]
type = "dob-flc"
[[waypoints]]
time = 0.0
position = [0.0, 0.0, 1.0]
euler_zyx = [0.0, 1.2, 0.0]
"#;

    #[test]
    fn draws_lie_in_their_ranges_and_depend_on_the_seed_only() {
        let s = scene(BASE);
        let r = Randomization::new(
            [
                ("start.position", vec![-0.1, 0.2]),
                ("robot.mass_scale", vec![0.9, 1.1]),
            ],
            &s,
        )
        .unwrap();
        assert_eq!(
            r.names(),
            vec![("robot.mass_scale", 3), ("start.position", 3)]
        );
        let mut distinct = std::collections::BTreeSet::new();
        for seed in 0..200 {
            let v = r.draw(seed);
            assert_eq!(v, r.draw(seed));
            assert!(v[..3].iter().all(|x| (0.9..=1.1).contains(x)), "{v:?}");
            assert!(v[3..].iter().all(|x| (-0.1..=0.2).contains(x)), "{v:?}");
            distinct.insert(v[0].to_bits());
        }
        assert_eq!(distinct.len(), 200);
        // One key's draws do not depend on the others given.
        let alone = Randomization::new([("start.position", vec![-0.1, 0.2])], &s).unwrap();
        assert_eq!(alone.draw(7)[..], r.draw(7)[3..]);
    }

    #[test]
    fn bad_ranges_name_the_key() {
        let s = scene(BASE);
        let e = Randomization::new([("payload.mas", vec![0.1, 0.2])], &s).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("randomize: unknown key `payload.mas`"),
            "{e}"
        );
        let e = Randomization::new([("start.yaw", vec![0.2, 0.1])], &s).unwrap_err();
        assert_eq!(
            e.to_string(),
            "randomize[`start.yaw`]: (0.2, 0.1): low must be <= high (rad added to the start pose's yaw)"
        );
        let e = Randomization::new([("payload.mass", vec![0.1, 0.2])], &s).unwrap_err();
        assert_eq!(
            e.field_error().to_string(),
            "randomize.payload.mass: the scene has no payload"
        );
        let e = Randomization::new([("noise.std", vec![0.1])], &s).unwrap_err();
        assert!(e.problem().starts_with("1 numbers"), "{e}");
    }

    /// Each end of a scene value's range goes through that value's own check, whose message
    /// it carries; the factors and offsets no scene key holds have their bounds here.
    #[test]
    fn both_ends_of_a_range_go_through_the_keys_own_check() {
        let windy = format!(
            "{BASE}[wind]\nreference_altitude = 1.0\nmean_speed = 2.0\ngust_std = 0.5\ngust_time_constant = 1.0\ndirection = [[0.0, 0.0]]\n"
        );
        let s = scene(&windy);
        let e = Randomization::new([("wind.mean_speed", vec![0.0, 1e6])], &s).unwrap_err();
        assert_eq!(
            e.field_error().to_string(),
            format!(
                "randomize.wind.mean_speed: (0, 1000000) is out of range: at its high end, {} (m/s, in [0, 35])",
                s.wind
                    .as_ref()
                    .map(|w| {
                        let mut w = w.clone();
                        w.mean_speed = 1e6;
                        FieldError::from(w.validate().unwrap_err()).to_string()
                    })
                    .unwrap()
            )
        );
        let e = Randomization::new([("wind.gust_std", vec![-1.0, 0.0])], &s).unwrap_err();
        assert!(
            e.problem()
                .contains("at its low end, wind.gust_std: -1 m/s"),
            "{e}"
        );
        assert!(Randomization::new([("wind.mean_speed", vec![0.0, 35.0])], &s).is_ok());
        let e = Randomization::new([("noise.std", vec![0.0, 2.0])], &s).unwrap_err();
        assert!(
            e.problem()
                .contains("at its high end, noise.std: 2 must be"),
            "{e}"
        );
        for (key, range) in [
            ("robot.mass_scale", [1e-300, 1.0]),
            ("robot.mass_scale", [1.0, 1e300]),
            ("rotors.thrust_scale", [0.4, 1.0]),
            ("start.yaw", [0.0, 4.0]),
            ("wind.direction", [-4.0, 0.0]),
        ] {
            let e = Randomization::new([(key, range.to_vec())], &s).unwrap_err();
            assert!(e.problem().contains("is out of range ["), "{key}: {e}");
        }
        assert!(Randomization::new([("robot.mass_scale", vec![0.5, 2.0])], &s).is_ok());
    }

    #[test]
    fn merging_puts_the_other_ranges_in_place_of_the_keys_both_give() {
        let s = scene(BASE);
        let a = Randomization::new(
            [
                ("start.yaw", vec![0.0, 0.1]),
                ("start.position", vec![0.0, 0.0]),
            ],
            &s,
        )
        .unwrap();
        let b = Randomization::new([("start.yaw", vec![0.5, 0.5])], &s).unwrap();
        let m = a.merged(&b);
        assert_eq!(m.names(), vec![("start.position", 3), ("start.yaw", 1)]);
        assert_eq!(m.draw(3)[3], 0.5);
        assert_eq!(m.draw(3)[..3], a.draw(3)[..3]);
    }
}
