//! `summary.json`: [`RunSummary`] is its schema, written and read back typed (`uam run`,
//! `compare`, `render --from-run`); every field is documented in `docs/outputs.md`.

use std::collections::BTreeMap;
use std::marker::PhantomData;
use std::path::{Path, PathBuf};

use anyhow::anyhow;
use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use uam_model::record::{COORDINATES, Event, TASK};
use uam_sim::disturbance::DisturbanceStats;
use uam_sim::estimation_metrics::{ESTIMATED, EstimationStats};
use uam_sim::force_metrics::ForceMetrics;
use uam_sim::metrics::PayloadMetrics;
use uam_sim::run_types::{RunOutput, Stop};

use crate::randomization::{Drawn, Randomization};
use crate::scene::EngineKind;
use crate::simulate::Prepared;

/// A fixed list of names for [`Named`] values.
pub trait Names {
    /// The names, in order.
    const NAMES: &'static [&'static str];
}

/// The eight generalized coordinates ([`COORDINATES`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coordinates;
impl Names for Coordinates {
    const NAMES: &'static [&'static str] = &COORDINATES;
}

/// The six task-space coordinates ([`TASK`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Task;
impl Names for Task {
    const NAMES: &'static [&'static str] = &TASK;
}

/// The onboard estimator's states ([`ESTIMATED`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimated;
impl Names for Estimated {
    const NAMES: &'static [&'static str] = &ESTIMATED;
}

/// How well the onboard estimator did (`sensing = "onboard"` only; see
/// [`uam_sim::estimation_metrics`]). Errors and NEES are over the periods with a valid
/// estimate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EstimationSummary {
    /// The estimator's name.
    pub estimator: String,
    /// When the estimate first became valid (s; negative: during the ground pre-roll); null
    /// if never.
    pub valid_from_s: Option<f64>,
    /// How long the ground pre-roll before t = 0 ran (s; absent: none, `[estimator]
    /// pre_roll`). The figures below cover the run only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pre_roll_s: Option<f64>,
    /// Control periods counted.
    pub periods: usize,
    /// Of them, those with a valid estimate.
    pub valid_periods: usize,
    /// RMS error per estimated state (m, m/s, rad, rad/s, m/s^2, rad, rad/s).
    pub rms_error: Named<Estimated>,
    /// Mean NEES of position and velocity (6 dof: about 6 for a consistent filter).
    pub mean_nees_pos_vel: Option<f64>,
    /// Mean NEES of the attitude (3 dof: about 3 for a consistent filter).
    pub mean_nees_attitude: Option<f64>,
    /// Mean NIS per dof of the pose updates (about 1 for a consistent filter).
    pub mean_nis_per_dof: Option<f64>,
    /// Pose updates fused.
    pub pose_updates: usize,
}

impl EstimationSummary {
    /// The summary of the run's estimator statistics.
    pub fn new(s: &EstimationStats) -> Self {
        Self {
            estimator: s.estimator.clone(),
            valid_from_s: s.valid_from,
            pre_roll_s: (s.pre_roll > 0.0).then_some(s.pre_roll),
            periods: s.periods,
            valid_periods: s.valid_periods,
            rms_error: Named::new(&s.rms()),
            mean_nees_pos_vel: finite(s.mean_nees_pos_vel()),
            mean_nees_attitude: finite(s.mean_nees_attitude()),
            mean_nis_per_dof: finite(s.mean_nis_per_dof()),
            pose_updates: s.nis_per_dof.1,
        }
    }
}

/// The observer estimate's error against the true lumped disturbance (`[outputs]
/// disturbance = true` only; see [`uam_sim::disturbance`]), per coordinate, over every
/// control period after the first (N for x, y, z; N m for the angles and joints).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceSummary {
    /// Control periods counted.
    pub periods: usize,
    /// RMS of `estimate - truth`.
    pub rms_error: Named<Coordinates>,
    /// Largest `|estimate - truth|`.
    pub peak_error: Named<Coordinates>,
    /// Mean of `estimate - truth` (the estimate's bias).
    pub mean_error: Named<Coordinates>,
}

impl DisturbanceSummary {
    /// The summary of the run's disturbance statistics.
    pub fn new(s: &DisturbanceStats) -> Self {
        Self {
            periods: s.periods,
            rms_error: Named::new(s.rms().as_slice()),
            peak_error: Named::new(s.peak.as_slice()),
            mean_error: Named::new(s.mean().as_slice()),
        }
    }
}

/// Values keyed by a fixed list of names: a JSON object `{name: value}` in the list's order;
/// reading one back requires exactly those names.
#[derive(Debug, Clone, PartialEq)]
pub struct Named<K: Names> {
    /// The values, in the order of `K::NAMES`.
    pub values: Vec<f64>,
    names: PhantomData<K>,
}

impl<K: Names> Named<K> {
    /// Wraps `values` (one per name).
    pub fn new(values: &[f64]) -> Self {
        assert_eq!(values.len(), K::NAMES.len(), "one value per name");
        Self {
            values: values.to_vec(),
            names: PhantomData,
        }
    }

    /// The value of `name`.
    pub fn get(&self, name: &str) -> Option<f64> {
        K::NAMES
            .iter()
            .position(|n| *n == name)
            .map(|i| self.values[i])
    }

    /// `(name, value)` pairs in order.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        K::NAMES.iter().copied().zip(self.values.iter().copied())
    }
}

impl<K: Names> Serialize for Named<K> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.values.len()))?;
        for (n, v) in self.iter() {
            m.serialize_entry(n, &finite(v))?;
        }
        m.end()
    }
}

impl<'de, K: Names> Deserialize<'de> for Named<K> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut map = BTreeMap::<String, Option<f64>>::deserialize(d)?;
        let mut values = Vec::with_capacity(K::NAMES.len());
        for n in K::NAMES {
            let v = map
                .remove(*n)
                .ok_or_else(|| D::Error::custom(format!("missing `{n}`")))?;
            values.push(v.unwrap_or(f64::NAN));
        }
        if let Some(extra) = map.keys().next() {
            return Err(D::Error::custom(format!("unknown name `{extra}`")));
        }
        Ok(Self {
            values,
            names: PhantomData,
        })
    }
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// `summary.json`: what a run did, how it ended, and the files it wrote.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSummary {
    /// The scene's `name`.
    pub scene: String,
    /// The scene file as given.
    pub scene_file: PathBuf,
    /// `sha256:` and the hex SHA-256 of the scene file's bytes.
    pub scene_hash: String,
    /// `dob-flc`, `dob-pd` or `dob-task`.
    pub controller: String,
    /// The seed of every random process.
    pub seed: u64,
    /// The engine.
    pub engine: EngineKind,
    /// The URDF used.
    pub robot: PathBuf,
    /// Whether the run reached its duration (`stop.kind == "completed"`).
    pub complete: bool,
    /// How and when it ended.
    pub stop: Stop,
    /// Simulated time reached (s).
    pub sim_time_s: f64,
    /// The requested duration (s).
    pub duration_s: f64,
    /// Control periods simulated.
    pub steps: usize,
    /// Rows of `timeseries.csv`.
    pub frames: usize,
    /// Wall-clock time of the simulation loop (s).
    pub wall_time_s: f64,
    /// Simulated over wall-clock time (null when too short to measure).
    pub real_time_factor: Option<f64>,
    /// RMS tracking error of each coordinate (m, rad).
    pub rms_error: Named<Coordinates>,
    /// Largest |error| of each coordinate (m, rad).
    pub max_abs_error: Named<Coordinates>,
    /// RMS task-space error of the end effector (m, rad).
    pub task_rms_error: Named<Task>,
    /// RMS length of the tool's position and orientation errors; absent in summaries written
    /// before it existed.
    #[serde(default)]
    pub tool_rms_error: Option<ToolRms>,
    /// Largest commanded rotor thrust (N); null before the first period.
    pub max_rotor_thrust_n: Option<f64>,
    /// Smallest commanded rotor thrust (N).
    pub min_rotor_thrust_n: Option<f64>,
    /// Largest |tau_m1| (N m).
    pub max_abs_tau1_nm: f64,
    /// Largest |tau_m2| (N m).
    pub max_abs_tau2_nm: f64,
    /// Control periods with an active actuator limit.
    pub saturated_steps: usize,
    /// The payload's story; null without a payload.
    pub payload: Option<PayloadMetrics>,
    /// The onboard estimator's errors and consistency; absent with `sensing = "paper"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub estimation: Option<EstimationSummary>,
    /// The observer's error against the true lumped disturbance; absent unless `[outputs]
    /// disturbance = true`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub disturbance_error: Option<DisturbanceSummary>,
    /// The values the scene's `[randomize]` table drew for this run's seed (`{key: value}`,
    /// or a list for a key with several draws); absent without the table.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub randomized: Option<BTreeMap<String, Drawn>>,
    /// The contact task's figures (`uam_sim::force_metrics`); absent without `[force]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force: Option<ForceMetrics>,
    /// Events in time order (at most 10,000).
    pub events: Vec<Event>,
    /// Events beyond those listed.
    pub events_dropped: usize,
    /// Exactly the files this run wrote into its folder (names relative to it).
    pub files: Vec<String>,
}

/// The RMS length of the tool's pose error (`tool_rms_error` of `summary.json`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToolRms {
    /// RMS of `|p_des - p|` (m, world frame): the root of the sum of the squared RMS of
    /// `x_e`, `y_e`, `z_e`.
    pub position_m: f64,
    /// RMS of the length of the ZYX angles of `R_des^T R` (rad): the root of the sum of the
    /// squared RMS of `psi_e`, `theta_e`, `phi_e`; to first order the RMS rotation angle
    /// between the tool's frame and its reference.
    pub orientation_rad: f64,
}

impl ToolRms {
    /// From `[position, orientation]`.
    pub fn new(v: [f64; 2]) -> Self {
        Self {
            position_m: v[0],
            orientation_rad: v[1],
        }
    }
}

impl RunSummary {
    /// The summary of a (possibly partial) run; `files` is filled in by the writer.
    pub fn new(p: &Prepared, out: &RunOutput) -> Self {
        let st = &out.stats;
        let rtf = (out.wall_time > 1e-6).then(|| out.sim_time / out.wall_time);
        let pl = out.payload;
        Self {
            scene: p.scene.name.clone(),
            scene_file: p.scene_path.clone(),
            scene_hash: p.scene_hash.clone(),
            controller: p.controller.kind.name().to_string(),
            seed: p.scene.seed,
            engine: p.scene.engine,
            robot: p.robot_path.clone(),
            complete: out.stop.is_complete(),
            stop: out.stop.clone(),
            sim_time_s: out.sim_time,
            duration_s: p.scene.duration,
            steps: out.steps,
            frames: out.frames_logged,
            wall_time_s: out.wall_time,
            real_time_factor: rtf.and_then(finite),
            rms_error: Named::new(&st.rms()),
            max_abs_error: Named::new(&st.max_abs),
            task_rms_error: Named::new(&st.task_rms()),
            tool_rms_error: Some(ToolRms::new(st.tool_rms())),
            max_rotor_thrust_n: finite(st.max_thrust),
            min_rotor_thrust_n: finite(st.min_thrust),
            max_abs_tau1_nm: st.max_tau1,
            max_abs_tau2_nm: st.max_tau2,
            saturated_steps: st.saturated_steps,
            payload: pl.present.then_some(pl),
            estimation: out.estimation.as_ref().map(EstimationSummary::new),
            disturbance_error: out.disturbance.as_ref().map(DisturbanceSummary::new),
            randomized: Randomization::of_scene(&p.scene)
                .ok()
                .filter(|r| !r.is_empty())
                .map(|r| r.record(p.scene.seed)),
            force: out.force,
            events: out.events.clone(),
            events_dropped: out.events_dropped,
            files: Vec::new(),
        }
    }

    /// Reads `summary.json` from a run folder.
    pub fn read(dir: &Path) -> anyhow::Result<Self> {
        let path = dir.join(SUMMARY_FILE);
        let text =
            uam_model::input::read_text(&path).map_err(|e| anyhow!("{}: {e}", path.display()))?;
        serde_json::from_str(&text)
            .map_err(|e| anyhow!("{}: not a summary of this uam version: {e}", path.display()))
    }
}

/// The summary's file name in a run folder.
pub const SUMMARY_FILE: &str = "summary.json";
