//! Delayed fusion: a history of past filter states, IMU samples and the samples (pose,
//! magnetometer, barometer: [`Aiding`]) fused in each interval, so that a sample taken at
//! `time` and delivered later is fused **at its time** and the IMU samples stored since are
//! propagated again to now. "Pose sample" below stands for any of them.
//!
//! The history holds one entry per IMU sample: the sample (taken at `t_k`), the pose
//! samples fused in the interval `(t_{k-1}, t_k]`, sorted by time, and the filter's state
//! at `t_k` after them. An entry is computed from the one before it: propagate from
//! `t_{k-1}` to each pose sample's time in turn, fuse it, then propagate to `t_k`, with the
//! IMU input over the interval taken as the mean of the samples at `t_{k-1}` and `t_k`
//! (trapezoidal; the first interval uses its one sample). A delayed sample is inserted into
//! the entry whose interval holds its time, and that entry and every later one are computed
//! again. A sample delivered on time takes the same path, so a delayed sample gives the state
//! the same sample would have given had it arrived when it was taken.
//!
//! Entries whose successors are older than `now - horizon` are dropped (the oldest kept
//! entry anchors the rest), so a sample can be fused if it was taken no earlier than
//! `now - horizon`; an older one is dropped and counted. Memory is bounded by the horizon
//! times the IMU rate; the history grows to that once and then reuses its storage.

use std::collections::VecDeque;

use uam_model::readings::{ImuSample, Innovation, PoseSample, Sample};

use crate::aiding_update::{fuse_barometer, fuse_magnetometer, fuse_stationary};
use crate::config::ImuNoise;
use crate::eskf::{FilterState, ImuInput};
use crate::pose_update::{UpdateRejected, fuse_pose, fuse_position, fuse_position_velocity};

/// A sample the history fuses at its time: any onboard [`Sample`] (a pose, a magnetometer or
/// a barometer sample; an encoder sample is the joint filter's, [`crate::joints`]: the
/// estimator never gives it to the history). A new aiding sensor's sample is fused by its arm
/// in [`fuse`].
pub type Aiding = Sample;

/// Fuses `sample` into `state` (at its time); returns the NIS and its dimension, or `None`
/// for a sample this filter does not fuse (the encoders).
fn fuse(sample: &Aiding, state: &mut FilterState) -> Result<Option<(f64, usize)>, UpdateRejected> {
    match sample {
        Aiding::Pose(s) => match (s.attitude, s.velocity) {
            (Some(q), _) => fuse_pose(state, &s.position, &s.position_std, &q, &s.attitude_std)
                .map(|nis| (nis, 6)),
            (None, Some(v)) => {
                fuse_position_velocity(state, &s.position, &s.position_std, &v, &s.velocity_std)
                    .map(|nis| (nis, 6))
            }
            (None, None) => fuse_position(state, &s.position, &s.position_std).map(|nis| (nis, 3)),
        }
        .map(Some),
        Aiding::Magnetometer(s) => fuse_magnetometer(state, s).map(|nis| Some((nis, 3))),
        Aiding::Barometer(s) => fuse_barometer(state, s).map(|nis| Some((nis, 1))),
        Aiding::Stationary(s) => fuse_stationary(state, s).map(|nis| Some((nis, 3))),
        Aiding::Encoders(_) => Ok(None),
    }
}

/// The most pose samples one IMU interval can hold; a further one is dropped and counted.
pub const MAX_FUSIONS_PER_INTERVAL: usize = 4;

/// Time stamps closer than this (s) are the same instant (the stamps of a sample delivered
/// late are computed as arrival minus latency, which rounds).
pub const TIME_TOLERANCE: f64 = 1e-9;

/// A sample held in the history, with whether its innovation has been reported.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Fusion {
    sample: Aiding,
    reported: bool,
}

/// One IMU sample's interval: see the module doc.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Entry {
    /// The IMU sample taken at the interval's end; `None` for the initial entry.
    imu: Option<ImuSample>,
    /// The pose samples fused in the interval, sorted by time; the first `count` are used.
    fusions: [Option<Fusion>; MAX_FUSIONS_PER_INTERVAL],
    /// The filter at the interval's end, after its fusions.
    state: FilterState,
}

/// What happened to a pose sample offered to [`History::add_pose`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PoseOutcome {
    /// Fused at its time.
    Fused,
    /// Taken before the history's oldest state: dropped.
    TooOld,
    /// Taken after the latest IMU sample: dropped.
    FromTheFuture,
    /// Its interval already holds [`MAX_FUSIONS_PER_INTERVAL`] samples: dropped.
    IntervalFull,
}

/// The delayed-fusion history (see the module doc).
#[derive(Debug, Clone)]
pub struct History {
    entries: VecDeque<Entry>,
    horizon: f64,
    noise: ImuNoise,
    gravity: f64,
    /// How many pose samples were dropped.
    dropped: usize,
    /// How many pose updates failed (innovation covariance not positive definite).
    rejected: usize,
    /// Whether the latest entry's state is still to be computed ([`History::push_imu`]): only
    /// its time is set.
    stale: bool,
}

impl History {
    /// The most memory (bytes) that a history keeping `horizon` (s) of IMU samples taken
    /// every `imu_dt` (s) holds: its most entries (one per sample over the horizon, and the
    /// anchor), with the growth of its storage by doubling. What a batch of simulations
    /// checks its size against before making any (Python's `uam.VecEnv`).
    pub fn memory_bound(horizon: f64, imu_dt: f64) -> u64 {
        let samples = (horizon / imu_dt).ceil();
        let entries = if samples.is_finite() && samples >= 0.0 {
            (samples as u64).saturating_add(2)
        } else {
            u64::MAX
        };
        entries
            .checked_next_power_of_two()
            .unwrap_or(u64::MAX)
            .saturating_mul(std::mem::size_of::<Entry>() as u64)
    }

    /// A history starting from `initial`, keeping `horizon` (s) of the past, propagating with
    /// the noise model `noise` and gravity `gravity` (m/s^2).
    pub fn new(initial: FilterState, horizon: f64, noise: ImuNoise, gravity: f64) -> Self {
        let mut entries = VecDeque::new();
        entries.push_back(Entry {
            imu: None,
            fusions: [None; MAX_FUSIONS_PER_INTERVAL],
            state: initial,
        });
        Self {
            entries,
            horizon,
            noise,
            gravity,
            dropped: 0,
            rejected: 0,
            stale: false,
        }
    }

    /// The filter's state at the latest IMU sample.
    pub fn latest(&self) -> &FilterState {
        debug_assert!(
            !self.stale,
            "the latest entry is computed before it is read"
        );
        &self.back().state
    }

    fn back(&self) -> &Entry {
        self.entries.back().expect("the history is never empty")
    }

    /// How many pose samples were dropped (too old, from the future, or an interval full).
    pub fn dropped(&self) -> usize {
        self.dropped
    }

    /// How many pose updates were refused as singular.
    pub fn rejected(&self) -> usize {
        self.rejected
    }

    /// Propagates to the IMU sample `imu` (taken at `imu.time`, after the latest one),
    /// reporting into `innovations`, and drops what the horizon no longer needs.
    pub fn add_imu(&mut self, imu: &ImuSample, innovations: &mut Vec<Innovation>) {
        self.push_imu(imu);
        self.settle(innovations);
    }

    /// [`History::add_imu`] but for the propagation to `imu`, which waits for
    /// [`History::settle`] or for the next sample fused by [`History::add`] (whose
    /// re-propagation computes the latest entry anyway). The same states as `add_imu` then
    /// `add`: the propagation `add_imu` made would be overwritten by the re-propagation.
    pub(crate) fn push_imu(&mut self, imu: &ImuSample) {
        self.settle(&mut Vec::new());
        let mut state = self.back().state;
        // The time the computation ends at, which placing a sample reads.
        state.time = imu.time;
        self.entries.push_back(Entry {
            imu: Some(*imu),
            fusions: [None; MAX_FUSIONS_PER_INTERVAL],
            state,
        });
        self.stale = true;
        let oldest_needed = imu.time - self.horizon;
        while self.entries.len() > 2 && self.entries[1].state.time < oldest_needed {
            self.entries.pop_front();
        }
    }

    /// Computes the latest entry if [`History::push_imu`] left it to be computed.
    pub(crate) fn settle(&mut self, innovations: &mut Vec<Innovation>) {
        if self.stale {
            self.compute(self.entries.len() - 1, innovations);
            self.stale = false;
        }
    }

    /// Fuses `pose` at its time `pose.time` (see the module doc), reporting its innovation.
    pub fn add_pose(
        &mut self,
        pose: &PoseSample,
        innovations: &mut Vec<Innovation>,
    ) -> PoseOutcome {
        self.add(&Aiding::Pose(*pose), innovations)
    }

    /// Fuses `sample` (any kind) at its time, reporting its innovation; what
    /// [`History::add_pose`] does for a pose.
    pub fn add(&mut self, sample: &Aiding, innovations: &mut Vec<Innovation>) -> PoseOutcome {
        let outcome = self.insert(sample);
        match outcome {
            Ok(k) => {
                self.recompute_from(k, innovations);
                PoseOutcome::Fused
            }
            Err(why) => {
                self.dropped += 1;
                why
            }
        }
    }

    /// Puts `sample` into the entry whose interval holds its time; returns that entry's
    /// index.
    fn insert(&mut self, sample: &Aiding) -> Result<usize, PoseOutcome> {
        let anchor = self.entries[0].state.time;
        let latest = self.back().state.time;
        let time = sample.time();
        if time > latest + TIME_TOLERANCE {
            return Err(PoseOutcome::FromTheFuture);
        }
        if time <= anchor + TIME_TOLERANCE || self.entries.len() < 2 {
            return Err(PoseOutcome::TooOld);
        }
        // The first entry (after the anchor) whose end is at or after the sample's time.
        let k = self
            .entries
            .partition_point(|e| e.state.time < time - TIME_TOLERANCE)
            .max(1);
        let entry = &mut self.entries[k];
        let mut sample = *sample;
        if (sample.time() - entry.state.time).abs() <= TIME_TOLERANCE {
            sample.set_time(entry.state.time);
        }
        let used = entry.fusions.iter().filter(|f| f.is_some()).count();
        if used == MAX_FUSIONS_PER_INTERVAL {
            return Err(PoseOutcome::IntervalFull);
        }
        // Insert sorted by time, after samples of the same time (arrival order).
        let at = entry.fusions[..used]
            .iter()
            .position(|f| f.is_some_and(|f| f.sample.time() > sample.time()))
            .unwrap_or(used);
        for i in (at..used).rev() {
            entry.fusions[i + 1] = entry.fusions[i];
        }
        entry.fusions[at] = Some(Fusion {
            sample,
            reported: false,
        });
        Ok(k)
    }

    /// Computes entries `k..` again from entry `k - 1`.
    fn recompute_from(&mut self, k: usize, innovations: &mut Vec<Innovation>) {
        for i in k..self.entries.len() {
            self.compute(i, innovations);
        }
        self.stale = false;
    }

    /// Computes entry `i`'s state from entry `i - 1` (see the module doc), in place.
    fn compute(&mut self, i: usize, innovations: &mut Vec<Innovation>) {
        let (noise, gravity) = (self.noise, self.gravity);
        let mut pair = self.entries.range_mut(i - 1..=i);
        let (Some(previous), Some(entry)) = (pair.next(), pair.next()) else {
            unreachable!("entry {i} and the one before it are in the history");
        };
        let previous_imu = previous.imu;
        // Copied once, from one entry to the next.
        entry.state = previous.state;
        let imu = entry.imu.expect("only the initial entry has no IMU sample");
        let input = match previous_imu {
            Some(p) => ImuInput {
                gyro: (p.gyro + imu.gyro) * 0.5,
                accel: (p.accel + imu.accel) * 0.5,
            },
            None => ImuInput {
                gyro: imu.gyro,
                accel: imu.accel,
            },
        };
        let state = &mut entry.state;
        for fusion in entry.fusions.iter_mut().flatten() {
            let s = &fusion.sample;
            let time = s.time();
            state.propagate(&input, time - state.time, &noise, gravity);
            state.time = time;
            let result = fuse(s, state);
            if !fusion.reported {
                fusion.reported = true;
                match result {
                    Ok(Some((nis, dim))) => innovations.push(Innovation { time, nis, dim }),
                    Ok(None) => {}
                    Err(_) => self.rejected += 1,
                }
            }
        }
        state.propagate(&input, imu.time - state.time, &noise, gravity);
        state.time = imu.time;
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{UnitQuaternion, Vector3};

    use uam_model::readings::PoseSourceKind;

    use super::*;
    use crate::eskf::{Covariance, Nominal};

    /// The bits of a filter state (nominal and covariance), for comparisons that tell `-0`
    /// from `+0` and do not fail on a NaN.
    fn bits(s: &FilterState) -> Vec<u64> {
        let n = &s.nominal;
        [s.time, n.baro_bias, s.baro_bias_walk]
            .iter()
            .chain(n.position.iter())
            .chain(n.velocity.iter())
            .chain(n.attitude.coords.iter())
            .chain(n.gyro_bias.iter())
            .chain(n.accel_bias.iter())
            .chain(s.covariance.iter())
            .map(|x| x.to_bits())
            .collect()
    }

    /// `push_imu`, the samples, then `settle` give the very states, innovations and counts of
    /// `add_imu` then the samples: late samples (one to twelve periods late, some beyond the
    /// horizon), samples in the latest interval, two in one period, and periods without any.
    #[test]
    fn deferring_the_latest_propagation_gives_the_same_states() {
        let dt = 1e-3;
        let nominal = Nominal {
            position: Vector3::new(0.1, -0.2, 1.0),
            velocity: Vector3::new(0.3, 0.0, -0.1),
            attitude: UnitQuaternion::from_euler_angles(0.05, -0.02, 0.3),
            gyro_bias: Vector3::zeros(),
            accel_bias: Vector3::zeros(),
            baro_bias: 0.0,
        };
        let initial = FilterState::new(0.0, nominal, Covariance::identity() * 1e-3);
        let mut eager = History::new(initial, 0.01, ImuNoise::default(), 9.81);
        let mut lazy = eager.clone();
        let (mut eager_innovations, mut lazy_innovations) = (Vec::new(), Vec::new());
        let pose = |k: usize, late: usize| {
            let t = k.saturating_sub(late) as f64 * dt + if late == 3 { 0.4 * dt } else { 0.0 };
            Aiding::Pose(PoseSample {
                source: PoseSourceKind::Mocap,
                time: t,
                arrival: k as f64 * dt,
                position: Vector3::new(0.1 + 0.3 * t, -0.2, 1.0 - 0.1 * t),
                position_std: Vector3::repeat(0.005),
                attitude: Some(UnitQuaternion::from_euler_angles(0.05, -0.02, 0.3)),
                attitude_std: Vector3::repeat(0.01),
                velocity: None,
                velocity_std: Vector3::zeros(),
                quality: None,
            })
        };
        let mut fused = 0;
        for k in 1..=400 {
            let phase = k as f64 * 0.01;
            let imu = ImuSample {
                time: k as f64 * dt,
                gyro: Vector3::new(0.1 * phase.sin(), 0.05, -0.02 * phase.cos()),
                accel: Vector3::new(0.2 * phase.cos(), -0.1, 9.81 + 0.3 * phase.sin()),
            };
            let samples: Vec<Aiding> = match k % 7 {
                0 => vec![pose(k, 10)],
                1 => vec![pose(k, 0)],
                2 => vec![pose(k, 3), pose(k, 1)],
                3 => vec![pose(k, 12)],
                _ => vec![],
            };
            eager.add_imu(&imu, &mut eager_innovations);
            lazy.push_imu(&imu);
            for s in &samples {
                let a = eager.add(s, &mut eager_innovations);
                let b = lazy.add(s, &mut lazy_innovations);
                assert_eq!(a, b, "period {k}");
                fused += usize::from(a == PoseOutcome::Fused);
            }
            lazy.settle(&mut lazy_innovations);
            assert_eq!(bits(eager.latest()), bits(lazy.latest()), "period {k}");
            assert_eq!(eager_innovations, lazy_innovations, "period {k}");
        }
        assert_eq!(eager.dropped(), lazy.dropped());
        assert_eq!(eager.rejected(), lazy.rejected());
        // Both paths were taken: samples fused late and samples dropped as too old.
        assert!(
            fused > 150 && eager.dropped() > 40,
            "{fused} fused, {} dropped",
            eager.dropped()
        );
    }

    #[test]
    fn a_history_never_holds_more_than_its_memory_bound() {
        let (horizon, dt) = (0.25, 1e-3);
        let nominal = Nominal {
            position: Vector3::zeros(),
            velocity: Vector3::zeros(),
            attitude: UnitQuaternion::identity(),
            gyro_bias: Vector3::zeros(),
            accel_bias: Vector3::zeros(),
            baro_bias: 0.0,
        };
        let initial = FilterState::new(0.0, nominal, Covariance::identity() * 1e-4);
        let mut h = History::new(initial, horizon, ImuNoise::default(), 9.81);
        let bound = History::memory_bound(horizon, dt);
        let mut innovations = Vec::new();
        let mut most = 0;
        for k in 1..=2000 {
            let imu = ImuSample {
                time: k as f64 * dt,
                gyro: Vector3::zeros(),
                accel: Vector3::new(0.0, 0.0, 9.81),
            };
            h.add_imu(&imu, &mut innovations);
            let held = (h.entries.capacity() * std::mem::size_of::<Entry>()) as u64;
            assert!(held <= bound, "{held} > {bound} after {k} samples");
            most = most.max(h.entries.len());
        }
        // The horizon's samples are kept, so the bound is of the right size, not just large.
        assert!(most as f64 >= horizon / dt, "{most}");
        assert!(bound <= 2 * (most as u64 + 2) * std::mem::size_of::<Entry>() as u64);
    }
}
