//! Controller settings (TOML `[controller]` of a scene), with working defaults and validation.
//!
//! Arrays of 8 are per coordinate, in the order of `q`: x, y, z, psi, theta, phi, theta1,
//! theta2. The paper gives no values for the DOB bandwidths or the FLC scaling factors; the
//! defaults come from one design procedure, stated in [`FuzzyGains::design`]: each outer loop
//! is designed as a second-order loop (natural frequency, damping) with a saturation level for
//! its commanded acceleration.

use serde::{Deserialize, Serialize};
use uam_model::{Dynamics, SharedRobot, Vector8};

use crate::error::ControlError;
use crate::fuzzy;

pub use uam_model::record::COORDINATES;

/// Which outer loop runs on the shared observer and allocation: the one registration point of
/// a controller. Comparisons, tables and plots iterate over [`ControllerKind::ALL`] (or the
/// kinds a command names) and read a kind's [`name`](ControllerKind::name),
/// [`label`](ControllerKind::label) and [`short`](ControllerKind::short) from here; they never
/// name a kind.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// Disturbance observer + Mamdani fuzzy outer loop (the paper's DOb-FLC).
    DobFlc,
    /// Disturbance observer + PD outer loop (the paper's DOb-PD baseline).
    DobPd,
    /// Disturbance observer + the task-space law of [`crate::task_space`]: the tool pose fed
    /// back through the whole robot's differential kinematics at the measured attitude.
    DobTask,
    /// Test-only (feature `test-controllers`): [`crate::test_controllers`]'s DOb-PD with its
    /// natural frequencies divided by sqrt 2, there to prove that a third kind needs no change
    /// in the comparisons.
    #[cfg(feature = "test-controllers")]
    DobPdSlow,
}

/// Which gains an outer loop reads (and `uam tune` tunes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GainFamily {
    /// The FLC's scaling factors ([`FuzzyGains`]).
    Fuzzy,
    /// PD gains ([`PdGains`]).
    Pd,
}

impl ControllerKind {
    /// Every kind, in the order of reports and of the plots' colours.
    pub const ALL: &'static [ControllerKind] = &[
        ControllerKind::DobFlc,
        ControllerKind::DobPd,
        ControllerKind::DobTask,
        #[cfg(feature = "test-controllers")]
        ControllerKind::DobPdSlow,
    ];

    /// The paper's comparison: DOb-FLC against its baseline DOb-PD (the baseline last).
    pub const PAPER_PAIR: [ControllerKind; 2] = [ControllerKind::DobFlc, ControllerKind::DobPd];

    /// The kebab-case name (`dob-flc`, `dob-pd`, `dob-task`).
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::DobFlc => "dob-flc",
            ControllerKind::DobPd => "dob-pd",
            ControllerKind::DobTask => "dob-task",
            #[cfg(feature = "test-controllers")]
            ControllerKind::DobPdSlow => "dob-pd-slow",
        }
    }

    /// Whether the kind exists for tests only (feature `test-controllers`): not offered to users.
    pub fn is_test_only(self) -> bool {
        match self {
            ControllerKind::DobFlc | ControllerKind::DobPd | ControllerKind::DobTask => false,
            #[cfg(feature = "test-controllers")]
            ControllerKind::DobPdSlow => true,
        }
    }

    /// The name in prose (`DOb-FLC`).
    pub fn label(self) -> &'static str {
        match self {
            ControllerKind::DobFlc => "DOb-FLC",
            ControllerKind::DobPd => "DOb-PD",
            ControllerKind::DobTask => "DOb-Task",
            #[cfg(feature = "test-controllers")]
            ControllerKind::DobPdSlow => "DOb-PD-slow",
        }
    }

    /// The short name of the outer loop (`FLC`), in column headings.
    pub fn short(self) -> &'static str {
        match self {
            ControllerKind::DobFlc => "FLC",
            ControllerKind::DobPd => "PD",
            ControllerKind::DobTask => "Task",
            #[cfg(feature = "test-controllers")]
            ControllerKind::DobPdSlow => "PD-slow",
        }
    }

    /// Which gains its outer loop reads.
    pub fn family(self) -> GainFamily {
        match self {
            ControllerKind::DobFlc => GainFamily::Fuzzy,
            ControllerKind::DobPd => GainFamily::Pd,
            // The task-space law reads the PD gains (see `crate::task_space::gains`).
            ControllerKind::DobTask => GainFamily::Pd,
            #[cfg(feature = "test-controllers")]
            ControllerKind::DobPdSlow => GainFamily::Pd,
        }
    }

    /// The coordinates (indices into `q`) whose gains of its [`family`](Self::family) it
    /// reads, and `uam tune` tunes: every one, but for `dob-task`, whose task-space law
    /// replaces theta1's and theta2's loops (it reads x's, y's, z's and psi's gains for the
    /// tool's rows, `crate::task_space::gains`, and theta's and phi's for the attitude loops).
    pub fn gain_coordinates(self) -> &'static [usize] {
        match self {
            ControllerKind::DobTask => &[0, 1, 2, 3, 4, 5],
            _ => &[0, 1, 2, 3, 4, 5, 6, 7],
        }
    }

    /// Its position in [`ControllerKind::ALL`] (which colour the plots give it).
    pub fn index(self) -> usize {
        ControllerKind::ALL
            .iter()
            .position(|k| *k == self)
            .unwrap_or(0)
    }

    /// Parses a kebab-case name.
    pub fn parse(s: &str) -> Option<Self> {
        ControllerKind::ALL.iter().copied().find(|k| k.name() == s)
    }

    /// The names of every kind offered to users (not the test-only ones), for error messages:
    /// `dob-flc, dob-pd, dob-task`.
    pub fn names() -> String {
        ControllerKind::ALL
            .iter()
            .filter(|k| !k.is_test_only())
            .map(|k| k.name())
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The `[controller]` section.
///
/// Every controller shares `observer` and `attitude`; `dob-pd` uses `pd` if given, else the PD
/// gains that equal the FLC's small-signal slope at the origin (so the two agree near zero
/// error): `kp = K_u K_e du/de(0)`, `kd = K_u K_de du/dde(0)`. `dob-task` reads the same PD
/// gains (mapped onto the tool's rows by `crate::task_space::gains`) and takes its
/// acceleration limits from the FLC's `k_u`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ControllerConfig {
    /// `dob-flc`, `dob-pd` or `dob-task`.
    #[serde(rename = "type")]
    pub kind: ControllerKind,
    /// Disturbance observer.
    #[serde(default)]
    pub observer: ObserverConfig,
    /// FLC scaling factors.
    #[serde(default)]
    pub fuzzy: FuzzyGains,
    /// PD gains of the baseline (default: matched to the FLC at the origin).
    #[serde(default)]
    pub pd: Option<PdGains>,
    /// Attitude reference generation.
    #[serde(default)]
    pub attitude: AttitudeConfig,
    /// The force loop's admittance (read only where the scene has a contact task, `[force]`).
    #[serde(
        default,
        skip_serializing_if = "crate::force_control::AdmittanceConfig::is_default"
    )]
    pub force: crate::force_control::AdmittanceConfig,
    /// The task-space law's options (read by `dob-task` only).
    #[serde(
        default,
        skip_serializing_if = "crate::task_space::TaskConfig::is_default"
    )]
    pub task: crate::task_space::TaskConfig,
}

impl ControllerConfig {
    /// Defaults for `kind`.
    pub fn new(kind: ControllerKind) -> Self {
        Self {
            kind,
            observer: ObserverConfig::default(),
            fuzzy: FuzzyGains::default(),
            pd: None,
            attitude: AttitudeConfig::default(),
            force: Default::default(),
            task: Default::default(),
        }
    }

    /// The PD gains the baseline uses.
    pub fn pd_gains(&self) -> PdGains {
        self.pd.clone().unwrap_or_else(|| self.fuzzy.matched_pd())
    }

    /// Checks every number; the error names the field.
    pub fn validate(&self) -> Result<(), ControlError> {
        positive("observer.bandwidth", &self.observer.bandwidth)?;
        if let Some(m) = &self.observer.nominal_inertia {
            positive("observer.nominal_inertia", m)?;
        }
        positive("fuzzy.k_e", &self.fuzzy.k_e)?;
        positive("fuzzy.k_de", &self.fuzzy.k_de)?;
        positive("fuzzy.k_u", &self.fuzzy.k_u)?;
        if let Some(pd) = &self.pd {
            non_negative("pd.kp", &pd.kp)?;
            non_negative("pd.kd", &pd.kd)?;
        }
        self.force.validate()?;
        let a = &self.attitude;
        if !(a.max_tilt.is_finite() && a.max_tilt > 0.0 && a.max_tilt < 1.4) {
            return Err(invalid(
                "attitude.max_tilt",
                format!("{} must be in (0, 1.4) rad", a.max_tilt),
            ));
        }
        if !(a.filter_frequency.is_finite() && a.filter_frequency > 0.0) {
            return Err(invalid(
                "attitude.filter_frequency",
                format!("{} Hz must be finite and > 0", a.filter_frequency),
            ));
        }
        Ok(())
    }
}

fn invalid(field: &str, detail: String) -> ControlError {
    ControlError::InvalidConfig {
        field: field.to_string(),
        detail,
    }
}

fn positive(field: &str, v: &[f64; 8]) -> Result<(), ControlError> {
    for (i, x) in v.iter().enumerate() {
        if !(x.is_finite() && *x > 0.0) {
            return Err(invalid(
                &format!("{field}[{i}] ({})", COORDINATES[i]),
                format!("{x} must be finite and > 0"),
            ));
        }
    }
    Ok(())
}

fn non_negative(field: &str, v: &[f64; 8]) -> Result<(), ControlError> {
    for (i, x) in v.iter().enumerate() {
        if !(x.is_finite() && *x >= 0.0) {
            return Err(invalid(
                &format!("{field}[{i}] ({})", COORDINATES[i]),
                format!("{x} must be finite and >= 0"),
            ));
        }
    }
    Ok(())
}

/// The observer's settings.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ObserverConfig {
    /// Low-pass bandwidths g_i (rad/s); default [`DEFAULT_BANDWIDTH`] (so a scene may set
    /// `q_filter` alone).
    #[serde(
        default = "default_bandwidth",
        deserialize_with = "uam_model::fixed_len::exact"
    )]
    pub bandwidth: [f64; 8],
    /// Nominal inertias M_n (kg, kg m^2); default: the diagonal of M(q) at hover with the arm
    /// hanging and no payload (the payload only adds inertia, so M_n stays below M).
    #[serde(default, deserialize_with = "uam_model::fixed_len::exact_opt")]
    pub nominal_inertia: Option<[f64; 8]>,
    /// The Q-filter of every coordinate (default: the paper's first order).
    #[serde(default, skip_serializing_if = "QFilter::is_first_order")]
    pub q_filter: QFilter,
}

/// The observer's Q-filter (`[controller.observer] q_filter`), both with the bandwidths `g_i`.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum QFilter {
    /// `g/(s + g)`: the paper's (`crate::observer`); a ramp is estimated with lag `1/g`.
    #[default]
    FirstOrder,
    /// `(2 g s + g^2)/(s + g)^2`: type 2, a ramp without steady lag (`crate::observer_ramp`).
    Ramp,
}

impl QFilter {
    /// Whether it is the default.
    pub fn is_first_order(&self) -> bool {
        *self == QFilter::FirstOrder
    }
}

/// The observer's default bandwidths g_i (rad/s), per coordinate of `q`.
pub const DEFAULT_BANDWIDTH: [f64; 8] = [25.0, 25.0, 25.0, 40.0, 60.0, 60.0, 60.0, 60.0];

fn default_bandwidth() -> [f64; 8] {
    DEFAULT_BANDWIDTH
}

impl Default for ObserverConfig {
    fn default() -> Self {
        Self {
            bandwidth: DEFAULT_BANDWIDTH,
            nominal_inertia: None,
            q_filter: QFilter::FirstOrder,
        }
    }
}

impl ObserverConfig {
    /// `M_n` for `robot`: the configured values or the hover diagonal (the robot shared if
    /// given as an `Arc`).
    pub fn nominal_for(&self, robot: impl SharedRobot) -> Vector8 {
        match &self.nominal_inertia {
            Some(m) => Vector8::from_column_slice(m),
            None => {
                let m = Dynamics::new(robot).mass_matrix(&hover_q());
                Vector8::from_fn(|i, _| m[(i, i)])
            }
        }
    }
}

/// The hover configuration used for nominal values: level, arm hanging straight down.
pub fn hover_q() -> Vector8 {
    let mut q = Vector8::zeros();
    q[6] = std::f64::consts::FRAC_PI_2;
    q
}

/// Scaling factors of the eight FLCs: `a_cmd = q_dd_ref + K_u FLC(K_e e, K_de de)`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FuzzyGains {
    /// Error scaling K_e (1/m, 1/rad).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub k_e: [f64; 8],
    /// Error-rate scaling K_de (s/m, s/rad).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub k_de: [f64; 8],
    /// Output scaling K_u (m/s^2, rad/s^2).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub k_u: [f64; 8],
}

/// One loop's design targets for [`FuzzyGains::design`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopDesign {
    /// Natural frequency of the small-signal loop (rad/s).
    pub omega: f64,
    /// Damping ratio of the small-signal loop.
    pub zeta: f64,
    /// Largest commanded acceleration (m/s^2 or rad/s^2).
    pub max_acceleration: f64,
}

/// What a loop design needs of the normalized FLC: its slopes at the origin along each input
/// and its largest output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlcShape {
    /// `du/de` at the origin.
    pub slope_e: f64,
    /// `du/dde` at the origin.
    pub slope_de: f64,
    /// The largest output, `u(1, 1)` (5/6).
    pub u_max: f64,
}

impl FlcShape {
    /// Those of [`crate::fuzzy`] (Table 1).
    pub fn of_table_1() -> Self {
        let (slope_e, slope_de) = fuzzy::origin_slopes();
        Self {
            slope_e,
            slope_de,
            u_max: fuzzy::evaluate(1.0, 1.0),
        }
    }

    /// The scalings `(K_e, K_de, K_u)` of one loop: `K_u = a_max / u_max`, then `K_e`, `K_de`
    /// so that the small-signal slopes give `kp = omega^2`, `kd = 2 zeta omega`.
    pub fn scalings(&self, d: &LoopDesign) -> (f64, f64, f64) {
        let k_u = d.max_acceleration / self.u_max;
        (
            d.omega * d.omega / (k_u * self.slope_e),
            2.0 * d.zeta * d.omega / (k_u * self.slope_de),
            k_u,
        )
    }
}

/// The default loop designs, per coordinate (x, y, z, psi, theta, phi, theta1, theta2).
pub const DEFAULT_DESIGN: [LoopDesign; 8] = [
    LoopDesign {
        omega: 2.0,
        zeta: 0.9,
        max_acceleration: 3.0,
    },
    LoopDesign {
        omega: 2.0,
        zeta: 0.9,
        max_acceleration: 3.0,
    },
    LoopDesign {
        omega: 3.0,
        zeta: 0.9,
        max_acceleration: 4.0,
    },
    LoopDesign {
        omega: 4.0,
        zeta: 0.9,
        max_acceleration: 8.0,
    },
    LoopDesign {
        omega: 16.0,
        zeta: 0.8,
        max_acceleration: 80.0,
    },
    LoopDesign {
        omega: 16.0,
        zeta: 0.8,
        max_acceleration: 80.0,
    },
    LoopDesign {
        omega: 12.0,
        zeta: 0.9,
        max_acceleration: 60.0,
    },
    LoopDesign {
        omega: 12.0,
        zeta: 0.9,
        max_acceleration: 60.0,
    },
];

impl FuzzyGains {
    /// Scaling factors from loop designs: `K_u = a_max / u_max` (u_max = 5/6), then `K_e`, `K_de`
    /// so that the FLC's small-signal slopes give `kp = omega^2`, `kd = 2 zeta omega`.
    pub fn design(designs: &[LoopDesign; 8]) -> Self {
        let shape = FlcShape::of_table_1();
        let mut g = Self {
            k_e: [0.0; 8],
            k_de: [0.0; 8],
            k_u: [0.0; 8],
        };
        for (i, d) in designs.iter().enumerate() {
            (g.k_e[i], g.k_de[i], g.k_u[i]) = shape.scalings(d);
        }
        g
    }

    /// The PD gains equal to this FLC's slope at the origin.
    pub fn matched_pd(&self) -> PdGains {
        let (se, sde) = fuzzy::origin_slopes();
        PdGains {
            kp: std::array::from_fn(|i| self.k_u[i] * self.k_e[i] * se),
            kd: std::array::from_fn(|i| self.k_u[i] * self.k_de[i] * sde),
        }
    }
}

impl Default for FuzzyGains {
    fn default() -> Self {
        Self::design(&DEFAULT_DESIGN)
    }
}

/// Gains of the PD baseline: `a_cmd = q_dd_ref + kp e + kd de`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PdGains {
    /// Proportional gains (1/s^2).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub kp: [f64; 8],
    /// Derivative gains (1/s).
    #[serde(deserialize_with = "uam_model::fixed_len::exact")]
    pub kd: [f64; 8],
}

/// How the attitude references are formed from Eq. 33-34.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct AttitudeConfig {
    /// Largest desired roll or pitch (rad).
    pub max_tilt: f64,
    /// Natural frequency of the command filter that smooths phi_des, theta_des and gives
    /// their rates and accelerations (rad/s).
    pub filter_frequency: f64,
}

impl Default for AttitudeConfig {
    fn default() -> Self {
        Self {
            max_tilt: 0.5,
            filter_frequency: 40.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_observer_table_may_set_the_q_filter_alone() {
        let c: ObserverConfig = toml::from_str("q_filter = \"ramp\"").unwrap();
        assert_eq!(c.q_filter, QFilter::Ramp);
        assert_eq!(c.bandwidth, DEFAULT_BANDWIDTH);
        assert_eq!(c.nominal_inertia, None);
        let e = toml::from_str::<ObserverConfig>("bandwidth = [1.0]").unwrap_err();
        assert!(
            e.to_string().contains("expected an array of length 8"),
            "{e}"
        );
    }
}
