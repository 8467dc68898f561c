//! Settings of [`super::AnyRobotController`]: a bandwidth per coordinate group, from which the
//! PD gains follow by the nominal inertia, the observer's bandwidths, the cascade's tilt limit
//! and command filter, and the allocation's priorities.

use super::gains::NamedBandwidths;
use super::task_space::TaskOptions;
use crate::allocation_wls::WlsConfig;
use crate::error::ControlError;

/// The outer law that makes the inner loop's reference accelerations.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum OuterLaw {
    /// A PD per coordinate toward the coordinate reference (DOb-PD; the default).
    #[default]
    Joint,
    /// The paper's fuzzy logic controller per coordinate toward the coordinate reference,
    /// the cascade's roll and pitch loops included (DOb-FLC; [`super::fuzzy_loops`]): its
    /// small-signal slopes the PD's of the same bandwidths, its output saturating at
    /// [`AnyRobotConfig::max_acceleration`].
    Fuzzy,
    /// A frame's pose (the tool's) through the whole robot's Jacobian, the redundancy to a
    /// posture in the null space, within the joint limits ([`super::task_space`]; DOb-Task).
    Task(TaskOptions),
}

/// The inertia the inner loop turns the reference accelerations into generalized forces with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Nominal {
    /// The diagonal of the multibody mass matrix at the start state, `tau = M_n a + d_hat`,
    /// the observer's estimate holding everything else (gravity, Coriolis terms, the
    /// off-diagonal inertia; the default).
    #[default]
    Diagonal,
    /// The full model at the measured state, `tau = M(q) a + C(q, q_dot) q_dot + G(q) + d_hat`,
    /// the observer's estimate the residual of that model (its momentum `M(q) q_dot`;
    /// [`super::observer`]): the commanded accelerations are realized within a step where the
    /// model is exact and the allocation within its limits.
    Full,
}

/// One value per coordinate group: the base position (x, y, z), the base attitude (yaw,
/// pitch, roll) and the joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Groups {
    /// x, y, z.
    pub position: f64,
    /// psi, theta, phi.
    pub attitude: f64,
    /// Every joint coordinate.
    pub joints: f64,
}

impl Groups {
    /// The value of coordinate `i` (0..3 position, 3..6 attitude, 6.. joints).
    pub fn of(&self, i: usize) -> f64 {
        match i {
            0..=2 => self.position,
            3..=5 => self.attitude,
            _ => self.joints,
        }
    }

    fn check(&self, field: &str, unit: &str) -> Result<(), ControlError> {
        for (name, v) in [
            ("position", self.position),
            ("attitude", self.attitude),
            ("joints", self.joints),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ControlError::InvalidConfig {
                    field: format!("{field}.{name}"),
                    detail: format!("{v} must be a positive finite number ({unit})"),
                });
            }
        }
        Ok(())
    }
}

/// The closed-loop bandwidths of the PD loops by default (rad/s): position 3, attitude 15
/// (five times the position's, so the cascade's inner loop follows its reference), joints 10.
pub const DEFAULT_LOOP_BANDWIDTH: Groups = Groups {
    position: 3.0,
    attitude: 15.0,
    joints: 10.0,
};

/// The observer's bandwidths by default (rad/s): position 25, attitude 40, joints 40 (the
/// paper's `DEFAULT_BANDWIDTH` for x, y, z and yaw, below its 60 on the rest: the joints of
/// other robots are lighter than the paper's and their nominal inertia less exact).
pub const DEFAULT_OBSERVER_BANDWIDTH: Groups = Groups {
    position: 25.0,
    attitude: 40.0,
    joints: 40.0,
};

/// The largest accelerations of DOb-FLC's loops by default ([`OuterLaw::Fuzzy`]; m/s^2 on
/// the position, rad/s^2 on the attitude and the joints): the paper robot's designs
/// (`crate::config::DEFAULT_DESIGN`: 3-4 m/s^2 on the position, 80 rad/s^2 on roll and pitch,
/// 60 rad/s^2 on the joints), the position's at its z value (4) and the attitude's at roll and
/// pitch's (80, the cascade's inner loop).
pub const DEFAULT_MAX_ACCELERATION: Groups = Groups {
    position: 4.0,
    attitude: 80.0,
    joints: 60.0,
};

/// Settings of an [`super::AnyRobotController`].
///
/// The PD gains of coordinate `i` follow from its loop bandwidth `w` (rad/s) and the damping
/// ratio `zeta`: `a_cmd = q_dd_ref + w^2 e + 2 zeta w e_dot` (1/s^2, 1/s), and the generalized
/// force `tau_i = M_n,i a_cmd,i + d_hat_i`, so the gains in force units are `M_n,i w^2` and
/// `2 zeta M_n,i w`: the nominal inertia sizes them ([`super::AnyRobotController::gains`]).
#[derive(Debug, Clone, PartialEq)]
pub struct AnyRobotConfig {
    /// Closed-loop bandwidth of each group's PD loops (rad/s).
    pub loop_bandwidth: Groups,
    /// Loop bandwidths by group or coordinate name over [`Self::loop_bandwidth`] (rad/s;
    /// [`super::gains`], resolved against the robot at construction).
    pub loop_by_name: NamedBandwidths,
    /// Damping ratio of every PD loop (1 is critical).
    pub damping: f64,
    /// Bandwidth `g` of each group's observer filter `Q = g / (s + g)` (rad/s).
    pub observer_bandwidth: Groups,
    /// Observer bandwidths by group or coordinate name over [`Self::observer_bandwidth`].
    pub observer_by_name: NamedBandwidths,
    /// Largest acceleration each group's fuzzy loop asks (m/s^2, rad/s^2; read by
    /// [`OuterLaw::Fuzzy`] only).
    pub max_acceleration: Groups,
    /// Largest accelerations by group or coordinate name over [`Self::max_acceleration`].
    pub max_acceleration_by_name: NamedBandwidths,
    /// Largest desired roll or pitch of the under-actuated cascade (rad, in (0, pi/2)).
    pub max_tilt: f64,
    /// Natural frequency of the cascade's command filter on the desired roll and pitch (rad/s;
    /// [`crate::attitude::CommandFilter`]).
    pub filter_frequency: f64,
    /// The allocation's priorities and weights.
    pub allocation: WlsConfig,
    /// The outer law ([`OuterLaw::Joint`] by default).
    pub outer: OuterLaw,
    /// The inner loop's inertia ([`Nominal::Diagonal`] by default).
    pub inertia: Nominal,
}

impl Default for AnyRobotConfig {
    fn default() -> Self {
        Self {
            loop_bandwidth: DEFAULT_LOOP_BANDWIDTH,
            loop_by_name: NamedBandwidths::default(),
            damping: 1.0,
            observer_bandwidth: DEFAULT_OBSERVER_BANDWIDTH,
            observer_by_name: NamedBandwidths::default(),
            max_acceleration: DEFAULT_MAX_ACCELERATION,
            max_acceleration_by_name: NamedBandwidths::default(),
            max_tilt: 0.5,
            filter_frequency: 40.0,
            allocation: WlsConfig::default(),
            outer: OuterLaw::Joint,
            inertia: Nominal::Diagonal,
        }
    }
}

impl AnyRobotConfig {
    /// Every number in range, the first bad one named.
    pub fn check(&self) -> Result<(), ControlError> {
        self.loop_bandwidth.check("loop_bandwidth", "rad/s")?;
        self.observer_bandwidth
            .check("observer_bandwidth", "rad/s")?;
        self.loop_by_name.check("loop_bandwidth")?;
        self.observer_by_name.check("observer_bandwidth")?;
        self.max_acceleration
            .check("max_acceleration", "m/s^2 or rad/s^2")?;
        self.max_acceleration_by_name.check("max_acceleration")?;
        let bad = |field: &str, v: f64, detail: &str| ControlError::InvalidConfig {
            field: field.to_owned(),
            detail: format!("{v} {detail}"),
        };
        if !(self.damping.is_finite() && self.damping > 0.0) {
            return Err(bad(
                "damping",
                self.damping,
                "must be a positive finite ratio",
            ));
        }
        if !(self.max_tilt > 0.0 && self.max_tilt < std::f64::consts::FRAC_PI_2) {
            return Err(bad("max_tilt", self.max_tilt, "must lie in (0, pi/2) rad"));
        }
        if !(self.filter_frequency.is_finite() && self.filter_frequency > 0.0) {
            return Err(bad(
                "filter_frequency",
                self.filter_frequency,
                "must be a positive finite frequency (rad/s)",
            ));
        }
        if let OuterLaw::Task(t) = &self.outer {
            t.check()?;
        }
        self.allocation.check()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bad_number_is_refused_by_its_field() {
        assert!(AnyRobotConfig::default().check().is_ok());
        let mut c = AnyRobotConfig::default();
        c.loop_bandwidth.attitude = -1.0;
        let e = c.check().unwrap_err().to_string();
        assert!(e.contains("loop_bandwidth.attitude"), "{e}");
        let c = AnyRobotConfig {
            max_tilt: 2.0,
            ..AnyRobotConfig::default()
        };
        let e = c.check().unwrap_err().to_string();
        assert!(e.contains("max_tilt"), "{e}");
        let mut c = AnyRobotConfig::default();
        c.observer_bandwidth.joints = f64::NAN;
        let e = c.check().unwrap_err().to_string();
        assert!(e.contains("observer_bandwidth.joints"), "{e}");
        // The task law's options, by their field under `outer`.
        let task = |t: TaskOptions| AnyRobotConfig {
            outer: OuterLaw::Task(t),
            ..AnyRobotConfig::default()
        };
        assert!(task(TaskOptions::new(0)).check().is_ok());
        for (t, field) in [
            (
                TaskOptions {
                    damping: -1.0,
                    ..TaskOptions::new(0)
                },
                "outer.damping",
            ),
            (
                TaskOptions {
                    limit_margin: 0.5,
                    ..TaskOptions::new(0)
                },
                "outer.limit_margin",
            ),
            (
                TaskOptions {
                    orientation_bandwidth: 0.0,
                    ..TaskOptions::new(0)
                },
                "outer.orientation_bandwidth",
            ),
        ] {
            let e = task(t).check().unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
    }
}
