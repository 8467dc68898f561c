//! Every bad input, one row each, against the real `uam` binary: the exit code (2 bad input,
//! one `error:` line on stderr naming the file, the line and the key), a fragment of that line,
//! and never a panic. Rows that edit a scene must fail on its line (`file:N:`). All rows run;
//! the failures are reported together, so a new bad input is one new row.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{edited_scene, root, tmp};

/// Prepares a row's `{out}` folder.
type Setup = fn(&Path) -> Result<(), String>;

struct Case {
    name: &'static str,
    /// Base scene copied into a temp dir and edited, if any ("scenes/hover.toml").
    scene: Option<&'static str>,
    /// Edits: (dotted key, raw TOML value) — set, or None to delete the key; `[[array]]` items
    /// via `waypoints[0].time`.
    edits: &'static [(&'static str, Option<&'static str>)],
    /// Arguments; `{scene}` is replaced by the edited scene's path, `{out}` by a fresh temp
    /// folder, `{robot}` by the path of a copy of the bundled robot edited by `robot`.
    args: &'static [&'static str],
    /// Text replacements `(from, to)` on a copy of `robot/aerial_manipulator.urdf` (its `.toml`
    /// copied beside it), for `{robot}`.
    robot: &'static [(&'static str, &'static str)],
    exit: i32,
    says: &'static str, // fragment that must appear in stderr
    /// Prepares the row's `{out}` folder before the command runs (a saved run to replay, say).
    setup: Option<Setup>,
}

/// `uam run` of the edited scene, cut short in case a row's scene would run.
const RUN: &[&str] = &["run", "{scene}", "--out", "{out}", "--duration", "0.05"];

const HOVER: Option<&str> = Some("scenes/hover.toml");
const PICK: Option<&str> = Some("scenes/pick_and_place_calm.toml");
const PAPER: Option<&str> = Some("scenes/paper.toml");
const ONBOARD: Option<&str> = Some("scenes/onboard.toml");
const CIRCLE: Option<&str> = Some("scenes/circle.toml");
const PUSH: Option<&str> = Some("scenes/push.toml");

/// A scene row: `scene` edited by `edits`, run, refused with exit 2 saying `says`.
const fn bad(
    name: &'static str,
    scene: Option<&'static str>,
    edits: &'static [(&'static str, Option<&'static str>)],
    says: &'static str,
) -> Case {
    Case {
        name,
        scene,
        edits,
        args: RUN,
        robot: &[],
        exit: 2,
        says,
        setup: None,
    }
}

/// A row of arguments only: refused with exit 2 saying `says`.
const fn arg(name: &'static str, args: &'static [&'static str], says: &'static str) -> Case {
    Case {
        args,
        ..bad(name, None, &[], says)
    }
}

/// Saves 0.2 s of the hover scene into `{out}/run`.
fn saved_run(out: &Path) -> Result<PathBuf, String> {
    let dir = out.join("run");
    let o = Command::new(env!("CARGO_BIN_EXE_uam"))
        .args(["run", "scenes/hover.toml", "--duration", "0.2", "--out"])
        .arg(&dir)
        .current_dir(root())
        .output()
        .map_err(|e| e.to_string())?;
    if !o.status.success() {
        return Err(format!(
            "saving a run failed: {}",
            String::from_utf8_lossy(&o.stderr)
        ));
    }
    Ok(dir)
}

/// `{out}/run` with `from` replaced by `to` in its file `name`.
fn tampered(out: &Path, name: &str, from: &str, to: &str) -> Result<(), String> {
    let path = saved_run(out)?.join(name);
    let text = std::fs::read_to_string(&path).map_err(|e| e.to_string())?;
    if !text.contains(from) {
        return Err(format!("`{from}` is not in {}", path.display()));
    }
    std::fs::write(&path, text.replacen(from, to, 1)).map_err(|e| e.to_string())
}

/// Replays `{out}/run` as a video.
const REPLAY: &[&str] = &[
    "render",
    "scenes/hover.toml",
    "--from-run",
    "{out}/run",
    "--out",
    "{out}/v.mp4",
];

/// The finger's visual, with a mesh visual after it whose file does not exist.
const MISSING_MESH: (&str, &str) = (
    "<material name=\"finger_green\"/>\n    </visual>",
    "<material name=\"finger_green\"/>\n    </visual>\n    <visual><geometry><mesh filename=\"meshes/finger.stl\"/></geometry></visual>",
);

const CASES: &[Case] = &[
    // The shipped scenes pass: every row below fails because of its own edit.
    Case {
        exit: 0,
        says: "",
        ..bad("hover_runs", HOVER, &[], "")
    },
    Case {
        exit: 0,
        says: "",
        ..bad("pick_and_place_runs", PICK, &[], "")
    },
    Case {
        exit: 0,
        says: "",
        ..bad("paper_runs", PAPER, &[], "")
    },
    Case {
        exit: 0,
        says: "",
        ..bad("onboard_runs", ONBOARD, &[], "")
    },
    // sensing = "onboard": [sensors], [estimator]
    bad(
        "sensing_unknown",
        HOVER,
        &[("sensing", Some("\"vision\""))],
        "unknown variant `vision`",
    ),
    bad(
        "onboard_without_pose_source",
        ONBOARD,
        &[("sensors.mocap", None)],
        "sensing: \"onboard\" needs a pose source",
    ),
    bad(
        "onboard_with_paper_noise",
        ONBOARD,
        &[("noise.std", Some("5e-3")), ("noise.mean", Some("1e-3"))],
        "noise: is the paper's sensor model",
    ),
    bad(
        "sensors_with_paper_sensing",
        PAPER,
        &[("sensors.mocap.rate", Some("120.0"))],
        "sensors: is read only with sensing = \"onboard\"",
    ),
    bad(
        "mocap_rate_negative",
        ONBOARD,
        &[("sensors.mocap.rate", Some("-120.0"))],
        "sensors.mocap.rate: -120 Hz must be finite and > 0",
    ),
    bad(
        "mocap_rate_above_control_rate",
        ONBOARD,
        &[("sensors.mocap.rate", Some("2000.0"))],
        "sensors.mocap.rate: 2000 Hz is faster than the control rate",
    ),
    bad(
        "mocap_latency_longer_than_the_run",
        ONBOARD,
        &[("sensors.mocap.latency", Some("100.0"))],
        "sensors.mocap.latency: 100 s is not shorter than the run",
    ),
    bad(
        "mocap_latency_longer_than_duration_option",
        ONBOARD,
        &[("sensors.mocap.latency", Some("0.06"))],
        "sensors.mocap.latency: 0.06 s is not shorter than the run (0.05 s)",
    ),
    bad(
        "mocap_latency_negative",
        ONBOARD,
        &[("sensors.mocap.latency", Some("-0.01"))],
        "sensors.mocap.latency",
    ),
    bad(
        "mocap_position_noise_nan",
        ONBOARD,
        &[("sensors.mocap.position_std", Some("nan"))],
        "sensors.mocap.position_std",
    ),
    bad(
        "mocap_dropout_one",
        ONBOARD,
        &[("sensors.mocap.dropout", Some("1.0"))],
        "sensors.mocap.dropout",
    ),
    // (Mocap and GNSS together are no longer refused (task sensorset): any mix of pose
    // sources runs; `uam-run/tests/onboard_scene.rs` runs one.)
    bad(
        "gnss_rate_zero",
        ONBOARD,
        &[("sensors.mocap", None), ("sensors.gnss.rate", Some("0.0"))],
        "sensors.gnss.rate",
    ),
    bad(
        "imu_noise_density_nan",
        ONBOARD,
        &[("sensors.imu.gyro_noise_density", Some("nan"))],
        "sensors.imu.gyro_noise_density: NaN must be finite and >= 0",
    ),
    bad(
        "imu_random_walk_negative",
        ONBOARD,
        &[("sensors.imu.accel_random_walk", Some("-1.0"))],
        "sensors.imu.accel_random_walk",
    ),
    bad(
        "imu_range_zero",
        ONBOARD,
        &[("sensors.imu.gyro_range", Some("0.0"))],
        "sensors.imu.gyro_range",
    ),
    bad(
        "imu_unknown_key",
        ONBOARD,
        &[("sensors.imu.gyro_noise", Some("1e-3"))],
        "gyro_noise",
    ),
    bad(
        "encoder_resolution_negative",
        ONBOARD,
        &[("sensors.encoders.resolution", Some("-0.001"))],
        "sensors.encoders.resolution",
    ),
    bad(
        "estimator_horizon_too_long",
        ONBOARD,
        &[("estimator.horizon", Some("20.0"))],
        "estimator.horizon",
    ),
    bad(
        "estimator_pre_roll_negative",
        ONBOARD,
        &[("estimator.pre_roll", Some("-1.0"))],
        "estimator.pre_roll: -1 s must be in [0, 50]",
    ),
    bad(
        "estimator_pre_roll_too_long",
        ONBOARD,
        &[("estimator.pre_roll", Some("90.0"))],
        "estimator.pre_roll: 90 s must be in [0, 50]",
    ),
    bad(
        "estimator_px4_parameter_unknown",
        ONBOARD,
        &[
            ("estimator.type", Some("\"px4-ekf2\"")),
            ("estimator.px4.EKF2_MAG_NOSE", Some("0.01")),
        ],
        "unknown field `EKF2_MAG_NOSE`",
    ),
    bad(
        "estimator_px4_parameter_negative",
        ONBOARD,
        &[
            ("estimator.type", Some("\"px4-ekf2\"")),
            ("estimator.px4.EKF2_GPS_P_GATE", Some("-1.0")),
        ],
        "estimator.px4.EKF2_GPS_P_GATE: -1 must be finite and in (0, 1000]",
    ),
    bad(
        "estimator_px4_parameters_for_the_eskf",
        ONBOARD,
        &[("estimator.px4.EKF2_MAG_NOISE", Some("0.01"))],
        "estimator.px4: is read only with type = \"px4-ekf2\"",
    ),
    bad(
        "estimator_noise_nan",
        ONBOARD,
        &[("estimator.imu.gyro_noise_density", Some("nan"))],
        "estimator.imu.gyro_noise_density",
    ),
    bad(
        "estimator_with_paper_sensing",
        PAPER,
        &[("estimator.horizon", Some("0.25"))],
        "estimator: is read only with sensing = \"onboard\"",
    ),
    // the contact task ([force], [force_sensor], [controller.force])
    bad(
        "force_set_point_zero",
        PUSH,
        &[("force.set_point", Some("0.0"))],
        "force.set_point: 0 N must be in (0, 100]",
    ),
    bad(
        "force_normal_zero",
        PUSH,
        &[("force.normal", Some("[0.0, 0.0, 0.0]"))],
        "force.normal",
    ),
    bad(
        "force_start_after_duration",
        PUSH,
        &[("force.start", Some("20.0"))],
        "force.start: 20 s must be in [0, duration = 15 s)",
    ),
    bad(
        "force_hold_after_duration",
        PUSH,
        &[("duration", Some("11.0"))],
        "force.hold: [7.5, 12] s must end by the run's duration (11 s)",
    ),
    bad(
        "force_end_before_start",
        PUSH,
        &[("force.end", Some("2.0"))],
        "force.end: 2 s must be after start (3 s)",
    ),
    bad(
        "force_hold_outside",
        PUSH,
        &[("force.hold", Some("[1.0, 12.0]"))],
        "force.hold: [1, 12] s must be an interval inside [start, end] = [3, 12] s",
    ),
    bad(
        "force_on_the_analytic_engine",
        PUSH,
        &[("engine", Some("\"analytic\""))],
        "force: a contact task needs engine = \"rapier\": the analytic engine has no contacts",
    ),
    bad(
        "force_sensor_without_task",
        HOVER,
        &[("force_sensor.noise_std", Some("0.1"))],
        "force_sensor: a wrist force sensor needs a contact task ([force])",
    ),
    bad(
        "force_sensor_noise_negative",
        PUSH,
        &[("force_sensor.noise_std", Some("-0.1"))],
        "force_sensor.noise_std: -0.1 must be finite and >= 0",
    ),
    bad(
        "force_sensor_rate_too_fast",
        PUSH,
        &[("force_sensor.rate", Some("2000.0"))],
        "force_sensor.rate",
    ),
    bad(
        "force_sensor_latency_too_long",
        PUSH,
        &[("force_sensor.latency", Some("20.0"))],
        "force_sensor.latency",
    ),
    bad(
        "force_admittance_damping_zero",
        PUSH,
        &[("controller.force.damping", Some("0.0"))],
        "controller.force.damping: 0 must be finite and > 0",
    ),
    bad(
        "force_admittance_approach_speed_zero",
        PUSH,
        &[("controller.force.approach_speed", Some("0.0"))],
        "controller.force.approach_speed: 0 must be finite and > 0",
    ),
    bad(
        "force_admittance_contact_force_nan",
        PUSH,
        &[("controller.force.contact_force", Some("nan"))],
        "controller.force.contact_force: NaN must be finite and > 0",
    ),
    bad(
        "force_sensor_frame_unknown",
        PUSH,
        &[("force_sensor.frame", Some("\"wrist\""))],
        "field `frame`: unknown variant `wrist`, expected `world` or `tool`",
    ),
    bad(
        "force_sensor_torque_noise_negative",
        PUSH,
        &[("force_sensor.torque_noise_std", Some("-0.001"))],
        "force_sensor.torque_noise_std: -0.001 must be finite and >= 0",
    ),
    bad(
        "force_sensor_bias_above_its_bound",
        PUSH,
        &[("force_sensor.bias_std", Some("11.0"))],
        "force_sensor.bias_std: 11 must be finite and >= 0, at most 10 N",
    ),
    bad(
        "force_sensor_bias_walk_inf",
        PUSH,
        &[("force_sensor.torque_bias_walk", Some("inf"))],
        "force_sensor.torque_bias_walk: inf must be finite and >= 0",
    ),
    // the task-space law's options ([controller.task])
    bad(
        "task_option_not_a_bool",
        CIRCLE,
        &[("controller.task.body_cancels_arm", Some("1"))],
        "body_cancels_arm",
    ),
    bad(
        "task_option_unknown_key",
        CIRCLE,
        &[("controller.task.body_cancel_arm", Some("false"))],
        "unknown field `body_cancel_arm`",
    ),
    bad(
        "force_unknown_key",
        PUSH,
        &[("force.stiffness", Some("100.0"))],
        "stiffness",
    ),
    // actuators, command_delay (actuator dynamics)
    bad(
        "actuators_unknown",
        HOVER,
        &[("actuators", Some("\"fast\""))],
        "unknown variant `fast`, expected `ideal` or `dynamic`",
    ),
    bad(
        "command_delay_negative",
        HOVER,
        &[
            ("actuators", Some("\"dynamic\"")),
            ("command_delay", Some("-1")),
        ],
        "command_delay: -1 must be a whole number of control periods in 0..=1000",
    ),
    bad(
        "command_delay_too_long",
        HOVER,
        &[
            ("actuators", Some("\"dynamic\"")),
            ("command_delay", Some("1001")),
        ],
        "command_delay: 1001 must be a whole number of control periods in 0..=1000",
    ),
    bad(
        "command_delay_fractional",
        HOVER,
        &[
            ("actuators", Some("\"dynamic\"")),
            ("command_delay", Some("1.5")),
        ],
        "command_delay",
    ),
    bad(
        "command_delay_without_dynamic_actuators",
        HOVER,
        &[("command_delay", Some("2"))],
        "command_delay: 2 periods needs actuators = \"dynamic\"",
    ),
    bad(
        "motor_time_constant_negative",
        HOVER,
        &[
            ("actuators", Some("\"dynamic\"")),
            ("motor_time_constant", Some("-0.03")),
        ],
        "motor_time_constant: -0.03 s must be finite and in 0..=1 s",
    ),
    bad(
        "motor_time_constant_nan",
        HOVER,
        &[
            ("actuators", Some("\"dynamic\"")),
            ("motor_time_constant", Some("nan")),
        ],
        "motor_time_constant: NaN s must be finite",
    ),
    bad(
        "motor_time_constant_without_dynamic_actuators",
        HOVER,
        &[("motor_time_constant", Some("0.03"))],
        "motor_time_constant: 0.03 s needs actuators = \"dynamic\"",
    ),
    Case {
        args: &[
            "run",
            "{scene}",
            "--out",
            "{out}/run",
            "--duration",
            "0.05",
            "--robot",
            "{out}/robot.urdf",
        ],
        setup: Some(|out| robot_without(out, "[servos]")),
        ..bad(
            "actuators_dynamic_robot_without_servos",
            HOVER,
            &[("actuators", Some("\"dynamic\""))],
            "actuators: \"dynamic\" needs the robot data file's [servos] table",
        )
    },
    Case {
        args: &[
            "run",
            "{scene}",
            "--out",
            "{out}/run",
            "--duration",
            "0.05",
            "--robot",
            "{out}/robot.urdf",
        ],
        setup: Some(|out| robot_without(out, "[rotors.dynamics]")),
        ..bad(
            "actuators_dynamic_robot_without_rotor_dynamics",
            HOVER,
            &[("actuators", Some("\"dynamic\""))],
            "actuators: \"dynamic\" needs the robot data file's [rotors.dynamics] table",
        )
    },
    // [limits]
    bad(
        "max_tilt_zero",
        HOVER,
        &[("limits.max_tilt", Some("0.0"))],
        "limits.max_tilt",
    ),
    bad(
        "max_tilt_half_pi",
        HOVER,
        &[("limits.max_tilt", Some("1.5708"))],
        "limits.max_tilt",
    ),
    bad(
        "max_tilt_nan",
        HOVER,
        &[("limits.max_tilt", Some("nan"))],
        "limits.max_tilt",
    ),
    bad(
        "min_altitude_negative",
        HOVER,
        &[("limits.min_altitude", Some("-0.1"))],
        "limits.min_altitude",
    ),
    bad(
        "min_altitude_inf",
        HOVER,
        &[("limits.min_altitude", Some("inf"))],
        "limits.min_altitude",
    ),
    bad(
        "min_altitude_above_initial_q",
        HOVER,
        &[("limits.min_altitude", Some("1.2"))],
        "limits.min_altitude: 1.2 m must be below the starting body altitude",
    ),
    bad(
        "min_altitude_above_ik_start",
        PICK,
        &[("limits.min_altitude", Some("3.0"))],
        "limits.min_altitude: 3 m must be below the starting body altitude",
    ),
    bad(
        "max_position_error_zero",
        HOVER,
        &[("limits.max_position_error", Some("0.0"))],
        "limits.max_position_error",
    ),
    bad(
        "max_position_error_inf",
        HOVER,
        &[("limits.max_position_error", Some("inf"))],
        "limits.max_position_error",
    ),
    // [initial]
    bad(
        "initial_theta1_beyond_limit",
        HOVER,
        &[("initial.q[6]", Some("3.5"))],
        "initial.q[6]: joint_1",
    ),
    bad(
        "initial_theta2_beyond_limit",
        HOVER,
        &[("initial.q[7]", Some("-2.5"))],
        "initial.q[7]: joint_2",
    ),
    bad(
        "initial_below_ground",
        HOVER,
        &[("initial.q[2]", Some("-0.3"))],
        "initial.q[2]",
    ),
    bad(
        "initial_tilted_beyond_max_tilt",
        HOVER,
        &[("initial.q[5]", Some("1.3"))],
        "initial.q[5]",
    ),
    bad(
        "initial_nan",
        HOVER,
        &[("initial.q[0]", Some("nan"))],
        "initial.q[0]",
    ),
    bad(
        "initial_inf",
        HOVER,
        &[("initial.q[1]", Some("-inf"))],
        "initial.q[1]",
    ),
    bad(
        "initial_q_too_short",
        HOVER,
        &[("initial.q", Some("[0.0, 0.0, 1.0]"))],
        "q",
    ),
    // [payload]
    bad(
        "payload_too_big_for_the_gripper",
        PICK,
        &[("payload.size", Some("0.2"))],
        "payload.size: a 0.2 m cube does not fit",
    ),
    bad(
        "payload_slips_through_the_gripper",
        PICK,
        &[("payload.size", Some("0.01"))],
        "payload.size",
    ),
    bad(
        "payload_size_inf",
        PICK,
        &[("payload.size", Some("inf"))],
        "payload.size",
    ),
    bad(
        "payload_mass_zero",
        PICK,
        &[("payload.mass", Some("0.0"))],
        "payload.mass",
    ),
    bad(
        "payload_mass_nan",
        PICK,
        &[("payload.mass", Some("nan"))],
        "payload.mass",
    ),
    bad(
        "payload_too_heavy_to_lift",
        PICK,
        &[("payload.mass", Some("1.0"))],
        "more than 80 %",
    ),
    bad(
        "payload_yaw_inf",
        PICK,
        &[("payload.yaw", Some("inf"))],
        "payload.yaw",
    ),
    bad(
        "payload_on_missing_stand",
        PICK,
        &[("payload.stand", Some("5"))],
        "payload.stand",
    ),
    // Times
    bad(
        "waypoint_time_negative",
        HOVER,
        &[("waypoints[0].time", Some("-1.0"))],
        "waypoints[0].time",
    ),
    bad(
        "waypoint_time_nan",
        HOVER,
        &[("waypoints[0].time", Some("nan"))],
        "waypoints[0].time",
    ),
    bad(
        "waypoint_times_not_increasing",
        PICK,
        &[("waypoints[2].time", Some("4.0"))],
        "waypoints[2].time",
    ),
    bad(
        "waypoint_below_ground",
        PICK,
        &[("waypoints[1].position", Some("[0.0, 0.0, -0.05]"))],
        "waypoints[1].position",
    ),
    bad(
        "waypoint_position_inf",
        PICK,
        &[("waypoints[1].position", Some("[inf, 0.0, 0.5]"))],
        "waypoints[1].position",
    ),
    bad(
        "first_waypoint_unreachable",
        PICK,
        &[(
            "waypoints[0].euler_zyx",
            Some("[0.6261763646268836, -0.73979851437992, 0.7502508580585278]"),
        )],
        "waypoints[0]: waypoint 0 (t = 0 s) is unreachable",
    ),
    bad(
        "path_starts_off_the_last_waypoint",
        CIRCLE,
        &[("path.segment[0].center", Some("[-0.3, 0.1, 0.8]"))],
        "path.segment[0]: path segment 0, 0.000 s into the path: the path must start at the last waypoint's pose",
    ),
    bad(
        "path_starts_moving",
        CIRCLE,
        &[("path.segment[0].ramp", Some("0.0"))],
        "path.segment[0]: path segment 0, 0.000 s into the path: the path must start at rest",
    ),
    // The path is checked only as far as the run flies it (it starts at 9 s): this row runs
    // the scene's whole duration, refused before its first period.
    Case {
        args: &["run", "{scene}", "--out", "{out}"],
        ..bad(
            "path_goes_below_the_ground",
            CIRCLE,
            &[
                ("path.segment[0].center", Some("[-0.9, 0.0, 0.8]")),
                ("path.segment[0].radius", Some("0.9")),
                ("path.segment[0].normal", Some("[0.0, 1.0, 0.0]")),
            ],
            "goes below the ground",
        )
    },
    bad(
        "gripper_event_after_duration",
        PICK,
        &[("gripper_events[1].time", Some("25.0"))],
        "gripper_events[1].time",
    ),
    bad(
        "gripper_event_negative",
        PICK,
        &[("gripper_events[0].time", Some("-0.5"))],
        "gripper_events[0].time",
    ),
    bad(
        "gripper_event_inf",
        PICK,
        &[("gripper_events[0].time", Some("inf"))],
        "gripper_events[0].time",
    ),
    bad(
        "actuator_loss_after_duration",
        PAPER,
        &[("actuator_loss[0].time", Some("71.0"))],
        "actuator_loss[0].time",
    ),
    bad(
        "actuator_loss_time_nan",
        PAPER,
        &[("actuator_loss[0].time", Some("nan"))],
        "actuator_loss[0].time",
    ),
    bad(
        "actuator_loss_scale_zero",
        PAPER,
        &[("actuator_loss[0].scale", Some("0.0"))],
        "actuator_loss[0].scale",
    ),
    bad(
        "control_rate_inf",
        HOVER,
        &[("control_rate", Some("inf"))],
        "control_rate",
    ),
    bad(
        "duration_inf_in_the_file",
        HOVER,
        &[("duration", Some("inf"))],
        "duration",
    ),
    // [wind]
    bad(
        "wind_mean_speed_negative",
        HOVER,
        &[("wind.mean_speed", Some("-2.0"))],
        "wind.mean_speed",
    ),
    bad(
        "wind_mean_speed_inf",
        HOVER,
        &[("wind.mean_speed", Some("inf"))],
        "wind.mean_speed",
    ),
    bad(
        "wind_gust_std_negative",
        HOVER,
        &[("wind.gust_std", Some("-0.5"))],
        "wind.gust_std",
    ),
    bad(
        "wind_gust_time_constant_zero",
        HOVER,
        &[("wind.gust_time_constant", Some("0.0"))],
        "wind.gust_time_constant",
    ),
    bad(
        "wind_gust_time_constant_inf",
        HOVER,
        &[("wind.gust_time_constant", Some("inf"))],
        "wind.gust_time_constant",
    ),
    bad(
        "wind_reference_altitude_zero",
        HOVER,
        &[("wind.reference_altitude", Some("0.0"))],
        "wind.reference_altitude",
    ),
    bad(
        "wind_direction_nan",
        HOVER,
        &[("wind.direction", Some("[[0.0, nan]]"))],
        "wind.direction",
    ),
    // [gripper]
    bad(
        "gripper_open_negative",
        PICK,
        &[("gripper.open", Some("-0.005"))],
        "gripper.open",
    ),
    bad(
        "gripper_open_beyond_finger_limit",
        PICK,
        &[("gripper.open", Some("0.03"))],
        "gripper.open",
    ),
    bad(
        "gripper_open_nan",
        PICK,
        &[("gripper.open", Some("nan"))],
        "gripper.open",
    ),
    bad(
        "grip_force_beyond_servo",
        PICK,
        &[("gripper.grip_force", Some("12.0"))],
        "gripper.grip_force",
    ),
    // [noise], [physics], [controller], [[stands]], [outputs]: inf refused where NaN is
    bad(
        "noise_std_negative",
        HOVER,
        &[("noise.std", Some("-5e-3"))],
        "noise.std",
    ),
    bad(
        "noise_std_inf",
        HOVER,
        &[("noise.std", Some("inf"))],
        "noise.std",
    ),
    bad(
        "noise_mean_nan",
        HOVER,
        &[("noise.mean", Some("nan"))],
        "noise.mean",
    ),
    bad(
        "physics_dt_inf",
        PICK,
        &[("physics.dt", Some("inf"))],
        "physics.dt",
    ),
    bad(
        "physics_friction_inf",
        PICK,
        &[("physics.friction", Some("inf"))],
        "physics.friction",
    ),
    bad(
        "observer_bandwidth_inf",
        HOVER,
        &[(
            "controller.observer.bandwidth",
            Some("[20.0, 20.0, inf, 20.0, 20.0, 20.0, 20.0, 20.0]"),
        )],
        "controller.observer.bandwidth[2] (z)",
    ),
    bad(
        "stand_top_inf",
        PICK,
        &[("stands[1].top", Some("[1.0, 0.6, inf]"))],
        "stands[1].top",
    ),
    bad(
        "log_rate_inf",
        HOVER,
        &[("outputs.log_rate", Some("inf"))],
        "outputs.log_rate",
    ),
    bad(
        "transform_rate_zero",
        HOVER,
        &[("outputs.transform_rate", Some("0.0"))],
        "outputs.transform_rate",
    ),
    bad(
        "outputs_disturbance_not_a_bool",
        HOVER,
        &[("outputs.disturbance", Some("1"))],
        "field `disturbance`: invalid type: integer `1`, expected a boolean",
    ),
    bad(
        "observer_q_filter_unknown",
        HOVER,
        &[("controller.observer.q_filter", Some("\"third-order\""))],
        "unknown variant `third-order`, expected `first-order` or `ramp`",
    ),
    bad(
        "randomize_unknown_key",
        HOVER,
        &[("randomize.payload.mas", Some("[0.1, 0.2]"))],
        "randomize.payload.mas: unknown key: expected one of `payload.mass`",
    ),
    bad(
        "randomize_low_above_high",
        HOVER,
        &[("randomize.start.yaw", Some("[0.2, 0.1]"))],
        "randomize.start.yaw: (0.2, 0.1): low must be <= high (rad added to the start pose's yaw)",
    ),
    bad(
        "randomize_not_a_range",
        HOVER,
        &[("randomize.noise.std", Some("0.1"))],
        "randomize.noise.std: expected a range [low, high] of two numbers",
    ),
    bad(
        "randomize_three_numbers",
        HOVER,
        &[("randomize.robot.mass_scale", Some("[0.9, 1.0, 1.1]"))],
        "randomize.robot.mass_scale: 3 numbers, expected a range (low, high) of two",
    ),
    bad(
        "randomize_scale_not_positive",
        HOVER,
        &[("randomize.rotors.thrust_scale", Some("[0.0, 1.1]"))],
        "randomize.rotors.thrust_scale: (0, 1.1) is out of range",
    ),
    bad(
        "randomize_payload_without_payload",
        HOVER,
        &[("randomize.payload.mass", Some("[0.1, 0.2]"))],
        "randomize.payload.mass: the scene has no payload",
    ),
    // The file itself: unknown key, wrong type, missing key, missing file
    bad("unknown_key", HOVER, &[("sede", Some("8"))], "sede"),
    bad(
        "unknown_key_in_a_table",
        HOVER,
        &[("limits.max_tlit", Some("1.0"))],
        "max_tlit",
    ),
    bad(
        "wrong_type",
        HOVER,
        &[("duration", Some("\"long\""))],
        "duration",
    ),
    bad(
        "wrong_type_in_an_item",
        PICK,
        &[("waypoints[1].time", Some("\"soon\""))],
        "time",
    ),
    Case {
        name: "missing_required_key",
        ..bad("", HOVER, &[("seed", None)], "seed")
    },
    Case {
        args: &["run", "scenes/does_not_exist.toml", "--out", "{out}"],
        ..bad("missing_scene_file", None, &[], "does_not_exist.toml")
    },
    // The robot
    Case {
        args: &[
            "run",
            "scenes/hover.toml",
            "--out",
            "{out}",
            "--duration",
            "0.05",
            "--robot",
            "{robot}",
        ],
        robot: &[MISSING_MESH],
        ..bad(
            "missing_mesh",
            None,
            &[],
            "visual mesh `meshes/finger.stl` does not exist",
        )
    },
    Case {
        args: &[
            "run",
            "scenes/hover.toml",
            "--out",
            "{out}",
            "--robot",
            "robot/missing.urdf",
        ],
        ..bad("missing_robot_file", None, &[], "robot/missing.urdf")
    },
    // ---- CLI arguments: rows for the argument classes go here. ----
    arg("run_without_arguments", &["run"], "required arguments"),
    arg("fk_without_q", &["fk"], "--q"),
    arg(
        "render_without_out",
        &["render", "scenes/hover.toml"],
        "--out",
    ),
    arg(
        "duration_negative_after_a_space",
        &[
            "run",
            "scenes/hover.toml",
            "--out",
            "{out}",
            "--duration",
            "-1",
        ],
        "must be positive",
    ),
    arg(
        "duration_1e308",
        &[
            "run",
            "scenes/hover.toml",
            "--out",
            "{out}",
            "--duration",
            "1e308",
        ],
        "physics steps",
    ),
    arg(
        "duration_1e7",
        &[
            "run",
            "scenes/hover.toml",
            "--out",
            "{out}",
            "--duration",
            "1e7",
        ],
        "physics steps",
    ),
    arg(
        "duration_below_one_control_period",
        &[
            "run",
            "scenes/hover.toml",
            "--out",
            "{out}",
            "--duration",
            "1e-9",
        ],
        "shorter than one control period",
    ),
    arg(
        "duration_not_a_number",
        &[
            "run",
            "scenes/hover.toml",
            "--out",
            "{out}",
            "--duration",
            "long",
        ],
        "--duration",
    ),
    Case {
        args: &["run", "{scene}", "--out", "{out}"],
        ..bad(
            "scene_duration_1e9",
            HOVER,
            &[("duration", Some("1e9"))],
            "physics steps",
        )
    },
    bad(
        "physics_dt_1e-8",
        HOVER,
        &[("physics.dt", Some("1e-8"))],
        "physics.dt",
    ),
    Case {
        args: &["run", "{scene}", "--out", "{out}"],
        ..bad(
            "control_rate_1e12",
            HOVER,
            &[
                ("engine", Some("\"analytic\"")),
                ("control_rate", Some("1e12")),
            ],
            "physics steps",
        )
    },
    arg(
        "seed_negative",
        &["run", "scenes/hover.toml", "--out", "{out}", "--seed", "-1"],
        "--seed",
    ),
    arg(
        "controller_unknown",
        &[
            "run",
            "scenes/hover.toml",
            "--out",
            "{out}",
            "--controller",
            "fuzzy-pid",
        ],
        "fuzzy-pid",
    ),
    arg(
        "model_coriolis_overflows",
        &[
            "model",
            "--q",
            "0,0,0,0,0,0,0,0",
            "--qd",
            "0,0,0,1e200,0,0,0,0",
        ],
        "not finite",
    ),
    Case {
        exit: 1,
        ..arg(
            "ik_no_solution_within_limits",
            &[
                "ik",
                "--pose",
                "0,0,0.8219226759330487,0.6261763646268836,-0.73979851437992,0.7502508580585278",
                "--require-within-limits",
            ],
            "no IK solution lies within the joint limits",
        )
    },
    arg(
        "render_fps_negative",
        &[
            "render",
            "scenes/hover.toml",
            "--out",
            "{out}/v.mp4",
            "--fps",
            "-5",
        ],
        "fps",
    ),
    arg(
        "render_msaa_3",
        &[
            "render",
            "scenes/hover.toml",
            "--out",
            "{out}/v.mp4",
            "--msaa",
            "3",
        ],
        "msaa",
    ),
    arg(
        "render_odd_width",
        &[
            "render",
            "scenes/hover.toml",
            "--out",
            "{out}/v.mp4",
            "--size",
            "1281x720",
        ],
        "width",
    ),
    arg(
        "render_camera_unknown",
        &[
            "render",
            "scenes/hover.toml",
            "--out",
            "{out}/v.mp4",
            "--camera",
            "drone",
        ],
        "drone",
    ),
    arg(
        "render_video_too_long",
        &[
            "render",
            "scenes/hover.toml",
            "--out",
            "{out}/v.mp4",
            "--duration",
            "1e5",
        ],
        "frames",
    ),
    Case {
        exit: 0,
        ..arg(
            "rerun_recording_inside_out",
            &[
                "run",
                "scenes/hover.toml",
                "--out",
                "{out}",
                "--duration",
                "0.2",
                "--rerun",
                "{out}/rec/run.rrd",
            ],
            "",
        )
    },
    Case {
        setup: Some(|out| {
            std::fs::create_dir_all(out.join("summary.json")).map_err(|e| e.to_string())
        }),
        ..arg(
            "summary_json_is_a_folder",
            &[
                "run",
                "scenes/hover.toml",
                "--out",
                "{out}",
                "--duration",
                "0.05",
            ],
            "summary.json is a folder",
        )
    },
    Case {
        setup: Some(|out| saved_run(out).map(|_| ())),
        ..arg(
            "replay_of_another_scene",
            &[
                "render",
                "scenes/pick_and_place_calm.toml",
                "--from-run",
                "{out}/run",
                "--out",
                "{out}/v.mp4",
            ],
            "not of scenes/pick_and_place_calm.toml",
        )
    },
    Case {
        setup: Some(|out| {
            tampered(
                out,
                "summary.json",
                "\"complete\": true",
                "\"complete\": false",
            )
        }),
        ..arg("replay_of_an_incomplete_run", REPLAY, "--allow-incomplete")
    },
    Case {
        setup: Some(|out| tampered(out, "timeseries.csv", "\n0.01,", "\nNaN,")),
        ..arg("replay_with_a_non_finite_cell", REPLAY, "is not finite")
    },
    Case {
        setup: Some(|out| tampered(out, "timeseries.csv", "\n0.01,", "\n0.01\n")),
        ..arg("replay_of_a_truncated_csv", REPLAY, "columns, expected")
    },
    Case {
        setup: Some(|out| {
            let dir = saved_run(out)?;
            std::fs::remove_file(dir.join("summary.json")).map_err(|e| e.to_string())
        }),
        ..arg("replay_without_a_summary", REPLAY, "summary.json")
    },
    // Plans over their size limits (`plan_limits.rs` tries every size class).
    arg(
        "sweep_of_a_hundred_million_seeds",
        &[
            "sweep",
            "scenes/hover.toml",
            "--seeds",
            "0..100000000",
            "--out",
            "{out}",
        ],
        "the plan's runs would be 200000000, more than the limit of 1000000",
    ),
    arg(
        "vary_grid_of_a_hundred_thousand_values",
        &[
            "sweep",
            "scenes/hover.toml",
            "--vary",
            "noise.std=0:1:100000",
            "--out",
            "{out}",
        ],
        "--vary noise.std=0:1:100000: the key's values would be 100000",
    ),
    arg(
        "tune_swarm_of_two_to_the_63",
        &[
            "tune",
            "scenes/hover.toml",
            "--controller",
            "dob-pd",
            "--particles",
            "9223372036854775808",
            "--out",
            "{out}",
        ],
        "--particles: the swarm would be 9223372036854775808",
    ),
    // The options of a tuning that converges (`tune_convergence.rs` runs the good ones).
    arg(
        "tune_without_restarts",
        &[
            "tune",
            "scenes/hover.toml",
            "--controller",
            "dob-pd",
            "--restarts",
            "0",
            "--out",
            "{out}",
        ],
        "--restarts 0: must be 1 to 1000",
    ),
    arg(
        "tune_with_no_patience",
        &[
            "tune",
            "scenes/hover.toml",
            "--controller",
            "dob-pd",
            "--patience",
            "0",
            "--out",
            "{out}",
        ],
        "--patience 0: must be 1 to 10000 generations",
    ),
    arg(
        "tune_tolerance_of_one",
        &[
            "tune",
            "scenes/hover.toml",
            "--controller",
            "dob-pd",
            "--tol",
            "1",
            "--out",
            "{out}",
        ],
        "a relative improvement in [0, 1)",
    ),
    arg(
        "tune_agreement_that_is_not_a_percentage",
        &[
            "tune",
            "scenes/hover.toml",
            "--controller",
            "dob-pd",
            "--agree",
            "two",
            "--out",
            "{out}",
        ],
        "is not a percentage",
    ),
    arg(
        "tune_agreement_of_zero",
        &[
            "tune",
            "scenes/hover.toml",
            "--controller",
            "dob-pd",
            "--agree",
            "0%",
            "--out",
            "{out}",
        ],
        "must be positive",
    ),
    arg(
        "tune_hard_limit_inside_the_initial_bound",
        &[
            "tune",
            "scenes/hover.toml",
            "--controller",
            "dob-pd",
            "--max-factor",
            "2",
            "--out",
            "{out}",
        ],
        "must be at least the initial bound 4",
    ),
    arg(
        "tune_vary_of_an_unknown_key",
        &[
            "tune",
            "scenes/paper.toml",
            "--controller",
            "dob-pd",
            "--vary",
            "payload.mas=0.2",
            "--out",
            "{out}",
        ],
        "unknown field `mas`",
    ),
    arg(
        "tune_vary_value_the_scene_refuses",
        &[
            "tune",
            "scenes/paper.toml",
            "--controller",
            "dob-pd",
            "--vary",
            "payload.mass=0.1,-1",
            "--out",
            "{out}",
        ],
        "--vary payload.mass=-1",
    ),
    arg(
        "tune_vary_of_the_seed",
        &[
            "tune",
            "scenes/paper.toml",
            "--controller",
            "dob-pd",
            "--vary",
            "seed=1,2",
            "--out",
            "{out}",
        ],
        "`seed` is set with --seeds",
    ),
    arg(
        "tune_restarts_beyond_the_run_limit",
        &[
            "tune",
            "scenes/hover.toml",
            "--controller",
            "dob-pd",
            "--restarts",
            "1000",
            "--budget",
            "100000",
            "--out",
            "{out}",
        ],
        "--budget x --restarts x --seeds x --vary",
    ),
    arg(
        "study_bootstrap_of_a_trillion",
        &[
            "study",
            "scenes/hover.toml",
            "--seeds",
            "2",
            "--resamples",
            "1000000000000",
            "--out",
            "{out}",
        ],
        "--resamples: the bootstrap resamples per interval would be 1000000000000",
    ),
    // Outputs that collide with each other or with an input.
    arg(
        "rerun_onto_the_runs_own_csv",
        &[
            "run",
            "scenes/hover.toml",
            "--out",
            "{out}",
            "--rerun",
            "{out}/timeseries.csv",
        ],
        "is the same file as the run's timeseries.csv",
    ),
    arg(
        "render_onto_the_scene",
        &["render", "scenes/hover.toml", "--out", "scenes/hover.toml"],
        "--out scenes/hover.toml would overwrite the scene",
    ),
    arg(
        "fuzzy_surface_png_onto_its_csv",
        &[
            "fuzzy-surface",
            "--out",
            "{out}/s.csv",
            "--png",
            "{out}/s.csv",
        ],
        "is the same file as --out",
    ),
    arg(
        "rerun_onto_the_scene",
        &[
            "run",
            "scenes/hover.toml",
            "--out",
            "{out}",
            "--rerun",
            "scenes/hover.toml",
        ],
        "would overwrite the scene",
    ),
    // Negative values of options that take ranges: clap's message names the option.
    arg(
        "seeds_negative",
        &[
            "sweep",
            "scenes/hover.toml",
            "--seeds",
            "-1..5",
            "--out",
            "{out}",
        ],
        "--seeds -1..5: `-1` is not a whole number",
    ),
    arg(
        "shard_negative",
        &[
            "sweep",
            "scenes/hover.toml",
            "--shard",
            "-1/3",
            "--out",
            "{out}",
        ],
        "--shard -1/3",
    ),
    // A wind that makes the run diverge: exit 3, not the plots' failure. (The speed is at its
    // physical bound, 35 m/s at a reference altitude of 1 mm: 35 km/s at the robot.)
    Case {
        exit: 3,
        ..bad(
            "wind_far_above_its_reference_altitude_diverges",
            HOVER,
            &[
                ("wind.mean_speed", Some("35.0")),
                ("wind.reference_altitude", Some("1e-3")),
            ],
            "run diverged",
        )
    },
    arg(
        "study_margin_of_zero",
        &[
            "study",
            "scenes/hover.toml",
            "--seeds",
            "2",
            "--margin",
            "0",
            "--out",
            "{out}",
        ],
        "--margin 0: must be a percentage in (0, 100)",
    ),
    // A study of one seed has no statistics.
    arg(
        "study_of_one_seed",
        &[
            "study",
            "scenes/hover.toml",
            "--seeds",
            "1",
            "--out",
            "{out}",
        ],
        "--seeds 0..1: a paired study needs at least 2 seeds",
    ),
    // `study --vary` takes `sweep --vary`'s syntax and checks (every value before any run).
    arg(
        "study_vary_without_values",
        &[
            "study",
            "scenes/hover.toml",
            "--seeds",
            "2",
            "--vary",
            "wind.mean_speed",
            "--out",
            "{out}",
        ],
        "--vary wind.mean_speed: expected KEY=A:B:N or KEY=a,b,c",
    ),
    arg(
        "study_vary_of_the_seed",
        &[
            "study",
            "scenes/hover.toml",
            "--seeds",
            "2",
            "--vary",
            "seed=1,2",
            "--out",
            "{out}",
        ],
        "--vary seed=1,2: `seed` is set with --seeds",
    ),
    arg(
        "study_vary_of_an_unknown_key",
        &[
            "study",
            "scenes/hover.toml",
            "--seeds",
            "2",
            "--vary",
            "wind.mean_sped=1,2",
            "--out",
            "{out}",
        ],
        "unknown field `mean_sped`",
    ),
    arg(
        "study_vary_of_a_negative_noise",
        &[
            "study",
            "scenes/hover.toml",
            "--seeds",
            "2",
            "--vary",
            "noise.std=-0.1,0.2",
            "--out",
            "{out}",
        ],
        "--vary noise.std=-0.1: ",
    ),
    arg(
        "study_vary_of_a_grid_of_zero_values",
        &[
            "study",
            "scenes/hover.toml",
            "--seeds",
            "2",
            "--vary",
            "noise.std=0:1:0",
            "--out",
            "{out}",
        ],
        "--vary noise.std=0:1:0: N = `0` must be a whole number >= 1",
    ),
    // ---- Fixed-size arrays: too many values as well as too few (issue 22, class 2). ----
    bad(
        "initial_q_nine_values",
        HOVER,
        &[(
            "initial.q",
            Some("[0.0, 0.045805088114434206, 1.0, 0.0, 0.0, 0.0, 1.2708, 0.0, 0.0]"),
        )],
        "field `q`: invalid length 9, expected an array of length 8",
    ),
    bad(
        "waypoint_position_four_values",
        PICK,
        &[("waypoints[1].position", Some("[0.0, 0.0, 0.5, 0.5]"))],
        "field `position`: invalid length 4, expected an array of length 3",
    ),
    bad(
        "waypoint_euler_zyx_five_values",
        PICK,
        &[(
            "waypoints[0].euler_zyx",
            Some("[0.0, 1.2708, 0.0, 0.0, 0.0]"),
        )],
        "field `euler_zyx`: invalid length 5, expected an array of length 3",
    ),
    bad(
        "stand_top_four_values",
        PICK,
        &[("stands[1].top", Some("[1.0, 0.6, 0.4, 1.0]"))],
        "field `top`: invalid length 4, expected an array of length 3",
    ),
    bad(
        "stand_width_three_values",
        PICK,
        &[("stands[0].width", Some("[0.03, 0.03, 0.03]"))],
        "field `width`: invalid length 3, expected an array of length 2",
    ),
    bad(
        "wind_direction_point_of_three",
        HOVER,
        &[("wind.direction", Some("[[0.0, 0.5], [1.0, 0.5, 2.0]]"))],
        "field `direction`: invalid length 3, expected an array of length 2",
    ),
    bad(
        "observer_bandwidth_twelve_values",
        HOVER,
        &[(
            "controller.observer.bandwidth",
            Some("[25.0, 25.0, 25.0, 40.0, 60.0, 60.0, 60.0, 60.0, 1.0, 1.0, 1.0, 1.0]"),
        )],
        "field `bandwidth`: invalid length 12, expected an array of length 8",
    ),
    Case {
        setup: Some(|out| {
            write_in(
                out,
                "gains.toml",
                "[controller.pd]\nkp = [4, 4, 9, 16, 256, 256, 144, 144, nan]\nkd = [3, 3, 5, 7, 25, 25, 21, 21]\n",
            )
        }),
        ..arg(
            "gains_kp_nine_values",
            &[
                "run",
                "scenes/hover.toml",
                "--out",
                "{out}/run",
                "--duration",
                "0.05",
                "--gains",
                "{out}/gains.toml",
            ],
            "gains.toml:2: field `kp`: invalid length 9, expected an array of length 8",
        )
    },
    // ---- Robots that load but are not physical (issue 22, class 6). ----
    Case {
        args: ROBOT_RUN,
        robot: &[(LINK_1_INERTIAL, "<link name=\"link_1\">")],
        ..bad(
            "urdf_moving_link_without_inertial",
            None,
            &[],
            "link `link_1` has no <inertial>, but the moving joint `joint_1` carries it",
        )
    },
    Case {
        args: ROBOT_RUN,
        robot: &[("multiplier=\"1\"", "multiplier=\"nan\"")],
        ..bad(
            "urdf_mimic_multiplier_nan",
            None,
            &[],
            "<mimic> multiplier NaN of joint `finger_right_joint` is not finite",
        )
    },
    Case {
        args: ROBOT_RUN,
        robot: &[("offset=\"0\"", "offset=\"-inf\"")],
        ..bad(
            "urdf_mimic_offset_inf",
            None,
            &[],
            "<mimic> offset -inf of joint `finger_right_joint` is not finite",
        )
    },
    Case {
        setup: Some(|out| deep_robot(out, 200_000)),
        ..arg(
            "urdf_nested_200000_deep",
            &[
                "run",
                "scenes/hover.toml",
                "--out",
                "{out}/run",
                "--duration",
                "0.05",
                "--robot",
                "{out}/deep.urdf",
            ],
            "elements nest deeper than 64 levels",
        )
    },
    arg(
        "scene_is_dev_zero",
        &["run", "/dev/zero", "--out", "{out}"],
        "/dev/zero: is a character device, not a regular file",
    ),
    arg(
        "scene_is_a_folder",
        &["run", "scenes", "--out", "{out}"],
        "scenes: is a folder, not a regular file",
    ),
    Case {
        setup: Some(|out| {
            std::fs::create_dir_all(out).map_err(|e| e.to_string())?;
            let made = Command::new("mkfifo")
                .arg(out.join("fifo.toml"))
                .status()
                .map_err(|e| format!("mkfifo: {e}"))?;
            made.success().then_some(()).ok_or("mkfifo failed".into())
        }),
        ..arg(
            "scene_is_a_fifo",
            &["run", "{out}/fifo.toml", "--out", "{out}/run"],
            "fifo.toml: is a FIFO, not a regular file",
        )
    },
    Case {
        setup: Some(|out| {
            std::fs::create_dir_all(out).map_err(|e| e.to_string())?;
            let f = std::fs::File::create(out.join("big.toml")).map_err(|e| e.to_string())?;
            f.set_len((16 << 20) + 1).map_err(|e| e.to_string())
        }),
        ..arg(
            "scene_over_16_mib",
            &["run", "{out}/big.toml", "--out", "{out}/run"],
            "is 16777217 bytes, more than the 16 MiB an input file may hold",
        )
    },
    arg(
        "robot_is_dev_zero",
        &[
            "run",
            "scenes/hover.toml",
            "--out",
            "{out}",
            "--robot",
            "/dev/zero",
        ],
        "/dev/zero is a character device, not a regular file",
    ),
    arg(
        "gains_file_is_a_folder",
        &[
            "run",
            "scenes/hover.toml",
            "--out",
            "{out}",
            "--gains",
            "scenes",
        ],
        "--gains scenes: is a folder, not a regular file",
    ),
    Case {
        setup: Some(|out| {
            let dir = saved_run(out)?;
            let csv = dir.join("timeseries.csv");
            std::fs::remove_file(&csv).map_err(|e| e.to_string())?;
            std::fs::create_dir(&csv).map_err(|e| e.to_string())
        }),
        ..arg(
            "replay_csv_is_a_folder",
            REPLAY,
            "timeseries.csv: is a folder, not a regular file",
        )
    },
    // ---- Errors that name their key or joint (issue 22, class 7). ----
    Case {
        setup: Some(|out| hover_with(out, "seed = 7\n", "seed = 7\nseed = 8\n")),
        ..arg(
            "scene_key_given_twice",
            &["run", "{out}/scene.toml", "--out", "{out}/run"],
            "duplicate key `seed`",
        )
    },
    Case {
        setup: Some(|out| hover_with(out, "[noise]\n", "[noise]\n[noise]\n")),
        ..arg(
            "scene_table_given_twice",
            &["run", "{out}/scene.toml", "--out", "{out}/run"],
            "duplicate key `noise`",
        )
    },
    Case {
        args: ROBOT_RUN,
        robot: &[(
            "<axis xyz=\"1 0 0\"/>\n    <!-- HS-5485HB",
            "<axis xyz=\"1 0\"/>\n    <!-- HS-5485HB",
        )],
        ..bad(
            "urdf_axis_of_two_values",
            None,
            &[],
            "joint `joint_1` (line 145): <axis xyz=\"1 0\">",
        )
    },
    // ---- Issue 33, classes 3 and 4: numbers that overflow between the checks; one
    // validator per key ([randomize] ends, every --vary value before the folder). ----
    bad(
        "estimator_initial_position_std_whose_square_overflows",
        ONBOARD,
        &[("estimator.initial_std.position", Some("1e160"))],
        "estimator.initial_std.position: 1000000000",
    ),
    bad(
        "estimator_initial_rate_std_of_1e300",
        ONBOARD,
        &[("estimator.joints.initial_rate_std", Some("1e300"))],
        "estimator.joints.initial_rate_std: 1000000000",
    ),
    bad(
        "estimator_valid_attitude_std_above_its_bound",
        ONBOARD,
        &[("estimator.valid_attitude_std", Some("2.0"))],
        "estimator.valid_attitude_std: 2 must be finite and > 0, at most 1 rad",
    ),
    bad(
        "mocap_position_std_whose_square_overflows",
        ONBOARD,
        &[("sensors.mocap.position_std", Some("1e160"))],
        "sensors.mocap.position_std: 1000000000",
    ),
    bad(
        "imu_gyro_noise_density_above_its_bound",
        ONBOARD,
        &[("sensors.imu.gyro_noise_density", Some("1.0"))],
        "sensors.imu.gyro_noise_density: 1 must be finite and >= 0, at most 0.1 rad/s/sqrt(Hz)",
    ),
    bad(
        "imu_scale_error_above_its_bound",
        ONBOARD,
        &[("sensors.imu.accel_scale_error", Some("1e300"))],
        "sensors.imu.accel_scale_error: 1000000000",
    ),
    bad(
        "encoder_resolution_above_its_bound",
        ONBOARD,
        &[("sensors.encoders.resolution", Some("1.0"))],
        "sensors.encoders.resolution: 1 rad must be finite and >= 0, at most 0.1 rad",
    ),
    bad(
        "force_sensor_noise_above_its_bound",
        PUSH,
        &[("force_sensor.noise_std", Some("1e300"))],
        "force_sensor.noise_std: 1000000000",
    ),
    bad(
        "noise_std_above_its_bound",
        HOVER,
        &[("noise.std", Some("2.0"))],
        "noise.std: 2 must be finite and >= 0, at most 1",
    ),
    bad(
        "noise_mean_above_its_bound",
        HOVER,
        &[("noise.mean", Some("-1e300"))],
        "noise.mean: -1000000000",
    ),
    bad(
        "wind_mean_speed_above_its_bound",
        HOVER,
        &[("wind.mean_speed", Some("1e6"))],
        "wind.mean_speed: 1000000 m/s must be finite and >= 0, at most 35 m/s",
    ),
    bad(
        "wind_gust_std_above_its_bound",
        HOVER,
        &[("wind.gust_std", Some("40.0"))],
        "wind.gust_std: 40 m/s must be finite and >= 0, at most 35 m/s",
    ),
    // [randomize]: both ends through the key's own rule, against the robot where it has one.
    bad(
        "randomize_payload_mass_over_the_thrust_margin",
        PICK,
        &[("randomize.payload.mass", Some("[2.0, 5.0]"))],
        "randomize.payload.mass: (2, 5) is out of range: at its low end, payload.mass: 2 kg with the",
    ),
    bad(
        "randomize_payload_mass_high_end_over_the_thrust_margin",
        PICK,
        &[("randomize.payload.mass", Some("[0.1, 0.9]"))],
        "randomize.payload.mass: (0.1, 0.9) is out of range: at its high end, payload.mass: 0.9 kg",
    ),
    bad(
        "randomize_payload_size_wider_than_the_fingers",
        PICK,
        &[("randomize.payload.size", Some("[0.04, 0.1]"))],
        "randomize.payload.size: (0.04, 0.1) is out of range: at its high end, payload.size: a 0.1 m cube does not fit the gripper",
    ),
    bad(
        "randomize_payload_size_through_the_fingers",
        PICK,
        &[("randomize.payload.size", Some("[0.01, 0.04]"))],
        "randomize.payload.size: (0.01, 0.04) is out of range: at its low end, payload.size: a 0.01 m cube slips through the gripper",
    ),
    bad(
        "randomize_start_four_metres_below_ground",
        HOVER,
        &[("randomize.start.position", Some("[-4.0, 0.0]"))],
        "randomize.start.position: (-4, 0) is out of range: at its low end,",
    ),
    bad(
        "randomize_mass_scale_of_1e300",
        HOVER,
        &[("randomize.robot.mass_scale", Some("[1.0, 1e300]"))],
        "randomize.robot.mass_scale: (1, 1000000000",
    ),
    bad(
        "randomize_thrust_scale_of_1e-300",
        HOVER,
        &[("randomize.rotors.thrust_scale", Some("[1e-300, 1.0]"))],
        "is out of range [0.5, 2] (a factor on each rotor's thrust coefficient, in [0.5, 2])",
    ),
    bad(
        "randomize_wind_mean_speed_of_a_million",
        HOVER,
        &[("randomize.wind.mean_speed", Some("[1e6, 1e6]"))],
        "randomize.wind.mean_speed: (1000000, 1000000) is out of range: at its low end, wind.mean_speed: 1000000 m/s must be finite and >= 0, at most 35 m/s",
    ),
    bad(
        "randomize_motor_time_constant_high_end",
        ONBOARD,
        &[("randomize.motor_time_constant", Some("[0.02, 1.5]"))],
        "randomize.motor_time_constant: (0.02, 1.5) is out of range: at its high end, motor_time_constant: 1.5 s must be finite and in 0..=1 s",
    ),
    bad(
        "randomize_noise_std_high_end",
        HOVER,
        &[("randomize.noise.std", Some("[0.0, 5.0]"))],
        "randomize.noise.std: (0, 5) is out of range: at its high end, noise.std: 5 must be",
    ),
    bad(
        "randomize_start_yaw_beyond_pi",
        HOVER,
        &[("randomize.start.yaw", Some("[0.0, 1e300]"))],
        "randomize.start.yaw: (0, 1000000000",
    ),
    // --vary: every value through every check of a run before anything is written
    // (`a_bad_vary_value_leaves_no_output_folder` below checks the folder too).
    arg(
        "sweep_vary_latency_longer_than_the_duration",
        &[
            "sweep",
            "scenes/onboard.toml",
            "--seeds",
            "1",
            "--duration",
            "0.05",
            "--vary",
            "sensors.mocap.latency=0.01,0.1",
            "--out",
            "{out}",
        ],
        "--vary sensors.mocap.latency=0.1: ",
    ),
    arg(
        "sweep_vary_payload_over_the_thrust_margin",
        &[
            "sweep",
            "scenes/pick_and_place_calm.toml",
            "--seeds",
            "1",
            "--vary",
            "payload.mass=0.1,2",
            "--out",
            "{out}",
        ],
        "--vary payload.mass=2: ",
    ),
    arg(
        "sweep_vary_key_given_twice",
        &[
            "sweep",
            "scenes/hover.toml",
            "--vary",
            "wind.mean_speed=1,2",
            "--vary",
            "wind.mean_speed=3",
            "--out",
            "{out}",
        ],
        "--vary wind.mean_speed: is varied twice: give all its values in one --vary",
    ),
    arg(
        "study_vary_key_given_twice",
        &[
            "study",
            "scenes/hover.toml",
            "--seeds",
            "2",
            "--vary",
            "noise.std=0.001",
            "--vary",
            "noise.std=0.002,0.003",
            "--out",
            "{out}",
        ],
        "--vary noise.std: is varied twice",
    ),
    arg(
        "tune_vary_key_given_twice",
        &[
            "tune",
            "scenes/hover.toml",
            "--controller",
            "dob-pd",
            "--vary",
            "noise.std=0.001",
            "--vary",
            "noise.std=0.002",
            "--out",
            "{out}",
        ],
        "--vary noise.std: is varied twice",
    ),
    arg(
        "vary_grid_of_one_value_with_two_ends",
        &[
            "sweep",
            "scenes/hover.toml",
            "--vary",
            "wind.mean_speed=1:2:1",
            "--out",
            "{out}",
        ],
        "--vary wind.mean_speed=1:2:1: a grid of one value needs A = B (1 != 2)",
    ),
    // Fixed-size arrays of the contact task: too many values refused, not dropped.
    bad(
        "force_hold_three_values",
        PUSH,
        &[("force.hold", Some("[7.5, 10.0, 12.0]"))],
        "invalid length 3, expected an array of length 2",
    ),
    bad(
        "force_normal_four_values",
        PUSH,
        &[("force.normal", Some("[0.0, 0.0, -1.0, 0.0]"))],
        "invalid length 4, expected an array of length 3",
    ),
    // Issue 33, classes 1, 2 and 8 (outputs through links, bounded checks, smaller ones).
    Case {
        setup: Some(|out| {
            std::fs::create_dir_all(out).map_err(|e| e.to_string())?;
            std::os::unix::fs::symlink("/nonexistent-uam-victim", out.join(".uam.lock"))
                .map_err(|e| e.to_string())
        }),
        ..bad(
            "lock_file_planted_as_a_link",
            HOVER,
            &[],
            ".uam.lock is a link: refusing to write an output through it",
        )
    },
    Case {
        args: &[
            "run",
            "scenes/hover.toml",
            "--out",
            "{out}",
            "--duration",
            "0.05",
            "--robot",
            "{robot}",
        ],
        robot: &[(
            "<material name=\"finger_green\"/>\n    </visual>",
            "<material name=\"finger_green\"/>\n    </visual>\n    <visual><geometry><mesh filename=\"/dev/zero\"/></geometry></visual>",
        )],
        ..bad(
            "mesh_is_a_device",
            None,
            &[],
            "visual mesh `/dev/zero` (/dev/zero) is not a regular file",
        )
    },
    arg(
        "fuzzy_surface_out_is_a_folder",
        &["fuzzy-surface", "--n", "5", "--out", "/tmp"],
        "/tmp is a folder: refusing to write an output through it",
    ),
    // Surfaces (issue 31, scene side): stand normals and panels, friction per surface, the
    // contact keys, a force window inside the run, a tool path in the surface's plane. The
    // force rows run without --duration (RUN's 0.05 s would refuse force.start first).
    bad(
        "stand_normal_zero",
        PICK,
        &[("stands[0].normal", Some("[0.0, 0.0, 0.0]"))],
        "stands[0].normal: [0.0, 0.0, 0.0] must be a finite, non-zero direction",
    ),
    bad(
        "stand_normal_nan",
        PICK,
        &[("stands[1].normal", Some("[nan, 0.0, 1.0]"))],
        "stands[1].normal",
    ),
    bad(
        "panel_without_depth",
        Some("scenes/wall.toml"),
        &[("stands[0].depth", None)],
        "stands[0].depth: is required: a stand with normal [-1.0, 0.0, 0.0] is a panel",
    ),
    bad(
        "depth_on_a_pillar",
        PICK,
        &[("stands[0].depth", Some("0.05"))],
        "stands[0].depth: is a panel's thickness, read only with a normal other than +z",
    ),
    bad(
        "panel_depth_zero",
        Some("scenes/wall.toml"),
        &[("stands[0].depth", Some("0.0"))],
        "stands[0].depth: 0 must be finite and > 0",
    ),
    bad(
        "payload_on_a_wall",
        PICK,
        &[
            ("stands[0].normal", Some("[-1.0, 0.0, 0.0]")),
            ("stands[0].depth", Some("0.05")),
        ],
        "payload.stand: stand 0 (\"pick_stand\") is a panel with normal [-1.0, 0.0, 0.0], not level",
    ),
    bad(
        "payload_placed_onto_a_tilted_panel",
        PICK,
        &[
            ("stands[1].normal", Some("[0.0, 0.3, 1.0]")),
            ("stands[1].depth", Some("0.05")),
        ],
        "payload.target_stand: stand 1 (\"place_stand\") is a panel",
    ),
    bad(
        "physics_friction_above_2",
        PICK,
        &[("physics.friction", Some("2.5"))],
        "physics.friction: 2.5 must be finite and in [0, 2]",
    ),
    bad(
        "physics_friction_negative",
        PICK,
        &[("physics.friction", Some("-0.1"))],
        "physics.friction: -0.1 must be finite and in [0, 2]",
    ),
    bad(
        "stand_friction_above_2",
        PICK,
        &[("stands[1].friction", Some("3.0"))],
        "stands[1].friction: 3 must be finite and in [0, 2]",
    ),
    bad(
        "stand_friction_nan",
        PICK,
        &[("stands[0].friction", Some("nan"))],
        "stands[0].friction: NaN must be finite and in [0, 2]",
    ),
    bad(
        "contact_frequency_above_a_quarter_of_the_step_rate",
        PICK,
        &[("physics.contact_frequency", Some("300.0"))],
        "physics.contact_frequency: 300 Hz is above 1 / (4 physics.dt) = 250 Hz",
    ),
    bad(
        "contact_damping_ratio_zero",
        PICK,
        &[("physics.contact_damping_ratio", Some("0.0"))],
        "physics.contact_damping_ratio: 0 must be finite and in (0, 100]",
    ),
    bad(
        "contact_damping_ratio_above_100",
        PICK,
        &[("physics.contact_damping_ratio", Some("150.0"))],
        "physics.contact_damping_ratio: 150 must be finite and in (0, 100]",
    ),
    Case {
        args: &["run", "{scene}", "--out", "{out}"],
        ..bad(
            "force_end_after_duration",
            PUSH,
            &[("force.end", Some("20.0"))],
            "force.end: 20 s must be by the run's duration (15 s)",
        )
    },
    Case {
        args: &["run", "{scene}", "--out", "{out}"],
        ..bad(
            "force_waypoint_leaves_the_surface_plane",
            PUSH,
            &[("waypoints[3].position", Some("[0.05, 0.0, 0.55]"))],
            "waypoints[3].position: the tool's reference moves -0.0050 m along the force normal at t = 11 s, inside the force window",
        )
    },
    Case {
        args: &["run", "{scene}", "--out", "{out}"],
        ..bad(
            "force_path_segment_leaves_the_wall_plane",
            Some("scenes/wall.toml"),
            &[("path.segment[1].end", Some("[0.07, -0.1, 0.85]"))],
            "path.segment[1]: the tool's reference moves +0.0010",
        )
    },
    Case {
        args: &["run", "{scene}", "--out", "{out}"],
        ..bad(
            "force_tilted_circle_leaves_the_wall_plane",
            Some("scenes/wall.toml"),
            &[("path.segment[0].normal", Some("[1.0, 0.1, 0.0]"))],
            "path.segment[0]: the tool's reference moves",
        )
    },
    // ---- Outdoor sensing (issue 32: magnetometer, barometer, GNSS with the ESKF). ----
    bad(
        "gnss_without_a_heading_source",
        ONBOARD,
        &[("sensors.mocap", None), ("sensors.gnss.rate", Some("10.0"))],
        "sensors.gnss: has no heading source",
    ),
    bad(
        "magnetometer_field_of_zero_length",
        Some("scenes/outdoor.toml"),
        &[("sensors.magnetometer.field", Some("[0.0, 0.0, 0.0]"))],
        "sensors.magnetometer.field: its length 0 uT",
    ),
    bad(
        "barometer_rate_negative",
        Some("scenes/outdoor.toml"),
        &[("sensors.barometer.rate", Some("-5.0"))],
        "sensors.barometer.rate: -5 Hz must be finite and > 0",
    ),
    bad(
        "gnss_velocity_std_negative",
        Some("scenes/outdoor.toml"),
        &[("sensors.gnss.velocity_std", Some("-0.1"))],
        "sensors.gnss.velocity_std",
    ),
    bad(
        "gnss_satellites_too_many",
        Some("scenes/outdoor.toml"),
        &[("sensors.gnss.satellites", Some("65"))],
        "sensors.gnss.satellites: 65 must be in [0, 64]",
    ),
    bad(
        "gnss_pdop_zero",
        Some("scenes/outdoor.toml"),
        &[("sensors.gnss.pdop", Some("0.0"))],
        "sensors.gnss.pdop: 0 must be finite and in (0, 99.99]",
    ),
    bad(
        "gnss_fix_unknown",
        Some("scenes/outdoor.toml"),
        &[("sensors.gnss.fix", Some("\"4d\""))],
        "unknown variant `4d`",
    ),
    // ---- Issue 29 (robotcmd): rotor sets refused by the one check of every loader of rotors
    // (`uam robot` and the paper's model alike), and rotors given by URDF link. The robot is
    // the bundled one written into `{out}` with its data file edited (`rotor_robot`). ----
    Case {
        setup: Some(|out| rotor_robot(out, &[("thrust_max = 6.0", "thrust_max = 2.0")])),
        ..arg(
            "robot_rotors_cannot_lift_the_weight",
            &["robot", "{out}/robot.urdf"],
            "the rotors cannot hover 11.7426 N: within their thrust limits they give 0.0000 to 8.0000 N along the base z",
        )
    },
    Case {
        setup: Some(|out| rotor_robot(out, &[("thrust_max = 6.0", "thrust_max = 2.0")])),
        ..arg(
            "run_robot_rotors_cannot_lift_the_weight",
            &[
                "run",
                "scenes/hover.toml",
                "--out",
                "{out}/run",
                "--duration",
                "0.05",
                "--robot",
                "{out}/robot.urdf",
            ],
            "the rotors cannot hover 11.7426 N: within their thrust limits they give 0.0000 to 8.0000 N along the base z",
        )
    },
    Case {
        setup: Some(|out| rotor_robot(out, &[("thrust_max = 6.0", "thrust_max = 3.0")])),
        ..arg(
            "robot_rotors_cannot_balance_the_centre_of_mass",
            &["robot", "{out}/robot.urdf", "--json"],
            "within their thrust limits (wrench residual",
        )
    },
    Case {
        setup: Some(|out| rotor_robot(out, &[(ROTOR_4, "")])),
        ..arg(
            "robot_three_rotors_rank_below_four",
            &["robot", "{out}/robot.urdf"],
            "the rotors' effectiveness matrix has rank 3 < 4",
        )
    },
    Case {
        setup: Some(|out| {
            rotor_robot(
                out,
                &[
                    (
                        ROTOR_1_AT,
                        "position = [0.2235, 0.0, 0.045]\naxis = [0.0, 0.5, 0.866]",
                    ),
                    (
                        "position = [0.0, -0.2235, 0.045]",
                        "position = [0.0, -0.2235, 0.045]\naxis = [-0.5, 0.0, 0.866]",
                    ),
                    (
                        "position = [-0.2235, 0.0, 0.045]",
                        "position = [-0.2235, 0.0, 0.045]\naxis = [0.0, -0.5, 0.866]",
                    ),
                    (
                        "position = [0.0, 0.2235, 0.045]",
                        "position = [0.0, 0.2235, 0.045]\naxis = [0.5, 0.0, 0.866]",
                    ),
                ],
            )
        }),
        ..arg(
            "robot_tilts_turn_the_yaw_against_the_spins",
            &["robot", "{out}/robot.urdf"],
            "the rotors' yaw contradicts their spins",
        )
    },
    Case {
        setup: Some(|out| rotor_robot(out, &[(ROTOR_1_AT, "link = \"no_such_link\"")])),
        ..arg(
            "robot_rotor_link_missing",
            &["robot", "{out}/robot.urdf"],
            "rotor `rotor_1`: link `no_such_link` is not in the URDF",
        )
    },
    Case {
        setup: Some(|out| rotor_robot(out, &[(ROTOR_1_AT, "link = \"link_1\"")])),
        ..arg(
            "robot_rotor_on_a_moving_link",
            &["robot", "{out}/robot.urdf"],
            "rotor `rotor_1`: link `link_1` moves relative to the base (joint `joint_1`)",
        )
    },
    Case {
        setup: Some(|out| {
            rotor_robot(
                out,
                &[(
                    ROTOR_1_AT,
                    "position = [0.2235, 0.0, 0.045]\nlink = \"base_link\"",
                )],
            )
        }),
        ..arg(
            "robot_rotor_with_link_and_position",
            &["robot", "{out}/robot.urdf"],
            "rotor `rotor_1`: give either `position` (and optionally `axis`) or `link`",
        )
    },
    Case {
        setup: Some(|out| rotor_robot(out, &[(ROTOR_1_AT, "link = \"base_link\"")])),
        ..arg(
            "run_robot_rotor_link_needs_the_generic_loader",
            &[
                "run",
                "scenes/hover.toml",
                "--out",
                "{out}/run",
                "--duration",
                "0.05",
                "--robot",
                "{out}/robot.urdf",
            ],
            "rotor `rotor_1`: `link = \"base_link\"` needs the generic loader (`uam robot`)",
        )
    },
    Case {
        setup: Some(|out| rotor_robot(out, &[])),
        ..arg(
            "robot_data_file_missing",
            &["robot", "{out}/robot.urdf", "--data", "{out}/none.toml"],
            "none.toml",
        )
    },
    // `uam model` / `uam fk` on any robot (issue 29): the coordinates' count, the frame, the
    // point payload (the paper chain's closed form only).
    arg(
        "model_q_count_names_the_coordinates",
        &["model", "--q", "0,0,1", "--qd", "0,0,0"],
        "--q 0,0,1: expected 8 values, one per coordinate of robot `uam_aerial_manipulator` (x, y, \
         z, psi, theta, phi, joint_1, joint_2), got 3",
    ),
    arg(
        "fk_unknown_frame",
        &["fk", "--q", "0,0,1,0,0,0,0,0", "--frame", "tip"],
        "--frame `tip`: robot `uam_aerial_manipulator` has no such link",
    ),
    arg(
        "model_payload_on_the_multibody_model",
        &[
            "model",
            "--robot",
            "robot/aerial_manipulator.urdf",
            "--data",
            "robot/aerial_manipulator.toml",
            "--q",
            "0,0,1,0,0,0,0,0",
            "--qd",
            "0,0,0,0,0,0,0,0",
            "--payload-mass",
            "0.1",
        ],
        "--payload-mass: a point payload is modelled only on the paper's arm chain",
    ),
    arg(
        "ik_numerical_unknown_hold",
        &[
            "ik",
            "--pose",
            "0,0,1,0,0,0",
            "--frame",
            "end_effector",
            "--hold",
            "pitch",
        ],
        "--hold `pitch`: robot `uam_aerial_manipulator` has no such coordinate",
    ),
    arg(
        "ik_numerical_posture_count",
        &[
            "ik",
            "--pose",
            "0,0,1,0,0,0",
            "--frame",
            "end_effector",
            "--posture",
            "0,0,1",
        ],
        "--posture 0,0,1: expected 8 values, one per coordinate",
    ),
    arg(
        "model_data_without_robot",
        &[
            "model",
            "--data",
            "robot/aerial_manipulator.toml",
            "--q",
            "0",
            "--qd",
            "0",
        ],
        "--robot",
    ),
    // issue 32, item 4 (PX4's EKF2): `[estimator] type`. A type not compiled in cannot be a
    // row here (this binary is built with the default feature `px4-ekf2`); its refusal is the
    // unit test `config::tests::a_type_not_compiled_in_is_refused_naming_the_feature`.
    bad(
        "estimator_type_unknown",
        ONBOARD,
        &[("estimator.type", Some("\"ekf3\""))],
        "unknown variant `ekf3`, expected `eskf` or `px4-ekf2`",
    ),
    // ---- Sensors as one open set (task sensorset: any mix of pose sources). ----
    bad(
        "mocap_and_gnss_with_a_gnss_rate_of_zero",
        ONBOARD,
        &[("sensors.gnss.rate", Some("0.0"))],
        "sensors.gnss.rate",
    ),
    // issue 29: package paths
    // A mesh of a package that neither --package-path, ROS_PACKAGE_PATH, the robot data's
    // package_paths nor the URDF's folder holds.
    Case {
        args: &["fk", "--robot", "{robot}", "--q", "0,0,1,0,0,0,0,0"],
        robot: &[(
            "<material name=\"finger_green\"/>\n    </visual>",
            "<material name=\"finger_green\"/>\n    </visual>\n    <visual><geometry><mesh filename=\"package://no_such_package/meshes/finger.stl\"/></geometry></visual>",
        )],
        ..bad(
            "mesh_package_not_found",
            None,
            &[],
            "package `no_such_package` (in package://no_such_package/meshes/finger.stl) not found in: ",
        )
    },
    // issue 29: package paths on run
    // The same mesh through `uam run` and `uam sweep`: their --package-path folder is searched
    // first (and named), then the URDF's folder.
    Case {
        args: &[
            "run",
            "scenes/hover.toml",
            "--robot",
            "{robot}",
            "--package-path",
            "/nonexistent-uam-packages",
            "--out",
            "{out}",
            "--duration",
            "0.05",
        ],
        robot: &[(
            "<material name=\"finger_green\"/>\n    </visual>",
            "<material name=\"finger_green\"/>\n    </visual>\n    <visual><geometry><mesh filename=\"package://no_such_package/meshes/finger.stl\"/></geometry></visual>",
        )],
        ..bad(
            "run_mesh_package_not_found",
            None,
            &[],
            "package `no_such_package` (in package://no_such_package/meshes/finger.stl) not found in: /nonexistent-uam-packages, ",
        )
    },
    Case {
        args: &[
            "sweep",
            "scenes/hover.toml",
            "--robot",
            "{robot}",
            "--package-path",
            "/nonexistent-uam-packages",
            "--seeds",
            "2",
            "--out",
            "{out}",
            "--duration",
            "0.05",
        ],
        robot: &[(
            "<material name=\"finger_green\"/>\n    </visual>",
            "<material name=\"finger_green\"/>\n    </visual>\n    <visual><geometry><mesh filename=\"package://no_such_package/meshes/finger.stl\"/></geometry></visual>",
        )],
        ..bad(
            "sweep_mesh_package_not_found",
            None,
            &[],
            "package `no_such_package` (in package://no_such_package/meshes/finger.stl) not found in: /nonexistent-uam-packages, ",
        )
    },
    // rapier29 (issue 29, item 5): `validate-dynamics --robot` on any robot.
    arg(
        "validate_any_robot_without_robot_data",
        &[
            "validate-dynamics",
            "--robot",
            "crates/uam-model/tests/fixtures/branched.urdf",
            "--samples",
            "1",
        ],
        "--robot crates/uam-model/tests/fixtures/branched.urdf: no robot data file crates/uam-model/tests/fixtures/branched.toml (the engine needs the robot's rotors); name one with --data FILE",
    ),
    arg(
        "validate_data_needs_robot",
        &[
            "validate-dynamics",
            "--data",
            "crates/uam-model/tests/fixtures/six_rotors.toml",
        ],
        "--robot",
    ),
    // ---- Issue 30 (hexarm): `[rotors] tilt_deg` out of range or undefined, refused naming the
    // key by the one check of rotor data (`uam robot` and the paper's model alike). The robot is
    // robot/hexarm.urdf written into `{out}` with hexarm_tilted.toml edited (`hexarm_robot`). ----
    Case {
        setup: Some(|out| hexarm_robot(out, &[(HEXARM_TILT, "tilt_deg = 90.0")])),
        ..arg(
            "robot_tilt_deg_90",
            &["robot", "{out}/robot.urdf"],
            "rotors.tilt_deg = 90: must be a finite angle in (-90, 90) deg",
        )
    },
    Case {
        setup: Some(|out| hexarm_robot(out, &[(HEXARM_TILT, "tilt_deg = -135.0")])),
        ..arg(
            "robot_tilt_deg_below_minus_90",
            &["robot", "{out}/robot.urdf", "--json"],
            "rotors.tilt_deg = -135: must be a finite angle in (-90, 90) deg",
        )
    },
    Case {
        setup: Some(|out| hexarm_robot(out, &[(HEXARM_TILT, "tilt_deg = nan")])),
        ..arg(
            "robot_tilt_deg_nan",
            &["robot", "{out}/robot.urdf"],
            "rotors.tilt_deg = NaN: must be a finite angle in (-90, 90) deg",
        )
    },
    Case {
        setup: Some(|out| hexarm_robot(out, &[(HEXARM_TILT, "tilt_deg = 90.0")])),
        ..arg(
            "model_tilt_deg_90",
            &[
                "model",
                "--robot",
                "{out}/robot.urdf",
                "--q",
                "0,0,0,0,0,0,0,0,0",
                "--qd",
                "0,0,0,0,0,0,0,0,0",
            ],
            "rotors.tilt_deg = 90: must be a finite angle in (-90, 90) deg",
        )
    },
    Case {
        setup: Some(|out| {
            hexarm_robot(
                out,
                &[(
                    HEXARM_ROTOR_1_AT,
                    "position = [0.185, 0.0, 0.03]\naxis = [0.0, 0.0, 1.0]",
                )],
            )
        }),
        ..arg(
            "robot_tilt_deg_with_an_axis",
            &["robot", "{out}/robot.urdf"],
            "rotor `rotor_1`: rotors.tilt_deg tilts rotors given by `position` alone, off the base z axis; this one gives its `axis`",
        )
    },
    Case {
        setup: Some(|out| hexarm_robot(out, &[(HEXARM_TILT, "tilt_deg = -20.0")])),
        ..arg(
            "robot_tilt_deg_against_the_spins",
            &["robot", "{out}/robot.urdf"],
            "the rotors' yaw contradicts their spins",
        )
    },
    Case {
        setup: Some(|out| {
            rotor_robot(
                out,
                &[("thrust_max = 6.0", "thrust_max = 6.0\ntilt_deg = 10.0")],
            )
        }),
        ..arg(
            "run_paper_robot_tilt_deg",
            &[
                "run",
                "scenes/hover.toml",
                "--out",
                "{out}/run",
                "--duration",
                "0.05",
                "--robot",
                "{out}/robot.urdf",
            ],
            "rotors.tilt_deg = 10: must be 0 on the paper's four-rotor model",
        )
    },
    // issue 29, item 6: mesh geometry (task meshes29)
    // A mesh that does not parse is refused at load, before any work, naming the link, the
    // URI and the file: by `fk` (a visual) and by `run` (a collision).
    Case {
        args: &["fk", "--robot", "{robot}", "--q", "0,0,1,0,0,0,0,0"],
        robot: &[(
            "<material name=\"finger_green\"/>\n    </visual>",
            concat!(
                "<material name=\"finger_green\"/>\n    </visual>\n    <visual><geometry><mesh filename=\"",
                env!("CARGO_MANIFEST_DIR"),
                "/../uam-model/tests/fixtures/meshes/malformed.stl\"/></geometry></visual>"
            ),
        )],
        ..bad(
            "mesh_that_does_not_parse",
            None,
            &[],
            concat!(
                "link `finger_left`: visual mesh `",
                env!("CARGO_MANIFEST_DIR"),
                "/../uam-model/tests/fixtures/meshes/malformed.stl` (",
                env!("CARGO_MANIFEST_DIR"),
                "/../uam-model/tests/fixtures/meshes/malformed.stl) does not parse as a mesh: "
            ),
        )
    },
    Case {
        args: &[
            "run",
            "scenes/hover.toml",
            "--robot",
            "{robot}",
            "--out",
            "{out}",
            "--duration",
            "0.05",
        ],
        robot: &[(
            "<material name=\"finger_green\"/>\n    </visual>",
            concat!(
                "<material name=\"finger_green\"/>\n    </visual>\n    <collision><geometry><mesh filename=\"",
                env!("CARGO_MANIFEST_DIR"),
                "/../uam-model/tests/fixtures/meshes/malformed.stl\"/></geometry></collision>"
            ),
        )],
        ..bad(
            "run_collision_mesh_that_does_not_parse",
            None,
            &[],
            concat!(
                "link `finger_left`: collision mesh `",
                env!("CARGO_MANIFEST_DIR"),
                "/../uam-model/tests/fixtures/meshes/malformed.stl` (",
                env!("CARGO_MANIFEST_DIR"),
                "/../uam-model/tests/fixtures/meshes/malformed.stl) does not parse as a mesh: "
            ),
        )
    },
    // A flat collision mesh parses but has no convex hull with volume: refused naming the link
    // before the run's folder is created.
    Case {
        args: &[
            "run",
            "scenes/hover.toml",
            "--robot",
            "{robot}",
            "--out",
            "{out}",
            "--duration",
            "0.05",
        ],
        robot: &[(
            "<material name=\"finger_green\"/>\n    </visual>",
            concat!(
                "<material name=\"finger_green\"/>\n    </visual>\n    <collision><geometry><mesh filename=\"",
                env!("CARGO_MANIFEST_DIR"),
                "/../uam-model/tests/fixtures/meshes/flat.stl\"/></geometry></collision>"
            ),
        )],
        ..bad(
            "run_flat_collision_mesh",
            None,
            &[],
            "link `finger_left`: collision mesh `",
        )
    },
    // ---- anyrun (issue 29 item 7, issue 30 items 5-6): `uam run` of a robot that is not the
    // paper's (scene/any_robot.rs). The paper scenes' robot-specific keys are refused on the
    // hexarm naming the key and the robot, before any work; the scene of any robot's own
    // values are checked. ----
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_wind_out_of_range",
            HEXARM_CIRCLE,
            &[("wind.mean_speed", Some("-3.0"))],
            "wind.mean_speed: -3 m/s must be finite and >= 0, at most 35 m/s",
        )
    },
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_refuses_paper_initial_q",
            HOVER,
            &[("wind", None)],
            "initial.q: the paper robot's 8-coordinate start state: robot `hexarm` is flown by the generic model",
        )
    },
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_body_and_tool_waypoints",
            HOVER_ANY,
            &[(
                "waypoints",
                Some("[{ time = 0.0, position = [0.0, 0.0, 1.0], euler_zyx = [0.0, 0.0, 0.0] }]"),
            )],
            "waypoints: give body waypoints or tool waypoints, not both",
        )
    },
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_path_without_tool_waypoints",
            HOVER_ANY,
            &[(
                "path",
                Some(
                    "{ segment = [{ type = \"line\", start = [0.0, 0.0, 0.5], end = [0.1, 0.0, 0.5], max_speed = 0.1, max_acceleration = 0.1, orientation = { mode = \"fixed\", euler_zyx = [0.0, 1.2708, 0.0] } }] }",
                ),
            )],
            "path: a tool path is flown after tool [[waypoints]]",
        )
    },
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_unknown_tool_frame",
            HEXARM_CIRCLE,
            &[("tool.frame", Some("\"gripper_tip\""))],
            "tool.frame: robot `hexarm` has no frame `gripper_tip` (its frames: ",
        )
    },
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_tool_waypoint_out_of_reach",
            HEXARM_CIRCLE,
            &[("waypoints[1].euler_zyx", Some("[0.0, 1.2708, 0.5]"))],
            "waypoints[1]: waypoint 1 (t = 2 s) is unreachable: frame `tool_frame` of robot `hexarm` cannot reach this pose with the body level",
        )
    },
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_tool_waypoints_with_initial",
            HEXARM_CIRCLE,
            &[("initial", Some("{ position = [0.0, 0.0, 1.0] }"))],
            "initial: a scene of tool waypoints starts at rest at the first waypoint's inverse kinematics",
        )
    },
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_refuses_controller_gains",
            HOVER_ANY,
            &[("controller.kp", Some("3.0"))],
            "controller.kp: a setting of the paper robot's controllers: robot `hexarm`",
        )
    },
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_body_waypoint_not_finite",
            HOVER_ANY,
            &[("body_waypoints[1].position", Some("[0.3, nan, 1.3]"))],
            "body_waypoints[1].position: NaN is not a finite number (m)",
        )
    },
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_body_waypoints_out_of_order",
            HOVER_ANY,
            &[("body_waypoints[1].time", Some("0.5"))],
            "body_waypoints[1].time: 0.5 s must be after the previous waypoint's 1 s",
        )
    },
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_body_waypoint_below_the_floor",
            HOVER_ANY,
            &[("body_waypoints[0].position", Some("[0.0, 0.0, 0.01]"))],
            "body_waypoints[0].position: the altitude 0.01 m is below limits.min_altitude 0.05 m",
        )
    },
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_unknown_controller",
            HOVER_ANY,
            &[("controller.type", Some("\"dob-lqr\""))],
            "unknown variant `dob-lqr`, expected one of `dob-pd`, `dob-flc`, `dob-task`",
        )
    },
    Case {
        args: &[
            "run",
            "{scene}",
            "--robot",
            "robot/hexarm.urdf",
            "--controller",
            "dob-pd-slow",
            "--out",
            "{out}",
        ],
        ..bad(
            "any_run_refuses_controller_flag",
            HOVER_ANY,
            &[],
            "controller `dob-pd-slow`: robot `hexarm` flies one of dob-pd, dob-flc, dob-task (the controllers of any robot)",
        )
    },
    // Gains keyed by coordinate (issue 30 item 1): a name the robot lacks, a bad value, a
    // gains file of another robot or of the paper robot's controllers, each named at its line.
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_gains_of_a_coordinate_the_robot_lacks",
            HOVER_ANY,
            &[(
                "controller.gains",
                Some("{ loop_bandwidth = { z = 4.0, wrist = 5.0 } }"),
            )],
            "controller.gains.loop_bandwidth.wrist: robot `hexarm` has no coordinate `wrist` (its coordinates: x, y, z, psi, theta, phi, shoulder, elbow, extension",
        )
    },
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_gains_bandwidth_not_positive",
            HOVER_ANY,
            &[(
                "controller.gains",
                Some("{ observer_bandwidth = { joints = -40.0 } }"),
            )],
            "controller.gains.observer_bandwidth.joints: -40 must be a positive finite bandwidth (rad/s)",
        )
    },
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_gains_unknown_key",
            HOVER_ANY,
            &[("controller.gains", Some("{ kp = { z = 4.0 } }"))],
            "unknown field `kp`, expected one of `robot`, `damping`, `loop_bandwidth`, `observer_bandwidth`, `task`, `max_acceleration`",
        )
    },
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_flc_largest_acceleration_of_a_coordinate_the_robot_lacks",
            HOVER_ANY,
            &[
                ("controller.type", Some("\"dob-flc\"")),
                (
                    "controller.gains",
                    Some("{ max_acceleration = { joint_2 = 30.0 } }"),
                ),
            ],
            "controller.gains.max_acceleration.joint_2: robot `hexarm` has no coordinate `joint_2`",
        )
    },
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_flc_largest_acceleration_not_positive",
            HOVER_ANY,
            &[(
                "controller.gains",
                Some("{ max_acceleration = { position = 0.0 } }"),
            )],
            "controller.gains.max_acceleration.position: 0 must be a positive finite acceleration (m/s^2 or rad/s^2)",
        )
    },
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_task_gains_not_positive",
            HEXARM_CIRCLE,
            &[("controller.gains", Some("{ task = { orientation = 0.0 } }"))],
            "controller.gains.task.orientation: 0 must be a positive finite number (rad/s)",
        )
    },
    Case {
        args: ANY_RUN,
        ..bad(
            "any_run_gains_of_another_robot_by_name",
            HOVER_ANY,
            &[(
                "controller.gains",
                Some("{ robot = \"aerial_manipulator\" }"),
            )],
            "controller.gains.robot: these gains are robot `aerial_manipulator`'s, and the run flies robot `hexarm`",
        )
    },
    Case {
        args: &[
            "run",
            "{scene}",
            "--robot",
            "robot/hexarm.urdf",
            "--gains",
            "{out}/paper_gains.toml",
            "--out",
            "{out}/run",
        ],
        setup: Some(|out| {
            write_in(
                out,
                "paper_gains.toml",
                "# the paper robot's joints\n[loop_bandwidth]\nz = 4.0\njoint_1 = 12.0\n",
            )
        }),
        ..bad(
            "any_run_gains_file_of_another_robot",
            HOVER_ANY,
            &[],
            "paper_gains.toml:4: loop_bandwidth.joint_1: robot `hexarm` has no coordinate `joint_1`",
        )
    },
    Case {
        args: &[
            "robot",
            "robot/aerial_manipulator.urdf",
            "--gains",
            "{out}/hexarm_gains.toml",
        ],
        setup: Some(|out| {
            write_in(
                out,
                "hexarm_gains.toml",
                "[loop_bandwidth]\nshoulder = 12.0\n",
            )
        }),
        ..bad(
            "robot_gains_file_of_another_robot",
            None,
            &[],
            "hexarm_gains.toml:2: loop_bandwidth.shoulder: robot `uam_aerial_manipulator` has no coordinate `shoulder` (its coordinates: x, y, z, psi, theta, phi, joint_1, joint_2",
        )
    },
    Case {
        args: &[
            "run",
            "{scene}",
            "--robot",
            "robot/hexarm.urdf",
            "--gains",
            "docs/studies/gains-circle-dob-flc.toml",
            "--out",
            "{out}",
        ],
        ..bad(
            "any_run_gains_file_of_the_paper_controllers",
            HOVER_ANY,
            &[],
            "a [controller] table is a gains file of the paper robot's controllers (as `uam tune` writes); a gains file of any other robot holds its bandwidths",
        )
    },
    // `uam study` of a scene of any robot (uam_study::any_study): its arms checked before
    // any run.
    arg(
        "any_study_without_a_robot",
        &[
            "study",
            "scenes/hexarm_circle.toml",
            "--seeds",
            "2",
            "--out",
            "{out}",
        ],
        "scenes/hexarm_circle.toml: a scene of any robot needs its robot: --robot URDF",
    ),
    arg(
        "any_study_of_one_controller",
        &[
            "study",
            "scenes/hexarm_circle.toml",
            "--robot",
            "robot/hexarm.urdf",
            "--controllers",
            "dob-pd",
            "--seeds",
            "2",
            "--out",
            "{out}",
        ],
        "controllers: a study of a scene of any robot compares two or more controllers (of dob-pd, dob-flc, dob-task) on one robot data file",
    ),
    arg(
        "any_study_of_controllers_and_data_files",
        &[
            "study",
            "scenes/hexarm_circle.toml",
            "--robot",
            "robot/hexarm.urdf",
            "--controllers",
            "dob-pd,dob-task",
            "--data",
            "robot/hexarm.toml",
            "--data",
            "robot/hexarm_tilted.toml",
            "--seeds",
            "2",
            "--out",
            "{out}",
        ],
        "controllers and data: a study varies the controllers or the robot data files, not both",
    ),
    arg(
        "any_study_of_a_test_controller",
        &[
            "study",
            "scenes/hexarm_circle.toml",
            "--robot",
            "robot/hexarm.urdf",
            "--controllers",
            "dob-pd-slow,dob-pd",
            "--seeds",
            "2",
            "--out",
            "{out}",
        ],
        "arm `dob-pd-slow`: controller `dob-pd-slow`: robot `hexarm` flies one of dob-pd, dob-flc, dob-task",
    ),
    arg(
        "any_tune_holdout_overlaps_training",
        &[
            "tune",
            "scenes/hexarm_circle.toml",
            "--robot",
            "robot/hexarm.urdf",
            "--controller",
            "dob-pd",
            "--seeds",
            "1000..1010",
            "--holdout",
            "1005..1020",
            "--out",
            "{out}",
        ],
        "--holdout 1005..1020 overlaps --seeds 1000..1010: held-out seeds must not be trained on",
    ),
    arg(
        "any_tune_no_restart",
        &[
            "tune",
            "scenes/hexarm_circle.toml",
            "--robot",
            "robot/hexarm.urdf",
            "--controller",
            "dob-pd",
            "--restarts",
            "0",
            "--out",
            "{out}",
        ],
        "--restarts 0: must be 1 to 1000",
    ),
    arg(
        "any_tune_with_vary",
        &[
            "tune",
            "scenes/hexarm_circle.toml",
            "--robot",
            "robot/hexarm.urdf",
            "--controller",
            "dob-pd",
            "--vary",
            "noise.std=1e-4,2e-4",
            "--out",
            "{out}",
        ],
        "--vary: not yet in a tuning of a scene of any robot",
    ),
    arg(
        "any_tune_without_its_robot",
        &[
            "tune",
            "scenes/hexarm_circle.toml",
            "--controller",
            "dob-pd",
            "--out",
            "{out}",
        ],
        "scenes/hexarm_circle.toml: a scene of any robot needs its robot: --robot URDF",
    ),
    arg(
        "any_tune_budget_below_a_generation",
        &[
            "tune",
            "scenes/hexarm_circle.toml",
            "--robot",
            "robot/hexarm.urdf",
            "--controller",
            "dob-pd",
            "--budget",
            "4",
            "--particles",
            "8",
            "--out",
            "{out}",
        ],
        "--budget 4 with --particles 8: at least two particles, and a budget of one generation at least",
    ),
    arg(
        "paper_tune_with_robot_data",
        &[
            "tune",
            "scenes/hover.toml",
            "--robot",
            "robot/aerial_manipulator.urdf",
            "--data",
            "robot/aerial_manipulator.toml",
            "--controller",
            "dob-pd",
            "--out",
            "{out}",
        ],
        "--data: only on a scene of any robot ([[body_waypoints]] or [tool]); scenes/hover.toml is a scene of the paper robot",
    ),
    arg(
        "any_study_with_vary",
        &[
            "study",
            "scenes/hexarm_circle.toml",
            "--robot",
            "robot/hexarm.urdf",
            "--controllers",
            "dob-pd,dob-task",
            "--vary",
            "noise.std=1e-4,2e-4",
            "--seeds",
            "2",
            "--out",
            "{out}",
        ],
        "--vary: not yet in a study of a scene of any robot",
    ),
    arg(
        "any_study_gains_of_no_arm",
        &[
            "study",
            "scenes/hexarm_circle.toml",
            "--robot",
            "robot/hexarm.urdf",
            "--data",
            "robot/hexarm.toml",
            "--data",
            "robot/hexarm_tilted.toml",
            "--controllers",
            "dob-pd",
            "--gains",
            "dob-task=docs/studies/gains-hexarm-tilted-dob-task.toml",
            "--seeds",
            "2",
            "--out",
            "{out}",
        ],
        "gains dob-task=docs/studies/gains-hexarm-tilted-dob-task.toml: no arm flies dob-task",
    ),
    arg(
        "any_study_without_resamples",
        &[
            "study",
            "scenes/hexarm_circle.toml",
            "--robot",
            "robot/hexarm.urdf",
            "--controllers",
            "dob-pd,dob-task",
            "--resamples",
            "0",
            "--seeds",
            "2",
            "--out",
            "{out}",
        ],
        "--resamples: must be at least 1",
    ),
    arg(
        "any_study_of_one_seed",
        &[
            "study",
            "scenes/hexarm_circle.toml",
            "--robot",
            "robot/hexarm.urdf",
            "--controllers",
            "dob-pd,dob-task",
            "--seeds",
            "1",
            "--out",
            "{out}",
        ],
        "--seeds 0..1: a paired study needs at least 2 seeds",
    ),
    Case {
        args: &[
            "study",
            "scenes/hexarm_circle.toml",
            "--robot",
            "robot/hexarm.urdf",
            "--controllers",
            "dob-pd,dob-task",
            "--seeds",
            "2",
            "--duration",
            "0.05",
            "--out",
            "{out}",
        ],
        setup: Some(|out| write_in(out, "study.json", "{}")),
        ..bad(
            "any_study_into_a_study_folder",
            None,
            &[],
            "holds a study already (",
        )
    },
    arg(
        "any_study_data_on_a_paper_scene",
        &[
            "study",
            "scenes/hover.toml",
            "--robot",
            "robot/hexarm.urdf",
            "--data",
            "robot/hexarm.toml",
            "--seeds",
            "2",
            "--out",
            "{out}",
        ],
        "--data robot/hexarm.toml: robot data files make the arms of a study of a scene of any robot",
    ),
];

/// `uam run` of the edited scene on the hexarm, cut short (rows of task anyrun).
const ANY_RUN: &[&str] = &[
    "run",
    "{scene}",
    "--robot",
    "robot/hexarm.urdf",
    "--out",
    "{out}",
    "--duration",
    "0.05",
];

/// The scene of any robot (task anyrun).
const HOVER_ANY: Option<&str> = Some("scenes/hover_any.toml");

/// The hexarm's scene of tool waypoints and a tool path (task anyrun).
const HEXARM_CIRCLE: Option<&str> = Some("scenes/hexarm_circle.toml");

/// Rotor 1's position line in the bundled robot data file.
const ROTOR_1_AT: &str = "position = [0.2235, 0.0, 0.045] # m, body frame";

/// Rotor 4's table in the bundled robot data file.
const ROTOR_4: &str = "[[rotors.rotor]]
name = \"rotor_4\"
position = [0.0, 0.2235, 0.045]
k_f = 1.556e-5
k_m = 3.170e-7
spin = -1
";

/// `{out}/robot.urdf`: the bundled robot, its data file `{out}/robot.toml` with `edits` (text
/// replacements, each of which must apply).
fn rotor_robot(out: &Path, edits: &[(&str, &str)]) -> Result<(), String> {
    let src = root().join("robot/aerial_manipulator.urdf");
    let mut data =
        std::fs::read_to_string(src.with_extension("toml")).map_err(|e| e.to_string())?;
    for (from, to) in edits {
        if !data.contains(from) {
            return Err(format!("`{from}` is not in the robot data file"));
        }
        data = data.replacen(from, to, 1);
    }
    std::fs::create_dir_all(out).map_err(|e| e.to_string())?;
    std::fs::copy(&src, out.join("robot.urdf")).map_err(|e| e.to_string())?;
    write_in(out, "robot.toml", &data)
}

/// The tilt line of robot/hexarm_tilted.toml.
const HEXARM_TILT: &str = "tilt_deg = 20.0";

/// Rotor 1's position line in robot/hexarm_tilted.toml.
const HEXARM_ROTOR_1_AT: &str = "position = [0.185, 0.0, 0.03] # m, base frame; 0 deg";

/// `{out}/robot.urdf`: robot/hexarm.urdf, its data file `{out}/robot.toml` robot/hexarm_tilted.toml
/// with `edits` (text replacements, each of which must apply).
fn hexarm_robot(out: &Path, edits: &[(&str, &str)]) -> Result<(), String> {
    let robot = root().join("robot");
    let mut data =
        std::fs::read_to_string(robot.join("hexarm_tilted.toml")).map_err(|e| e.to_string())?;
    for (from, to) in edits {
        if !data.contains(from) {
            return Err(format!("`{from}` is not in robot/hexarm_tilted.toml"));
        }
        data = data.replacen(from, to, 1);
    }
    std::fs::create_dir_all(out).map_err(|e| e.to_string())?;
    std::fs::copy(robot.join("hexarm.urdf"), out.join("robot.urdf")).map_err(|e| e.to_string())?;
    write_in(out, "robot.toml", &data)
}

/// `uam run` of the hover scene with the edited robot `{robot}`.
const ROBOT_RUN: &[&str] = &[
    "run",
    "scenes/hover.toml",
    "--out",
    "{out}",
    "--duration",
    "0.05",
    "--robot",
    "{robot}",
];

/// Link 1 with its `<inertial>`.
const LINK_1_INERTIAL: &str = "<link name=\"link_1\">
    <inertial>
      <origin xyz=\"0 -0.042 0\" rpy=\"0 0 0\"/>
      <mass value=\"0.055\"/>
      <inertia ixx=\"2.53e-5\" ixy=\"0\" ixz=\"0\" iyy=\"6.99e-6\" iyz=\"0\" izz=\"2.66e-5\"/>
    </inertial>";

/// Writes `text` to `{out}/name`.
fn write_in(out: &Path, name: &str, text: &str) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| e.to_string())?;
    std::fs::write(out.join(name), text).map_err(|e| e.to_string())
}

/// `{out}/scene.toml`: the hover scene with `from` replaced by `to` (edits `toml_edit` cannot
/// make, such as a key given twice).
fn hover_with(out: &Path, from: &str, to: &str) -> Result<(), String> {
    let text =
        std::fs::read_to_string(root().join("scenes/hover.toml")).map_err(|e| e.to_string())?;
    if !text.contains(from) {
        return Err(format!("`{from}` is not in scenes/hover.toml"));
    }
    write_in(out, "scene.toml", &text.replacen(from, to, 1))
}

/// `{out}/deep.urdf` (with its `.toml`): the bundled robot with `depth` nested elements.
fn deep_robot(out: &Path, depth: usize) -> Result<(), String> {
    let src = root().join("robot/aerial_manipulator.urdf");
    let urdf = std::fs::read_to_string(&src).map_err(|e| e.to_string())?;
    let nest = format!("{}{}", "<x>".repeat(depth), "</x>".repeat(depth));
    write_in(
        out,
        "deep.urdf",
        &urdf.replace("</robot>", &format!("{nest}</robot>")),
    )?;
    std::fs::copy(src.with_extension("toml"), out.join("deep.toml"))
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// A copy of the bundled robot in `out` (`robot.urdf`, `robot.toml`) whose data file lacks
/// the table `table` (its header to the next blank line).
fn robot_without(out: &Path, table: &str) -> Result<(), String> {
    let src = root().join("robot/aerial_manipulator.urdf");
    std::fs::create_dir_all(out).map_err(|e| e.to_string())?;
    std::fs::copy(&src, out.join("robot.urdf")).map_err(|e| e.to_string())?;
    let data = std::fs::read_to_string(src.with_extension("toml")).map_err(|e| e.to_string())?;
    let start = data
        .find(table)
        .ok_or_else(|| format!("`{table}` is not in the robot data file"))?;
    let end = start + data[start..].find("\n\n").unwrap_or(data.len() - start);
    write_in(
        out,
        "robot.toml",
        &format!("{}{}", &data[..start], &data[end..]),
    )
}

/// A copy of the bundled robot in `dir` with `edits` applied; the URDF's path.
fn robot_copy(dir: &Path, edits: &[(&str, &str)]) -> Result<PathBuf, String> {
    let src = root().join("robot/aerial_manipulator.urdf");
    let mut urdf = std::fs::read_to_string(&src).map_err(|e| e.to_string())?;
    for (from, to) in edits {
        if !urdf.contains(from) {
            return Err(format!("robot edit: `{from}` is not in the URDF"));
        }
        urdf = urdf.replace(from, to);
    }
    let path = dir.join("robot.urdf");
    std::fs::write(&path, urdf).map_err(|e| e.to_string())?;
    std::fs::copy(src.with_extension("toml"), dir.join("robot.toml")).map_err(|e| e.to_string())?;
    Ok(path)
}

/// Longest a row may run: a bad value that slips through must not hang the table.
const ROW_TIMEOUT: Duration = Duration::from_secs(120);

/// Runs `uam args` in the workspace root (stderr to a file in `dir`, read once it ends); its
/// exit code and stderr. Killed after [`ROW_TIMEOUT`].
fn run(args: &[String], dir: &Path) -> Result<(Option<i32>, String), String> {
    let err_path = dir.join("stderr.txt");
    let err_file = std::fs::File::create(&err_path).map_err(|e| e.to_string())?;
    let mut child = Command::new(env!("CARGO_BIN_EXE_uam"))
        .args(args)
        .current_dir(root())
        .stdout(Stdio::null())
        .stderr(err_file)
        .spawn()
        .map_err(|e| format!("cannot start uam: {e}"))?;
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().map_err(|e| e.to_string())? {
            break s;
        }
        if start.elapsed() > ROW_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("still running after {ROW_TIMEOUT:?}: killed"));
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let stderr = std::fs::read_to_string(&err_path).map_err(|e| e.to_string())?;
    Ok((status.code(), stderr))
}

/// Runs one row; what is wrong with it, if anything.
fn check(c: &Case, dir: &Path) -> Result<(), String> {
    let scene = match c.scene {
        Some(base) => {
            let path = dir.join(Path::new(base).file_name().unwrap());
            std::fs::write(&path, edited_scene(base, c.edits)).map_err(|e| e.to_string())?;
            Some(path)
        }
        None => None,
    };
    let robot = if c.robot.is_empty() {
        None
    } else {
        Some(robot_copy(dir, c.robot)?)
    };
    let out = dir.join("out");
    if let Some(setup) = c.setup {
        setup(&out).map_err(|e| format!("setup: {e}"))?;
    }
    let args: Vec<String> = c
        .args
        .iter()
        .map(|a| {
            let mut a = a.replace("{out}", out.to_str().unwrap());
            if let Some(s) = &scene {
                a = a.replace("{scene}", s.to_str().unwrap());
            }
            if let Some(r) = &robot {
                a = a.replace("{robot}", r.to_str().unwrap());
            }
            a
        })
        .collect();
    let (code, stderr) = run(&args, dir)?;
    let mut wrong = Vec::new();
    if code != Some(c.exit) {
        wrong.push(format!("exit {code:?}, expected {}", c.exit));
    }
    if !stderr.contains(c.says) {
        wrong.push(format!("stderr lacks `{}`", c.says));
    }
    if c.exit == 2 {
        if stderr.contains("panicked") {
            wrong.push("stderr has a panic".into());
        }
        let errors = stderr.lines().filter(|l| l.starts_with("error:")).count();
        if errors != 1 {
            wrong.push(format!("{errors} `error:` lines, expected one"));
        }
        // An edited key is in the file: the error names its file and line.
        if let Some(s) = &scene
            && c.edits.iter().any(|(_, v)| v.is_some())
        {
            let at = format!("{}:", s.display());
            let has_line = stderr.match_indices(&at).any(|(i, _)| {
                let rest = &stderr[i + at.len()..];
                let digits = rest.chars().take_while(char::is_ascii_digit).count();
                digits > 0 && rest[digits..].starts_with(": ")
            });
            if !has_line {
                wrong.push(format!("stderr does not name `{at}LINE:`"));
            }
        }
    }
    if wrong.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{}; stderr: {}",
            wrong.join(", "),
            stderr.trim_end()
        ))
    }
}

#[test]
fn every_bad_input_is_refused_with_its_exit_code_and_message() {
    let base = tmp("bad-inputs");
    let mut names = std::collections::HashSet::new();
    let failures: Vec<String> = CASES
        .iter()
        .filter_map(|c| {
            assert!(names.insert(c.name), "row name `{}` used twice", c.name);
            let dir = base.join(c.name);
            std::fs::create_dir_all(&dir).unwrap();
            check(c, &dir).err().map(|e| format!("  {}: {e}", c.name))
        })
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} rows failed:\n{}",
        failures.len(),
        CASES.len(),
        failures.join("\n")
    );
}

/// Issue 33, class 4: a `--vary` value that a run would refuse (a latency longer than
/// `--duration`, a payload over the thrust margin, a start the robot checks refuse) is
/// refused before the output folder is created: exit 2, the error naming the key and value
/// and the scene given, and no folder afterwards. For `sweep`, `study` and `tune` alike.
#[test]
fn a_bad_vary_value_leaves_no_output_folder() {
    let base = tmp("bad-vary-no-folder");
    let cases: [(&str, &[&str], &str); 4] = [
        (
            "sweep_latency",
            &[
                "sweep",
                "scenes/onboard.toml",
                "--seeds",
                "1",
                "--duration",
                "0.05",
                "--vary",
                "sensors.mocap.latency=0.01,0.1",
            ],
            "--vary sensors.mocap.latency=0.1: scenes/onboard.toml:",
        ),
        (
            "sweep_payload",
            &[
                "sweep",
                "scenes/pick_and_place_calm.toml",
                "--seeds",
                "1",
                "--vary",
                "payload.mass=2",
            ],
            "--vary payload.mass=2: scenes/pick_and_place_calm.toml:",
        ),
        (
            "study_payload",
            &[
                "study",
                "scenes/pick_and_place_calm.toml",
                "--seeds",
                "2",
                "--vary",
                "payload.mass=0.1,2",
            ],
            "--vary payload.mass=2: ",
        ),
        (
            "tune_latency",
            &[
                "tune",
                "scenes/onboard.toml",
                "--controller",
                "dob-pd",
                "--duration",
                "0.05",
                "--vary",
                "sensors.mocap.latency=0.1",
            ],
            "--vary sensors.mocap.latency=0.1: ",
        ),
    ];
    let mut failures = Vec::new();
    for (name, args, says) in cases {
        let dir = base.join(name);
        std::fs::create_dir_all(&dir).unwrap();
        let out = dir.join("out");
        let mut a: Vec<String> = args.iter().map(|s| s.to_string()).collect();
        a.extend(["--out".to_string(), out.to_str().unwrap().to_string()]);
        match run(&a, &dir) {
            Ok((code, stderr)) => {
                if code != Some(2) || !stderr.contains(says) || stderr.contains("scenes/v") {
                    failures.push(format!("{name}: exit {code:?}, stderr: {}", stderr.trim()));
                }
                if out.exists() {
                    failures.push(format!("{name}: {} was created", out.display()));
                }
            }
            Err(e) => failures.push(format!("{name}: {e}")),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
