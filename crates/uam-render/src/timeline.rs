//! Sampling a run at the video frame rate: the frame at any time, interpolated.
//!
//! Logged frames need not be evenly spaced nor at the video rate. Video frame `k` shows time
//! `t0 + k / fps`; its [`Frame`] is linearly interpolated between the two logged frames around
//! it (Euler angles along the shorter arc, the payload's rotation by slerp); discrete fields
//! (saturation) come from the nearer frame.

use nalgebra::{Rotation3, UnitQuaternion};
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
            wind_force: Vector3::zeros(),
            payload: None,
            contact_force: Some(0.0),
            saturated: false,
            measured: Default::default(),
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

    #[test]
    fn unordered_or_empty_runs_are_rejected() {
        assert!(validate_frames(&[]).is_err());
        assert!(validate_frames(&[frame(1.0, 0.0, 0.0), frame(0.5, 0.0, 0.0)]).is_err());
        assert!(validate_frames(&[frame(f64::NAN, 0.0, 0.0)]).is_err());
        assert!(validate_frames(&[frame(0.0, 0.0, 0.0), frame(0.0, 0.0, 0.0)]).is_ok());
    }
}
