//! The metric registry: every metric a comparison of runs reports, in one table. Each entry has
//! its column name, its unit, which direction is better, its kind (yes/no, a count, a value or
//! a timing) and how it is read from a run's [`RunSummary`]. `runs.csv` (header and rows),
//! `uam compare`, `uam study` (its verdicts read the direction), the study plots and the Python
//! package iterate over [`Metric::all`]; none of them names a metric to decide what it means.
//!
//! Adding a metric is one variant here, one row in [`Metric::def`] and its place in
//! [`Metric::all`]; `runs.csv`'s header follows (and its documented text in `docs/studies.md`).

use uam_model::record::{COORDINATES, TASK};

use crate::summary::RunSummary;

/// Which direction of a metric is better.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Better {
    /// Lower is better (errors, slip, saturation).
    Lower,
    /// Higher is better (completion, holding, placing).
    Higher,
    /// Neither: a size that is not a quality (peak thrust, peak torque); a verdict says
    /// "lower" or "higher", not "better" or "worse".
    Neither,
}

/// What sort of number a metric is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Yes or no (1 or 0), written `true` / `false` in `runs.csv`.
    Boolean,
    /// A whole number of events, written without a decimal point.
    Count,
    /// A measured value.
    Value,
    /// A timing: depends on the machine and its load, not on the run; left out of studies and
    /// of the checks that results do not depend on `--jobs`.
    Timing,
}

/// A metric, the key of the registry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    /// The run reached its duration.
    Complete,
    /// The payload was lifted and never dropped until release (absent without payload).
    Held,
    /// The payload was released and rests on its target stand at the end of the run (absent
    /// without payload).
    Placed,
    /// Largest payload slip in the tool frame while held.
    MaxSlipMm,
    /// Final distance of the payload from its target.
    PlacementErrorMm,
    /// RMS error of coordinate `i` of [`COORDINATES`].
    Rms(usize),
    /// RMS task-space error of coordinate `i` of [`TASK`].
    TaskRms(usize),
    /// RMS length of the tool's position error (`tool_rms_error.position_m`).
    ToolRmsPosition,
    /// RMS length of the tool's orientation error (`tool_rms_error.orientation_rad`).
    ToolRmsOrientation,
    /// RMS error of the true normal contact force over a contact task's scored window
    /// (`force.rms_error_n`; absent without `[force]`).
    ForceRmsErrorN,
    /// Largest absolute error of that force over the window (`force.max_error_n`).
    ForceMaxErrorN,
    /// Largest true normal contact force of the run, the touch-down included (`force.peak_n`).
    ForcePeakN,
    /// Largest true normal contact force within 0.5 s of the first contact
    /// (`force.touchdown_peak_n`).
    ForceTouchdownPeakN,
    /// Contact openings inside the window (`force.contact_losses`).
    ForceContactLosses,
    /// Largest tangential deviation of the tool from its reference in the window
    /// (`force.slip_mm`).
    ForceSlipMm,
    /// Largest tangential deviation of the tool from its reference while it touches, over
    /// the whole run (`force.contact_slip_mm`).
    ForceContactSlipMm,
    /// Largest commanded rotor thrust.
    MaxRotorThrustN,
    /// Largest |tau_m1|.
    MaxAbsTau1Nm,
    /// Largest |tau_m2|.
    MaxAbsTau2Nm,
    /// Control periods with an active actuator limit.
    SaturatedSteps,
    /// Simulated over wall-clock time.
    RealTimeFactor,
}

/// A metric's entry in the registry.
#[derive(Debug, Clone)]
pub struct MetricDef {
    /// The column name in `runs.csv` and the name in every report (`task_rms_x_e`).
    pub name: String,
    /// The unit (`m`, `rad`, `mm`, `N`, `N m`; `1` for yes/no and counts).
    pub unit: &'static str,
    /// Which direction is better.
    pub better: Better,
    /// What sort of number it is.
    pub kind: Kind,
    /// A headline metric: drawn in the per-condition plots of `uam study --vary`.
    pub main: bool,
    read: fn(&RunSummary, usize) -> Option<f64>,
    arg: usize,
}

impl MetricDef {
    /// The metric's value in a run's summary (`None`: absent, or not finite).
    pub fn read(&self, s: &RunSummary) -> Option<f64> {
        (self.read)(s, self.arg).filter(|x| x.is_finite())
    }
}

fn yes(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

/// Metres for the first three coordinates of a pose (positions), radians after.
fn pose_unit(i: usize) -> &'static str {
    if i < 3 { "m" } else { "rad" }
}

/// The unit of coordinate `i` of [`COORDINATES`] (x, y, z in m; angles and joints in rad).
fn coordinate_unit(i: usize) -> &'static str {
    pose_unit(i)
}

impl Metric {
    /// Every metric, in the order of `runs.csv`'s columns (after `engine` and the varied keys;
    /// the `stop` column, a kind rather than a number, follows `complete`).
    pub fn all() -> Vec<Metric> {
        let mut m = vec![
            Metric::Complete,
            Metric::Held,
            Metric::Placed,
            Metric::MaxSlipMm,
            Metric::PlacementErrorMm,
        ];
        m.extend((0..COORDINATES.len()).map(Metric::Rms));
        m.extend((0..TASK.len()).map(Metric::TaskRms));
        m.extend([
            Metric::MaxRotorThrustN,
            Metric::MaxAbsTau1Nm,
            Metric::MaxAbsTau2Nm,
            Metric::SaturatedSteps,
            // Metrics added later go after the first ones (the timing stays last): a study's
            // bootstrap stream of a metric follows its place among the non-timing metrics, so
            // appending keeps the reports made before them reproducible.
            Metric::ToolRmsPosition,
            Metric::ToolRmsOrientation,
            Metric::ForceRmsErrorN,
            Metric::ForceMaxErrorN,
            Metric::ForcePeakN,
            Metric::ForceContactLosses,
            Metric::ForceSlipMm,
            Metric::ForceContactSlipMm,
            Metric::ForceTouchdownPeakN,
            Metric::RealTimeFactor,
        ]);
        m
    }

    /// The metric's entry: the one place that says what it is.
    pub fn def(self) -> MetricDef {
        use Better::*;
        use Kind::*;
        let d = |name: &str,
                 unit: &'static str,
                 better: Better,
                 kind: Kind,
                 main: bool,
                 read: fn(&RunSummary, usize) -> Option<f64>,
                 arg: usize| MetricDef {
            name: name.to_string(),
            unit,
            better,
            kind,
            main,
            read,
            arg,
        };
        match self {
            Metric::Complete => d(
                "complete",
                "1",
                Higher,
                Boolean,
                false,
                |s, _| Some(yes(s.complete)),
                0,
            ),
            Metric::Held => d(
                "held",
                "1",
                Higher,
                Boolean,
                false,
                |s, _| s.payload.map(|p| yes(p.held)),
                0,
            ),
            Metric::Placed => d(
                "placed",
                "1",
                Higher,
                Boolean,
                true,
                |s, _| s.payload.map(|p| yes(p.placed)),
                0,
            ),
            Metric::MaxSlipMm => d(
                "max_slip_mm",
                "mm",
                Lower,
                Value,
                true,
                |s, _| s.payload.and_then(|p| p.max_slip_mm),
                0,
            ),
            Metric::PlacementErrorMm => d(
                "placement_error_mm",
                "mm",
                Lower,
                Value,
                true,
                |s, _| s.payload.and_then(|p| p.placement_error_mm),
                0,
            ),
            Metric::Rms(i) => d(
                &format!("rms_{}", COORDINATES[i]),
                coordinate_unit(i),
                Lower,
                Value,
                false,
                |s, i| Some(s.rms_error.values[i]),
                i,
            ),
            Metric::TaskRms(i) => d(
                &format!("task_rms_{}", TASK[i]),
                pose_unit(i),
                Lower,
                Value,
                true,
                |s, i| Some(s.task_rms_error.values[i]),
                i,
            ),
            Metric::ToolRmsPosition => d(
                "tool_rms_position",
                "m",
                Lower,
                Value,
                true,
                |s, _| s.tool_rms_error.map(|t| t.position_m),
                0,
            ),
            Metric::ToolRmsOrientation => d(
                "tool_rms_orientation",
                "rad",
                Lower,
                Value,
                true,
                |s, _| s.tool_rms_error.map(|t| t.orientation_rad),
                0,
            ),
            Metric::ForceRmsErrorN => d(
                "force_rms_error_n",
                "N",
                Lower,
                Value,
                true,
                |s, _| s.force.map(|f| f.rms_error_n),
                0,
            ),
            Metric::ForceMaxErrorN => d(
                "force_max_error_n",
                "N",
                Lower,
                Value,
                false,
                |s, _| s.force.map(|f| f.max_error_n),
                0,
            ),
            Metric::ForcePeakN => d(
                "force_peak_n",
                "N",
                Lower,
                Value,
                false,
                |s, _| s.force.map(|f| f.peak_n),
                0,
            ),
            Metric::ForceTouchdownPeakN => d(
                "force_touchdown_peak_n",
                "N",
                Lower,
                Value,
                false,
                |s, _| s.force.map(|f| f.touchdown_peak_n),
                0,
            ),
            Metric::ForceContactLosses => d(
                "force_contact_losses",
                "1",
                Lower,
                Count,
                true,
                |s, _| s.force.map(|f| f64::from(f.contact_losses)),
                0,
            ),
            Metric::ForceSlipMm => d(
                "force_slip_mm",
                "mm",
                Lower,
                Value,
                true,
                |s, _| s.force.map(|f| f.slip_mm),
                0,
            ),
            Metric::ForceContactSlipMm => d(
                "force_contact_slip_mm",
                "mm",
                Lower,
                Value,
                false,
                |s, _| s.force.map(|f| f.contact_slip_mm),
                0,
            ),
            Metric::MaxRotorThrustN => d(
                "max_rotor_thrust_n",
                "N",
                Neither,
                Value,
                false,
                |s, _| s.max_rotor_thrust_n,
                0,
            ),
            Metric::MaxAbsTau1Nm => d(
                "max_abs_tau1_nm",
                "N m",
                Neither,
                Value,
                false,
                |s, _| Some(s.max_abs_tau1_nm),
                0,
            ),
            Metric::MaxAbsTau2Nm => d(
                "max_abs_tau2_nm",
                "N m",
                Neither,
                Value,
                false,
                |s, _| Some(s.max_abs_tau2_nm),
                0,
            ),
            Metric::SaturatedSteps => d(
                "saturated_steps",
                "1",
                Lower,
                Count,
                false,
                |s, _| Some(s.saturated_steps as f64),
                0,
            ),
            Metric::RealTimeFactor => d(
                "real_time_factor",
                "1",
                Higher,
                Timing,
                false,
                |s, _| s.real_time_factor,
                0,
            ),
        }
    }

    /// The column's name.
    pub fn name(self) -> String {
        self.def().name
    }

    /// Which direction is better.
    pub fn better(self) -> Better {
        self.def().better
    }

    /// Whether the metric is yes/no (`complete`, `held`, `placed`).
    pub fn is_boolean(self) -> bool {
        self.def().kind == Kind::Boolean
    }

    /// Whether the metric depends on the machine rather than the run (`real_time_factor`).
    pub fn is_timing(self) -> bool {
        self.def().kind == Kind::Timing
    }

    /// The metric's value in a run's summary.
    pub fn read(self, s: &RunSummary) -> Option<f64> {
        self.def().read(s)
    }

    /// The metric named `name`.
    pub fn by_name(name: &str) -> Option<Metric> {
        Metric::all().into_iter().find(|m| m.name() == name)
    }
}
