//! The time series under `plots/`: which values a frame contributes, and a columnar buffer that
//! sends them to Rerun in chunks (one `send_columns` per series every [`CHUNK_SECS`] of
//! simulation time), which is far cheaper than one log call per value.

use rerun::{EntityPath, RecordingStream, Scalars, SeriesLines, TimeColumn};
use uam_model::RobotModel;
use uam_model::interface::MEASURED;
use uam_model::math::wrap_angle;
use uam_model::record::Frame;

use crate::entities::{
    FORCE_UNITS, PLOTS, Q_NAMES, Q_UNITS, SIM_TIME, STEP, TASK_ERROR_NAMES, TASK_ERROR_UNITS,
    U_LIMIT_NAMES, U_LIMIT_UNITS, U_NAMES, U_UNITS, plot_path,
};
use crate::error::RecordError;

/// Simulation time covered by one chunk of buffered series (s): the plots of a live stream lag
/// by at most this much.
pub(crate) const CHUNK_SECS: f64 = 1.0;

/// Number of series a frame contributes.
pub(crate) const SERIES: usize = 8 + 8 + 6 + 6 + 8 + MEASURED.len() + 2;

/// Units of the measured signals, in the order of [`MEASURED`].
const MEASURED_UNITS: [&str; 19] = [
    "m", "m", "m", "rad", "rad", "rad", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s", "m/s^2",
    "m/s^2", "m/s^2", "rad", "rad", "rad/s", "rad/s",
];

/// Entity path, legend name and unit of each series, in the order of [`frame_values`].
pub(crate) fn series() -> Vec<(String, String)> {
    let mut s = Vec::with_capacity(SERIES);
    let mut group = |group: &str, names: &[&str], units: &[&str]| {
        for (n, u) in names.iter().zip(units) {
            s.push((plot_path(group, n), format!("{group} {n} ({u})")));
        }
    };
    group("q", &Q_NAMES, &Q_UNITS);
    group("q_des", &Q_NAMES, &Q_UNITS);
    group("task_error", &TASK_ERROR_NAMES, &TASK_ERROR_UNITS);
    group("u", &U_NAMES, &U_UNITS);
    group("disturbance", &Q_NAMES, &FORCE_UNITS);
    group("measured", &MEASURED, &MEASURED_UNITS);
    s.push((
        format!("{PLOTS}/contact_force"),
        "contact force (N)".to_string(),
    ));
    s.push((format!("{PLOTS}/saturated"), "saturated (0/1)".to_string()));
    s
}

/// The values of one frame, in the order of [`series`]. Task-space errors are the end effector
/// minus its reference, angles wrapped into `(-pi, pi]`.
pub(crate) fn frame_values(f: &Frame) -> [f64; SERIES] {
    let mut v = [0.0; SERIES];
    v[0..8].copy_from_slice(f.q.as_slice());
    v[8..16].copy_from_slice(f.q_des.as_slice());
    for k in 0..3 {
        v[16 + k] = f.ee_position[k] - f.ee_position_des[k];
        v[19 + k] = wrap_angle(f.ee_euler[k] - f.ee_euler_des[k]);
    }
    v[22..28].copy_from_slice(f.u.as_slice());
    v[28..36].copy_from_slice(f.disturbance.as_slice());
    v[36..55].copy_from_slice(&f.measured.signals());
    v[55] = f.contact_force.unwrap_or(f64::NAN);
    v[56] = if f.saturated { 1.0 } else { 0.0 };
    v
}

/// Entity path and legend of each input-limit series, in the order of [`limit_values`].
pub(crate) fn limit_series() -> Vec<(String, String)> {
    U_LIMIT_NAMES
        .iter()
        .zip(U_LIMIT_UNITS)
        .map(|(n, u)| (plot_path("u_limit", n), format!("{n} ({u})")))
        .collect()
}

/// The input limits of the robot: rotor thrust range (N) and the arm joints' effort limits (N m).
pub(crate) fn limit_values(robot: &RobotModel) -> [f64; 6] {
    let [l1, l2] = robot.arm_limits();
    [
        robot.rotors.thrust_max,
        robot.rotors.thrust_min,
        l1.effort,
        -l1.effort,
        l2.effort,
        -l2.effort,
    ]
}

/// Logs the static legend names of every series (and a grey colour for the limits).
pub(crate) fn log_legends(rec: &RecordingStream) -> Result<(), RecordError> {
    for (path, name) in series() {
        rec.log_static(path, &SeriesLines::new().with_names([name]))
            .map_err(crate::error::rerun)?;
    }
    for (path, name) in limit_series() {
        let style = SeriesLines::new()
            .with_names([name])
            .with_colors([rerun::Color::from_rgb(150, 150, 150)]);
        rec.log_static(path, &style).map_err(crate::error::rerun)?;
    }
    Ok(())
}

/// Rows of series values waiting to be sent.
pub(crate) struct SeriesBuffer {
    paths: Vec<EntityPath>,
    times: Vec<f64>,
    steps: Vec<i64>,
    values: Vec<Vec<f64>>,
}

impl SeriesBuffer {
    /// An empty buffer for the series of [`series`].
    pub(crate) fn new() -> Self {
        let paths: Vec<EntityPath> = series().into_iter().map(|(p, _)| p.into()).collect();
        let values = vec![Vec::new(); paths.len()];
        Self {
            paths,
            times: Vec::new(),
            steps: Vec::new(),
            values,
        }
    }

    /// Appends one frame's row.
    pub(crate) fn push(&mut self, step: i64, frame: &Frame) {
        self.times.push(frame.time);
        self.steps.push(step);
        for (column, value) in self.values.iter_mut().zip(frame_values(frame)) {
            column.push(value);
        }
    }

    /// Whether the buffer spans a full chunk and should be sent.
    pub(crate) fn is_full(&self) -> bool {
        match (self.times.first(), self.times.last()) {
            (Some(a), Some(b)) => b - a >= CHUNK_SECS,
            _ => false,
        }
    }

    /// Sends every buffered row (one chunk per series) and empties the buffer.
    pub(crate) fn send(&mut self, rec: &RecordingStream) -> Result<(), RecordError> {
        if self.times.is_empty() {
            return Ok(());
        }
        for (path, column) in self.paths.iter().zip(&mut self.values) {
            let times = [
                TimeColumn::new_duration_secs(SIM_TIME, self.times.iter().copied()),
                TimeColumn::new_sequence(STEP, self.steps.iter().copied()),
            ];
            let data = Scalars::new(column.drain(..))
                .columns_of_unit_batches()
                .map_err(crate::error::rerun)?;
            rec.send_columns(path.clone(), times, data)
                .map_err(crate::error::rerun)?;
        }
        self.times.clear();
        self.steps.clear();
        Ok(())
    }
}
