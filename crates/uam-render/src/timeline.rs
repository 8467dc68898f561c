//! Sampling a run at the video frame rate: the frame at any time, interpolated.
//!
//! Logged frames need not be evenly spaced nor at the video rate. Video frame `k` shows time
//! `t0 + k / fps`; its [`Frame`] is linearly interpolated between the two logged frames around
//! it (Euler angles along the shorter arc, the payload's rotation by slerp); discrete fields
//! (saturation) come from the nearer frame.
//!
//! [`VideoSampler`] does the same as the run goes, one logged frame at a time: it keeps only
//! the video frames and the box around the drone's path, so a run of any length sampled at
//! the video rate holds `duration * fps` frames, never every logged one.

use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use uam_model::Transform;
use uam_model::record::Frame;

use crate::error::RenderError;
use uam_model::math::wrap_angle;

/// Checks that `frames` is non-empty with finite, non-decreasing times.
pub fn validate_frames(frames: &[Frame]) -> Result<(), RenderError> {
    if frames.is_empty() {
        return Err(RenderError::InvalidInput {
            what: "frames",
            detail: "the run has no frames".into(),
        });
    }
    for (k, w) in frames.windows(2).enumerate() {
        if w[1].time.partial_cmp(&w[0].time).is_none_or(|o| o.is_lt()) {
            return Err(RenderError::InvalidInput {
                what: "frames",
                detail: format!(
                    "frame {} has time {} s after {} s: times must be finite and non-decreasing",
                    k + 1,
                    w[1].time,
                    w[0].time
                ),
            });
        }
    }
    if !frames[0].time.is_finite() || !frames[frames.len() - 1].time.is_finite() {
        return Err(RenderError::InvalidInput {
            what: "frames",
            detail: "frame times must be finite".into(),
        });
    }
    Ok(())
}

/// Number of video frames covering `frames` at `fps`: from the first frame's time through
/// the last one's, inclusive (a 70 s run at 30 fps gives 2101).
pub fn video_frame_count(frames: &[Frame], fps: f64) -> u64 {
    match (frames.first(), frames.last()) {
        (Some(a), Some(b)) => ((b.time - a.time) * fps + 1e-9).floor().max(0.0) as u64 + 1,
        _ => 0,
    }
}

/// The state at `time` (s), interpolated; clamped to the first and last frames.
///
/// `frames` must pass [`validate_frames`].
pub fn sample(frames: &[Frame], time: f64) -> Frame {
    let n = frames.len();
    let i = frames.partition_point(|f| f.time <= time);
    if i == 0 {
        return with_time(frames[0], time);
    }
    if i >= n {
        return with_time(frames[n - 1], time);
    }
    let (a, b) = (&frames[i - 1], &frames[i]);
    let span = b.time - a.time;
    let s = if span > 0.0 {
        ((time - a.time) / span).clamp(0.0, 1.0)
    } else {
        1.0
    };
    interpolate(a, b, s, time)
}

/// A run sampled at the video rate: video frame `k` at `t0 + k / fps`, and the drone's path as
/// the corners of its bounding box (what the fixed camera frames).
#[derive(Debug, Clone, PartialEq)]
pub struct SampledRun {
    /// One frame per video frame, as [`sample`] gives it.
    pub frames: Vec<Frame>,
    /// The lowest and highest corner of the box around every finite drone position (m,
    /// world); empty if no position was finite.
    pub path_box: Vec<Vector3<f64>>,
    /// Logged frames seen.
    pub logged: u64,
    /// The video rate it was sampled at (frames/s).
    pub fps: f64,
}

/// Samples a run at `fps` as its frames arrive ([`VideoSampler::push`], times
/// non-decreasing): the frames [`SampledRun`] holds are exactly
/// `sample(all_frames, t0 + k / fps)` for `k` in `0..video_frame_count(all_frames, fps)`,
/// without keeping the logged frames.
#[derive(Debug, Clone)]
pub struct VideoSampler {
    fps: f64,
    t0: f64,
    /// The latest logged frame.
    last: Option<Frame>,
    logged: u64,
    frames: Vec<Frame>,
    lo: Vector3<f64>,
    hi: Vector3<f64>,
}

impl VideoSampler {
    /// A sampler at `fps` video frames per second (1 to 240).
    pub fn new(fps: f64) -> Result<Self, RenderError> {
        crate::config::validate_fps(fps)?;
        Ok(Self {
            fps,
            t0: 0.0,
            last: None,
            logged: 0,
            frames: Vec::new(),
            lo: Vector3::repeat(f64::INFINITY),
            hi: Vector3::repeat(f64::NEG_INFINITY),
        })
    }

    /// The time of video frame `k` (s).
    fn target(&self, k: usize) -> f64 {
        self.t0 + k as f64 / self.fps
    }

    /// Takes the next logged frame: its time must be finite and not before the previous one's.
    pub fn push(&mut self, frame: &Frame) -> Result<(), RenderError> {
        if !frame.time.is_finite() {
            return Err(RenderError::InvalidInput {
                what: "frames",
                detail: format!(
                    "frame {} has time {} s: frame times must be finite",
                    self.logged, frame.time
                ),
            });
        }
        let p = frame.q.xyz();
        if p.iter().all(|v| v.is_finite()) {
            self.lo = self.lo.inf(&p);
            self.hi = self.hi.sup(&p);
        }
        match self.last {
            None => self.t0 = frame.time,
            Some(a) => {
                if frame.time < a.time {
                    return Err(RenderError::InvalidInput {
                        what: "frames",
                        detail: format!(
                            "frame {} has time {} s after {} s: times must be finite and non-decreasing",
                            self.logged, frame.time, a.time
                        ),
                    });
                }
                // Every video time in [a.time, frame.time) lies between `a` (the last frame
                // at or before it) and `frame` (the first after it), as in `sample`.
                loop {
                    let time = self.target(self.frames.len());
                    if frame.time <= time {
                        break;
                    }
                    let span = frame.time - a.time;
                    let s = ((time - a.time) / span).clamp(0.0, 1.0);
                    self.frames.push(interpolate(&a, frame, s, time));
                }
            }
        }
        self.last = Some(*frame);
        self.logged += 1;
        Ok(())
    }

    /// Video frames sampled so far.
    pub fn sampled(&self) -> usize {
        self.frames.len()
    }

    /// Logged frames pushed so far.
    pub fn logged(&self) -> u64 {
        self.logged
    }

    /// The sampled run; an error if no frame was pushed.
    pub fn finish(mut self) -> Result<SampledRun, RenderError> {
        let Some(last) = self.last else {
            return Err(RenderError::InvalidInput {
                what: "frames",
                detail: "the run has no frames".into(),
            });
        };
        let count = ((last.time - self.t0) * self.fps + 1e-9).floor().max(0.0) as usize + 1;
        self.frames.truncate(count);
        while self.frames.len() < count {
            let time = self.target(self.frames.len());
            self.frames.push(with_time(last, time));
        }
        let path_box = if self.lo.iter().all(|v| v.is_finite()) {
            vec![self.lo, self.hi]
        } else {
            Vec::new()
        };
        Ok(SampledRun {
            frames: self.frames,
            path_box,
            logged: self.logged,
            fps: self.fps,
        })
    }
}

fn with_time(mut f: Frame, time: f64) -> Frame {
    f.time = time;
    f
}

/// `a` at `s = 0`, `b` at `s = 1`.
fn interpolate(a: &Frame, b: &Frame, s: f64, time: f64) -> Frame {
    let lerp = |x: f64, y: f64| x + (y - x) * s;
    let lerp_angle = |x: f64, y: f64| x + wrap_angle(y - x) * s;
    let mut q = a.q + (b.q - a.q) * s;
    for k in 3..6 {
        q[k] = lerp_angle(a.q[k], b.q[k]);
    }
    let mut q_des = a.q_des + (b.q_des - a.q_des) * s;
    for k in 3..6 {
        q_des[k] = lerp_angle(a.q_des[k], b.q_des[k]);
    }
    let euler = |x: &nalgebra::Vector3<f64>, y: &nalgebra::Vector3<f64>| {
        nalgebra::Vector3::new(
            lerp_angle(x[0], y[0]),
            lerp_angle(x[1], y[1]),
            lerp_angle(x[2], y[2]),
        )
    };
    let near = if s < 0.5 { a } else { b };
    Frame {
        time,
        q,
        q_des,
        gripper: lerp(a.gripper, b.gripper),
        ee_position: a.ee_position.lerp(&b.ee_position, s),
        ee_euler: euler(&a.ee_euler, &b.ee_euler),
        ee_position_des: a.ee_position_des.lerp(&b.ee_position_des, s),
        ee_euler_des: euler(&a.ee_euler_des, &b.ee_euler_des),
        u: a.u.lerp(&b.u, s),
        disturbance: a.disturbance.lerp(&b.disturbance, s),
        disturbance_true: near.disturbance_true,
        wind_force: a.wind_force.lerp(&b.wind_force, s),
        payload: match (a.payload, b.payload) {
            (Some(pa), Some(pb)) => Some(lerp_pose(&pa, &pb, s)),
            _ => near.payload,
        },
        contact_force: match (a.contact_force, b.contact_force) {
            (Some(x), Some(y)) => Some(lerp(x, y)),
            _ => near.contact_force,
        },
        saturated: near.saturated,
        measured: near.measured,
        onboard: near.onboard,
        rotor_speeds: near.rotor_speeds,
        force: near.force,
    }
}

fn lerp_pose(a: &Transform, b: &Transform, s: f64) -> Transform {
    let qa = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(a.r));
    let qb = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(b.r));
    let r = qa
        .try_slerp(&qb, s, 1e-9)
        .unwrap_or(if s < 0.5 { qa } else { qb });
    Transform::new(*r.to_rotation_matrix().matrix(), a.p.lerp(&b.p, s))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector3, Vector6};
    use uam_model::Vector8;

    fn frame(time: f64, x: f64, yaw: f64) -> Frame {
        let mut q = Vector8::zeros();
        q[0] = x;
        q[3] = yaw;
        Frame {
            time,
            q,
            q_des: q,
            gripper: 0.0,
            ee_position: Vector3::zeros(),
            ee_euler: Vector3::zeros(),
            ee_position_des: Vector3::zeros(),
            ee_euler_des: Vector3::zeros(),
            u: Vector6::zeros(),
            disturbance: Vector8::zeros(),
            disturbance_true: None,
            wind_force: Vector3::zeros(),
            payload: None,
            contact_force: Some(0.0),
            saturated: false,
            measured: Default::default(),
            onboard: None,
            rotor_speeds: None,
            force: None,
        }
    }

    #[test]
    fn samples_interpolate_between_frames_and_clamp_at_the_ends() {
        let frames = [frame(0.0, 0.0, 3.0), frame(1.0, 2.0, -3.0)];
        let mid = sample(&frames, 0.25);
        assert!((mid.q[0] - 0.5).abs() < 1e-12);
        // Yaw goes the short way through +-pi, not through 0.
        let expected = wrap_angle(3.0 + 0.25 * wrap_angle(-6.0));
        assert!((mid.q[3] - expected).abs() < 1e-12 && mid.q[3].abs() > 3.0);
        assert_eq!(sample(&frames, -1.0).q[0], 0.0);
        assert_eq!(sample(&frames, 5.0).q[0], 2.0);
        assert_eq!(sample(&frames, 5.0).time, 5.0);
    }

    #[test]
    fn a_70_s_run_at_30_fps_has_2101_video_frames() {
        let frames = [frame(0.0, 0.0, 0.0), frame(70.0, 0.0, 0.0)];
        assert_eq!(video_frame_count(&frames, 30.0), 2101);
        assert_eq!(video_frame_count(&frames[..1], 30.0), 1);
    }

    /// The sampler, fed frame by frame, gives bit for bit what `sample` gives on the whole
    /// run: uneven steps, repeated times, a video rate not dividing the log rate, a last frame
    /// between video times.
    #[test]
    fn sampling_as_the_run_goes_equals_sampling_the_whole_run() {
        let mut frames = Vec::new();
        let mut t = 0.25;
        for k in 0..400 {
            frames.push(frame(t, (k as f64 * 0.37).sin(), (k as f64 * 0.05) - 3.0));
            if k % 17 == 5 {
                frames.push(frame(t, 0.5, 1.0));
            }
            t += 0.01 + 0.004 * ((k % 3) as f64);
        }
        for fps in [1.0, 7.0, 30.0, 100.0, 240.0] {
            let mut sampler = VideoSampler::new(fps).unwrap();
            for f in &frames {
                sampler.push(f).unwrap();
            }
            let run = sampler.finish().unwrap();
            let count = video_frame_count(&frames, fps) as usize;
            assert_eq!(run.frames.len(), count, "{fps} fps");
            assert_eq!(run.logged, frames.len() as u64);
            let t0 = frames[0].time;
            for (k, got) in run.frames.iter().enumerate() {
                let want = sample(&frames, t0 + k as f64 / fps);
                assert_eq!(
                    format!("{got:?}"),
                    format!("{want:?}"),
                    "{fps} fps, frame {k}"
                );
            }
            let xs: Vec<f64> = frames.iter().map(|f| f.q[0]).collect();
            let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            assert_eq!((run.path_box[0].x, run.path_box[1].x), (lo, hi));
        }
        let mut one = VideoSampler::new(30.0).unwrap();
        one.push(&frames[0]).unwrap();
        assert_eq!(one.finish().unwrap().frames.len(), 1);
    }

    #[test]
    fn the_sampler_rejects_what_validate_frames_rejects() {
        assert!(VideoSampler::new(30.0).unwrap().finish().is_err());
        let mut s = VideoSampler::new(30.0).unwrap();
        s.push(&frame(1.0, 0.0, 0.0)).unwrap();
        assert!(s.push(&frame(0.5, 0.0, 0.0)).is_err());
        let mut s = VideoSampler::new(30.0).unwrap();
        assert!(s.push(&frame(f64::NAN, 0.0, 0.0)).is_err());
        assert!(VideoSampler::new(0.0).is_err());
    }

    #[test]
    fn unordered_or_empty_runs_are_rejected() {
        assert!(validate_frames(&[]).is_err());
        assert!(validate_frames(&[frame(1.0, 0.0, 0.0), frame(0.5, 0.0, 0.0)]).is_err());
        assert!(validate_frames(&[frame(f64::NAN, 0.0, 0.0)]).is_err());
        assert!(validate_frames(&[frame(0.0, 0.0, 0.0), frame(0.0, 0.0, 0.0)]).is_ok());
    }
}
