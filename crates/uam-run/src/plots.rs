//! The figures of a run in the manner of the paper's Fig. 7-10: quadrotor coordinates, joints,
//! actuator efforts with their limits, task space; plus tracking errors, disturbance estimates,
//! the payload and (runs with actuator dynamics) the rotor speeds, commanded and actual.
//! `compare` overlays several runs, one colour each.

use std::path::{Path, PathBuf};

use plotters::style::RGBColor;
use uam_model::RobotModel;
use uam_model::math::wrap_angle;
use uam_model::record::{COORDINATE_UNITS, COORDINATES, Event, Frame};

use crate::plot::{DESIRED, PALETTE, Panel, Series, nth_color, panels};

/// A run to draw: its frames and a label (the controller's name).
pub struct Run<'a> {
    /// Label.
    pub label: &'a str,
    /// Frames.
    pub frames: &'a [Frame],
}

/// Name and unit of coordinate `i`.
fn q_label(i: usize) -> String {
    format!("{} ({})", COORDINATES[i], COORDINATE_UNITS[i])
}

fn series(
    label: String,
    frames: &[Frame],
    f: impl Fn(&Frame) -> f64,
    color: plotters::style::RGBColor,
    dashed: bool,
) -> Series {
    Series {
        label,
        points: frames.iter().map(|fr| (fr.time, f(fr))).collect(),
        color,
        dashed,
    }
}

/// One series per run of `f`, coloured by run.
fn per_run(runs: &[Run<'_>], f: impl Fn(&Frame) -> f64 + Copy) -> Vec<Series> {
    runs.iter()
        .enumerate()
        .map(|(k, r)| series(r.label.to_string(), r.frames, f, nth_color(k), false))
        .collect()
}

fn tracked(
    runs: &[Run<'_>],
    title: String,
    actual: impl Fn(&Frame) -> f64 + Copy,
    desired: impl Fn(&Frame) -> f64 + Copy,
) -> Panel {
    let mut s = vec![series(
        "desired".into(),
        runs[0].frames,
        desired,
        DESIRED,
        true,
    )];
    s.extend(per_run(runs, actual));
    Panel {
        title,
        series: s,
        limits: vec![],
    }
}

/// Draws every figure into `dir`; returns the files written.
pub fn draw_all(
    dir: &Path,
    runs: &[Run<'_>],
    events: &[Event],
    robot: &RobotModel,
    title: &str,
) -> anyhow::Result<Vec<PathBuf>> {
    let ev: Vec<(f64, String)> = events
        .iter()
        .filter(|e| !matches!(e.kind, uam_model::record::EventKind::SaturationStart))
        .map(|e| (e.time, e.kind.name().to_string()))
        .collect();
    let mut files = Vec::new();
    let mut save =
        |name: &str, fig_title: &str, cols: usize, p: Vec<Panel>| -> anyhow::Result<()> {
            let path = dir.join(name);
            panels(&path, &format!("{title}: {fig_title}"), cols, &p, &ev)?;
            files.push(path);
            Ok(())
        };

    // Fig. 7: quadrotor space (x, y, z, phi, theta, psi).
    let order = [0usize, 1, 2, 5, 4, 3];
    let p = order
        .iter()
        .map(|&i| tracked(runs, q_label(i), move |f| f.q[i], move |f| f.q_des[i]))
        .collect();
    save("quadrotor.png", "quadrotor coordinates (Fig. 7)", 3, p)?;

    // Fig. 8: joints.
    let p = (6..8)
        .map(|i| tracked(runs, q_label(i), move |f| f.q[i], move |f| f.q_des[i]))
        .collect();
    save("joints.png", "manipulator joints (Fig. 8)", 2, p)?;

    // Fig. 9: efforts with limits.
    let (lo, hi) = (robot.rotors.thrust_min, robot.rotors.thrust_max);
    let [l1, l2] = robot.arm_limits();
    let mut p = Vec::new();
    for r in runs {
        let s = (0..4)
            .map(|j| {
                series(
                    format!("F{}", j + 1),
                    r.frames,
                    move |f| f.u[j],
                    PALETTE[j],
                    false,
                )
            })
            .collect();
        p.push(Panel {
            title: format!("rotor thrusts (N), {}", r.label),
            series: s,
            limits: vec![lo, hi],
        });
    }
    for (i, (name, lim)) in [
        (4usize, ("tau_m1 (N m)", l1.effort)),
        (5, ("tau_m2 (N m)", l2.effort)),
    ] {
        let s = per_run(runs, move |f| f.u[i]);
        p.push(Panel {
            title: name.into(),
            series: s,
            limits: vec![-lim, lim],
        });
    }
    save("efforts.png", "actuator efforts and limits (Fig. 9)", 2, p)?;

    // Fig. 10: task space.
    let names = [
        ("x_e", "m"),
        ("y_e", "m"),
        ("z_e", "m"),
        ("phi_e", "rad"),
        ("theta_e", "rad"),
        ("psi_e", "rad"),
    ];
    let p = (0..6)
        .map(|k| {
            let title = format!("{} ({})", names[k].0, names[k].1);
            match k {
                0..=2 => tracked(
                    runs,
                    title,
                    move |f| f.ee_position[k],
                    move |f| f.ee_position_des[k],
                ),
                _ => {
                    let e = [2usize, 1, 0][k - 3];
                    tracked(
                        runs,
                        title,
                        move |f| f.ee_euler[e],
                        move |f| f.ee_euler_des[e],
                    )
                }
            }
        })
        .collect();
    save("task_space.png", "end effector (Fig. 10)", 3, p)?;

    // Tracking errors.
    let p = (0..8)
        .map(|i| Panel {
            title: format!("error {}", q_label(i)),
            series: per_run(runs, move |f| {
                if (3..6).contains(&i) {
                    wrap_angle(f.q_des[i] - f.q[i])
                } else {
                    f.q_des[i] - f.q[i]
                }
            }),
            limits: vec![],
        })
        .collect();
    save("errors.png", "tracking errors", 4, p)?;

    // Disturbance estimates and wind.
    let mut p: Vec<Panel> = (0..8)
        .map(|i| Panel {
            title: format!("disturbance estimate {}", COORDINATES[i]),
            series: per_run(runs, move |f| f.disturbance[i]),
            limits: vec![],
        })
        .collect();
    p.push(Panel {
        title: "wind force (N)".into(),
        series: (0..2)
            .map(|j| {
                series(
                    ["F_wx", "F_wy"][j].into(),
                    runs[0].frames,
                    move |f| f.wind_force[j],
                    PALETTE[j],
                    false,
                )
            })
            .collect(),
        limits: vec![],
    });
    save("disturbance.png", "DOB estimates and wind", 3, p)?;

    // Payload.
    if runs[0].frames.iter().any(|f| f.payload.is_some()) {
        let p = vec![
            Panel {
                title: "payload height (m)".into(),
                series: per_run(runs, |f| f.payload.map_or(f64::NAN, |t| t.p.z)),
                limits: vec![],
            },
            Panel {
                title: "finger contact force (N)".into(),
                series: per_run(runs, |f| f.contact_force.unwrap_or(f64::NAN)),
                limits: vec![],
            },
            Panel {
                title: "gripper opening (m)".into(),
                series: per_run(runs, |f| f.gripper),
                limits: vec![],
            },
        ];
        save("payload.png", "payload", 3, p)?;
    }

    // Rotor speeds, commanded and actual (runs with actuator dynamics).
    if runs
        .iter()
        .any(|r| r.frames.iter().any(|f| f.rotor_speeds.is_some()))
    {
        let p = (0..4)
            .map(|j| {
                let mut s = Vec::new();
                for (k, r) in runs.iter().enumerate() {
                    let name = |what: &str| match runs.len() {
                        1 => what.to_string(),
                        _ => format!("{} {what}", r.label),
                    };
                    let speed = |actual: bool| {
                        move |f: &Frame| {
                            f.rotor_speeds.map_or(f64::NAN, |w| {
                                if actual { w.actual[j] } else { w.commanded[j] }
                            })
                        }
                    };
                    // The command light and under the actual speed, which is drawn on top.
                    let c = nth_color(k);
                    let light = RGBColor(c.0 / 2 + 127, c.1 / 2 + 127, c.2 / 2 + 127);
                    s.push(series(
                        name("commanded"),
                        r.frames,
                        speed(false),
                        light,
                        false,
                    ));
                    s.push(series(name("actual"), r.frames, speed(true), c, false));
                }
                Panel {
                    title: format!("rotor {} speed (rad/s)", j + 1),
                    series: s,
                    limits: vec![],
                }
            })
            .collect();
        save(
            "rotor_speeds.png",
            "rotor speeds, commanded and actual",
            2,
            p,
        )?;
    }
    Ok(files)
}
