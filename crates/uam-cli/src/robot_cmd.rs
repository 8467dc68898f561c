//! `uam robot URDF [--json] [--data FILE]`: what a user checks first about a robot of any tree
//! and rotor layout (`uam_model::aerial_robot`): the coordinates, the link masses, the rotors'
//! effectiveness matrix, its rank, the wrench axes they produce, the hover thrusts, and the
//! gains its controller flies with (the model's defaults, or a gains file's over them).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use serde_json::{Value, json};
use uam_model::aerial_robot::AerialRobot;
use uam_model::rotor_set::WRENCH_AXES;
use uam_run::any_run::{CoordinateGains, hover_gains, read_gains_file};
use uam_run::scene::any_robot::AnyGains;

/// `uam robot`: a robot's coordinates, masses, rotor effectiveness and hover.
#[derive(Debug, clap::Args)]
pub(crate) struct RobotArgs {
    /// The robot's URDF.
    #[arg(value_name = "URDF")]
    urdf: PathBuf,
    /// The robot data file (rotors, gravity); default: the URDF's path with `.toml`.
    #[arg(long, value_name = "FILE")]
    data: Option<PathBuf>,
    /// Print JSON (keys `coordinates`, `mass`, `effectiveness`, `rank`, `controllable`,
    /// `fully_actuated`, `hover_thrusts`, `hover_residual`, `gains`, `damping`) instead of text.
    #[arg(long)]
    json: bool,
    /// A gains file of the robot (bandwidths keyed by coordinate group or name, as
    /// `uam run --gains` reads): checked on the robot and shown resolved in `gains`.
    #[arg(long, value_name = "FILE")]
    gains: Option<PathBuf>,
    #[command(flatten)]
    packages: crate::args::PackagePathArg,
}

/// Loads the robot (exit 2 with the reason when it is refused) and prints its report.
pub(crate) fn robot(a: &RobotArgs) -> anyhow::Result<()> {
    let r = AerialRobot::load_with(&a.urdf, a.data.as_deref(), &a.packages.path())
        .with_context(|| format!("robot {}", a.urdf.display()))?;
    let file = match &a.gains {
        Some(path) => read_gains_file(path, &r)?,
        None => AnyGains::default(),
    };
    // A robot no controller of any robot flies is still described (the reason given in
    // place of its gains); a gains file asked for must apply.
    let gains = match hover_gains(&r, &file) {
        Ok(g) => Ok(g),
        Err(e) if a.gains.is_some() => return Err(e),
        Err(e) => Err(format!("{e:#}")),
    };
    if a.json {
        crate::print_json(&report(&r, &gains));
    } else {
        crate::print_stdout(&text(&r, &gains));
    }
    Ok(())
}

/// The gains per coordinate at the hover start and the damping ratio, or why no controller
/// flies the robot.
type Gains = Result<(BTreeMap<String, CoordinateGains>, f64), String>;

/// The JSON report.
fn report(r: &AerialRobot, gains: &Gains) -> Value {
    let e = r.rotors.effectiveness();
    let controllable: Vec<&str> = WRENCH_AXES
        .iter()
        .zip(r.rotors.controllable())
        .filter_map(|(name, c)| c.then_some(*name))
        .collect();
    let mut v = json!({
        "coordinates": r.model.coordinates().names(),
        "mass": {
            "total": r.total_mass(),
            "links": r.links.iter().map(|l| json!({"name": l.name, "mass": l.mass})).collect::<Vec<_>>(),
        },
        "effectiveness": (0..6)
            .map(|k| (0..e.ncols()).map(|j| e[(k, j)]).collect::<Vec<f64>>())
            .collect::<Vec<_>>(),
        "rank": r.rotors.rank(),
        "controllable": controllable,
        "fully_actuated": r.rotors.fully_actuated(),
        "hover_thrusts": r.hover.thrusts,
        "hover_residual": r.hover.residual.as_slice(),
        "gains": gains.as_ref().ok().map(|g| &g.0),
        "damping": gains.as_ref().ok().map(|g| g.1),
    });
    if let (Err(why), Some(m)) = (gains, v.as_object_mut()) {
        m.insert("gains_error".into(), json!(why));
    }
    v
}

/// The text report.
fn text(r: &AerialRobot, gains: &Gains) -> String {
    let mut s = String::new();
    let names = r.model.coordinates().names();
    let _ = writeln!(s, "robot `{}`", r.model.name());
    let _ = writeln!(s, "coordinates ({}): {}", names.len(), names.join(", "));
    let _ = writeln!(s, "mass: {:.6} kg", r.total_mass());
    for l in &r.links {
        let _ = writeln!(s, "  {:<24} {:.6} kg", l.name, l.mass);
    }
    let rotors = r.rotors.rotors();
    let _ = writeln!(
        s,
        "effectiveness (base wrench per N of thrust, base frame, about the base origin; N, N m):"
    );
    let _ = write!(s, "  {:<9}", "");
    for rotor in rotors {
        let _ = write!(s, " {:>12}", rotor.name);
    }
    s.push('\n');
    let e = r.rotors.effectiveness();
    for (k, axis) in WRENCH_AXES.iter().enumerate() {
        let _ = write!(s, "  {axis:<9}");
        for j in 0..rotors.len() {
            let _ = write!(s, " {:>12.6}", e[(k, j)]);
        }
        s.push('\n');
    }
    let c = r.rotors.controllable();
    let axes: Vec<&str> = WRENCH_AXES
        .iter()
        .zip(c)
        .filter_map(|(name, ok)| ok.then_some(*name))
        .collect();
    let _ = writeln!(s, "rank: {}", r.rotors.rank());
    let _ = writeln!(s, "produces alone: {}", axes.join(", "));
    let _ = writeln!(
        s,
        "fully actuated: {}",
        if r.rotors.fully_actuated() {
            "yes"
        } else {
            "no"
        }
    );
    let _ = writeln!(
        s,
        "hover at rest ({:.4} N): thrusts {} N",
        r.total_mass() * r.model.gravity(),
        r.hover
            .thrusts
            .iter()
            .map(|f| format!("{f:.4}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        s,
        "hover residual: {:.3e} (N, N m)",
        r.hover.residual.norm()
    );
    let gains = match gains {
        Ok(g) => g,
        Err(why) => {
            let _ = write!(s, "gains: none: {why}");
            return s;
        }
    };
    let _ = writeln!(
        s,
        "gains at the hover start (level, the arm at home; damping {}): M_n the mass matrix's \
         diagonal (kg, kg m^2), w the PD loop's and g the observer's bandwidth (rad/s), \
         kp = M_n w^2, kd = 2 zeta M_n w (force units):",
        gains.1
    );
    let _ = write!(
        s,
        "  {:<20} {:>12} {:>8} {:>12} {:>12} {:>8}",
        "coordinate", "M_n", "w", "kp", "kd", "g"
    );
    for name in names {
        let g = &gains.0[name];
        let _ = write!(
            s,
            "\n  {:<20} {:>12.6} {:>8.3} {:>12.6} {:>12.6} {:>8.3}",
            name, g.nominal_inertia, g.loop_bandwidth, g.kp, g.kd, g.observer_bandwidth
        );
    }
    s
}
