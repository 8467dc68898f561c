//! Task-space tool paths: a chain of continuous segments ([`crate::path_segment`]: line, arc,
//! circle, figure-eight), each timed ([`crate::time_scaling`]) and carrying the tool's
//! orientation, sampled at any time as a [`TaskSample`]: the tool's pose, twist and
//! acceleration, all in the world frame (m, m/s, m/s^2; rad/s, rad/s^2).
//!
//! Segments follow each other in time: segment `k` starts when segment `k - 1` ends. Lines and
//! arcs move rest to rest on a trapezoidal speed profile within their limits; circles and
//! figure-eights turn at a fixed period, ramping the phase rate up and down over `ramp` s
//! (from and to rest) or, with `ramp = 0`, moving at full speed from their first instant to
//! their last. [`TaskPath::new`] refuses a chain whose position, velocity, orientation or
//! angular velocity jumps at a join (tolerance [`JOIN_TOLERANCE`]).
//!
//! Linear quantities are exact derivatives of the position; the angular velocity and
//! acceleration are those of `R(t)` (`R_dot = skew(omega) R`, world frame). Before `t = 0` the
//! path holds its first pose at rest, after its end its last pose at rest.
//!
//! A scene flies it after its waypoints ([`crate::trajectory::JointTrajectory::with_path`]);
//! `dob-task` ([`crate::task_space`]) follows it in task space.

use nalgebra::{Matrix3, Vector3};
use uam_model::math::{euler_zyx, rotation_zyx, unit_direction};

use crate::error::ControlError;
use crate::path_segment::{Arc, Circle, Curve, FigureEight, Line, PathSegment, ToolOrientation};
use crate::time_scaling::Trapezoid;
use crate::trajectory::TaskSample;

/// The largest jump allowed at a join: m for position, m/s for velocity, Frobenius norm of
/// the rotation difference, rad/s for angular velocity.
pub const JOIN_TOLERANCE: f64 = 1e-9;

/// A tangent-yaw segment's tangent must keep a horizontal part of at least this fraction of
/// its length (see [`ToolOrientation::Tangent`]).
pub const MIN_HORIZONTAL: f64 = 1e-3;

/// A validated orientation rule.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Orientation {
    Fixed(Matrix3<f64>),
    Tangent {
        yaw_offset: f64,
        pitch: f64,
        roll: f64,
    },
}

/// One timed segment.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Timed {
    curve: Curve,
    scaling: Trapezoid,
    orientation: Orientation,
    start: f64,
}

impl Timed {
    /// The sample at local time `tau` (s from the segment's start, inside `[0, duration]`).
    fn at(&self, tau: f64) -> TaskSample {
        let u = self.scaling.at(tau);
        let j = self.curve.jet(u.s);
        let velocity = j.d1 * u.rate;
        let acceleration = j.d2 * (u.rate * u.rate) + j.d1 * u.accel;
        let (rotation, yaw_rate, yaw_accel) = match self.orientation {
            Orientation::Fixed(r) => (r, 0.0, 0.0),
            Orientation::Tangent {
                yaw_offset,
                pitch,
                roll,
            } => {
                // heading(u) = atan2(d1y, d1x); its first two derivatives in u.
                let (x, y) = (j.d1.x, j.d1.y);
                let d = x * x + y * y;
                let n = x * j.d2.y - y * j.d2.x;
                let n_u = x * j.d3.y - y * j.d3.x;
                let d_u = 2.0 * (x * j.d2.x + y * j.d2.y);
                let h1 = n / d;
                let h2 = (n_u * d - n * d_u) / (d * d);
                (
                    rotation_zyx(y.atan2(x) + yaw_offset, pitch, roll),
                    h1 * u.rate,
                    h2 * u.rate * u.rate + h1 * u.accel,
                )
            }
        };
        TaskSample {
            position: j.p,
            velocity,
            acceleration,
            rotation,
            angular_velocity: Vector3::z() * yaw_rate,
            angular_acceleration: Vector3::z() * yaw_accel,
            euler: Vector3::from(euler_zyx(&rotation)),
        }
    }

    fn end(&self) -> f64 {
        self.start + self.scaling.duration()
    }
}

/// A chain of timed segments (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct TaskPath {
    segments: Vec<Timed>,
}

impl TaskPath {
    /// Checks every segment's numbers (a field named `segment[k].<field>` in the error), times
    /// them one after the other and checks that they join continuously (a
    /// [`ControlError::PathDiscontinuity`] naming the later segment).
    pub fn new(segments: &[PathSegment]) -> Result<Self, ControlError> {
        if segments.is_empty() {
            return Err(invalid("segment", "a path needs at least one segment"));
        }
        let mut timed: Vec<Timed> = Vec::with_capacity(segments.len());
        for (k, s) in segments.iter().enumerate() {
            let field = |name: &str| format!("segment[{k}].{name}");
            let start = timed.last().map_or(0.0, Timed::end);
            let (curve, scaling, orientation, horizontal) = match s {
                PathSegment::Line(l) => line(l, &field)?,
                PathSegment::Arc(a) => arc(a, &field)?,
                PathSegment::Circle(c) => circle(c, &field)?,
                PathSegment::FigureEight(f) => figure_eight(f, &field)?,
            };
            let orientation = checked_orientation(&orientation, horizontal, &field)?;
            let next = Timed {
                curve,
                scaling,
                orientation,
                start,
            };
            if let Some(prev) = timed.last() {
                check_join(k, &prev.at(prev.scaling.duration()), &next.at(0.0))?;
            }
            timed.push(next);
        }
        Ok(Self { segments: timed })
    }

    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.segments.last().map_or(0.0, Timed::end)
    }

    /// Number of segments.
    pub fn len(&self) -> usize {
        self.segments.len()
    }

    /// Always false: a path has at least one segment.
    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }

    /// Start time of segment `k` (s); `None` past the last segment.
    pub fn segment_start(&self, k: usize) -> Option<f64> {
        self.segments.get(k).map(|s| s.start)
    }

    /// Duration of segment `k` (s); `None` past the last segment.
    pub fn segment_duration(&self, k: usize) -> Option<f64> {
        self.segments.get(k).map(|s| s.scaling.duration())
    }

    /// Segment `k` alone at its local time `tau` (s from its start, clamped to its
    /// `[0, duration]`), the end points included: for checking the joins.
    pub fn sample_segment(&self, k: usize, tau: f64) -> Option<TaskSample> {
        let s = self.segments.get(k)?;
        Some(s.at(tau.clamp(0.0, s.scaling.duration())))
    }

    /// The tool's reference at time `t` (s); at rest at the first pose before 0 and at the last
    /// pose after [`TaskPath::duration`].
    pub fn sample(&self, t: f64) -> TaskSample {
        let at_rest = |mut s: TaskSample| {
            s.velocity = Vector3::zeros();
            s.acceleration = Vector3::zeros();
            s.angular_velocity = Vector3::zeros();
            s.angular_acceleration = Vector3::zeros();
            s
        };
        let first = &self.segments[0];
        if t < 0.0 {
            return at_rest(first.at(0.0));
        }
        let last = &self.segments[self.segments.len() - 1];
        if t > last.end() {
            return at_rest(last.at(last.scaling.duration()));
        }
        // The last segment starting at or before t.
        let k = self.segments.partition_point(|s| s.start <= t).max(1) - 1;
        let s = &self.segments[k];
        s.at((t - s.start).min(s.scaling.duration()))
    }
}

fn invalid(field: impl Into<String>, detail: impl Into<String>) -> ControlError {
    ControlError::InvalidPath {
        field: field.into(),
        detail: detail.into(),
    }
}

/// A curve, its timing, its orientation rule and a lower bound on the horizontal part of its
/// unit tangent.
type Built = (Curve, Trapezoid, ToolOrientation, f64);

fn finite_vec(
    v: &[f64; 3],
    name: &str,
    field: &dyn Fn(&str) -> String,
) -> Result<Vector3<f64>, ControlError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(Vector3::from(*v))
    } else {
        Err(invalid(field(name), format!("{v:?} is not finite")))
    }
}

fn positive(
    x: f64,
    name: &str,
    unit: &str,
    field: &dyn Fn(&str) -> String,
) -> Result<f64, ControlError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(invalid(
            field(name),
            format!("{x} {unit} must be finite and > 0"),
        ))
    }
}

fn unit(
    v: &[f64; 3],
    name: &str,
    field: &dyn Fn(&str) -> String,
) -> Result<Vector3<f64>, ControlError> {
    // The scaled norm: `[1e308, 1e308, 1e308]` has a direction although its norm overflows.
    unit_direction(&finite_vec(v, name, field)?)
        .ok_or_else(|| invalid(field(name), format!("{v:?} has no direction (zero length)")))
}

/// The unit part of `v` perpendicular to the unit `n`.
fn perpendicular(
    v: &[f64; 3],
    n: &Vector3<f64>,
    name: &str,
    field: &dyn Fn(&str) -> String,
) -> Result<Vector3<f64>, ControlError> {
    let v = unit(v, name, field)?;
    (v - n * n.dot(&v))
        .try_normalize(1e-9)
        .ok_or_else(|| invalid(field(name), "is parallel to `normal`"))
}

fn line(l: &Line, field: &dyn Fn(&str) -> String) -> Result<Built, ControlError> {
    let start = finite_vec(&l.start, "start", field)?;
    let end = finite_vec(&l.end, "end", field)?;
    let v = positive(l.max_speed, "max_speed", "m/s", field)?;
    let a = positive(l.max_acceleration, "max_acceleration", "m/s^2", field)?;
    let length = (end - start).norm();
    if length <= 0.0 {
        return Err(invalid(
            field("end"),
            "equals `start` (a line needs a length)",
        ));
    }
    if !length.is_finite() {
        return Err(invalid(
            field("end"),
            "is too far from `start`: the line's length overflows",
        ));
    }
    Ok((
        Curve::Line { start, end, length },
        Trapezoid::fastest(length, v, a),
        l.orientation,
        ((end - start) / length).xy().norm(),
    ))
}

fn arc(a: &Arc, field: &dyn Fn(&str) -> String) -> Result<Built, ControlError> {
    let center = finite_vec(&a.center, "center", field)?;
    let start = finite_vec(&a.start, "start", field)?;
    let n = unit(&a.normal, "normal", field)?;
    let v = positive(a.max_speed, "max_speed", "m/s", field)?;
    let acc = positive(a.max_acceleration, "max_acceleration", "m/s^2", field)?;
    if !a.angle.is_finite() || a.angle == 0.0 {
        return Err(invalid(
            field("angle"),
            format!("{} rad must be finite and nonzero", a.angle),
        ));
    }
    let radial = start - center;
    let radius = radial.norm();
    if radius <= 0.0 {
        return Err(invalid(
            field("start"),
            "equals `center` (an arc needs a radius)",
        ));
    }
    if !radius.is_finite() {
        return Err(invalid(
            field("start"),
            "is too far from `center`: the arc's radius overflows",
        ));
    }
    let off = radial.dot(&n).abs();
    if off > 1e-9 * radius.max(1.0) {
        return Err(invalid(
            field("start"),
            format!("lies {off:e} m off the plane through `center` perpendicular to `normal`"),
        ));
    }
    let e1 = radial / radius;
    let e2 = n.cross(&e1);
    // Tangential acceleration a / sqrt(2); cruise speed with centripetal v^2 / r <= a / sqrt(2).
    let a_t = acc / std::f64::consts::SQRT_2;
    let cruise = v.min((a_t * radius).sqrt());
    Ok((
        Curve::Arc {
            center,
            radius,
            sigma: a.angle.signum(),
            e1,
            e2,
        },
        Trapezoid::fastest(radius * a.angle.abs(), cruise, a_t),
        a.orientation,
        n.z.abs(),
    ))
}

/// The phase timing of a periodic segment: `laps` turns of 2 pi at `2 pi / period` rad/s.
fn periodic(
    period: f64,
    laps: u32,
    ramp: f64,
    field: &dyn Fn(&str) -> String,
) -> Result<Trapezoid, ControlError> {
    let period = positive(period, "period", "s", field)?;
    if laps == 0 {
        return Err(invalid(field("laps"), "must be at least 1"));
    }
    let total = period * f64::from(laps);
    if !(ramp.is_finite() && (0.0..=total).contains(&ramp)) {
        return Err(invalid(
            field("ramp"),
            format!("{ramp} s must be finite, >= 0 and <= laps * period = {total} s"),
        ));
    }
    let rate = 2.0 * std::f64::consts::PI / period;
    Ok(Trapezoid::cruising(
        2.0 * std::f64::consts::PI * f64::from(laps),
        rate,
        ramp,
    ))
}

fn circle(c: &Circle, field: &dyn Fn(&str) -> String) -> Result<Built, ControlError> {
    let center = finite_vec(&c.center, "center", field)?;
    let radius = positive(c.radius, "radius", "m", field)?;
    let n = unit(&c.normal, "normal", field)?;
    let e1 = perpendicular(&c.start_direction, &n, "start_direction", field)?;
    let scaling = periodic(c.period, c.laps, c.ramp, field)?;
    Ok((
        Curve::Circle {
            center,
            radius,
            e1,
            e2: n.cross(&e1),
        },
        scaling,
        c.orientation,
        n.z.abs(),
    ))
}

fn figure_eight(f: &FigureEight, field: &dyn Fn(&str) -> String) -> Result<Built, ControlError> {
    let center = finite_vec(&f.center, "center", field)?;
    let half_width = positive(f.half_width, "half_width", "m", field)?;
    let n = unit(&f.normal, "normal", field)?;
    let e1 = perpendicular(&f.long_axis, &n, "long_axis", field)?;
    let scaling = periodic(f.period, f.laps, f.ramp, field)?;
    Ok((
        Curve::FigureEight {
            center,
            half_width,
            e1,
            e2: n.cross(&e1),
        },
        scaling,
        f.orientation,
        n.z.abs(),
    ))
}

/// Checks the orientation's numbers and, for a tangent yaw, that the tangent never turns
/// vertical: `horizontal` bounds the horizontal part of the segment's unit tangent from below
/// (a line's direction; `|normal_z|` of a planar segment, whose tangents lie in its plane).
fn checked_orientation(
    o: &ToolOrientation,
    horizontal: f64,
    field: &dyn Fn(&str) -> String,
) -> Result<Orientation, ControlError> {
    match *o {
        ToolOrientation::Fixed { euler_zyx } => {
            let e = finite_vec(&euler_zyx, "orientation.euler_zyx", field)?;
            Ok(Orientation::Fixed(rotation_zyx(e.x, e.y, e.z)))
        }
        ToolOrientation::Tangent {
            yaw_offset,
            pitch,
            roll,
        } => {
            for (name, x) in [("yaw_offset", yaw_offset), ("pitch", pitch), ("roll", roll)] {
                if !x.is_finite() {
                    return Err(invalid(
                        field(&format!("orientation.{name}")),
                        format!("{x} rad is not finite"),
                    ));
                }
            }
            if horizontal < MIN_HORIZONTAL {
                return Err(invalid(
                    field("orientation"),
                    format!(
                        "a tangent yaw needs a tangent that is never vertical (horizontal part \
                         {horizontal:e} < {MIN_HORIZONTAL:e}: a vertical line, or a plane that \
                         contains the vertical)"
                    ),
                ));
            }
            Ok(Orientation::Tangent {
                yaw_offset,
                pitch,
                roll,
            })
        }
    }
}

fn check_join(k: usize, end: &TaskSample, start: &TaskSample) -> Result<(), ControlError> {
    let gaps = [
        ("position (m)", (end.position - start.position).norm()),
        ("velocity (m/s)", (end.velocity - start.velocity).norm()),
        (
            "orientation (|R_a - R_b|)",
            (end.rotation - start.rotation).norm(),
        ),
        (
            "angular velocity (rad/s)",
            (end.angular_velocity - start.angular_velocity).norm(),
        ),
    ];
    for (quantity, gap) in gaps {
        if gap.is_nan() || gap > JOIN_TOLERANCE {
            return Err(ControlError::PathDiscontinuity {
                segment: k,
                quantity: quantity.into(),
                gap,
            });
        }
    }
    Ok(())
}
