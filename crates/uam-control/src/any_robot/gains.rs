//! Bandwidths (and DOb-FLC's largest accelerations) keyed by name (issue 30, item 1): per coordinate group or per coordinate, by the
//! coordinate's name as the robot's model gives it ([`uam_model::multibody::Coordinates`]:
//! `x`, `y`, `z`, `psi`, `theta`, `phi`, then each moving URDF joint), resolved against the
//! robot a controller flies, so a table written for one robot is refused on another that lacks
//! one of its coordinates, naming it.
//!
//! A coordinate's value is, in this order of precedence: its own name's entry, its group's
//! entry (`position`: x, y, z; `attitude`: psi, theta, phi; `joints`: every joint), the
//! [`Groups`] default.

use nalgebra::DVector;

use super::config::Groups;
use crate::error::ControlError;

/// The names of the coordinate groups a table may key ([`Groups`]'s fields).
pub const GROUP_NAMES: [&str; 3] = ["position", "attitude", "joints"];

/// The group of coordinate `i` (0..3 position, 3..6 attitude, 6.. joints): a name of
/// [`GROUP_NAMES`].
pub fn group_of(i: usize) -> &'static str {
    match i {
        0..=2 => "position",
        3..=5 => "attitude",
        _ => "joints",
    }
}

/// Bandwidths by name (rad/s): each key a group of [`GROUP_NAMES`] or a coordinate of the
/// robot, in the order written (a name at most once).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NamedBandwidths(pub Vec<(String, f64)>);

/// What the values of the table `field` are, for messages.
fn what(field: &str) -> &'static str {
    match field {
        "max_acceleration" => "acceleration (m/s^2 or rad/s^2)",
        _ => "bandwidth (rad/s)",
    }
}

impl NamedBandwidths {
    /// No entry: every coordinate its group's default.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Every value a positive finite number and every name given once (`field` names the
    /// table in messages, e.g. `loop_bandwidth`); the names are checked against a robot by
    /// [`Self::resolve`].
    pub fn check(&self, field: &str) -> Result<(), ControlError> {
        for (k, (name, v)) in self.0.iter().enumerate() {
            if !(v.is_finite() && *v > 0.0) {
                return Err(ControlError::InvalidConfig {
                    field: format!("{field}.{name}"),
                    detail: format!("{v} must be a positive finite {}", what(field)),
                });
            }
            if self.0[..k].iter().any(|(n, _)| n == name) {
                return Err(ControlError::InvalidConfig {
                    field: format!("{field}.{name}"),
                    detail: "is given twice".into(),
                });
            }
        }
        Ok(())
    }

    /// The bandwidth of every coordinate of `coordinates` (the model's names, in order; the
    /// first six the base's), from `defaults` and this table's entries (see the module docs).
    /// A name that is neither a group nor one of `coordinates` is refused, naming it, the
    /// robot (`robot`) and its coordinates; so is a group name that is also a coordinate's
    /// (ambiguous).
    pub fn resolve(
        &self,
        field: &str,
        defaults: &Groups,
        coordinates: &[String],
        robot: &str,
    ) -> Result<DVector<f64>, ControlError> {
        self.check(field)?;
        let mut out = DVector::from_fn(coordinates.len(), |i, _| defaults.of(i));

        for (name, v) in &self.0 {
            if GROUP_NAMES.contains(&name.as_str()) {
                if name == "joints" && coordinates.len() <= 6 {
                    return Err(ControlError::InvalidConfig {
                        field: format!("{field}.{name}"),
                        detail: format!("robot `{robot}` has no joints"),
                    });
                }
                if coordinates.iter().any(|c| c == name) {
                    return Err(ControlError::InvalidConfig {
                        field: format!("{field}.{name}"),
                        detail: format!(
                            "`{name}` is both a coordinate group and a coordinate of robot \
                             `{robot}`: the table cannot tell which it means"
                        ),
                    });
                }
                for i in (0..coordinates.len()).filter(|&i| group_of(i) == name) {
                    out[i] = *v;
                }
            }
        }
        for (name, v) in &self.0 {
            if GROUP_NAMES.contains(&name.as_str()) {
                continue;
            }
            if coordinates.iter().filter(|c| *c == name).count() > 1 {
                return Err(ControlError::InvalidConfig {
                    field: format!("{field}.{name}"),
                    detail: format!(
                        "robot `{robot}` has two coordinates named `{name}` (a joint named as a \
                         base coordinate): the table cannot tell which it means"
                    ),
                });
            }
            match coordinates.iter().position(|c| c == name) {
                Some(i) => out[i] = *v,
                None => {
                    return Err(ControlError::InvalidConfig {
                        field: format!("{field}.{name}"),
                        detail: format!(
                            "robot `{robot}` has no coordinate `{name}` (its coordinates: {}; \
                             or a group: {}); were these gains written for another robot?",
                            coordinates.join(", "),
                            GROUP_NAMES.join(", ")
                        ),
                    });
                }
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(joints: &[&str]) -> Vec<String> {
        ["x", "y", "z", "psi", "theta", "phi"]
            .iter()
            .chain(joints)
            .map(|s| s.to_string())
            .collect()
    }

    fn table(entries: &[(&str, f64)]) -> NamedBandwidths {
        NamedBandwidths(entries.iter().map(|(n, v)| (n.to_string(), *v)).collect())
    }

    const D: Groups = Groups {
        position: 3.0,
        attitude: 15.0,
        joints: 10.0,
    };

    #[test]
    fn a_coordinate_overrides_its_group_whatever_the_order() {
        let c = names(&["shoulder", "elbow"]);
        let w = table(&[
            ("elbow", 7.0),
            ("joints", 12.0),
            ("z", 4.0),
            ("position", 2.0),
        ])
        .resolve("loop_bandwidth", &D, &c, "r")
        .unwrap();
        assert_eq!(w.as_slice(), &[2.0, 2.0, 4.0, 15.0, 15.0, 15.0, 12.0, 7.0]);
        let w = NamedBandwidths::default()
            .resolve("loop_bandwidth", &D, &c, "r")
            .unwrap();
        assert_eq!(w.as_slice(), &[3.0, 3.0, 3.0, 15.0, 15.0, 15.0, 10.0, 10.0]);
    }

    #[test]
    fn a_name_of_another_robot_is_refused_by_name() {
        let c = names(&["joint_1", "joint_2"]);
        let e = table(&[("z", 4.0), ("extension", 9.0)])
            .resolve("loop_bandwidth", &D, &c, "aerial_manipulator")
            .unwrap_err()
            .to_string();
        assert!(e.contains("loop_bandwidth.extension"), "{e}");
        assert!(
            e.contains("robot `aerial_manipulator` has no coordinate `extension`"),
            "{e}"
        );
        assert!(e.contains("joint_1, joint_2"), "{e}");
    }

    #[test]
    fn bad_values_twice_given_names_and_ambiguous_groups_are_refused() {
        let c = names(&["joints"]);
        for (t, want) in [
            (table(&[("x", 0.0)]), "observer_bandwidth.x"),
            (table(&[("x", f64::NAN)]), "observer_bandwidth.x"),
            (table(&[("y", 1.0), ("y", 2.0)]), "given twice"),
            (table(&[("joints", 2.0)]), "both a coordinate group"),
        ] {
            let e = t
                .resolve("observer_bandwidth", &D, &c, "r")
                .unwrap_err()
                .to_string();
            assert!(e.contains(want), "{want}: {e}");
        }
        // A joint named as a base coordinate cannot be keyed; `joints` on a robot without any.
        let twice = names(&["z"]);
        let e = table(&[("z", 4.0)])
            .resolve("loop_bandwidth", &D, &twice, "r")
            .unwrap_err()
            .to_string();
        assert!(e.contains("two coordinates named `z`"), "{e}");
        let e = table(&[("joints", 4.0)])
            .resolve("loop_bandwidth", &D, &names(&[]), "r")
            .unwrap_err()
            .to_string();
        assert!(e.contains("robot `r` has no joints"), "{e}");
    }
}
