//! The wrist force/torque sensor: the engine's contact wrench on the tool (the fingers and the
//! palm: the normal and the friction forces, and their moment about the tool point), read in
//! the sensor's frame, with white Gaussian noise and a bias (a turn-on value and a random-walk
//! drift) on each of its six axes, sampled at its own rate on the control grid and delivered
//! after a latency ([`super::schedule`]); between samples the last delivered reading is held
//! (zero before the first). Unlike the other onboard sensors it runs with either sensing
//! model: a force controller reads it (`Measurement::wrist_force`, `Measurement::wrist_torque`).
//!
//! The frame is a key (`frame`): `"tool"` is a six-axis load cell at the wrist, reading in the
//! tool's own frame (the end effector's, `uam_model::kinematics`), its torques about the tool
//! point; `"world"` (the default, the sensor as first built) reads the force along the world
//! axes. The force noise draws from its own seeded stream ([`FORCE_STREAM`], three draws per
//! sample, as first built); the torque noise and both biases from a second one
//! ([`WRENCH_STREAM`]), so the torques and the biases change no force noise and no other
//! sensor's.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::bounds::{MAX_FORCE_BIAS_WALK, MAX_FORCE_STD, MAX_TORQUE_BIAS_WALK, MAX_TORQUE_STD};
use super::schedule::{Schedule, validate_std, validate_timing};
use crate::error::ModelError;
use crate::rng::Rng;

/// The force noise's stream tag ("WRIST").
pub const FORCE_STREAM: u64 = 0x57_5249_5354;
/// The torque noise's and the biases' stream tag ("WRENCH").
pub const WRENCH_STREAM: u64 = 0x5752_454E_4348;

/// The frame a wrist sensor reads in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SensorFrame {
    /// The world's axes (the force about the tool point, as first built).
    #[default]
    World,
    /// The tool's own frame: a six-axis load cell at the wrist.
    Tool,
}

/// A force and a torque (N; N m), in a frame the context names.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    /// Force (N).
    pub force: Vector3<f64>,
    /// Torque (N m).
    pub torque: Vector3<f64>,
}

impl Wrench {
    /// The wrench's six components: force x, y, z, then torque x, y, z.
    pub fn components(&self) -> [f64; 6] {
        let (f, t) = (&self.force, &self.torque);
        [f.x, f.y, f.z, t.x, t.y, t.z]
    }
}

/// The wrist force sensor (the scene's `[force_sensor]`). Defaults: every control period, no
/// latency, 0.05 N noise per force axis and 2.5 mN m per torque axis (a small six-axis load
/// cell's resolution class: ATI's Mini40 resolves 0.01 N and 0.25 mN m), no bias, the world's
/// axes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ForceSensorConfig {
    /// Sample rate (Hz), at most the control rate; `None` samples every control period.
    pub rate: Option<f64>,
    /// Delay from taking a sample to its arrival (s).
    pub latency: f64,
    /// Standard deviation of the white noise on each force axis (N, >= 0; 0 reads the truth).
    pub noise_std: f64,
    /// Standard deviation of the white noise on each torque axis (N m, >= 0).
    pub torque_noise_std: f64,
    /// The frame the sensor reads in.
    pub frame: SensorFrame,
    /// Standard deviation of each force axis's turn-on bias (N, >= 0): drawn once per run.
    pub bias_std: f64,
    /// Standard deviation of each torque axis's turn-on bias (N m, >= 0).
    pub torque_bias_std: f64,
    /// Random walk of each force axis's bias (N/sqrt(s), >= 0): the bias's std grows as
    /// `bias_walk sqrt(t)`.
    pub bias_walk: f64,
    /// Random walk of each torque axis's bias (N m/sqrt(s), >= 0).
    pub torque_bias_walk: f64,
}

impl Default for ForceSensorConfig {
    fn default() -> Self {
        Self {
            rate: None,
            latency: 0.0,
            noise_std: 0.05,
            torque_noise_std: 0.0025,
            frame: SensorFrame::World,
            bias_std: 0.0,
            torque_bias_std: 0.0,
            bias_walk: 0.0,
            torque_bias_walk: 0.0,
        }
    }
}

impl ForceSensorConfig {
    /// Checks every field against the run's `duration` and control period `control_dt` (s);
    /// the error names the field (`force_sensor.latency`).
    pub fn validate(&self, duration: f64, control_dt: f64) -> Result<(), ModelError> {
        const P: &str = "force_sensor";
        validate_std(P, "noise_std", self.noise_std, MAX_FORCE_STD, "N")?;
        validate_std(
            P,
            "torque_noise_std",
            self.torque_noise_std,
            MAX_TORQUE_STD,
            "N m",
        )?;
        validate_std(P, "bias_std", self.bias_std, MAX_FORCE_STD, "N")?;
        validate_std(
            P,
            "torque_bias_std",
            self.torque_bias_std,
            MAX_TORQUE_STD,
            "N m",
        )?;
        validate_std(
            P,
            "bias_walk",
            self.bias_walk,
            MAX_FORCE_BIAS_WALK,
            "N/sqrt(s)",
        )?;
        validate_std(
            P,
            "torque_bias_walk",
            self.torque_bias_walk,
            MAX_TORQUE_BIAS_WALK,
            "N m/sqrt(s)",
        )?;
        validate_timing(
            P,
            self.rate.unwrap_or(1.0 / control_dt),
            self.latency,
            duration,
            control_dt,
        )
    }

    /// Whether the sensor has a bias (turn-on or drift) on any axis.
    fn biased(&self) -> bool {
        self.bias_std > 0.0
            || self.torque_bias_std > 0.0
            || self.bias_walk > 0.0
            || self.torque_bias_walk > 0.0
    }
}

/// The wrist sensor's state.
#[derive(Debug, Clone)]
pub struct ForceSensor {
    config: ForceSensorConfig,
    /// The bias walk's std per sample: `walk sqrt(1 / rate)` (force; torque).
    walk_step: (f64, f64),
    schedule: Schedule<Wrench>,
    rng: Rng,
    wrench_rng: Rng,
    bias: Wrench,
    held: Wrench,
    samples: u64,
}

impl ForceSensor {
    /// The sensor with `config` (valid) on a control grid of period `control_dt` (s), its noise
    /// from `seed`'s [`FORCE_STREAM`] and [`WRENCH_STREAM`]; the turn-on bias is drawn here.
    pub fn new(config: &ForceSensorConfig, control_dt: f64, seed: u64) -> Self {
        let rate = config.rate.unwrap_or(1.0 / control_dt);
        let mut wrench_rng = Rng::stream(seed, WRENCH_STREAM);
        let mut draw = |std: f64| {
            if std > 0.0 {
                Vector3::from_fn(|_, _| wrench_rng.normal(0.0, std))
            } else {
                Vector3::zeros()
            }
        };
        let bias = Wrench {
            force: draw(config.bias_std),
            torque: draw(config.torque_bias_std),
        };
        let step = (1.0 / rate).sqrt();
        Self {
            config: *config,
            walk_step: (config.bias_walk * step, config.torque_bias_walk * step),
            schedule: Schedule::new(rate, config.latency),
            rng: Rng::stream(seed, FORCE_STREAM),
            wrench_rng,
            bias,
            held: Wrench::default(),
            samples: 0,
        }
    }

    /// The frame the sensor reads in.
    pub fn frame(&self) -> SensorFrame {
        self.config.frame
    }

    /// The bias now (in the sensor's frame).
    pub fn bias(&self) -> Wrench {
        self.bias
    }

    /// One control period at `time` (s) with the true contact wrench on the tool `truth` (in
    /// the sensor's frame, the torque about the tool point): takes a noisy sample if one is
    /// due, and returns the latest reading delivered by now (held between arrivals; zero
    /// before the first arrival).
    pub fn read(&mut self, time: f64, truth: &Wrench) -> Wrench {
        if self.schedule.due(time) {
            let c = &self.config;
            let mut noisy = *truth;
            if c.noise_std > 0.0 {
                noisy.force = truth.force.map(|f| f + self.rng.normal(0.0, c.noise_std));
            }
            if c.torque_noise_std > 0.0 {
                let std = c.torque_noise_std;
                noisy.torque = truth.torque.map(|t| t + self.wrench_rng.normal(0.0, std));
            }
            if c.biased() {
                // The walk advances once per sample, after the sample it biases.
                noisy.force += self.bias.force;
                noisy.torque += self.bias.torque;
                let (wf, wt) = self.walk_step;
                if wf > 0.0 {
                    self.bias.force += Vector3::from_fn(|_, _| self.wrench_rng.normal(0.0, wf));
                }
                if wt > 0.0 {
                    self.bias.torque += Vector3::from_fn(|_, _| self.wrench_rng.normal(0.0, wt));
                }
            }
            self.schedule.push(time, noisy);
            self.samples += 1;
        }
        if let Some((_, w)) = self.schedule.arrived(time) {
            self.held = w;
        }
        self.held
    }

    /// Samples taken so far.
    pub fn samples(&self) -> u64 {
        self.samples
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With no noise the reading is the truth, delayed by exactly the latency in whole control
    /// periods (a ramp read back shifted by 3 periods).
    #[test]
    fn an_ideal_sensor_reads_the_truth_its_latency_late_in_whole_periods() {
        let dt = 1e-3;
        let c = ForceSensorConfig {
            rate: None,
            latency: 3e-3,
            noise_std: 0.0,
            torque_noise_std: 0.0,
            ..Default::default()
        };
        let mut s = ForceSensor::new(&c, dt, 1);
        for k in 0..50 {
            let t = k as f64 * dt;
            let w = |j: f64| Wrench {
                force: Vector3::new(j, -2.0 * j, 0.5),
                torque: Vector3::new(0.1 * j, 0.0, -j),
            };
            let r = s.read(t, &w(k as f64));
            if k < 3 {
                assert_eq!(r, Wrench::default(), "period {k}");
            } else {
                assert_eq!(r, w((k - 3) as f64), "period {k}");
            }
        }
        assert_eq!(s.samples(), 50);
    }

    /// The noise's sample mean and standard deviation match the configured ones (0 and
    /// `noise_std`) within their sampling error over 20,000 samples, on each axis; a reading
    /// is held between samples at a rate below the control rate.
    #[test]
    fn the_noise_has_the_configured_std_and_readings_are_held_between_samples() {
        let dt = 1e-3;
        let std = 0.2;
        let tstd = 0.01;
        let c = ForceSensorConfig {
            rate: Some(250.0),
            latency: 0.0,
            noise_std: std,
            torque_noise_std: tstd,
            ..Default::default()
        };
        let mut s = ForceSensor::new(&c, dt, 7);
        let truth = Wrench {
            force: Vector3::new(1.0, 2.0, 3.0),
            torque: Vector3::new(-0.1, 0.2, 0.05),
        };
        let n = 80_000;
        let mut sum = [0.0; 6];
        let mut sq = [0.0; 6];
        let mut last = Wrench::default();
        for k in 0..n {
            let r = s.read(k as f64 * dt, &truth);
            if k % 4 == 0 {
                let (a, b) = (r.components(), truth.components());
                for i in 0..6 {
                    let e = a[i] - b[i];
                    sum[i] += e;
                    sq[i] += e * e;
                }
            } else {
                assert_eq!(r, last, "held between samples (period {k})");
            }
            last = r;
        }
        let m = (n / 4) as f64;
        assert_eq!(s.samples(), n as u64 / 4);
        for i in 0..6 {
            let std = if i < 3 { std } else { tstd };
            let mean = sum[i] / m;
            let sd = (sq[i] / m - mean * mean).sqrt();
            assert!(mean.abs() < 4.0 * std / m.sqrt(), "axis {i}: mean {mean}");
            assert!(
                (sd - std).abs() < 4.0 * std / (2.0 * m).sqrt(),
                "axis {i}: std {sd}"
            );
        }
    }

    /// The torque noise and the biases draw from their own stream: switching them on changes
    /// no force noise draw (the force readings less the bias are the same bits).
    #[test]
    fn torques_and_biases_leave_the_force_noise_unchanged() {
        let dt = 1e-3;
        let plain = ForceSensorConfig {
            torque_noise_std: 0.0,
            ..Default::default()
        };
        let rich = ForceSensorConfig {
            torque_noise_std: 0.01,
            torque_bias_std: 0.02,
            torque_bias_walk: 0.01,
            ..Default::default()
        };
        let (mut a, mut b) = (
            ForceSensor::new(&plain, dt, 3),
            ForceSensor::new(&rich, dt, 3),
        );
        let truth = Wrench {
            force: Vector3::new(0.5, -1.0, 2.0),
            torque: Vector3::zeros(),
        };
        let mut torque_moved = false;
        for k in 0..1000 {
            let t = k as f64 * dt;
            let (ra, rb) = (a.read(t, &truth), b.read(t, &truth));
            assert_eq!(ra.force, rb.force, "period {k}");
            torque_moved |= rb.torque != Vector3::zeros();
        }
        assert!(torque_moved);
    }

    /// The turn-on bias has the configured std across runs (400 seeds, each axis) and stays
    /// put without a walk; with a walk the bias's variance grows as `walk^2 t` (400 seeds over
    /// 4 s): both within 4 sampling errors (the std of a sample variance is `sqrt(2 / n)`
    /// times the variance).
    #[test]
    fn the_bias_has_its_turn_on_std_and_walks_at_its_density() {
        let dt = 1e-3;
        let seeds = 400;
        let on = ForceSensorConfig {
            noise_std: 0.0,
            torque_noise_std: 0.0,
            bias_std: 0.3,
            torque_bias_std: 0.02,
            ..Default::default()
        };
        let walk = ForceSensorConfig {
            noise_std: 0.0,
            torque_noise_std: 0.0,
            bias_walk: 0.1,
            torque_bias_walk: 0.004,
            rate: Some(100.0),
            ..Default::default()
        };
        let steps = 4000;
        let mut var_on = [0.0; 6];
        let mut var_walk = [0.0; 6];
        for seed in 0..seeds {
            let mut s = ForceSensor::new(&on, dt, seed);
            let first = s.read(0.0, &Wrench::default());
            for k in 1..200 {
                assert_eq!(s.read(k as f64 * dt, &Wrench::default()), first);
            }
            let mut w = ForceSensor::new(&walk, dt, seed);
            for k in 0..steps {
                w.read(k as f64 * dt, &Wrench::default());
            }
            let (a, b) = (first.components(), w.bias().components());
            for i in 0..6 {
                var_on[i] += a[i] * a[i] / seeds as f64;
                var_walk[i] += b[i] * b[i] / seeds as f64;
            }
        }
        let tol = 4.0 * (2.0 / seeds as f64).sqrt();
        // 4 s of walk: 400 samples at 100 Hz, each adding walk^2 / 100.
        let t = steps as f64 * dt;
        for i in 0..6 {
            let (s_on, s_walk) = if i < 3 {
                (on.bias_std, walk.bias_walk)
            } else {
                (on.torque_bias_std, walk.torque_bias_walk)
            };
            let want_on = s_on * s_on;
            let want_walk = s_walk * s_walk * t;
            assert!(
                (var_on[i] / want_on - 1.0).abs() < tol,
                "axis {i}: turn-on variance {} against {want_on}",
                var_on[i]
            );
            assert!(
                (var_walk[i] / want_walk - 1.0).abs() < tol,
                "axis {i}: walk variance {} against {want_walk}",
                var_walk[i]
            );
        }
    }

    /// Every field is checked, the error naming it.
    #[test]
    fn bad_settings_name_their_field() {
        let bad = ForceSensorConfig {
            noise_std: -1.0,
            ..Default::default()
        };
        let e = bad.validate(1.0, 1e-3).unwrap_err().to_string();
        assert!(e.contains("force_sensor.noise_std"), "{e}");
        let bad = ForceSensorConfig {
            latency: 2.0,
            ..Default::default()
        };
        let e = bad.validate(1.0, 1e-3).unwrap_err().to_string();
        assert!(e.contains("force_sensor.latency"), "{e}");
        for (field, bad) in [
            (
                "torque_noise_std",
                ForceSensorConfig {
                    torque_noise_std: f64::NAN,
                    ..Default::default()
                },
            ),
            (
                "bias_std",
                ForceSensorConfig {
                    bias_std: 11.0,
                    ..Default::default()
                },
            ),
            (
                "torque_bias_walk",
                ForceSensorConfig {
                    torque_bias_walk: -1.0,
                    ..Default::default()
                },
            ),
        ] {
            let e = bad.validate(1.0, 1e-3).unwrap_err().to_string();
            assert!(e.contains(&format!("force_sensor.{field}")), "{e}");
        }
    }
}
