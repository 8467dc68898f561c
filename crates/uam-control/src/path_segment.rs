//! The tool path's segment families as curves `p(u)` of one parameter, with their first three
//! derivatives in `u` (a "jet"); [`crate::path`] times them and adds the tool's orientation.
//!
//! - [`Line`]: `u` is the arc length (m), `p = start (1 - u/L) + end (u/L)`;
//! - [`Arc`]: `u` is the arc length (m) around `center`, turning `angle` rad about `normal`
//!   (right-handed, so a positive angle turns counter-clockwise seen from the normal's tip);
//! - [`Circle`]: `u` is the phase (rad), `p = c + r (cos u e1 + sin u e2)`, `e1` the start
//!   direction, `e2 = normal x e1`;
//! - [`FigureEight`]: the lemniscate of Gerono, `u` the phase (rad),
//!   `p = c + a sin(u) e1 + a sin(u) cos(u) e2`: it starts at the crossing point `c`, spans
//!   `+-a` along `e1` and `+-a/2` along `e2`, and one period is `u` from 0 to 2 pi.
//!
//! Positions in m, world frame; every number is checked by [`crate::path::TaskPath::new`].

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The tool's orientation along a segment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ToolOrientation {
    /// One fixed orientation, `R = Rz(psi) Ry(theta) Rx(phi)`.
    Fixed {
        /// `[psi, theta, phi]` (rad).
        #[serde(deserialize_with = "uam_model::fixed_len::exact")]
        euler_zyx: [f64; 3],
    },
    /// Yaw follows the path's horizontal tangent: `R = Rz(heading + yaw_offset) Ry(pitch)
    /// Rx(roll)`, `heading = atan2(t_y, t_x)` of the geometric tangent `t = dp/du` (defined at
    /// rest too). The tangent must never be (near) vertical: a line's unit direction needs a
    /// horizontal part of at least [`crate::path::MIN_HORIZONTAL`], and an arc's, circle's or
    /// figure-eight's unit plane normal a vertical part of at least that.
    Tangent {
        /// Added to the heading (rad).
        #[serde(default)]
        yaw_offset: f64,
        /// Fixed pitch (rad).
        #[serde(default)]
        pitch: f64,
        /// Fixed roll (rad).
        #[serde(default)]
        roll: f64,
    },
}

/// One segment of a tool path, tagged by its family (`type = "line" | "arc" | "circle" |
/// "figure-eight"` in a file).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum PathSegment {
    /// A straight line.
    Line(Line),
    /// A circular arc.
    Arc(Arc),
    /// Full circles.
    Circle(Circle),
    /// Figure-eights.
    FigureEight(FigureEight),
}

/// `p(u)` and its first three derivatives in the segment's parameter `u` (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jet {
    /// `p` (m).
    pub p: Vector3<f64>,
    /// `dp/du`.
    pub d1: Vector3<f64>,
    /// `d2p/du2`.
    pub d2: Vector3<f64>,
    /// `d3p/du3`.
    pub d3: Vector3<f64>,
}

/// A straight line from `start` to `end`, timed by a trapezoid on arc length within
/// `max_speed` and `max_acceleration` (rest to rest).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Line {
    /// Start point (m, world).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub start: [f64; 3],
    /// End point (m, world); not equal to `start`.
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub end: [f64; 3],
    /// Speed limit (m/s, > 0).
    pub max_speed: f64,
    /// Acceleration limit (m/s^2, > 0).
    pub max_acceleration: f64,
    /// The tool's orientation along the segment.
    pub orientation: ToolOrientation,
}

/// A circular arc starting at `start`, turning `angle` about `normal` through `center`, timed
/// by a trapezoid on arc length (rest to rest). The speed stays within `max_speed` and the
/// whole acceleration (tangential and centripetal) within `max_acceleration`: the tangential
/// acceleration is `max_acceleration / sqrt(2)` and the cruise speed at most
/// `sqrt(max_acceleration r / sqrt(2))`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arc {
    /// Centre (m, world).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub center: [f64; 3],
    /// Start point (m, world): `start - center` is perpendicular to `normal`, not zero.
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub start: [f64; 3],
    /// Axis the arc turns about (any length > 0).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub normal: [f64; 3],
    /// Signed turn (rad, nonzero, right-handed about `normal`).
    pub angle: f64,
    /// Speed limit (m/s, > 0).
    pub max_speed: f64,
    /// Acceleration limit (m/s^2, > 0), tangential and centripetal together.
    pub max_acceleration: f64,
    /// The tool's orientation along the segment.
    pub orientation: ToolOrientation,
}

/// A full circle, `laps` times around at one lap per `period`, counter-clockwise about
/// `normal`. With `ramp > 0` the phase rate rises linearly from rest to `2 pi / period` in
/// `ramp` s and falls back to rest in the last `ramp` s (so it chains with rest-to-rest
/// segments); with `ramp = 0` it moves at full speed from start to end.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Circle {
    /// Centre (m, world).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub center: [f64; 3],
    /// Radius (m, > 0).
    pub radius: f64,
    /// Axis (any length > 0); the circle turns counter-clockwise seen from its tip.
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub normal: [f64; 3],
    /// Direction from the centre to the start point; its part perpendicular to `normal` is used
    /// (must not be parallel to `normal`).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub start_direction: [f64; 3],
    /// Time of one lap at full rate (s, > 0).
    pub period: f64,
    /// Number of laps (>= 1).
    pub laps: u32,
    /// Time to reach full rate and to stop (s, 0 <= ramp <= laps * period).
    #[serde(default)]
    pub ramp: f64,
    /// The tool's orientation along the segment.
    pub orientation: ToolOrientation,
}

/// A figure-eight (the lemniscate of Gerono) through `center`, `laps` times at one figure per
/// `period`, with the same `ramp` as [`Circle`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FigureEight {
    /// The crossing point and start (m, world).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub center: [f64; 3],
    /// Half the extent along the long axis (m, > 0); the short axis spans half as much.
    pub half_width: f64,
    /// Normal of the figure's plane (any length > 0).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub normal: [f64; 3],
    /// The long axis; its part perpendicular to `normal` is used (not parallel to `normal`).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub long_axis: [f64; 3],
    /// Time of one figure at full rate (s, > 0).
    pub period: f64,
    /// Number of figures (>= 1).
    pub laps: u32,
    /// Time to reach full rate and to stop (s, 0 <= ramp <= laps * period).
    #[serde(default)]
    pub ramp: f64,
    /// The tool's orientation along the segment.
    pub orientation: ToolOrientation,
}

/// A validated curve in world coordinates (built by [`crate::path::TaskPath::new`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Curve {
    Line {
        start: Vector3<f64>,
        end: Vector3<f64>,
        length: f64,
    },
    /// `p = c + r (cos(sigma u / r) e1 + sin(sigma u / r) e2)`, `sigma = +-1`.
    Arc {
        center: Vector3<f64>,
        radius: f64,
        sigma: f64,
        e1: Vector3<f64>,
        e2: Vector3<f64>,
    },
    Circle {
        center: Vector3<f64>,
        radius: f64,
        e1: Vector3<f64>,
        e2: Vector3<f64>,
    },
    FigureEight {
        center: Vector3<f64>,
        half_width: f64,
        e1: Vector3<f64>,
        e2: Vector3<f64>,
    },
}

impl Curve {
    /// The jet at parameter `u`.
    pub(crate) fn jet(&self, u: f64) -> Jet {
        match *self {
            Curve::Line { start, end, length } => {
                let l = u / length;
                let d = (end - start) / length;
                Jet {
                    p: start * (1.0 - l) + end * l,
                    d1: d,
                    d2: Vector3::zeros(),
                    d3: Vector3::zeros(),
                }
            }
            Curve::Arc {
                center,
                radius,
                sigma,
                e1,
                e2,
            } => {
                let (s, c) = (sigma * u / radius).sin_cos();
                let radial = e1 * c + e2 * s;
                let tangent = e2 * c - e1 * s;
                Jet {
                    p: center + radial * radius,
                    d1: tangent * sigma,
                    d2: -radial / radius,
                    d3: -tangent * (sigma / (radius * radius)),
                }
            }
            Curve::Circle {
                center,
                radius,
                e1,
                e2,
            } => {
                let (s, c) = u.sin_cos();
                let radial = (e1 * c + e2 * s) * radius;
                let tangent = (e2 * c - e1 * s) * radius;
                Jet {
                    p: center + radial,
                    d1: tangent,
                    d2: -radial,
                    d3: -tangent,
                }
            }
            Curve::FigureEight {
                center,
                half_width: a,
                e1,
                e2,
            } => {
                let (s, c) = u.sin_cos();
                let (s2, c2) = (2.0 * u).sin_cos();
                Jet {
                    p: center + e1 * (a * s) + e2 * (0.5 * a * s2),
                    d1: e1 * (a * c) + e2 * (a * c2),
                    d2: -(e1 * (a * s) + e2 * (2.0 * a * s2)),
                    d3: -(e1 * (a * c) + e2 * (4.0 * a * c2)),
                }
            }
        }
    }
}
