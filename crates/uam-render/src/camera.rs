//! Cameras: where the eye is for each frame, and the view-projection matrix.
//!
//! The world frame is z-up (see `docs/conventions.md`). Projection follows wgpu's clip space:
//! right-handed view, depth mapped to `[0, 1]`, y up in normalized device coordinates.

use std::str::FromStr;

use nalgebra::{Matrix4, Point3, Vector3};
use uam_model::math::wrap_angle;

use crate::error::RenderError;

/// Vertical field of view (rad).
pub const FOV_Y: f64 = 50.0 * std::f64::consts::PI / 180.0;
/// Near clipping distance (m).
pub const NEAR: f64 = 0.05;
/// Far clipping distance (m).
pub const FAR: f64 = 200.0;

/// Which camera films the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CameraMode {
    /// Behind (along the drone's heading, `-x_b` turned by yaw only) and above the drone,
    /// following its position and yaw smoothly.
    #[default]
    Chase,
    /// World-fixed, framing the stands, the payload and the drone's path.
    Fixed,
    /// From the `-y` side, looking along `+y` (x to the right, z up), following the drone's
    /// position smoothly.
    Side,
}

impl CameraMode {
    /// The names [`FromStr`] accepts.
    pub const NAMES: [&'static str; 3] = ["chase", "fixed", "side"];

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            CameraMode::Chase => "chase",
            CameraMode::Fixed => "fixed",
            CameraMode::Side => "side",
        }
    }
}

impl FromStr for CameraMode {
    type Err = RenderError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "chase" => Ok(CameraMode::Chase),
            "fixed" => Ok(CameraMode::Fixed),
            "side" => Ok(CameraMode::Side),
            _ => Err(RenderError::InvalidConfig {
                field: "camera",
                detail: format!("`{s}`; use one of {}", CameraMode::NAMES.join(", ")),
            }),
        }
    }
}

/// Chase camera: distance behind the drone (m), height above it (m).
const CHASE_BACK: f64 = 1.6;
const CHASE_UP: f64 = 0.6;
/// Side camera: distance to the side (m), height above the drone (m).
const SIDE_DISTANCE: f64 = 2.0;
const SIDE_UP: f64 = 0.3;
/// Time constants of the follow filters (s): the look-at point, the eye's base, the yaw.
const TAU_TARGET: f64 = 0.15;
const TAU_BASE: f64 = 0.5;
const TAU_YAW: f64 = 1.0;
/// A gap in time longer than this (s), or time going backwards, snaps the camera.
const MAX_GAP: f64 = 1.0;
/// The look-at point sits this far below the body frame (m): between hull and gripper.
const TARGET_DROP: f64 = 0.1;

/// The eye of one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraPose {
    /// Eye position (m, world).
    pub eye: Vector3<f64>,
    /// Look-at point (m, world).
    pub target: Vector3<f64>,
}

impl CameraPose {
    /// The view-projection matrix (world -> wgpu clip space) for an image of `aspect` =
    /// width / height.
    pub fn view_projection(&self, aspect: f64) -> Matrix4<f64> {
        perspective_zo(FOV_Y, aspect, NEAR, FAR) * look_at(&self.eye, &self.target)
    }
}

/// A camera that follows a run frame by frame (its filters keep state between frames).
#[derive(Debug, Clone)]
pub struct Camera {
    mode: CameraMode,
    /// Filtered drone position, filtered eye base, filtered yaw, time of the last update.
    state: Option<FollowState>,
    /// Points the fixed camera frames (m, world).
    fixed_points: Vec<Vector3<f64>>,
    fixed_pose: Option<CameraPose>,
    aspect: f64,
}

#[derive(Debug, Clone, Copy)]
struct FollowState {
    time: f64,
    target: Vector3<f64>,
    base: Vector3<f64>,
    yaw: f64,
}

impl Camera {
    /// A camera of `mode` for images of `aspect` = width / height; `scene_points` (m, world)
    /// are what the fixed camera frames besides the drone (stand and payload corners).
    pub fn new(mode: CameraMode, aspect: f64, scene_points: Vec<Vector3<f64>>) -> Self {
        Self {
            mode,
            state: None,
            fixed_points: scene_points,
            fixed_pose: None,
            aspect,
        }
    }

    /// The mode.
    pub fn mode(&self) -> CameraMode {
        self.mode
    }

    /// Makes the fixed camera frame `points` (m, world), e.g. the whole drone path, in addition
    /// to the scene. Without this call it frames the scene and the first drone position.
    pub fn frame_points(&mut self, points: impl IntoIterator<Item = Vector3<f64>>) {
        self.fixed_points.extend(points);
        self.fixed_pose = None;
    }

    /// Forgets the follow filters: the next frame is filmed from its ideal pose.
    pub fn reset(&mut self) {
        self.state = None;
    }

    /// The camera pose for the drone at `position` (m, world) with yaw `yaw` (rad) at `time`
    /// (s); advances the follow filters.
    pub fn update(&mut self, time: f64, position: Vector3<f64>, yaw: f64) -> CameraPose {
        if self.mode == CameraMode::Fixed {
            if self.fixed_pose.is_none() {
                let mut pts = self.fixed_points.clone();
                pts.push(position);
                self.fixed_pose = Some(fixed_pose(&pts, self.aspect));
            }
            if let Some(p) = self.fixed_pose {
                return p;
            }
        }
        let target = position - Vector3::new(0.0, 0.0, TARGET_DROP);
        let state = match self.state {
            Some(s) if time >= s.time && time - s.time <= MAX_GAP && finite(&s) => {
                let dt = time - s.time;
                let a_t = 1.0 - (-dt / TAU_TARGET).exp();
                let a_b = 1.0 - (-dt / TAU_BASE).exp();
                let a_y = 1.0 - (-dt / TAU_YAW).exp();
                FollowState {
                    time,
                    target: s.target + (target - s.target) * a_t,
                    base: s.base + (target - s.base) * a_b,
                    yaw: s.yaw + wrap_angle(yaw - s.yaw) * a_y,
                }
            }
            _ => FollowState {
                time,
                target,
                base: target,
                yaw,
            },
        };
        self.state = Some(state);
        let eye = match self.mode {
            CameraMode::Chase => {
                let heading = Vector3::new(state.yaw.cos(), state.yaw.sin(), 0.0);
                state.base - heading * CHASE_BACK + Vector3::new(0.0, 0.0, CHASE_UP)
            }
            _ => state.base + Vector3::new(0.0, -SIDE_DISTANCE, SIDE_UP),
        };
        CameraPose {
            eye,
            target: state.target,
        }
    }
}

fn finite(s: &FollowState) -> bool {
    s.target.iter().chain(s.base.iter()).all(|v| v.is_finite()) && s.yaw.is_finite()
}

/// A world-fixed pose, from the front-right and above, that keeps the bounding sphere of
/// `points` in view.
fn fixed_pose(points: &[Vector3<f64>], aspect: f64) -> CameraPose {
    let finite: Vec<Vector3<f64>> = points
        .iter()
        .copied()
        .filter(|p| p.iter().all(|v| v.is_finite()))
        .collect();
    let (lo, hi) = finite.iter().fold(
        (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        ),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    );
    let (centre, radius) = if finite.is_empty() {
        (Vector3::new(0.0, 0.0, 0.5), 1.0)
    } else {
        ((lo + hi) * 0.5, ((hi - lo).norm() * 0.5).max(0.6))
    };
    let half_fov = (FOV_Y * 0.5).min((aspect * (FOV_Y * 0.5).tan()).atan());
    let distance = (radius / half_fov.sin()) * 1.05;
    let direction = Vector3::new(0.55, -1.0, 0.45).normalize();
    CameraPose {
        eye: centre + direction * distance,
        target: centre,
    }
}

/// Right-handed look-at view matrix, world z up.
fn look_at(eye: &Vector3<f64>, target: &Vector3<f64>) -> Matrix4<f64> {
    let forward = target - eye;
    // Looking straight up or down: pick another up vector.
    let up = if forward.cross(&Vector3::z()).norm() < 1e-9 * forward.norm().max(1e-9) {
        Vector3::y()
    } else {
        Vector3::z()
    };
    Matrix4::look_at_rh(&Point3::from(*eye), &Point3::from(*target), &up)
}

/// Right-handed perspective projection to wgpu clip space (depth in `[0, 1]`).
fn perspective_zo(fov_y: f64, aspect: f64, near: f64, far: f64) -> Matrix4<f64> {
    let f = 1.0 / (fov_y * 0.5).tan();
    let mut m = Matrix4::zeros();
    m[(0, 0)] = f / aspect;
    m[(1, 1)] = f;
    m[(2, 2)] = far / (near - far);
    m[(2, 3)] = near * far / (near - far);
    m[(3, 2)] = -1.0;
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_target_projects_to_the_image_centre_at_valid_depth() {
        let pose = CameraPose {
            eye: Vector3::new(-2.0, 0.0, 1.5),
            target: Vector3::new(0.0, 0.0, 1.0),
        };
        let vp = pose.view_projection(16.0 / 9.0);
        let c = vp * nalgebra::Vector4::new(0.0, 0.0, 1.0, 1.0);
        assert!((c.x / c.w).abs() < 1e-12 && (c.y / c.w).abs() < 1e-12);
        let z = c.z / c.w;
        assert!(z > 0.0 && z < 1.0);
        // A point above the target is higher in the image (NDC y up).
        let a = vp * nalgebra::Vector4::new(0.0, 0.0, 1.2, 1.0);
        assert!(a.y / a.w > 0.0);
    }

    #[test]
    fn camera_names_round_trip() {
        for n in CameraMode::NAMES {
            assert_eq!(n.parse::<CameraMode>().map(|m| m.name()).ok(), Some(n));
        }
        assert!("top".parse::<CameraMode>().is_err());
    }
}
