//! `timeseries.csv`: one row per logged frame, a header row, plain numbers (shortest
//! round-trip formatting, so a run reads back bit-identical and a digest is reproducible).
//! Rows are streamed while the run goes ([`Writer`]): the file holds every frame computed so
//! far, and an interrupted run's file ends on a whole row. Columns are documented in
//! `docs/outputs.md`; [`read`] parses them back by name into frames for plots, rendering or
//! recording a saved run, refusing non-finite values. A run with `sensing = "onboard"` has
//! the columns of [`onboard_columns`] after those (the estimate, its 3-sigma bounds, then each
//! configured sensor's columns from its registration, `uam_model::onboard::REGISTRY`, then
//! the true velocity); [`read`] accepts them and leaves them out of the frames.

use std::io::BufRead;
use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use uam_model::Transform;
use uam_model::interface::{MEASURED, Measurement};
use uam_model::math::euler_zyx;
use uam_model::math::{Vector6, Vector8};
use uam_model::onboard::SensorSet;
use uam_model::record::{COORDINATES, Frame, INPUTS, OnboardFrame, RotorSpeeds, TASK};

/// The file's name in a run folder.
pub const TIMESERIES_FILE: &str = "timeseries.csv";

const PAYLOAD: [&str; 7] = [
    "payload_x",
    "payload_y",
    "payload_z",
    "payload_qw",
    "payload_qx",
    "payload_qy",
    "payload_qz",
];

/// The rotor speed columns of a run with actuator dynamics (rad/s), after every other column:
/// the commanded speeds of rotors 1..4, then the actual ones.
pub const ROTOR_SPEEDS: [&str; 8] = uam_model::record::ROTOR_SPEEDS;

/// The header row's names of a run without actuator dynamics.
pub fn columns() -> Vec<String> {
    columns_with(false)
}

/// The header row's names; with the [`ROTOR_SPEEDS`] columns at the end when `rotor_speeds`
/// (a run with `actuators = "dynamic"`).
pub fn columns_with(rotor_speeds: bool) -> Vec<String> {
    let mut c = vec!["time".to_string()];
    c.extend(COORDINATES.iter().map(|n| n.to_string()));
    c.extend(COORDINATES.iter().map(|n| format!("{n}_des")));
    c.extend(TASK.iter().map(|n| n.to_string()));
    c.extend(TASK.iter().map(|n| format!("{n}_des")));
    c.extend(INPUTS.iter().map(|n| n.to_string()));
    c.extend(COORDINATES.iter().map(|n| format!("dist_{n}")));
    c.extend(["wind_x", "wind_y", "wind_z"].map(String::from));
    c.extend(PAYLOAD.map(String::from));
    c.extend(["contact_force", "gripper", "saturated"].map(String::from));
    c.extend(MEASURED.iter().map(|n| format!("meas_{n}")));
    if rotor_speeds {
        c.extend(ROTOR_SPEEDS.map(String::from));
    }
    c
}

/// The columns a run with `sensing = "onboard"` and the sensors `sensors` adds after
/// [`columns`], in the order of [`for_each_onboard_value`] (units in docs/outputs.md): the
/// estimate and its 3-sigma bounds, each configured sensor's columns in the order of
/// `uam_model::onboard::REGISTRY` (a sensor not configured adds none), the true velocity.
pub fn onboard_columns(sensors: SensorSet) -> Vec<String> {
    let xyz = |prefix: &str, suffix: &str| -> Vec<String> {
        ["x", "y", "z"]
            .iter()
            .map(|a| format!("{prefix}{a}{suffix}"))
            .collect()
    };
    let mut c: Vec<String> = Vec::new();
    c.push("est_valid".into());
    c.extend(xyz("est_", ""));
    c.extend(xyz("est_v", ""));
    c.extend(["est_psi", "est_theta", "est_phi"].map(String::from));
    c.extend(xyz("est_gyro_bias_", ""));
    c.extend(xyz("est_accel_bias_", ""));
    c.extend(
        [
            "est_theta1",
            "est_theta2",
            "est_theta1_rate",
            "est_theta2_rate",
        ]
        .map(String::from),
    );
    c.extend(xyz("est_", "_3sigma"));
    c.extend(xyz("est_v", "_3sigma"));
    c.extend(xyz("est_att_", "_3sigma"));
    c.extend(xyz("est_gyro_bias_", "_3sigma"));
    c.extend(xyz("est_accel_bias_", "_3sigma"));
    c.extend(sensors.columns().map(|col| col.name.to_string()));
    c.extend(xyz("true_v", ""));
    c
}

/// The columns of the true lumped disturbance (N, N m), last of all where the run measures it
/// (`[outputs] disturbance = true`): `dist_true_x ... dist_true_theta2`, beside the estimate's
/// `dist_*`.
pub fn disturbance_columns() -> Vec<String> {
    COORDINATES
        .iter()
        .map(|n| format!("dist_true_{n}"))
        .collect()
}

/// The columns of a contact task (a scene with `[force]`), last of all: the true contact
/// force on the tool (N, world), the wrist sensor's reading (N, world), the true and measured
/// normal forces and the set point (N; 0 while the force loop is off). Not read back into
/// frames.
pub const FORCE_COLUMNS: [&str; 9] = [
    "force_x",
    "force_y",
    "force_z",
    "force_meas_x",
    "force_meas_y",
    "force_meas_z",
    "force_normal",
    "force_normal_meas",
    "force_set_point",
];

/// The columns of a wrist sensor that reads in the tool's frame (`[force_sensor] frame =
/// "tool"`), after the [`FORCE_COLUMNS`]: its reading (noise, bias and latency applied), then
/// the true contact wrench on the tool, both in the tool's frame (N; N m about the tool point).
/// Not read back into frames.
pub const WRENCH_COLUMNS: [&str; 12] = [
    "ft_fx",
    "ft_fy",
    "ft_fz",
    "ft_tx",
    "ft_ty",
    "ft_tz",
    "ft_true_fx",
    "ft_true_fy",
    "ft_true_fz",
    "ft_true_tx",
    "ft_true_ty",
    "ft_true_tz",
];

/// The optional column groups of a run's file, after [`columns`]: the rotor speeds
/// ([`ROTOR_SPEEDS`], a run with `actuators = "dynamic"`), then the [`onboard_columns`] (a run
/// with `sensing = "onboard"`), then the [`disturbance_columns`] (`[outputs] disturbance`),
/// then the [`FORCE_COLUMNS`] (a scene with `[force]`), then the [`WRENCH_COLUMNS`] (a
/// tool-frame wrist sensor).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ColumnSet {
    /// The rotor speed columns.
    pub rotor_speeds: bool,
    /// The onboard sensing columns, for these sensors.
    pub onboard: Option<SensorSet>,
    /// The true lumped disturbance's columns.
    pub disturbance: bool,
    /// The contact task's force columns ([`FORCE_COLUMNS`]).
    pub force: bool,
    /// A tool-frame wrist sensor's columns ([`WRENCH_COLUMNS`]; only with `force`).
    pub wrench: bool,
}

impl ColumnSet {
    /// Every combination (the onboard columns for no sensor: [`ColumnSet::with_sensors`]
    /// sets them).
    pub const ALL: [ColumnSet; 32] = {
        let mut all = [ColumnSet {
            rotor_speeds: false,
            onboard: None,
            disturbance: false,
            force: false,
            wrench: false,
        }; 32];
        let mut k = 0;
        while k < 32 {
            all[k] = ColumnSet {
                rotor_speeds: k & 1 != 0,
                onboard: if k & 2 != 0 {
                    Some(SensorSet::EMPTY)
                } else {
                    None
                },
                disturbance: k & 4 != 0,
                force: k & 8 != 0,
                wrench: k & 16 != 0,
            };
            k += 1;
        }
        all
    };
}

impl ColumnSet {
    /// This set with the onboard columns (where it has them) for `sensors`.
    pub fn with_sensors(self, sensors: SensorSet) -> Self {
        Self {
            onboard: self.onboard.map(|_| sensors),
            ..self
        }
    }
}

/// The header of a run's file: [`columns_with`] the rotor speeds of `set`, then the
/// [`onboard_columns`] of its sensors where `set.onboard` is set, then the other groups.
pub fn columns_for(set: ColumnSet) -> Vec<String> {
    let mut c = columns_with(set.rotor_speeds);
    if let Some(sensors) = set.onboard {
        c.extend(onboard_columns(sensors));
    }
    if set.disturbance {
        c.extend(disturbance_columns());
    }
    if set.force {
        c.extend(FORCE_COLUMNS.map(String::from));
    }
    if set.wrench {
        c.extend(WRENCH_COLUMNS.map(String::from));
    }
    c
}

/// Gives `f` the onboard columns' values ([`onboard_columns`]`(sensors)`) of a frame's
/// onboard record; NaN (an empty cell) for what is absent: everything without a record, a
/// sensor's values before its first sample arrived (and what its sample does not hold: the
/// attitude of a position-only source), each as its registration writes them.
pub fn for_each_onboard_value(
    ob: Option<&OnboardFrame>,
    sensors: SensorSet,
    mut f: impl FnMut(f64),
) {
    let Some(ob) = ob else {
        (0..onboard_columns(sensors).len()).for_each(|_| f(f64::NAN));
        return;
    };
    let e = &ob.estimate;
    f(if e.valid { 1.0 } else { 0.0 });
    e.position.iter().for_each(|v| f(*v));
    e.velocity.iter().for_each(|v| f(*v));
    euler_zyx(e.attitude.to_rotation_matrix().matrix())
        .into_iter()
        .for_each(&mut f);
    e.gyro_bias.iter().for_each(|v| f(*v));
    e.accel_bias.iter().for_each(|v| f(*v));
    e.joint_positions.iter().for_each(|v| f(*v));
    e.joint_velocities.iter().for_each(|v| f(*v));
    for std in [
        &e.position_std,
        &e.velocity_std,
        &e.attitude_std,
        &e.gyro_bias_std,
        &e.accel_bias_std,
    ] {
        std.iter().for_each(|s| f(3.0 * s));
    }
    for (k, registration) in sensors.iter() {
        (registration.values)(ob, ob.latest[k].as_ref(), &mut f);
    }
    ob.true_velocity.iter().for_each(|v| f(*v));
}

/// Gives `f` every value of a frame's row, in the order of [`columns`]; NaN marks an absent
/// value (no payload, no contact force), an empty cell in the CSV.
pub fn for_each_value(fr: &Frame, f: impl FnMut(f64)) {
    for_each_value_with(fr, false, f)
}

/// [`for_each_value`] in the order of [`columns_with`]`(rotor_speeds)`: with `rotor_speeds`,
/// the frame's rotor speeds last (NaN where it has none: the first row).
pub fn for_each_value_with(fr: &Frame, rotor_speeds: bool, mut f: impl FnMut(f64)) {
    let mut push = |v: f64| f(v);
    push(fr.time);
    fr.q.iter().for_each(|v| push(*v));
    fr.q_des.iter().for_each(|v| push(*v));
    fr.ee_position
        .iter()
        .chain(fr.ee_euler.iter())
        .for_each(|v| push(*v));
    fr.ee_position_des
        .iter()
        .chain(fr.ee_euler_des.iter())
        .for_each(|v| push(*v));
    fr.u.iter().for_each(|v| push(*v));
    fr.disturbance.iter().for_each(|v| push(*v));
    fr.wind_force.iter().for_each(|v| push(*v));
    match &fr.payload {
        Some(t) => {
            let q = UnitQuaternion::from_matrix(&t.r);
            t.p.iter().for_each(|v| push(*v));
            [q.w, q.i, q.j, q.k].iter().for_each(|v| push(*v));
        }
        None => (0..7).for_each(|_| push(f64::NAN)),
    }
    push(fr.contact_force.unwrap_or(f64::NAN));
    push(fr.gripper);
    push(if fr.saturated { 1.0 } else { 0.0 });
    fr.measured.signals().iter().for_each(|v| push(*v));
    if rotor_speeds {
        match &fr.rotor_speeds {
            Some(r) => r
                .commanded
                .iter()
                .chain(r.actual.iter())
                .for_each(|v| push(*v)),
            None => (0..8).for_each(|_| push(f64::NAN)),
        }
    }
}

/// Streams frames into a `timeseries.csv`, one row each, flushed at [`Writer::finish`] (and
/// whenever its buffer fills).
///
/// The file only ever holds whole rows: rows are buffered whole and the buffer is written out
/// between rows; when a write fails (a full disk, say), the file is cut back to the last row
/// known written, and the error names the file, the rows kept and the cause. Later writes
/// report that first failure again and write nothing.
///
/// Formatting the numbers is most of a row's cost, and many columns hold the same value from
/// one row to the next (references between manoeuvres, the gripper, a resting payload, zeros):
/// a value whose bits equal the previous row's in its column reuses that row's text, and an
/// exact `+0` is written as `0`; both are the text `{}` writes, so the file is the same. Every
/// other value is written by `float_text::push_display`: zmij's shortest digits laid out as
/// `{}` lays them out, the same bytes in about a third of the instructions.
pub struct Writer {
    path: PathBuf,
    file: std::fs::File,
    /// Whole rows not yet written to the file.
    buffer: Vec<u8>,
    /// Bytes of the file known written (the header and whole rows).
    committed: u64,
    /// Rows known written.
    rows_committed: usize,
    /// The first write failure, once one happened.
    failed: Option<String>,
    line: Vec<u8>,
    /// The previous row's text, and each of its cells: the value's bits and its text's range.
    previous: Vec<u8>,
    cells: Vec<(u64, std::ops::Range<usize>)>,
    rows: usize,
    /// Which optional column groups the rows carry.
    set: ColumnSet,
}

/// Bytes buffered before they are written out.
const BUFFER_BYTES: usize = 1 << 16;

impl Writer {
    /// Creates the file and writes the header ([`columns`]).
    pub fn create(path: &Path) -> anyhow::Result<Self> {
        Self::create_with(path, ColumnSet::default())
    }

    /// Creates the file and writes the header [`columns_for`]`(set)`.
    pub fn create_with(path: &Path, set: ColumnSet) -> anyhow::Result<Self> {
        Self::create_inner(path, set, &columns_for(set))
    }

    /// Creates the file with the header `columns`, for rows written by
    /// [`Self::write_values`] (a run of any robot, its columns named by its model).
    pub fn create_columns(path: &Path, columns: &[String]) -> anyhow::Result<Self> {
        Self::create_inner(path, ColumnSet::default(), columns)
    }

    fn create_inner(path: &Path, set: ColumnSet, columns: &[String]) -> anyhow::Result<Self> {
        // Never through a link, never into a FIFO or a device ([`crate::nofollow`]).
        let file = crate::nofollow::create(path)
            .with_context(|| format!("cannot create {}", path.display()))?;
        let mut w = Self {
            path: path.to_path_buf(),
            file,
            buffer: Vec::with_capacity(BUFFER_BYTES + 4096),
            committed: 0,
            rows_committed: 0,
            failed: None,
            line: Vec::with_capacity(1024),
            previous: Vec::with_capacity(1024),
            cells: Vec::with_capacity(columns.len()),
            rows: 0,
            set,
        };
        w.buffer.extend_from_slice(columns.join(",").as_bytes());
        w.buffer.push(b'\n');
        w.write_out()?;
        Ok(w)
    }

    /// Writes the buffered rows to the file; on failure cuts the file back to its whole rows.
    fn write_out(&mut self) -> anyhow::Result<()> {
        use std::io::Write as _;
        if let Some(why) = &self.failed {
            anyhow::bail!("{why}");
        }
        if self.buffer.is_empty() {
            return Ok(());
        }
        match self.file.write_all(&self.buffer) {
            Ok(()) => {
                self.committed += self.buffer.len() as u64;
                self.rows_committed = self.rows;
                self.buffer.clear();
                Ok(())
            }
            Err(e) => {
                // A partial write may have left part of a row: cut it off (this frees space,
                // so it works on a full disk too).
                let cut = self.file.set_len(self.committed);
                let why = format!(
                    "cannot write {} after {} rows: {e}{}",
                    self.path.display(),
                    self.rows_committed,
                    match cut {
                        Ok(()) => String::new(),
                        Err(c) => format!(" (and cannot cut it back to whole rows: {c})"),
                    }
                );
                self.buffer.clear();
                self.failed = Some(why.clone());
                anyhow::bail!("{why}")
            }
        }
    }

    /// Rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Appends one frame.
    pub fn write(&mut self, fr: &Frame) -> anyhow::Result<()> {
        let set = self.set;
        self.row(|cell_of| {
            for_each_value_with(fr, set.rotor_speeds, &mut *cell_of);
            if let Some(sensors) = set.onboard {
                for_each_onboard_value(fr.onboard.as_ref(), sensors, &mut *cell_of);
            }
            if set.disturbance {
                match &fr.disturbance_true {
                    Some(d) => d.iter().for_each(|v| cell_of(*v)),
                    None => (0..8).for_each(|_| cell_of(f64::NAN)),
                }
            }
            if set.force {
                match &fr.force {
                    Some(ff) => ff
                        .true_force
                        .iter()
                        .chain(ff.measured.iter())
                        .chain([ff.true_normal, ff.measured_normal, ff.set_point].iter())
                        .for_each(|v| cell_of(*v)),
                    None => (0..FORCE_COLUMNS.len()).for_each(|_| cell_of(f64::NAN)),
                }
            }
            if set.wrench {
                match fr.force.as_ref().and_then(|ff| ff.sensor.as_ref()) {
                    Some(w) => w
                        .reading
                        .components()
                        .iter()
                        .chain(w.truth.components().iter())
                        .for_each(|v| cell_of(*v)),
                    None => (0..WRENCH_COLUMNS.len()).for_each(|_| cell_of(f64::NAN)),
                }
            }
        })
    }

    /// Appends one row of `values`, one per column of [`Self::create_columns`]'s header (NaN
    /// as an empty cell), written as [`Self::write`] writes a frame's.
    pub fn write_values(&mut self, values: &[f64]) -> anyhow::Result<()> {
        self.row(|cell_of| values.iter().for_each(|v| cell_of(*v)))
    }

    /// Appends the row whose cells `fill` gives, in column order.
    fn row(&mut self, fill: impl FnOnce(&mut dyn FnMut(f64))) -> anyhow::Result<()> {
        let (line, previous, cells) = (&mut self.line, &self.previous, &mut self.cells);
        line.clear();
        let mut k = 0;
        let mut cell_of = |v: f64| {
            if k > 0 {
                line.push(b',');
            }
            let start = line.len();
            let bits = v.to_bits();
            match cells.get(k) {
                Some((b, text)) if *b == bits => line.extend_from_slice(&previous[text.clone()]),
                // NaN marks an absent value (no payload): an empty cell.
                _ if v.is_nan() => {}
                _ if bits == 0 => line.push(b'0'),
                _ => crate::float_text::push_display(line, v),
            }
            let cell = (bits, start..line.len());
            match cells.get_mut(k) {
                Some(c) => *c = cell,
                None => cells.push(cell),
            }
            k += 1;
        };
        fill(&mut cell_of);
        std::mem::swap(&mut self.line, &mut self.previous);
        if let Some(why) = &self.failed {
            anyhow::bail!("{why}");
        }
        self.buffer.extend_from_slice(&self.previous);
        self.buffer.push(b'\n');
        self.rows += 1;
        if self.buffer.len() >= BUFFER_BYTES {
            self.write_out()?;
        }
        Ok(())
    }

    /// Writes out what is buffered, syncs and closes the file; returns the rows written.
    pub fn finish(mut self) -> anyhow::Result<usize> {
        self.write_out()?;
        self.file
            .sync_all()
            .with_context(|| format!("cannot write {}", self.path.display()))?;
        Ok(self.rows)
    }
}

/// Writes `frames` as a whole CSV, with the rotor speed columns where a frame has rotor speeds.
pub fn write(path: &Path, frames: &[Frame]) -> anyhow::Result<()> {
    let mut w = Writer::create_with(
        path,
        ColumnSet {
            rotor_speeds: frames.iter().any(|f| f.rotor_speeds.is_some()),
            onboard: frames.iter().find_map(|f| f.onboard.map(|o| o.sensors)),
            disturbance: frames.iter().any(|f| f.disturbance_true.is_some()),
            force: frames.iter().any(|f| f.force.is_some()),
            wrench: frames
                .iter()
                .any(|f| f.force.is_some_and(|ff| ff.sensor.is_some())),
        },
    )?;
    for f in frames {
        w.write(f)?;
    }
    w.finish().map(|_| ())
}

/// Column positions, looked up by name in the header.
struct Layout {
    names: Vec<String>,
}

impl Layout {
    fn at(&self, name: &str) -> usize {
        self.names
            .iter()
            .position(|n| n == name)
            .unwrap_or_else(|| panic!("column `{name}` is in columns()"))
    }
}

/// Reads a `timeseries.csv` back into frames: every row, or with `max_frames` about that many,
/// evenly spread (every k-th row, the last row always kept), so memory stays bounded however
/// long the run. Refuses a header of another format, a row of another width and any cell that
/// is not a finite number (an empty payload cell means no payload).
pub fn read(path: &Path, max_frames: Option<usize>) -> anyhow::Result<Vec<Frame>> {
    read_with(path, max_frames, true)
}

/// [`read`] for figures: a cell that is not finite (`inf`, or empty where a number belongs,
/// as the rows of a diverging run hold) reads as NaN, which the figures leave out, instead of
/// refusing the file.
pub fn read_for_plots(path: &Path, max_frames: Option<usize>) -> anyhow::Result<Vec<Frame>> {
    read_with(path, max_frames, false)
}

/// The lines of a `timeseries.csv` opened through the input checks, its header read off: the
/// header and the lines after it. An empty or unreadable file is refused, naming it.
fn open_with_header(
    path: &Path,
) -> anyhow::Result<(String, std::io::Lines<std::io::BufReader<std::fs::File>>)> {
    let f = uam_model::input::open(path).map_err(|e| anyhow!("{}: {e}", path.display()))?;
    let mut lines = std::io::BufReader::new(f).lines();
    let header = lines
        .next()
        .ok_or_else(|| anyhow!("{}: empty file", path.display()))?
        .with_context(|| format!("cannot read {}", path.display()))?;
    Ok((header, lines))
}

/// The columns `names` of a `timeseries.csv`, one `Vec` per row in the order of `names`
/// (rows thinned as [`read`] does with `max_rows`): for figures of the columns that frames do
/// not hold (the onboard ones). An empty cell reads as NaN; a column missing from the header,
/// a row of another width or a cell that is not a number is refused, naming it.
pub fn read_columns(
    path: &Path,
    names: &[&str],
    max_rows: Option<usize>,
) -> anyhow::Result<Vec<Vec<f64>>> {
    let (header, lines) = open_with_header(path)?;
    let header: Vec<&str> = header.split(',').collect();
    let at = names
        .iter()
        .map(|n| {
            header
                .iter()
                .position(|h| h == n)
                .ok_or_else(|| anyhow!("{}: no column `{n}`", path.display()))
        })
        .collect::<anyhow::Result<Vec<usize>>>()?;
    let every = match max_rows {
        Some(m) if m > 0 => open_with_header(path)?.1.count().div_ceil(m).max(1),
        _ => 1,
    };
    let mut rows = Vec::new();
    let mut pending = None;
    for (n, line) in lines.enumerate() {
        let line = line.with_context(|| format!("cannot read {}", path.display()))?;
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != header.len() {
            return Err(anyhow!(
                "{}:{}: {} columns, expected {} (a truncated file?)",
                path.display(),
                n + 2,
                cells.len(),
                header.len()
            ));
        }
        let row = at
            .iter()
            .map(|&i| match cells[i] {
                "" => Ok(f64::NAN),
                c => c.parse::<f64>().map_err(|_| {
                    anyhow!(
                        "{}:{}: column `{}` is not a number (`{c}`)",
                        path.display(),
                        n + 2,
                        header[i]
                    )
                }),
            })
            .collect::<anyhow::Result<Vec<f64>>>()?;
        if n.is_multiple_of(every) {
            rows.push(row);
            pending = None;
        } else {
            pending = Some(row);
        }
    }
    rows.extend(pending);
    Ok(rows)
}

fn read_with(path: &Path, max_frames: Option<usize>, finite: bool) -> anyhow::Result<Vec<Frame>> {
    let every = match max_frames {
        Some(m) if m > 0 => open_with_header(path)?.1.count().div_ceil(m).max(1),
        _ => 1,
    };
    let mut frames = Vec::new();
    let mut pending: Option<Frame> = None;
    let mut n = 0usize;
    frames_with(path, finite, |frame| {
        if n.is_multiple_of(every) {
            frames.push(frame);
            pending = None;
        } else {
            pending = Some(frame);
        }
        n += 1;
        Ok(())
    })?;
    frames.extend(pending);
    Ok(frames)
}

/// Reads a `timeseries.csv` row by row, calling `f` with each frame in order (nothing is
/// kept: memory does not depend on the file's length); the checks of [`read`]. An error from
/// `f` ends the reading and is returned. The number of rows read.
pub fn for_each_frame(
    path: &Path,
    f: impl FnMut(Frame) -> anyhow::Result<()>,
) -> anyhow::Result<usize> {
    frames_with(path, true, f)
}

/// [`for_each_frame`], refusing cells that are not finite when `finite`, else reading them as
/// NaN (see [`read_for_plots`]).
fn frames_with(
    path: &Path,
    finite: bool,
    mut f: impl FnMut(Frame) -> anyhow::Result<()>,
) -> anyhow::Result<usize> {
    let (header, lines) = open_with_header(path)?;
    let names: Vec<&str> = header.split(',').collect();
    // A header of any of the column sets, with the onboard columns of the sensors whose
    // columns it holds (the onboard columns are not read back).
    let sensors = SensorSet::from_columns(&names);
    let set = ColumnSet::ALL
        .into_iter()
        .map(|set| set.with_sensors(sensors))
        .find(|set| names == columns_for(*set))
        .unwrap_or_default();
    let with_speeds = set.rotor_speeds;
    let expected = columns_for(set);
    if names != expected.iter().map(String::as_str).collect::<Vec<_>>() {
        return Err(anyhow!(
            "{}: header does not match the timeseries format of this uam version",
            path.display()
        ));
    }
    let layout = Layout { names: expected };
    let col = |name: &str| layout.at(name);
    let (time, q0, qd0) = (col("time"), col("x"), col("x_des"));
    let (ee0, eed0, u0) = (col("x_e"), col("x_e_des"), col("F1"));
    let (dist0, wind0, pay0) = (col("dist_x"), col("wind_x"), col("payload_x"));
    let (contact, gripper, saturated) = (col("contact_force"), col("gripper"), col("saturated"));
    let meas0 = col("meas_x");
    let speeds0 = with_speeds.then(|| col(ROTOR_SPEEDS[0]));
    let dist_true0 = set.disturbance.then(|| col("dist_true_x"));
    let width = layout.names.len();
    let mut rows = 0;
    for (n, line) in lines.enumerate() {
        let line = line.with_context(|| format!("cannot read {}", path.display()))?;
        let row = n + 2;
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != width {
            return Err(anyhow!(
                "{}:{row}: {} columns, expected {width} (a truncated file?)",
                path.display(),
                cells.len(),
            ));
        }
        let num = |i: usize| -> anyhow::Result<f64> {
            match cells[i].parse::<f64>() {
                Ok(v) if v.is_finite() || !finite => Ok(v),
                Err(_) if !finite && cells[i].is_empty() => Ok(f64::NAN),
                Ok(_) => Err(anyhow!(
                    "{}:{row}: column `{}` is not finite ({})",
                    path.display(),
                    layout.names[i],
                    cells[i]
                )),
                Err(_) => Err(anyhow!(
                    "{}:{row}: column `{}` is not a number (`{}`)",
                    path.display(),
                    layout.names[i],
                    cells[i]
                )),
            }
        };
        let v8 = |at: usize| -> anyhow::Result<Vector8> {
            let mut v = Vector8::zeros();
            for k in 0..8 {
                v[k] = num(at + k)?;
            }
            Ok(v)
        };
        let v3 = |at: usize| -> anyhow::Result<Vector3<f64>> {
            Ok(Vector3::new(num(at)?, num(at + 1)?, num(at + 2)?))
        };
        let mut u = Vector6::zeros();
        for k in 0..6 {
            u[k] = num(u0 + k)?;
        }
        let payload = if cells[pay0..pay0 + 7].iter().all(|c| c.is_empty()) {
            None
        } else {
            let q = UnitQuaternion::from_quaternion(Quaternion::new(
                num(pay0 + 3)?,
                num(pay0 + 4)?,
                num(pay0 + 5)?,
                num(pay0 + 6)?,
            ));
            Some(Transform::new(
                q.to_rotation_matrix().into_inner(),
                v3(pay0)?,
            ))
        };
        let frame = Frame {
            time: num(time)?,
            q: v8(q0)?,
            q_des: v8(qd0)?,
            ee_position: v3(ee0)?,
            ee_euler: v3(ee0 + 3)?,
            ee_position_des: v3(eed0)?,
            ee_euler_des: v3(eed0 + 3)?,
            u,
            disturbance: v8(dist0)?,
            disturbance_true: match dist_true0 {
                Some(at) if !cells[at..at + 8].iter().all(|c| c.is_empty()) => Some(v8(at)?),
                _ => None,
            },
            wind_force: v3(wind0)?,
            payload,
            contact_force: if cells[contact].is_empty() {
                None
            } else {
                Some(num(contact)?)
            },
            gripper: num(gripper)?,
            saturated: num(saturated)? != 0.0,
            measured: {
                let mut m = [0.0; 19];
                for (k, v) in m.iter_mut().enumerate() {
                    *v = num(meas0 + k)?;
                }
                Measurement::from_signals(num(time)?, &m)
            },
            onboard: None,
            rotor_speeds: match speeds0 {
                Some(at) if !cells[at..at + 8].iter().all(|c| c.is_empty()) => {
                    let mut v = [0.0; 8];
                    for (k, x) in v.iter_mut().enumerate() {
                        *x = num(at + k)?;
                    }
                    Some(RotorSpeeds {
                        commanded: [v[0], v[1], v[2], v[3]],
                        actual: [v[4], v[5], v[6], v[7]],
                    })
                }
                _ => None,
            },
            // The force columns are not read back.
            force: None,
        };
        f(frame)?;
        rows += 1;
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(t: f64) -> Frame {
        Frame {
            time: t,
            q: Vector8::from_fn(|i, _| t + i as f64),
            q_des: Vector8::from_fn(|i, _| -t - i as f64),
            gripper: 0.01,
            ee_position: Vector3::new(t, 2.0, 3.0),
            ee_euler: Vector3::new(0.1, 0.2, 0.3),
            ee_position_des: Vector3::new(1.0, 2.0, t),
            ee_euler_des: Vector3::new(0.3, 0.2, 0.1),
            u: Vector6::from_fn(|i, _| i as f64 * 0.5),
            disturbance: Vector8::from_fn(|i, _| i as f64 * 1e-3),
            disturbance_true: None,
            wind_force: Vector3::new(0.1, -0.2, 0.0),
            payload: (t > 0.5)
                .then(|| Transform::new(nalgebra::Matrix3::identity(), Vector3::new(t, 0.0, 1.0))),
            contact_force: (t > 0.3).then_some(t * 2.0),
            saturated: t > 1.0,
            measured: Measurement::from_signals(t, &std::array::from_fn(|i| t - i as f64 * 0.25)),
            onboard: None,
            rotor_speeds: None,
            force: None,
        }
    }

    fn tmp(name: &str) -> PathBuf {
        std::env::temp_dir().join(format!("uam-ts-{}-{name}.csv", std::process::id()))
    }

    #[test]
    fn frames_read_back_bit_identical_by_column_name() {
        let frames: Vec<Frame> = (0..20).map(|k| frame(k as f64 * 0.1)).collect();
        let p = tmp("roundtrip");
        write(&p, &frames).unwrap();
        assert_eq!(read(&p, None).unwrap(), frames);
        let _ = std::fs::remove_file(p);
    }

    /// The onboard sensors of `scenes/onboard.toml`: the IMU, mocap, the encoders.
    fn mocap_sensors() -> SensorSet {
        uam_model::onboard::SensorsConfig {
            mocap: Some(uam_model::onboard::MocapConfig::default()),
            ..Default::default()
        }
        .configured()
    }

    const ONBOARD: ColumnSet = ColumnSet {
        rotor_speeds: false,
        onboard: Some(SensorSet::EMPTY),
        disturbance: false,
        force: false,
        wrench: false,
    };

    fn onboard_record(t: f64, with_pose: bool) -> OnboardFrame {
        use uam_model::readings::{Estimate, ImuSample, PoseSample, PoseSourceKind, Sample};
        let v = |a: f64| Vector3::new(a, a + 0.5, a - 0.5);
        OnboardFrame {
            estimate: Estimate {
                time: t,
                valid: t > 0.2,
                position: v(t),
                velocity: v(0.1),
                attitude: UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
                gyro_bias: v(1e-3),
                accel_bias: v(1e-2),
                position_std: v(1.0),
                velocity_std: v(2.0),
                attitude_std: v(3.0),
                gyro_bias_std: v(4.0),
                accel_bias_std: v(5.0),
                joint_positions: nalgebra::Vector2::new(1.0, 2.0),
                joint_velocities: nalgebra::Vector2::new(0.1, 0.2),
                pv_covariance: [[0.0; 6]; 6],
                attitude_covariance: nalgebra::Matrix3::identity(),
            },
            imu: ImuSample {
                time: t,
                gyro: v(0.01),
                accel: v(9.81),
            },
            sensors: mocap_sensors(),
            latest: [
                None,
                with_pose.then_some(Sample::Pose(PoseSample {
                    source: PoseSourceKind::Mocap,
                    time: t - 0.01,
                    arrival: t,
                    position: v(t),
                    position_std: v(1e-3),
                    attitude: Some(UnitQuaternion::identity()),
                    attitude_std: v(1e-3),
                    velocity: None,
                    velocity_std: v(0.0),
                    quality: None,
                })),
                None,
                None,
                None,
                None,
                None,
                None,
            ],
            gyro_bias: v(2e-3),
            accel_bias: v(2e-2),
            true_velocity: v(0.2),
        }
    }

    #[test]
    fn onboard_runs_add_their_columns_and_still_read_back() {
        let frames: Vec<Frame> = (0..10)
            .map(|k| {
                let t = k as f64 * 0.1;
                Frame {
                    onboard: Some(onboard_record(t, k > 2)),
                    ..frame(t)
                }
            })
            .collect();
        let mut n = 0;
        let set = ONBOARD.with_sensors(mocap_sensors());
        for_each_onboard_value(frames[5].onboard.as_ref(), mocap_sensors(), |_| n += 1);
        assert_eq!(n, onboard_columns(mocap_sensors()).len());
        let p = tmp("onboard");
        let mut w = Writer::create_with(&p, set).unwrap();
        for f in &frames {
            w.write(f).unwrap();
        }
        w.finish().unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next().unwrap(), columns_for(set).join(","));
        let header = columns_for(set);
        let at = |name: &str| header.iter().position(|c| c == name).unwrap();
        for (k, line) in lines.enumerate() {
            let cells: Vec<&str> = line.split(',').collect();
            assert_eq!(cells.len(), header.len());
            // 3-sigma columns are three stds; no pose before the fourth row.
            assert_eq!(cells[at("est_vy_3sigma")], "7.5");
            assert_eq!(cells[at("meas_pose_x")].is_empty(), k <= 2);
            assert!(cells[at("meas_enc_theta1")].is_empty());
        }
        // Read back: the paper columns as written, the onboard ones left out.
        let back = read(&p, None).unwrap();
        let paper: Vec<Frame> = frames
            .iter()
            .map(|f| Frame {
                onboard: None,
                ..*f
            })
            .collect();
        assert_eq!(back, paper);
        let _ = std::fs::remove_file(p);
    }

    /// A run with actuator dynamics: 8 more columns at the end, empty in the first row (no
    /// period yet), read back as they were; the other columns as in a run without them.
    #[test]
    fn rotor_speed_columns_read_back_and_are_absent_without_dynamics() {
        let frames: Vec<Frame> = (0..20)
            .map(|k| Frame {
                rotor_speeds: (k > 0).then(|| RotorSpeeds {
                    commanded: std::array::from_fn(|j| 400.0 + k as f64 + j as f64 * 0.1),
                    actual: std::array::from_fn(|j| 399.0 + k as f64 - j as f64 * 0.1),
                }),
                ..frame(k as f64 * 0.1)
            })
            .collect();
        let p = tmp("speeds");
        write(&p, &frames).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        let header = text.lines().next().unwrap();
        assert_eq!(header, columns_with(true).join(","));
        assert!(
            header.ends_with(
                "omega1_cmd,omega2_cmd,omega3_cmd,omega4_cmd,omega1,omega2,omega3,omega4"
            )
        );
        assert!(text.lines().nth(1).unwrap().ends_with(",,,,,,,,"));
        assert_eq!(read(&p, None).unwrap(), frames);
        let plain: Vec<Frame> = frames
            .iter()
            .map(|f| Frame {
                rotor_speeds: None,
                force: None,
                ..*f
            })
            .collect();
        write(&p, &plain).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        assert_eq!(text.lines().next().unwrap(), columns().join(","));
        assert_eq!(read(&p, None).unwrap(), plain);
        let _ = std::fs::remove_file(p);
    }

    /// A run that measures the true disturbance: 8 more columns last, empty in the first row,
    /// read back as written, and told apart from the rotor speeds' 8 columns by name.
    #[test]
    fn true_disturbance_columns_read_back_and_are_told_from_rotor_speeds() {
        let frames: Vec<Frame> = (0..20)
            .map(|k| Frame {
                disturbance_true: (k > 0).then(|| Vector8::from_fn(|i, _| k as f64 - i as f64)),
                ..frame(k as f64 * 0.1)
            })
            .collect();
        let p = tmp("dist-true");
        write(&p, &frames).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        let header = text.lines().next().unwrap();
        assert!(
            header.ends_with(",dist_true_theta1,dist_true_theta2"),
            "{header}"
        );
        assert_eq!(
            header.split(',').count(),
            columns_with(true).len(),
            "as wide as the rotor speeds' set"
        );
        assert!(text.lines().nth(1).unwrap().ends_with(",,,,,,,,"));
        assert_eq!(read(&p, None).unwrap(), frames);
        let _ = std::fs::remove_file(p);
    }

    #[test]
    fn decimated_reads_keep_the_first_and_last_rows_within_the_bound() {
        let frames: Vec<Frame> = (0..1001).map(|k| frame(k as f64 * 1e-3)).collect();
        let p = tmp("decimated");
        write(&p, &frames).unwrap();
        let d = read(&p, Some(100)).unwrap();
        assert!(d.len() <= 101, "{}", d.len());
        assert_eq!(d.first(), frames.first());
        assert_eq!(d.last(), frames.last());
        let _ = std::fs::remove_file(p);
    }

    #[test]
    fn non_finite_and_short_rows_are_refused_naming_row_and_column() {
        let p = tmp("bad");
        write(&p, &[frame(0.0), frame(0.1)]).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        let mut cells: Vec<String> = lines[2].split(',').map(String::from).collect();
        let z = columns().iter().position(|c| c == "z").unwrap();
        cells[z] = "NaN".into();
        lines[2] = cells.join(",");
        std::fs::write(&p, lines.join("\n")).unwrap();
        let e = read(&p, None).unwrap_err().to_string();
        assert!(e.contains(":3: column `z` is not finite"), "{e}");
        std::fs::write(&p, format!("{}\n{}\n1,2", lines[0], lines[1])).unwrap();
        let e = read(&p, None).unwrap_err().to_string();
        assert!(e.contains(":3: 2 columns"), "{e}");
        let _ = std::fs::remove_file(p);
    }
}
