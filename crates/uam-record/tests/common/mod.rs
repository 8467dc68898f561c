//! Shared by the tests and the benchmark: a synthetic run, and a reader of `.rrd` files built on
//! Rerun's own decoder (`re_log_encoding`, re-exported by the SDK as
//! `rerun::external::re_log_encoding`).

#![allow(dead_code, unreachable_pub)]

use std::collections::{BTreeMap, BTreeSet};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use nalgebra::{Vector3, Vector6};
use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};
use uam_model::math::{Transform, Vector8};
use uam_model::record::{BoxItem, Event, EventKind, Frame, SceneLayout};
use uam_model::{RobotModel, bundled_robot_path};

/// The bundled robot.
pub fn robot() -> RobotModel {
    RobotModel::load(bundled_robot_path()).expect("bundled robot loads")
}

/// A scene with two stands and a payload on the first.
pub fn layout() -> SceneLayout {
    let stand = |name: &str, x: f64| BoxItem {
        name: name.into(),
        pose: Transform::new(nalgebra::Matrix3::identity(), Vector3::new(x, 0.0, 0.25)),
        size: [0.2, 0.2, 0.5],
        color: [0.5, 0.35, 0.2, 1.0],
    };
    SceneLayout {
        ground_z: 0.0,
        stands: vec![stand("pick", 0.5), stand("place", -0.5)],
        payload: Some(BoxItem {
            name: "payload".into(),
            pose: Transform::new(nalgebra::Matrix3::identity(), Vector3::new(0.5, 0.0, 0.52)),
            size: [0.04, 0.04, 0.04],
            color: [0.9, 0.2, 0.2, 1.0],
        }),
    }
}

/// `n` frames at `dt` (s) from t = 0: hover at q = [0, 0, 1, 0, 0, 0, pi/2, 0] with a small
/// circle of the body and a swing of the arm.
pub fn frames(n: usize, dt: f64) -> Vec<Frame> {
    (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            let (s, c) = (0.5 * t).sin_cos();
            let q = Vector8::from_column_slice(&[
                0.05 * s,
                0.05 * (1.0 - c),
                1.0 + 0.02 * s,
                0.1 * s,
                0.01 * c,
                -0.01 * s,
                PI / 2.0 + 0.2 * s,
                0.1 * s,
            ]);
            let mut q_des = q;
            q_des[0] += 0.001;
            let ee = Vector3::new(q[0], q[1] - 0.2, q[2] - 0.1);
            Frame {
                time: t,
                q,
                q_des,
                gripper: 0.01,
                ee_position: ee,
                ee_euler: Vector3::new(q[3], 0.0, PI / 2.0),
                ee_position_des: ee + Vector3::new(0.002, 0.0, 0.0),
                ee_euler_des: Vector3::new(q[3], 0.0, -PI + 0.01),
                u: Vector6::new(4.2, 4.1, 4.2, 4.3, 0.05 * s, -0.02),
                disturbance: Vector8::from_element(0.01 * c),
                disturbance_true: None,
                wind_force: Vector3::new(0.5 * s, 0.2, 0.0),
                payload: Some(Transform::new(
                    nalgebra::Matrix3::identity(),
                    Vector3::new(0.5, 0.0, 0.52 + 0.1 * t),
                )),
                contact_force: Some(if t > 0.5 { 3.0 } else { 0.0 }),
                saturated: i % 500 == 0,
                measured: Default::default(),
                onboard: None,
                rotor_speeds: None,
                force: None,
            }
        })
        .collect()
}

/// A few events within the first 2 s.
pub fn events() -> Vec<Event> {
    let e = |time, kind, detail: &str| Event {
        time,
        kind,
        detail: detail.into(),
    };
    vec![
        e(0.5, EventKind::Grasp, "closing on the payload"),
        e(0.8, EventKind::LiftOff, "payload left stand `pick`"),
        e(1.2, EventKind::SaturationStart, "F1 at its upper limit"),
        e(1.5, EventKind::Release, ""),
    ]
}

/// A file path in the system's temp folder, removed when dropped.
pub struct TempRrd(PathBuf);

impl TempRrd {
    /// The path.
    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempRrd {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// A fresh, process-unique path `name` in the system's temp folder.
pub fn temp_rrd(name: &str) -> TempRrd {
    let dir = std::env::temp_dir().join("uam-record-tests");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(format!("{}-{name}", std::process::id()));
    let _ = std::fs::remove_file(&path);
    TempRrd(path)
}

/// What a recording holds, per entity, decoded with Rerun's own decoder.
#[derive(Debug, Default)]
pub struct Contents {
    /// Entity path (as Rerun prints it, with a leading `/`) -> entity data.
    pub entities: BTreeMap<String, EntityData>,
    /// Every timeline seen on temporal data.
    pub timelines: BTreeSet<String>,
    /// Number of recording chunks.
    pub chunks: usize,
    /// Whether a blueprint store was present.
    pub has_blueprint: bool,
}

/// The data of one entity.
#[derive(Debug, Default)]
pub struct EntityData {
    /// Whether it has static data.
    pub has_static: bool,
    /// Distinct time points per timeline (raw: nanoseconds for `sim_time`, the index for `step`).
    pub times: BTreeMap<String, BTreeSet<i64>>,
    /// Temporal rows.
    pub rows: usize,
    /// Component identifiers seen.
    pub components: BTreeSet<String>,
}

impl EntityData {
    /// Number of distinct time points on `timeline`.
    pub fn points(&self, timeline: &str) -> usize {
        self.times.get(timeline).map_or(0, BTreeSet::len)
    }
}

/// Reads every message of `path` and tallies the recording's chunks per entity.
pub fn read(path: &Path) -> Contents {
    let file = std::fs::File::open(path).expect("recording exists");
    let decoder = DecoderApp::decode_eager(std::io::BufReader::new(file)).expect("valid rrd");
    let mut out = Contents::default();
    for msg in decoder {
        let msg = msg.expect("message decodes");
        let LogMsg::ArrowMsg(store, arrow) = msg else {
            continue;
        };
        if !store.is_recording() {
            out.has_blueprint = true;
            continue;
        }
        let chunk = Chunk::from_arrow_msg(&arrow).expect("chunk decodes");
        out.chunks += 1;
        let entity = out
            .entities
            .entry(chunk.entity_path().to_string())
            .or_default();
        for d in chunk.component_descriptors() {
            entity.components.insert(d.component.to_string());
        }
        if chunk.is_static() {
            entity.has_static = true;
            continue;
        }
        entity.rows += chunk.num_rows();
        for (name, column) in chunk.timelines() {
            out.timelines.insert(name.to_string());
            entity
                .times
                .entry(name.to_string())
                .or_default()
                .extend(column.times_raw().iter().copied());
        }
    }
    out
}

/// `frame` with an onboard record (an estimate a little off the truth, with its standard
/// deviations) and, from `t > 0`, rotor speeds: a frame of a run with `sensing = "onboard"`
/// and `actuators = "dynamic"`.
pub fn with_onboard(frame: &Frame) -> Frame {
    use nalgebra::{UnitQuaternion, Vector2};
    use uam_model::math::rotation_zyx;
    use uam_model::readings::{Estimate, ImuSample};
    use uam_model::record::{OnboardFrame, RotorSpeeds};
    let q = frame.q;
    let r = rotation_zyx(q[3], q[4], q[5]);
    let attitude = UnitQuaternion::from_matrix(&r)
        * UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, 0.002));
    let s = Vector3::from_element;
    Frame {
        onboard: Some(OnboardFrame {
            estimate: Estimate {
                time: frame.time,
                valid: frame.time >= 0.1,
                position: Vector3::new(q[0] + 0.001, q[1], q[2]),
                velocity: Vector3::zeros(),
                attitude,
                gyro_bias: s(1e-4),
                accel_bias: s(1e-3),
                position_std: s(1e-3),
                velocity_std: s(1e-2),
                attitude_std: s(2e-3),
                gyro_bias_std: s(1e-4),
                accel_bias_std: s(1e-2),
                joint_positions: Vector2::new(q[6], q[7]),
                joint_velocities: Vector2::zeros(),
                pv_covariance: [[0.0; 6]; 6],
                attitude_covariance: nalgebra::Matrix3::identity() * 4e-6,
            },
            imu: ImuSample {
                time: frame.time,
                gyro: Vector3::zeros(),
                accel: Vector3::new(0.0, 0.0, 9.81),
            },
            sensors: uam_model::onboard::SensorsConfig::default().configured(),
            latest: [None; uam_model::readings::MAX_SAMPLES],
            gyro_bias: Vector3::zeros(),
            accel_bias: Vector3::zeros(),
            true_velocity: Vector3::new(0.01, 0.0, 0.0),
        }),
        rotor_speeds: (frame.time > 0.0).then_some(RotorSpeeds {
            commanded: [400.0, 401.0, 402.0, 403.0],
            actual: [399.0, 400.0, 401.0, 402.0],
        }),
        ..*frame
    }
}

/// The `[f32; 3]` values of `component` (e.g. `Transform3D:translation`, `Arrows3D:vectors`)
/// of `entity` (as Rerun prints it, with a leading `/`) in each of its temporal rows, in the
/// order they were logged, decoded with Rerun's own decoder.
pub fn rows_f32x3(path: &Path, entity: &str, component: &str) -> Vec<Vec<[f32; 3]>> {
    let file = std::fs::File::open(path).expect("recording exists");
    let decoder = DecoderApp::decode_eager(std::io::BufReader::new(file)).expect("valid rrd");
    let mut out = Vec::new();
    for msg in decoder {
        let LogMsg::ArrowMsg(store, arrow) = msg.expect("message decodes") else {
            continue;
        };
        if !store.is_recording() {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(&arrow).expect("chunk decodes");
        if chunk.is_static() || chunk.entity_path().to_string() != entity {
            continue;
        }
        out.extend(
            chunk
                .iter_slices::<[f32; 3]>(
                    rerun::ComponentIdentifier::try_new(component).expect("a component"),
                )
                .map(<[[f32; 3]]>::to_vec),
        );
    }
    out
}
