//! Task-space paths: the sampled twist and acceleration are the derivatives of the sampled
//! pose, the limits hold, circles and figure-eights have their geometry and period, and the
//! segments join without jumps (or are refused, naming the segment).

use std::f64::consts::{FRAC_PI_2, PI, SQRT_2};

use nalgebra::{Matrix3, Vector3};
use uam_control::ControlError;
use uam_control::path::TaskPath;
use uam_control::path_segment::{Arc, Circle, FigureEight, Line, PathSegment, ToolOrientation};

const LEVEL: ToolOrientation = ToolOrientation::Fixed {
    euler_zyx: [0.3, 0.1, -0.2],
};
const TANGENT: ToolOrientation = ToolOrientation::Tangent {
    yaw_offset: 0.0,
    pitch: 0.0,
    roll: 0.0,
};

fn line(start: [f64; 3], end: [f64; 3], o: ToolOrientation) -> PathSegment {
    PathSegment::Line(Line {
        start,
        end,
        max_speed: 0.5,
        max_acceleration: 1.5,
        orientation: o,
    })
}

fn circle(radius: f64, period: f64, laps: u32, ramp: f64, o: ToolOrientation) -> Circle {
    Circle {
        center: [0.0, 0.0, 1.0],
        radius,
        normal: [0.0, 0.0, 1.0],
        start_direction: [1.0, 0.0, 0.0],
        period,
        laps,
        ramp,
        orientation: o,
    }
}

/// A chain that turns a corner on an arc with the yaw following the tangent, then goes round
/// a tilted circle and a figure-eight with the tool held at the last heading: line (+x) ->
/// quarter arc (to +y) -> line (+y) -> two laps of a circle in a tilted plane -> a
/// figure-eight, all joined at rest (ramped).
fn chain() -> Vec<PathSegment> {
    let end_y = 1.0 + 0.3;
    let n = Vector3::from(TILT).normalize();
    let start_dir = Vector3::new(1.0, 0.0, 0.0);
    let e1 = (start_dir - n * n.dot(&start_dir)).normalize();
    let radius = 0.25;
    let center = Vector3::new(1.3, end_y, 1.0) - e1 * radius;
    let heading = ToolOrientation::Fixed {
        euler_zyx: [FRAC_PI_2, 0.0, 0.0],
    };
    vec![
        line([0.0, 0.0, 1.0], [1.0, 0.0, 1.0], TANGENT),
        PathSegment::Arc(Arc {
            center: [1.0, 0.3, 1.0],
            start: [1.0, 0.0, 1.0],
            normal: [0.0, 0.0, 1.0],
            angle: FRAC_PI_2,
            max_speed: 0.4,
            max_acceleration: 1.0,
            orientation: TANGENT,
        }),
        line([1.3, 0.3, 1.0], [1.3, end_y, 1.0], TANGENT),
        PathSegment::Circle(Circle {
            center: center.into(),
            radius,
            normal: TILT,
            start_direction: start_dir.into(),
            period: 3.0,
            laps: 2,
            ramp: 1.0,
            orientation: heading,
        }),
        PathSegment::FigureEight(FigureEight {
            center: [1.3, end_y, 1.0],
            half_width: 0.4,
            normal: [0.0, 0.0, 1.0],
            long_axis: [0.0, 1.0, 0.0],
            period: 5.0,
            laps: 1,
            ramp: 1.5,
            orientation: heading,
        }),
    ]
}

/// A plane normal tilted away from the vertical.
const TILT: [f64; 3] = [0.2, -0.1, 1.0];

/// The paths whose derivatives are checked: the chain, and a tilted circle and a tilted
/// figure-eight with the yaw following the tangent (one ramped, one at full speed throughout).
fn derivative_cases() -> Vec<TaskPath> {
    let offset = ToolOrientation::Tangent {
        yaw_offset: 0.4,
        pitch: -0.2,
        roll: 0.3,
    };
    let tilted_circle = Circle {
        normal: TILT,
        ..circle(0.3, 2.0, 2, 0.7, offset)
    };
    let tilted_eight = FigureEight {
        center: [0.0, 0.0, 1.0],
        half_width: 0.5,
        normal: [-0.3, 0.2, 1.0],
        long_axis: [1.0, 0.5, 0.0],
        period: 3.0,
        laps: 1,
        ramp: 0.0,
        orientation: offset,
    };
    vec![
        TaskPath::new(&chain()).expect("the chain joins"),
        TaskPath::new(&[PathSegment::Circle(tilted_circle)]).unwrap(),
        TaskPath::new(&[PathSegment::FigureEight(tilted_eight)]).unwrap(),
    ]
}

fn log_world(a: &Matrix3<f64>, b: &Matrix3<f64>) -> Vector3<f64> {
    // The SO(3) log, well conditioned for small angles: atan2 of sin and cos of the angle.
    let m = a * b.transpose();
    let v = Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    ) / 2.0;
    let sin = v.norm();
    let cos = (m.trace() - 1.0) / 2.0;
    if sin == 0.0 {
        return Vector3::zeros();
    }
    v * (sin.atan2(cos) / sin)
}

/// The sampled velocity, acceleration, angular velocity and angular acceleration agree with
/// central differences (h = 1e-5 s) of the sampled position and rotation at 20 000 times per
/// path, skipping the few times within 3 h of a jump in the (piecewise constant)
/// time-scaling acceleration.
#[test]
fn twist_and_acceleration_are_derivatives_of_the_pose() {
    for path in derivative_cases() {
        check_derivatives(&path);
    }
}

fn check_derivatives(path: &TaskPath) {
    let h = 1e-5;
    let n = 20_000;
    let (mut worst_v, mut worst_a, mut worst_w, mut worst_al) =
        (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    let mut skipped = 0;
    for i in 1..n {
        let t = path.duration() * i as f64 / n as f64;
        let s = path.sample(t);
        let jump = (path.sample(t + 3.0 * h).acceleration - path.sample(t - 3.0 * h).acceleration)
            .norm()
            .max(
                (path.sample(t + 3.0 * h).angular_acceleration
                    - path.sample(t - 3.0 * h).angular_acceleration)
                    .norm(),
            );
        if jump > 0.05 {
            skipped += 1;
            continue;
        }
        let (pp, pm) = (path.sample(t + h), path.sample(t - h));
        let (p2p, p2m) = (path.sample(t + 2.0 * h), path.sample(t - 2.0 * h));
        let v = (pp.position - pm.position) / (2.0 * h);
        let a = (pp.position - 2.0 * s.position + pm.position) / (h * h);
        let w = log_world(&pp.rotation, &pm.rotation) / (2.0 * h);
        let w_plus = log_world(&p2p.rotation, &s.rotation) / (2.0 * h);
        let w_minus = log_world(&s.rotation, &p2m.rotation) / (2.0 * h);
        let al = (w_plus - w_minus) / (2.0 * h);
        worst_v = worst_v.max((v - s.velocity).norm());
        worst_a = worst_a.max((a - s.acceleration).norm());
        worst_w = worst_w.max((w - s.angular_velocity).norm());
        worst_al = worst_al.max((al - s.angular_acceleration).norm());
    }
    println!(
        "worst FD error: v {worst_v:.2e} m/s, a {worst_a:.2e} m/s^2, w {worst_w:.2e} rad/s, \
         alpha {worst_al:.2e} rad/s^2; {skipped} of {n} times skipped"
    );
    // The time scalings switch acceleration at most 4 times per segment (a tangent yaw's
    // acceleration jumps with them): each switch hides at most 3 sample times.
    assert!(skipped <= 3 * 4 * path.len(), "{skipped} times skipped");
    assert!(worst_v < 1e-8, "velocity {worst_v:e}");
    assert!(worst_a < 1e-4, "acceleration {worst_a:e}");
    assert!(worst_w < 1e-7, "angular velocity {worst_w:e}");
    assert!(worst_al < 1e-4, "angular acceleration {worst_al:e}");
}

/// Speed and acceleration (tangential and centripetal together) sampled every 10 us stay
/// within each line's and arc's limits, and the limits are reached.
#[test]
fn lines_and_arcs_stay_within_their_limits() {
    let segments = [
        line([0.0, 0.0, 1.0], [2.0, 1.0, 0.5], LEVEL),
        line([0.0, 0.0, 1.0], [0.05, 0.0, 1.0], LEVEL),
        PathSegment::Arc(Arc {
            center: [0.0, 0.0, 1.0],
            start: [0.3, 0.0, 1.0],
            normal: [0.0, 1.0, 1.0],
            angle: -4.0,
            max_speed: 2.0,
            max_acceleration: 1.0,
            orientation: LEVEL,
        }),
        PathSegment::Arc(Arc {
            center: [0.0, 0.0, 1.0],
            start: [2.0, 0.0, 1.0],
            normal: [0.0, 0.0, 1.0],
            angle: 1.0,
            max_speed: 0.3,
            max_acceleration: 1.0,
            orientation: TANGENT,
        }),
    ];
    for seg in &segments {
        let (v_max, a_max) = match seg {
            PathSegment::Line(l) => (l.max_speed, l.max_acceleration),
            PathSegment::Arc(a) => (a.max_speed, a.max_acceleration),
            _ => unreachable!(),
        };
        let path = TaskPath::new(std::slice::from_ref(seg)).unwrap();
        let n = (path.duration() / 1e-5) as usize;
        let (mut v_peak, mut a_peak) = (0.0_f64, 0.0_f64);
        for i in 0..=n {
            let s = path.sample(path.duration() * i as f64 / n as f64);
            v_peak = v_peak.max(s.velocity.norm());
            a_peak = a_peak.max(s.acceleration.norm());
        }
        println!(
            "{seg:?}: peak speed {v_peak} (limit {v_max}), peak accel {a_peak} (limit {a_max})"
        );
        assert!(v_peak <= v_max * (1.0 + 1e-12), "speed {v_peak} > {v_max}");
        assert!(
            a_peak <= a_max * (1.0 + 1e-12),
            "acceleration {a_peak} > {a_max}"
        );
        // Each profile reaches at least one of its limits (or a/sqrt(2) on an arc).
        assert!(v_peak > 0.999 * v_max || a_peak > 0.999 * a_max / SQRT_2);
    }
}

/// A line's trapezoid: duration `L / v + v / a` when it reaches `v`, `2 sqrt(L / a)` when it
/// does not, and at that time it is exactly (bit for bit) at its end, at rest.
#[test]
fn line_reaches_its_end_exactly_at_its_duration() {
    let (v, a): (f64, f64) = (0.5, 1.5);
    for end in [[2.0_f64, 1.0, 0.5], [0.05, 0.0, 1.0]] {
        let start = [0.0, 0.0, 1.0];
        let l = (Vector3::from(end) - Vector3::from(start)).norm();
        let expected = if l >= v * v / a {
            l / v + v / a
        } else {
            2.0 * (l / a).sqrt()
        };
        let path = TaskPath::new(&[line(start, end, LEVEL)]).unwrap();
        assert!(
            (path.duration() - expected).abs() < 1e-12,
            "{} vs {expected}",
            path.duration()
        );
        let s = path.sample(path.duration());
        assert_eq!(s.position, Vector3::from(end));
        assert_eq!(s.velocity, Vector3::zeros());
        assert_eq!(path.sample(1e3).position, Vector3::from(end));
        assert!(path.sample(path.duration() * 0.999).position != Vector3::from(end));
    }
}

/// Every sample of a circle lies at its radius; between the ramps it moves at `2 pi r / T`
/// and returns to the same point after one period; the whole takes `laps T + ramp`; a
/// tangent yaw turns at `2 pi / T`.
#[test]
fn circle_has_its_radius_and_period() {
    let (r, period, laps, ramp) = (0.4, 2.5, 3, 0.8);
    let c = circle(r, period, laps, ramp, TANGENT);
    let path = TaskPath::new(&[PathSegment::Circle(c)]).unwrap();
    assert!((path.duration() - (f64::from(laps) * period + ramp)).abs() < 1e-12);
    let center = Vector3::from(c.center);
    let mut worst = 0.0_f64;
    for i in 0..=10_000 {
        let t = path.duration() * i as f64 / 10_000.0;
        let s = path.sample(t);
        worst = worst.max(((s.position - center).norm() - r).abs());
        if t > ramp && t + period < path.duration() - ramp {
            assert!((s.velocity.norm() - 2.0 * PI * r / period).abs() < 1e-12);
            assert!((s.acceleration.norm() - r * (2.0 * PI / period).powi(2)).abs() < 1e-12);
            assert!((s.angular_velocity.z - 2.0 * PI / period).abs() < 1e-12);
            assert!((path.sample(t + period).position - s.position).norm() < 1e-12);
        }
    }
    assert!(worst < 1e-14, "radius error {worst:e}");
    assert!((path.sample(path.duration()).position - Vector3::new(r, 0.0, 1.0)).norm() < 1e-12);
}

/// A figure-eight satisfies Gerono's `x^4 = a^2 (x^2 - y^2)` in its plane, spans `+-a` and
/// `+-a/2`, starts at its centre and repeats with its period.
#[test]
fn figure_eight_is_a_gerono_lemniscate_with_its_period() {
    let f = FigureEight {
        center: [0.5, -0.2, 1.2],
        half_width: 0.6,
        normal: [0.0, 0.0, 1.0],
        long_axis: [1.0, 1.0, 0.0],
        period: 4.0,
        laps: 2,
        ramp: 0.0,
        orientation: LEVEL,
    };
    let path = TaskPath::new(&[PathSegment::FigureEight(f)]).unwrap();
    assert!((path.duration() - 8.0).abs() < 1e-12);
    let c = Vector3::from(f.center);
    let e1 = Vector3::new(1.0, 1.0, 0.0).normalize();
    let e2 = Vector3::z().cross(&e1);
    let a = f.half_width;
    let (mut x_max, mut y_max) = (0.0_f64, 0.0_f64);
    for i in 0..=20_000 {
        let t = 8.0 * i as f64 / 20_000.0;
        let d = path.sample(t).position - c;
        let (x, y) = (d.dot(&e1), d.dot(&e2));
        assert!(d.z.abs() < 1e-15);
        assert!((x.powi(4) - a * a * (x * x - y * y)).abs() < 1e-14);
        x_max = x_max.max(x.abs());
        y_max = y_max.max(y.abs());
        if t + 4.0 <= 8.0 {
            assert!((path.sample(t + 4.0).position - path.sample(t).position).norm() < 1e-12);
        }
    }
    assert!((x_max - a).abs() < 1e-6 && (y_max - a / 2.0).abs() < 1e-6);
    assert!((path.sample(0.0).position - c).norm() == 0.0);
}

/// At each join of the chain, the pose and the twist just before and just after agree, and
/// the segment's own end and the next one's start agree within the join tolerance.
#[test]
fn segments_join_continuously() {
    let path = TaskPath::new(&chain()).unwrap();
    for k in 1..path.len() {
        let a = path.sample_segment(k - 1, f64::INFINITY).unwrap();
        let b = path.sample_segment(k, 0.0).unwrap();
        assert!((a.position - b.position).norm() <= 1e-9);
        assert!((a.velocity - b.velocity).norm() <= 1e-9);
        assert!((a.rotation - b.rotation).norm() <= 1e-9);
        assert!((a.angular_velocity - b.angular_velocity).norm() <= 1e-9);
        let t = path.segment_start(k).unwrap();
        let (before, after) = (path.sample(t - 1e-7), path.sample(t + 1e-7));
        assert!((before.position - after.position).norm() < 1e-6);
        assert!((before.velocity - after.velocity).norm() < 1e-5);
    }
}

fn expect_jump(segments: &[PathSegment], segment: usize, quantity: &str) {
    match TaskPath::new(segments) {
        Err(ControlError::PathDiscontinuity {
            segment: s,
            quantity: q,
            ..
        }) => {
            assert_eq!(s, segment);
            assert!(q.starts_with(quantity), "{q}");
        }
        other => panic!("expected a jump at segment {segment}, got {other:?}"),
    }
}

/// A gap, a velocity step (a full-speed circle after a line that stops), a turn of the
/// tangent yaw at a corner and a change of fixed orientation are each refused, naming the
/// later segment.
#[test]
fn jumps_at_joins_are_refused_naming_the_segment() {
    let a = line([0.0, 0.0, 1.0], [1.0, 0.0, 1.0], LEVEL);
    expect_jump(
        &[a, line([1.0, 0.0, 1.001], [2.0, 0.0, 1.0], LEVEL)],
        1,
        "position",
    );
    let c = circle(0.5, 2.0, 1, 0.0, LEVEL);
    let to_circle = line([0.0, 0.0, 1.0], [0.5, 0.0, 1.0], LEVEL);
    expect_jump(&[to_circle, PathSegment::Circle(c)], 1, "velocity");
    let t = |s, e| line(s, e, TANGENT);
    expect_jump(
        &[
            a,
            t([1.0, 0.0, 1.0], [1.0, 1.0, 1.0]),
            t([1.0, 1.0, 1.0], [2.0, 1.0, 1.0]),
        ],
        1,
        "orientation",
    );
    expect_jump(
        &[
            t([0.0, 0.0, 1.0], [1.0, 0.0, 1.0]),
            t([1.0, 0.0, 1.0], [1.0, 1.0, 1.0]),
        ],
        1,
        "orientation",
    );
    // A ramped circle after a line that stops at its start point joins.
    let ramped = circle(0.5, 2.0, 1, 0.5, LEVEL);
    TaskPath::new(&[to_circle, PathSegment::Circle(ramped)]).expect("joins at rest");
}

fn expect_field(segments: &[PathSegment], field: &str) {
    match TaskPath::new(segments) {
        Err(ControlError::InvalidPath { field: f, detail }) => {
            assert_eq!(f, field, "{detail}");
        }
        other => panic!("expected a bad `{field}`, got {other:?}"),
    }
}

/// Zero, negative and NaN numbers are refused with the field's name.
#[test]
fn bad_numbers_are_refused_naming_the_field() {
    let ok = Line {
        start: [0.0, 0.0, 1.0],
        end: [1.0, 0.0, 1.0],
        max_speed: 0.5,
        max_acceleration: 1.0,
        orientation: LEVEL,
    };
    let l = |f: &dyn Fn(&mut Line)| {
        let mut x = ok;
        f(&mut x);
        PathSegment::Line(x)
    };
    expect_field(&[l(&|x| x.max_speed = 0.0)], "segment[0].max_speed");
    expect_field(
        &[l(&|x| x.max_acceleration = -1.0)],
        "segment[0].max_acceleration",
    );
    expect_field(&[l(&|x| x.max_speed = f64::NAN)], "segment[0].max_speed");
    expect_field(&[l(&|x| x.end[1] = f64::NAN)], "segment[0].end");
    expect_field(&[l(&|x| x.end = x.start)], "segment[0].end");
    expect_field(
        &[l(&|x| {
            x.orientation = ToolOrientation::Fixed {
                euler_zyx: [0.0, f64::INFINITY, 0.0],
            }
        })],
        "segment[0].orientation.euler_zyx",
    );
    let vertical = |x: &mut Line| {
        x.end = [0.0, 0.0, 2.0];
        x.orientation = TANGENT;
    };
    expect_field(&[l(&vertical)], "segment[0].orientation");
    let c = |f: &dyn Fn(&mut Circle)| {
        let mut x = circle(0.5, 2.0, 1, 0.5, LEVEL);
        f(&mut x);
        PathSegment::Circle(x)
    };
    let end = PathSegment::Line(Line {
        start: [-1.0, 0.0, 1.0],
        end: [0.5, 0.0, 1.0],
        ..ok
    });
    expect_field(&[end, c(&|x| x.radius = 0.0)], "segment[1].radius");
    expect_field(&[c(&|x| x.radius = f64::NAN)], "segment[0].radius");
    expect_field(&[c(&|x| x.period = -2.0)], "segment[0].period");
    expect_field(&[c(&|x| x.laps = 0)], "segment[0].laps");
    expect_field(&[c(&|x| x.ramp = 2.5)], "segment[0].ramp");
    expect_field(&[c(&|x| x.ramp = -0.1)], "segment[0].ramp");
    expect_field(&[c(&|x| x.normal = [0.0; 3])], "segment[0].normal");
    expect_field(
        &[c(&|x| x.start_direction = [0.0, 0.0, 3.0])],
        "segment[0].start_direction",
    );
    let arc = Arc {
        center: [0.0, 0.0, 1.0],
        start: [1.0, 0.0, 1.0],
        normal: [0.0, 0.0, 1.0],
        angle: 1.0,
        max_speed: 1.0,
        max_acceleration: 1.0,
        orientation: LEVEL,
    };
    expect_field(
        &[PathSegment::Arc(Arc { angle: 0.0, ..arc })],
        "segment[0].angle",
    );
    expect_field(
        &[PathSegment::Arc(Arc {
            start: [1.0, 0.0, 1.1],
            ..arc
        })],
        "segment[0].start",
    );
    expect_field(
        &[PathSegment::Arc(Arc {
            start: arc.center,
            ..arc
        })],
        "segment[0].start",
    );
    expect_field(&[], "segment");
    let f = FigureEight {
        center: [0.0, 0.0, 1.0],
        half_width: -0.5,
        normal: [0.0, 0.0, 1.0],
        long_axis: [1.0, 0.0, 0.0],
        period: 4.0,
        laps: 1,
        ramp: 0.0,
        orientation: LEVEL,
    };
    expect_field(&[PathSegment::FigureEight(f)], "segment[0].half_width");
}

/// Directions whose norm overflows keep their direction (the scaled norm): a circle with
/// `normal = [0, 0, 1e308]` and `start_direction = [1e308, 0, 1e308]` is the circle of the
/// unit normal and the unit start direction, point for point, not a line; a line whose length
/// overflows is refused.
#[test]
fn directions_whose_norm_overflows_keep_their_direction() {
    let unit = circle(0.5, 2.0, 1, 0.5, LEVEL);
    let huge = Circle {
        normal: [0.0, 0.0, 1e308],
        start_direction: [1e308, 0.0, 1e308],
        ..unit
    };
    let a = TaskPath::new(&[PathSegment::Circle(unit)]).unwrap();
    let b = TaskPath::new(&[PathSegment::Circle(huge)]).expect("a direction");
    for i in 0..=100 {
        let t = a.duration() * f64::from(i) / 100.0;
        let (pa, pb) = (a.sample(t).position, b.sample(t).position);
        assert!((pa - pb).norm() < 1e-12, "t = {t}: {pa} vs {pb}");
    }
    // The three components at 1e308: still the unit normal's circle (its plane tilted).
    let tilted = Circle {
        normal: [1e308, 1e308, 1e308],
        start_direction: [1e308, -1e308, 0.0],
        ..unit
    };
    let p = TaskPath::new(&[PathSegment::Circle(tilted)]).expect("a direction");
    let center = Vector3::from(unit.center);
    let n = Vector3::new(1.0, 1.0, 1.0).normalize();
    for i in 0..=100 {
        let s = p.sample(p.duration() * f64::from(i) / 100.0);
        assert!(((s.position - center).norm() - 0.5).abs() < 1e-12);
        assert!((s.position - center).dot(&n).abs() < 1e-12);
    }
    let far = Line {
        start: [-1e308, 0.0, 1.0],
        end: [1e308, 0.0, 1.0],
        max_speed: 0.5,
        max_acceleration: 1.0,
        orientation: LEVEL,
    };
    expect_field(&[PathSegment::Line(far)], "segment[0].end");
}
