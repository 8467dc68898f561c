//! Test-only truth and sensors: analytic trajectories with their exact gyro and specific
//! force, and seeded noise that follows the filter's own noise model (so that a consistent
//! filter must pass the chi-square checks).

#![allow(dead_code, unreachable_pub)]

use nalgebra::{UnitQuaternion, Vector2, Vector3};
use uam_model::math::{euler_rates_to_body, rotation_zyx};
use uam_model::readings::{EncoderSample, ImuSample, PoseSample, PoseSourceKind, Readings, Sample};
use uam_model::rng::Rng;

/// Gravity used by every test (m/s^2).
pub const G: f64 = 9.81;

/// The true state at one instant, with the IMU's exact readings.
#[derive(Debug, Clone, Copy)]
pub struct Truth {
    pub position: Vector3<f64>,
    pub velocity: Vector3<f64>,
    pub attitude: UnitQuaternion<f64>,
    /// Body angular velocity (rad/s, body).
    pub gyro: Vector3<f64>,
    /// Specific force `R^T (a + g e_z)` (m/s^2, body).
    pub specific_force: Vector3<f64>,
}

pub trait Trajectory {
    fn at(&self, t: f64) -> Truth;
}

/// A body spinning at a constant body rate `omega` under a constant body-frame specific force
/// `f`, in closed form: `R(t) = R0 Exp(omega t)` and, with `n = omega / |omega|`,
/// `w = |omega|`, `Exp(omega t) f = f_par + cos(w t) f_perp + sin(w t) n x f` (Rodrigues),
/// integrated once and twice in time for the velocity and the position.
pub struct Spin {
    pub p0: Vector3<f64>,
    pub v0: Vector3<f64>,
    pub r0: UnitQuaternion<f64>,
    pub omega: Vector3<f64>,
    pub f: Vector3<f64>,
}

impl Trajectory for Spin {
    fn at(&self, t: f64) -> Truth {
        let w = self.omega.norm();
        let n = self.omega / w;
        let f_par = n * n.dot(&self.f);
        let f_perp = self.f - f_par;
        let nxf = n.cross(&self.f);
        let (s, c) = (w * t).sin_cos();
        let once = f_par * t + f_perp * (s / w) + nxf * ((1.0 - c) / w);
        let twice =
            f_par * (t * t / 2.0) + f_perp * ((1.0 - c) / (w * w)) + nxf * (t / w - s / (w * w));
        let g = Vector3::new(0.0, 0.0, -G);
        Truth {
            position: self.p0 + self.v0 * t + self.r0 * twice + g * (t * t / 2.0),
            velocity: self.v0 + self.r0 * once + g * t,
            attitude: self.r0 * UnitQuaternion::from_scaled_axis(self.omega * t),
            gyro: self.omega,
            specific_force: self.f,
        }
    }
}

/// One sinusoid `a sin(2 pi freq t + phase)` with its first two derivatives.
#[derive(Debug, Clone, Copy)]
pub struct Sine {
    pub amplitude: f64,
    pub frequency: f64,
    pub phase: f64,
}

impl Sine {
    fn eval(&self, t: f64) -> [f64; 3] {
        let w = 2.0 * std::f64::consts::PI * self.frequency;
        let (s, c) = (w * t + self.phase).sin_cos();
        [
            self.amplitude * s,
            self.amplitude * w * c,
            -self.amplitude * w * w * s,
        ]
    }
}

/// A hover that sways: position `p0 + sines` and ZYX Euler angles `[psi, theta, phi]` as
/// sines, with the exact body rate `W(theta, phi) Phi_dot` and specific force
/// `R^T (p_ddot + g e_z)`.
pub struct Sway {
    pub p0: Vector3<f64>,
    pub position: [Sine; 3],
    pub euler: [Sine; 3],
}

impl Sway {
    /// A gentle sway about `p0` (a few cm, a few degrees, below 1 Hz).
    pub fn gentle(p0: Vector3<f64>) -> Self {
        let s = |amplitude, frequency, phase| Sine {
            amplitude,
            frequency,
            phase,
        };
        Self {
            p0,
            position: [s(0.05, 0.4, 0.0), s(0.04, 0.3, 1.0), s(0.03, 0.5, 2.0)],
            euler: [s(0.1, 0.2, 0.5), s(0.05, 0.6, 0.3), s(0.06, 0.7, 1.3)],
        }
    }
}

impl Trajectory for Sway {
    fn at(&self, t: f64) -> Truth {
        let p = self.position.map(|s| s.eval(t));
        let e = self.euler.map(|s| s.eval(t));
        let (psi, theta, phi) = (e[0][0], e[1][0], e[2][0]);
        let rates = Vector3::new(e[0][1], e[1][1], e[2][1]);
        let r = rotation_zyx(psi, theta, phi);
        let acc = Vector3::new(p[0][2], p[1][2], p[2][2]);
        Truth {
            position: self.p0 + Vector3::new(p[0][0], p[1][0], p[2][0]),
            velocity: Vector3::new(p[0][1], p[1][1], p[2][1]),
            attitude: UnitQuaternion::from_matrix(&r),
            gyro: euler_rates_to_body(theta, phi) * rates,
            specific_force: r.transpose() * (acc + Vector3::new(0.0, 0.0, G)),
        }
    }
}

/// The test sensors' noise, in the units of the estimator's `ImuNoise`.
#[derive(Debug, Clone, Copy)]
pub struct SensorNoise {
    pub gyro_noise_density: f64,
    pub gyro_bias_walk: f64,
    pub accel_noise_density: f64,
    pub accel_bias_walk: f64,
    /// The initial biases' std per axis (rad/s, m/s^2).
    pub gyro_bias_std: f64,
    pub accel_bias_std: f64,
    /// The pose source's noise (m, rad about body axes), per axis.
    pub position_std: f64,
    pub attitude_std: f64,
}

impl SensorNoise {
    pub const ZERO: Self = Self {
        gyro_noise_density: 0.0,
        gyro_bias_walk: 0.0,
        accel_noise_density: 0.0,
        accel_bias_walk: 0.0,
        gyro_bias_std: 0.0,
        accel_bias_std: 0.0,
        position_std: 0.0,
        attitude_std: 0.0,
    };
}

/// The pose source's schedule: a sample taken every `every` IMU steps, arriving `latency`
/// IMU steps later; `with_attitude` for motion capture, position only (GNSS) otherwise.
#[derive(Debug, Clone, Copy)]
pub struct PoseSchedule {
    pub every: usize,
    pub latency: usize,
    pub with_attitude: bool,
    /// The std the samples declare (m, rad); may differ from the noise actually added.
    pub declared_position_std: f64,
    pub declared_attitude_std: f64,
}

/// The test sensors over one trajectory: IMU every step `dt`, poses on `schedule`, encoders
/// reading `joints(t)` every step quantised to `resolution`.
pub struct Sensors<'a, T: Trajectory> {
    pub trajectory: &'a T,
    pub dt: f64,
    pub noise: SensorNoise,
    pub schedule: PoseSchedule,
    pub rng: Rng,
    pub gyro_bias: Vector3<f64>,
    pub accel_bias: Vector3<f64>,
    /// Samples taken and waiting to arrive: (arrival step, sample).
    pending: Vec<(usize, PoseSample)>,
}

impl<'a, T: Trajectory> Sensors<'a, T> {
    pub fn new(
        trajectory: &'a T,
        dt: f64,
        noise: SensorNoise,
        schedule: PoseSchedule,
        seed: u64,
    ) -> Self {
        let mut rng = Rng::new(seed);
        let gyro_bias = Vector3::from_fn(|_, _| rng.normal(0.0, noise.gyro_bias_std));
        let accel_bias = Vector3::from_fn(|_, _| rng.normal(0.0, noise.accel_bias_std));
        Self {
            trajectory,
            dt,
            noise,
            schedule,
            rng,
            gyro_bias,
            accel_bias,
            pending: Vec::new(),
        }
    }

    fn gauss3(&mut self, std: f64) -> Vector3<f64> {
        let rng = &mut self.rng;
        Vector3::from_fn(|_, _| rng.normal(0.0, std))
    }

    /// The readings at step `k` (time `k dt`); the biases walk after the step's IMU sample.
    pub fn readings(&mut self, k: usize) -> Readings {
        let t = k as f64 * self.dt;
        let truth = self.trajectory.at(t);
        let n = self.noise;
        let sq = self.dt.sqrt();
        let gyro = truth.gyro + self.gyro_bias + self.gauss3(n.gyro_noise_density / sq);
        let accel =
            truth.specific_force + self.accel_bias + self.gauss3(n.accel_noise_density / sq);
        let imu = ImuSample {
            time: t,
            gyro,
            accel,
        };
        let gw = self.gauss3(n.gyro_bias_walk * sq);
        let aw = self.gauss3(n.accel_bias_walk * sq);
        self.gyro_bias += gw;
        self.accel_bias += aw;

        let s = self.schedule;
        if k.is_multiple_of(s.every) {
            let position = truth.position + self.gauss3(n.position_std);
            let attitude = s.with_attitude.then(|| {
                let d = self.gauss3(n.attitude_std);
                truth.attitude * UnitQuaternion::from_scaled_axis(d)
            });
            let sample = PoseSample {
                source: if s.with_attitude {
                    PoseSourceKind::Mocap
                } else {
                    PoseSourceKind::Gnss
                },
                time: t,
                arrival: (k + s.latency) as f64 * self.dt,
                position,
                position_std: Vector3::repeat(s.declared_position_std),
                attitude,
                attitude_std: if s.with_attitude {
                    Vector3::repeat(s.declared_attitude_std)
                } else {
                    Vector3::zeros()
                },
                velocity: None,
                velocity_std: Vector3::zeros(),
                quality: None,
            };
            self.pending.push((k + s.latency, sample));
        }
        let pose = self
            .pending
            .iter()
            .position(|(arrival, _)| *arrival == k)
            .map(|i| self.pending.remove(i).1);
        let mut r = Readings::new(t, imu);
        if let Some(p) = pose {
            r = r.with(Sample::Pose(p));
        }
        r
    }
}

/// An encoder reading of `angles` (rad) quantised to `resolution` (rad), taken at `time`,
/// arriving at `arrival`.
pub fn encoder(time: f64, arrival: f64, angles: Vector2<f64>, resolution: f64) -> EncoderSample {
    EncoderSample {
        time,
        arrival,
        angles: angles.map(|a| (a / resolution).round() * resolution),
        resolution,
    }
}

/// The two-sided 95 % band of the mean of `runs` independent chi-square variables with `dof`
/// degrees of freedom each: `[chi2_{0.025}(runs dof), chi2_{0.975}(runs dof)] / runs`.
pub fn chi_square_band(runs: usize, dof: usize) -> (f64, f64) {
    use statrs::distribution::{ChiSquared, ContinuousCDF};
    let n = (runs * dof) as f64;
    let chi = ChiSquared::new(n).expect("dof > 0");
    (
        chi.inverse_cdf(0.025) / runs as f64,
        chi.inverse_cdf(0.975) / runs as f64,
    )
}

/// Whether `s` is a pose sample.
pub fn is_pose(s: &Sample) -> bool {
    matches!(s, Sample::Pose(_))
}

/// `readings` with the samples for which `which` is true left out.
pub fn without(readings: &Readings, which: impl Fn(&Sample) -> bool) -> Readings {
    let mut r = *readings;
    r.samples.retain(|s| !which(s));
    r
}

/// The same readings with each sample for which `which` is true (of any kind) delivered
/// `latency` steps after it arrived in `on_time` (its arrival stamp moved, its time kept);
/// those that would arrive past the end are lost.
pub fn delayed(
    on_time: &[Readings],
    latency: usize,
    which: impl Fn(&Sample) -> bool,
) -> Vec<Readings> {
    let mut out: Vec<Readings> = on_time.iter().map(|r| without(r, &which)).collect();
    for (k, r) in on_time.iter().enumerate() {
        if k + latency >= out.len() {
            break;
        }
        let arrival = out[k + latency].time;
        for s in r.samples.iter().filter(|s| which(s)) {
            let mut s = *s;
            match &mut s {
                Sample::Pose(p) => p.arrival = arrival,
                Sample::Encoders(e) => e.arrival = arrival,
                Sample::Magnetometer(m) => m.arrival = arrival,
                Sample::Barometer(b) => b.arrival = arrival,
                Sample::Stationary(z) => z.arrival = arrival,
            }
            assert!(
                out[k + latency].samples.push(s),
                "a period holds every sensor's sample"
            );
        }
    }
    out
}
