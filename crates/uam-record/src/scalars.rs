//! The time series under `plots/`: which values a frame contributes (always; the onboard
//! estimate's errors and bounds and the rotor speeds where the recording asks for them and the
//! frame has them), and a columnar buffer that sends them to Rerun in chunks (one `send_columns` per series every [`CHUNK_SECS`] of
//! simulation time), which is far cheaper than one log call per value.

use rerun::{EntityPath, RecordingStream, Scalars, SeriesLines, TimeColumn};
use uam_model::RobotModel;
use uam_model::interface::MEASURED;
use uam_model::math::wrap_angle;
use uam_model::onboard::SensorSet;
use uam_model::record::{Frame, OnboardFrame};

use uam_model::estimation_error::{BOUNDED, ESTIMATED, ESTIMATED_UNITS};

use crate::entities::{
    DISTURBANCE_TRUE_GROUP, ESTIMATE_GROUP, FORCE_GROUP, FORCE_UNITS, PLOTS, Q_NAMES, Q_UNITS,
    ROTOR_SPEED_GROUP, ROTOR_SPEED_NAMES, SIM_TIME, STEP, TASK_ERROR_NAMES, TASK_ERROR_UNITS,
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
    log_names(rec, series())?;
    for (path, name) in limit_series() {
        let style = SeriesLines::new()
            .with_names([name])
            .with_colors([rerun::Color::from_rgb(150, 150, 150)]);
        rec.log_static(path, &style).map_err(crate::error::rerun)?;
    }
    Ok(())
}

/// Logs the static legend name of each series of `series` (its entity path and name).
pub(crate) fn log_names(
    rec: &RecordingStream,
    series: impl IntoIterator<Item = (String, String)>,
) -> Result<(), RecordError> {
    for (path, name) in series {
        rec.log_static(path, &SeriesLines::new().with_names([name]))
            .map_err(crate::error::rerun)?;
    }
    Ok(())
}

/// Entity path and legend of each estimate series, in the order of [`estimate_values`]: per
/// bounded state of [`ESTIMATED`], its error, `+3 sigma` and `-3 sigma`, then the validity.
pub(crate) fn estimate_series() -> Vec<(String, String)> {
    let mut s = Vec::with_capacity(3 * BOUNDED + 1);
    for (n, u) in ESTIMATED.iter().zip(ESTIMATED_UNITS).take(BOUNDED) {
        let path = |leaf: &str| format!("{}/{leaf}", plot_path(ESTIMATE_GROUP, n));
        s.push((path("error"), format!("{n} error ({u})")));
        s.push((path("plus_3sigma"), format!("{n} +3 sigma ({u})")));
        s.push((path("minus_3sigma"), format!("{n} -3 sigma ({u})")));
    }
    s.push((
        plot_path(ESTIMATE_GROUP, "valid"),
        "estimate valid (0/1)".to_string(),
    ));
    s
}

/// The estimate series' values of a frame's onboard record (truth minus estimate, the
/// convention of [`uam_model::estimation_error`]); `None` without one.
pub(crate) fn estimate_values(f: &Frame) -> Option<Vec<f64>> {
    let ob = f.onboard.as_ref()?;
    let e = ob.errors(&f.q);
    let mut v = Vec::with_capacity(3 * BOUNDED + 1);
    for k in 0..BOUNDED {
        v.extend([e.error[k], e.three_sigma[k], -e.three_sigma[k]]);
    }
    v.push(if ob.estimate.valid { 1.0 } else { 0.0 });
    Some(v)
}

/// Entity path and legend of each raw-reading series of the configured sensors `sensors`:
/// every registered sensor's CSV columns (`uam_model::onboard::REGISTRY`), as
/// `plots/estimate/readings/<column>`, in the order of [`readings_values`].
pub(crate) fn readings_series(sensors: SensorSet) -> Vec<(String, String)> {
    sensors
        .columns()
        .map(|c| {
            (
                plot_path(ESTIMATE_GROUP, &format!("readings/{}", c.name)),
                format!("{} ({})", c.name, c.unit),
            )
        })
        .collect()
}

/// The raw-reading series' values of an onboard record (each sensor's latest sample so far;
/// NaN before its first), as its registration writes them.
pub(crate) fn readings_values(ob: &OnboardFrame) -> Vec<f64> {
    let mut v = Vec::with_capacity(48);
    for (k, r) in ob.sensors.iter() {
        (r.values)(ob, ob.latest[k].as_ref(), &mut |x| v.push(x));
    }
    v
}

/// Entity path and legend of each rotor speed series, in the order of
/// [`rotor_speed_values`]: the commanded speeds of rotors 1..4, then the actual ones.
pub(crate) fn rotor_speed_series() -> Vec<(String, String)> {
    ROTOR_SPEED_NAMES
        .iter()
        .map(|n| (plot_path(ROTOR_SPEED_GROUP, n), format!("{n} (rad/s)")))
        .collect()
}

/// The rotor speed series' values of a frame; `None` without rotor speeds.
pub(crate) fn rotor_speed_values(f: &Frame) -> Option<Vec<f64>> {
    let w = f.rotor_speeds?;
    Some(w.commanded.iter().chain(&w.actual).copied().collect())
}

/// Entity path and legend of each true disturbance series, in the order of
/// [`disturbance_true_values`]: one per coordinate of `q` (N, N m).
pub(crate) fn disturbance_true_series() -> Vec<(String, String)> {
    Q_NAMES
        .iter()
        .zip(FORCE_UNITS)
        .map(|(n, u)| {
            (
                plot_path(DISTURBANCE_TRUE_GROUP, n),
                format!("true disturbance {n} ({u})"),
            )
        })
        .collect()
}

/// The true disturbance series' values of a frame; `None` where the frame has none (the
/// first, or a run that does not measure it).
pub(crate) fn disturbance_true_values(f: &Frame) -> Option<Vec<f64>> {
    f.disturbance_true.map(|d| d.as_slice().to_vec())
}

/// The contact task's series under `plots/force/`, in the order of [`force_values`] (N; N m).
const FORCE_SERIES: [(&str, &str); 9] = [
    ("normal_true", "N"),
    ("normal_meas", "N"),
    ("set_point", "N"),
    ("wrist_fx", "N"),
    ("wrist_fy", "N"),
    ("wrist_fz", "N"),
    ("wrist_tx", "N m"),
    ("wrist_ty", "N m"),
    ("wrist_tz", "N m"),
];

/// Entity path and legend of each force series, in the order of [`force_values`]: the true
/// and measured normal force, the set point, then the wrist sensor's reading in the world's
/// frame (force, then torque about the tool point).
pub(crate) fn force_series() -> Vec<(String, String)> {
    FORCE_SERIES
        .iter()
        .map(|(n, u)| (plot_path(FORCE_GROUP, n), format!("{n} ({u})")))
        .collect()
}

/// The force series' values of a frame; `None` without a contact task.
pub(crate) fn force_values(f: &Frame) -> Option<Vec<f64>> {
    let ff = f.force?;
    let mut v = vec![ff.true_normal, ff.measured_normal, ff.set_point];
    v.extend(ff.measured.iter().chain(ff.measured_torque.iter()));
    Some(v)
}

/// Logs the static legend names of the optional series asked for (the bounds grey).
pub(crate) fn log_optional_legends(
    rec: &RecordingStream,
    estimate: bool,
    rotor_speeds: bool,
    disturbance_true: bool,
    force: bool,
) -> Result<(), RecordError> {
    let mut all = Vec::new();
    if estimate {
        all.extend(estimate_series());
    }
    if rotor_speeds {
        all.extend(rotor_speed_series());
    }
    if disturbance_true {
        all.extend(disturbance_true_series());
    }
    if force {
        all.extend(force_series());
    }
    for (path, name) in all {
        let mut style = SeriesLines::new().with_names([name]);
        if path.ends_with("3sigma") {
            style = style.with_colors([rerun::Color::from_rgb(150, 150, 150)]);
        }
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
    /// An empty buffer for the series of `series` (their paths and legends).
    pub(crate) fn new(series: Vec<(String, String)>) -> Self {
        let paths: Vec<EntityPath> = series.into_iter().map(|(p, _)| p.into()).collect();
        let values = vec![Vec::new(); paths.len()];
        Self {
            paths,
            times: Vec::new(),
            steps: Vec::new(),
            values,
        }
    }

    /// Appends one row: the values at `time` (s), one per series.
    pub(crate) fn push(&mut self, step: i64, time: f64, values: impl IntoIterator<Item = f64>) {
        self.times.push(time);
        self.steps.push(step);
        for (column, value) in self.values.iter_mut().zip(values) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector2, Vector3};
    use uam_model::math::{Vector6, Vector8};
    use uam_model::readings::{Estimate, ImuSample};
    use uam_model::record::{OnboardFrame, RotorSpeeds};

    fn frame() -> Frame {
        let q = Vector8::from_column_slice(&[1.0, 2.0, 3.0, 0.2, 0.0, 0.0, 1.0, 0.0]);
        let v = Vector3::new;
        Frame {
            time: 0.5,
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
            contact_force: None,
            saturated: false,
            measured: Default::default(),
            onboard: Some(OnboardFrame {
                estimate: Estimate {
                    time: 0.5,
                    valid: true,
                    position: v(1.1, 2.0, 3.0),
                    velocity: v(0.0, 0.2, 0.0),
                    // Yaw 0.25 where the truth has 0.2: an error of -0.05 rad about body z.
                    attitude: UnitQuaternion::from_euler_angles(0.0, 0.0, 0.25),
                    gyro_bias: v(0.0, 0.0, 0.01),
                    accel_bias: v(0.1, 0.0, 0.0),
                    position_std: v(0.01, 0.02, 0.03),
                    velocity_std: v(0.1, 0.1, 0.1),
                    attitude_std: v(0.01, 0.01, 0.02),
                    gyro_bias_std: v(1e-3, 1e-3, 1e-3),
                    accel_bias_std: v(0.05, 0.05, 0.05),
                    joint_positions: Vector2::zeros(),
                    joint_velocities: Vector2::zeros(),
                    pv_covariance: [[0.0; 6]; 6],
                    attitude_covariance: nalgebra::Matrix3::identity(),
                },
                imu: ImuSample {
                    time: 0.5,
                    gyro: Vector3::zeros(),
                    accel: Vector3::zeros(),
                },
                sensors: uam_model::onboard::SensorsConfig::default().configured(),
                latest: [None; uam_model::readings::MAX_SAMPLES],
                gyro_bias: v(0.0, 0.0, 0.0),
                accel_bias: v(0.0, 0.0, 0.0),
                true_velocity: v(0.0, 0.5, 0.0),
            }),
            rotor_speeds: Some(RotorSpeeds {
                commanded: [1.0, 2.0, 3.0, 4.0],
                actual: [5.0, 6.0, 7.0, 8.0],
            }),
            force: None,
        }
    }

    /// Errors are truth minus estimate with symmetric bounds, next to their names.
    /// The raw-reading series are the configured sensors' CSV columns, one value each: the
    /// IMU's true biases and sample from the frame, an encoder sample not yet received NaN.
    #[test]
    fn readings_series_follow_the_configured_sensors() {
        let f = frame();
        let ob = f.onboard.unwrap();
        let series = readings_series(ob.sensors);
        let values = readings_values(&ob);
        assert_eq!(series.len(), values.len());
        let at = |leaf: &str| {
            series
                .iter()
                .position(|(p, _)| p == &format!("plots/estimate/readings/{leaf}"))
                .unwrap_or_else(|| panic!("{leaf}"))
        };
        assert_eq!(values[at("true_gyro_bias_x")], ob.gyro_bias.x);
        assert_eq!(values[at("meas_imu_accel_z")], ob.imu.accel.z);
        assert!(values[at("meas_enc_theta1")].is_nan());
        // Mocap is not configured here: no series of it.
        assert!(!series.iter().any(|(p, _)| p.contains("meas_pose")));
        assert_eq!(series[at("meas_enc_time")].1, "meas_enc_time (s)");
    }

    #[test]
    fn estimate_series_hold_each_state_error_and_its_bounds() {
        let f = frame();
        let names = estimate_series();
        let values = estimate_values(&f).unwrap();
        assert_eq!(names.len(), values.len());
        let at = |p: &str| {
            let i = names.iter().position(|(n, _)| n == p).unwrap();
            values[i]
        };
        assert!((at("plots/estimate/x/error") + 0.1).abs() < 1e-12);
        assert!((at("plots/estimate/vy/error") - 0.3).abs() < 1e-12);
        assert!((at("plots/estimate/att_z/error") + 0.05).abs() < 1e-9);
        assert!(at("plots/estimate/att_x/error").abs() < 1e-9);
        assert!((at("plots/estimate/gyro_bias_z/error") + 0.01).abs() < 1e-12);
        assert!((at("plots/estimate/z/plus_3sigma") - 0.09).abs() < 1e-12);
        assert!((at("plots/estimate/z/minus_3sigma") + 0.09).abs() < 1e-12);
        assert_eq!(at("plots/estimate/valid"), 1.0);
        let paper = Frame {
            onboard: None,
            rotor_speeds: None,
            force: None,
            ..f
        };
        assert!(estimate_values(&paper).is_none());
        assert!(rotor_speed_values(&paper).is_none());
    }

    #[test]
    fn rotor_speed_series_are_commanded_then_actual() {
        let names = rotor_speed_series();
        let values = rotor_speed_values(&frame()).unwrap();
        assert_eq!(names[0].0, "plots/rotor_speeds/omega1_cmd");
        assert_eq!(names[7].0, "plots/rotor_speeds/omega4");
        assert_eq!(values, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
    }
}
