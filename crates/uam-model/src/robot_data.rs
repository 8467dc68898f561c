//! The typed robot data file that sits beside the URDF (`<stem>.toml`): rotors, gripper drive
//! and wind areas, which URDF cannot hold (urdf-rs drops unknown tags); and its checks, each
//! failure a [`RobotDataError`] naming the rotor or key and what is wrong.

use serde::{Deserialize, Serialize};

/// Root of `robot/aerial_manipulator.toml`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RobotData {
    /// Gravitational acceleration (m/s^2), acting along -z of the world frame.
    pub gravity: f64,
    /// The four rotors.
    pub rotors: RotorsData,
    /// The gripper drive.
    pub gripper: GripperData,
    /// Wind effective areas of paper Eq. 37.
    pub wind: WindAreas,
    /// The arm joints' servo dynamics; optional (without it a scene cannot use
    /// `actuators = "dynamic"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub servos: Option<ServosData>,
    /// Folders where the URDF's `package://` meshes are searched after the command line's and
    /// `ROS_PACKAGE_PATH`'s, each relative to this file's folder
    /// ([`crate::robot::PackagePath`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub package_paths: Vec<std::path::PathBuf>,
}

/// Rotor section.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RotorsData {
    /// Rotor (propeller + motor bell) inertia about its spin axis I_r (kg m^2).
    pub inertia: f64,
    /// Lowest thrust a rotor can give (N).
    pub thrust_min: f64,
    /// Highest thrust a rotor can give (N).
    pub thrust_max: f64,
    /// Tilt of the rotors about their radial arms (deg, `|tilt| < 90`; absent or 0: no tilt):
    /// each rotor given by `position` alone has its thrust axis, +z_b, turned about the unit
    /// vector from the base z axis to its hub (in the base xy plane) by `spin * tilt_deg`,
    /// right-handed ([`RotorsData::rotor_pose`]), so rotors of alternating spin tilt
    /// alternately and a positive tilt's lever arm turns the base the way the rotor's drag
    /// does. Generic rotor set only: the paper's four-rotor model refuses a tilt
    /// ([`RotorsData::check`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tilt_deg: Option<f64>,
    /// Rotors 1..4 in the paper's numbering.
    pub rotor: Vec<RotorData>,
    /// The motors' speed dynamics, the same for every rotor; optional (without it a scene
    /// cannot use `actuators = "dynamic"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dynamics: Option<RotorDynamicsData>,
}

/// `[rotors.dynamics]`: each rotor's speed follows its command through a first-order lag
/// (`uam_model::motor`).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RotorDynamicsData {
    /// Time constant while a rotor speeds up (s, >= 0; 0 = instantaneous).
    pub time_constant_up: f64,
    /// Time constant while a rotor slows down (s, >= 0; 0 = instantaneous).
    pub time_constant_down: f64,
    /// Highest rotor speed (rad/s, > 0).
    pub speed_max: f64,
}

/// `[servos]`: each arm joint's torque follows its command through a first-order lag
/// (`uam_model::servo`); the speed limit is the URDF's `<limit velocity>`.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ServosData {
    /// Torque time constant (s, >= 0; 0 = instantaneous): `1 / (2 pi bandwidth)`.
    pub torque_time_constant: f64,
}

/// One rotor.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RotorData {
    /// Name, for messages and visual matching.
    pub name: String,
    /// Rotor hub in the body frame (m); required unless [`Self::link`] gives the pose.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::fixed_len::exact_opt"
    )]
    pub position: Option<[f64; 3]>,
    /// Thrust direction in the body frame, a unit vector (norm within [`AXIS_NORM_TOLERANCE`]
    /// of 1, normalised where used); optional, +z_b when absent. The four-rotor model that runs
    /// today takes +z only ([`RotorsData::check`]); other axes are for
    /// [`crate::rotor_set::RotorSet`].
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::fixed_len::exact_opt"
    )]
    pub axis: Option<[f64; 3]>,
    /// A URDF link that gives the rotor's pose instead of `position` and `axis`: the hub at
    /// the link's origin, the thrust along the link's z, both in the base frame at rest (the
    /// generic loader, [`crate::aerial_robot`], resolves it; the link must be the base or
    /// fixed to it, a propeller's own revolute joint is frozen at 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link: Option<String>,
    /// Thrust coefficient K_F (N s^2 rad^-2): F = K_F Omega^2.
    pub k_f: f64,
    /// Drag-torque coefficient K_M (N m s^2 rad^-2): M = K_M Omega^2.
    pub k_m: f64,
    /// +1: spins counter-clockwise seen from above (angular velocity along +z_b); -1 clockwise.
    pub spin: i32,
}

/// Gripper drive.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GripperData {
    /// The finger joints (URDF names), driven together; positive values open.
    pub joints: Vec<String>,
    /// Servo stall torque (N m).
    pub servo_torque_max: f64,
    /// Pinion radius (m): each finger's force is `tau / (2 r)`.
    pub pinion_radius: f64,
}

/// Effective areas of paper Eq. 37.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WindAreas {
    /// A_e1 (m^2): multiplies sin of the attitude angle.
    pub area_1: f64,
    /// A_e2 (m^2): multiplies cos of the attitude angle.
    pub area_2: f64,
}

impl WindAreas {
    /// Both areas finite and non-negative (the one check of a robot data file's `[wind]`,
    /// the paper robot's and any robot's).
    pub fn check(&self) -> Result<(), RobotDataError> {
        let ok = |a: f64| a.is_finite() && a >= 0.0;
        if ok(self.area_1) && ok(self.area_2) {
            Ok(())
        } else {
            Err(RobotDataError::WindAreas {
                area_1: self.area_1,
                area_2: self.area_2,
            })
        }
    }
}

/// What is wrong with a robot data file that parsed (the parse errors themselves are
/// [`crate::ModelError::RobotData`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RobotDataError {
    /// `rotors.rotor` does not list exactly four rotors.
    #[error("rotors.rotor must list 4 rotors, found {found}")]
    RotorCount {
        /// How many it lists.
        found: usize,
    },
    /// A rotor's `k_f` or `k_m` is not a positive finite number.
    #[error("rotor `{rotor}`: k_f and k_m must be positive")]
    RotorCoefficients {
        /// The rotor's name.
        rotor: String,
        /// Its `k_f`.
        k_f: f64,
        /// Its `k_m`.
        k_m: f64,
    },
    /// A rotor's `spin` is neither 1 nor -1.
    #[error("rotor `{rotor}`: spin must be 1 or -1, got {spin}")]
    RotorSpin {
        /// The rotor's name.
        rotor: String,
        /// Its `spin`.
        spin: i32,
    },
    /// A rotor's `position` has a non-finite coordinate.
    #[error("rotor `{rotor}`: position is not finite")]
    RotorPosition {
        /// The rotor's name.
        rotor: String,
        /// Its `position` (m).
        position: [f64; 3],
    },
    /// A rotor's `axis` is not finite or not a unit vector within [`AXIS_NORM_TOLERANCE`].
    #[error("rotor `{rotor}`: axis must be a unit vector (norm within 1e-3 of 1), got norm {norm}")]
    RotorAxis {
        /// The rotor's name.
        rotor: String,
        /// Its `axis`.
        axis: [f64; 3],
        /// The axis's norm.
        norm: f64,
    },
    /// A rotor gives both `link` and `position`/`axis`, or neither.
    #[error(
        "rotor `{rotor}`: give either `position` (and optionally `axis`) or `link`, not both and not neither"
    )]
    RotorPose {
        /// The rotor's name.
        rotor: String,
    },
    /// A rotor gives its pose by `link` where no URDF resolves it (the paper's four-rotor
    /// model, or a rotor set built from the data file alone).
    #[error(
        "rotor `{rotor}`: `link = \"{link}\"` needs the generic loader (`uam robot`); the paper's four-rotor model takes `position`"
    )]
    RotorLinkUnresolved {
        /// The rotor's name.
        rotor: String,
        /// The link it names.
        link: String,
    },
    /// A rotor's `axis` is not +z on the four-rotor model of the paper (the one the
    /// controllers and engines use today).
    #[error(
        "rotor `{rotor}`: axis must be [0, 0, 1] on the paper's four-rotor model (other axes are for the generic rotor set only)"
    )]
    RotorAxisNotZ {
        /// The rotor's name.
        rotor: String,
        /// Its `axis`.
        axis: [f64; 3],
    },
    /// `rotors.rotor` is empty.
    #[error("rotors.rotor must list at least one rotor")]
    NoRotors,
    /// `rotors.tilt_deg` is not a finite angle below 90 deg in magnitude.
    #[error("rotors.tilt_deg = {tilt_deg}: must be a finite angle in (-90, 90) deg")]
    RotorTilt {
        /// The value (deg).
        tilt_deg: f64,
    },
    /// `rotors.tilt_deg` is not 0 and a rotor cannot be tilted by it: its axis is given
    /// (`axis` or `link`), or its hub lies on the base z axis (no radial arm to tilt about).
    #[error(
        "rotor `{rotor}`: rotors.tilt_deg tilts rotors given by `position` alone, off the base z axis; {reason}"
    )]
    RotorTiltUndefined {
        /// The rotor's name.
        rotor: String,
        /// Why, in words.
        reason: &'static str,
    },
    /// `rotors.tilt_deg` is not 0 on the paper's four-rotor model (the one the controllers
    /// and engines use today).
    #[error(
        "rotors.tilt_deg = {tilt_deg}: must be 0 on the paper's four-rotor model (tilted rotors are for the generic rotor set only)"
    )]
    RotorTiltNotZero {
        /// The value (deg).
        tilt_deg: f64,
    },
    /// `rotors.inertia` is negative or not finite.
    #[error("rotors.inertia must be non-negative, got {inertia}")]
    RotorInertia {
        /// The value (kg m^2).
        inertia: f64,
    },
    /// `rotors.thrust_min` and `rotors.thrust_max` do not satisfy `0 <= min < max`.
    #[error("rotor thrust range [{thrust_min}, {thrust_max}] must satisfy 0 <= min < max")]
    ThrustRange {
        /// `rotors.thrust_min` (N).
        thrust_min: f64,
        /// `rotors.thrust_max` (N).
        thrust_max: f64,
    },
    /// The rotor positions and spins give a singular wrench matrix.
    #[error("rotor layout cannot produce independent thrust, roll, pitch and yaw")]
    RotorLayout,
    /// `gravity` is not a positive finite number.
    #[error("gravity must be positive, got {gravity}")]
    Gravity {
        /// The value (m/s^2).
        gravity: f64,
    },
    /// `gripper.servo_torque_max` or `gripper.pinion_radius` is not positive.
    #[error("gripper servo_torque_max and pinion_radius must be positive")]
    GripperDrive {
        /// `gripper.servo_torque_max` (N m).
        servo_torque_max: f64,
        /// `gripper.pinion_radius` (m).
        pinion_radius: f64,
    },
    /// `gripper.joints` is empty.
    #[error("gripper.joints must name at least one finger joint")]
    NoGripperJoints,
    /// `gripper.joints` names a joint the URDF does not have.
    #[error("gripper joint `{joint}` is not in the URDF")]
    UnknownGripperJoint {
        /// The name.
        joint: String,
    },
    /// A value of `[rotors.dynamics]` or `[servos]` is out of its range.
    #[error("{field} = {value}: must be {expected}")]
    ActuatorDynamics {
        /// The dotted key (`rotors.dynamics.speed_max`).
        field: &'static str,
        /// Its value.
        value: f64,
        /// The range, in words.
        expected: &'static str,
    },
    /// `wind.area_1` or `wind.area_2` is negative or not finite.
    #[error("wind areas must be non-negative")]
    WindAreas {
        /// `wind.area_1` (m^2).
        area_1: f64,
        /// `wind.area_2` (m^2).
        area_2: f64,
    },
}

/// How far a rotor axis's norm may differ from 1 (rounding in a hand-written file, such as
/// `0.866` for cos 30 deg); a larger difference is refused as a typo ([`RobotDataError::RotorAxis`]).
pub const AXIS_NORM_TOLERANCE: f64 = 1e-3;

impl RotorData {
    /// Checks one rotor given by `position` (of any set): positive finite `k_f` and `k_m`, a
    /// spin of +-1, a finite position and, where given, a finite axis of unit norm within
    /// [`AXIS_NORM_TOLERANCE`]. Returns the position and the unit axis (the given one
    /// normalised, +z when absent). A rotor given by `link` is refused here
    /// ([`RobotDataError::RotorLinkUnresolved`]): only the generic loader has the URDF that
    /// resolves it ([`Self::check_pose`]).
    pub fn check(&self) -> Result<([f64; 3], [f64; 3]), RobotDataError> {
        if let Some(link) = self.check_pose()? {
            return Err(RobotDataError::RotorLinkUnresolved {
                rotor: self.name.clone(),
                link: link.to_owned(),
            });
        }
        let position = self.position.unwrap_or_default();
        let axis = check_rotor(
            &self.name, position, self.axis, self.k_f, self.k_m, self.spin,
        )?;
        Ok((position, axis))
    }

    /// The pose's source: `Some(link)` for a rotor given by `link` alone, `None` for one given
    /// by `position` (and optionally `axis`); both or neither refused
    /// ([`RobotDataError::RotorPose`]).
    pub fn check_pose(&self) -> Result<Option<&str>, RobotDataError> {
        match (&self.link, self.position, self.axis) {
            (Some(link), None, None) => Ok(Some(link)),
            (None, Some(_), _) => Ok(None),
            _ => Err(RobotDataError::RotorPose {
                rotor: self.name.clone(),
            }),
        }
    }
}

/// The one check of a rotor's values, for the robot data file and for a rotor set built in
/// code ([`crate::rotor_set::RotorSet::new`]): see [`RotorData::check`]. Returns the unit axis.
pub fn check_rotor(
    name: &str,
    position: [f64; 3],
    axis: Option<[f64; 3]>,
    k_f: f64,
    k_m: f64,
    spin: i32,
) -> Result<[f64; 3], RobotDataError> {
    if !(k_f.is_finite() && k_f > 0.0 && k_m.is_finite() && k_m > 0.0) {
        return Err(RobotDataError::RotorCoefficients {
            rotor: name.to_owned(),
            k_f,
            k_m,
        });
    }
    if spin != 1 && spin != -1 {
        return Err(RobotDataError::RotorSpin {
            rotor: name.to_owned(),
            spin,
        });
    }
    if position.iter().any(|x| !x.is_finite()) {
        return Err(RobotDataError::RotorPosition {
            rotor: name.to_owned(),
            position,
        });
    }
    let Some(a) = axis else {
        return Ok([0.0, 0.0, 1.0]);
    };
    let norm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    if !(norm.is_finite() && (norm - 1.0).abs() <= AXIS_NORM_TOLERANCE) {
        return Err(RobotDataError::RotorAxis {
            rotor: name.to_owned(),
            axis: a,
            norm,
        });
    }
    Ok([a[0] / norm, a[1] / norm, a[2] / norm])
}

/// The one check of a thrust range (N): `0 <= thrust_min < thrust_max`, both finite.
pub fn check_thrust_range(thrust_min: f64, thrust_max: f64) -> Result<(), RobotDataError> {
    if thrust_min >= 0.0 && thrust_max > thrust_min && thrust_max.is_finite() {
        Ok(())
    } else {
        Err(RobotDataError::ThrustRange {
            thrust_min,
            thrust_max,
        })
    }
}

impl RotorsData {
    /// Checks the rotor section for the paper's four-rotor model ([`crate::rotor::RotorSet`]):
    /// four rotors, then [`Self::check_any_count`], each given by `position` (not `link`), its
    /// axis +z (or absent).
    pub fn check(&self) -> Result<(), RobotDataError> {
        if self.rotor.len() != 4 {
            return Err(RobotDataError::RotorCount {
                found: self.rotor.len(),
            });
        }
        self.check_any_count()?;
        if let Some(tilt_deg) = self.tilt_deg
            && tilt_deg != 0.0
        {
            return Err(RobotDataError::RotorTiltNotZero { tilt_deg });
        }
        for r in &self.rotor {
            let (_, unit) = r.check()?;
            if let Some(axis) = r.axis
                && unit != [0.0, 0.0, 1.0]
            {
                return Err(RobotDataError::RotorAxisNotZ {
                    rotor: r.name.clone(),
                    axis,
                });
            }
        }
        Ok(())
    }

    /// Checks the rotor section for a rotor set of any size ([`crate::rotor_set::RotorSet`]):
    /// at least one rotor, each passing [`RotorData::check`] (or, given by `link`,
    /// [`RotorData::check_pose`] and the coefficients' and spin's checks, its pose left to
    /// the generic loader); `tilt_deg` finite in (-90, 90) and, where not 0, every rotor given
    /// by `position` alone off the base z axis ([`Self::rotor_pose`]); a non-negative
    /// inertia; `0 <= thrust_min < thrust_max`; `[rotors.dynamics]` where given.
    pub fn check_any_count(&self) -> Result<(), RobotDataError> {
        if self.rotor.is_empty() {
            return Err(RobotDataError::NoRotors);
        }
        self.check_tilt()?;
        for r in &self.rotor {
            match r.check_pose()? {
                Some(_) => {
                    check_rotor(&r.name, [0.0; 3], None, r.k_f, r.k_m, r.spin)?;
                    if self.tilt() != 0.0 {
                        return Err(RobotDataError::RotorTiltUndefined {
                            rotor: r.name.clone(),
                            reason: "this one takes its axis from its `link`",
                        });
                    }
                }
                None => {
                    self.rotor_pose(r)?;
                }
            }
        }
        if !(self.inertia.is_finite() && self.inertia >= 0.0) {
            return Err(RobotDataError::RotorInertia {
                inertia: self.inertia,
            });
        }
        check_thrust_range(self.thrust_min, self.thrust_max)?;
        if let Some(d) = &self.dynamics {
            d.check()?;
        }
        Ok(())
    }

    /// `tilt_deg` (deg), 0 when absent.
    pub fn tilt(&self) -> f64 {
        self.tilt_deg.unwrap_or(0.0)
    }

    /// `tilt_deg` finite in (-90, 90) where given ([`RobotDataError::RotorTilt`]).
    pub fn check_tilt(&self) -> Result<(), RobotDataError> {
        match self.tilt_deg {
            Some(tilt_deg) if !(tilt_deg.is_finite() && tilt_deg.abs() < 90.0) => {
                Err(RobotDataError::RotorTilt { tilt_deg })
            }
            _ => Ok(()),
        }
    }

    /// The hub (m) and unit thrust axis of rotor `r`, given by `position` (and optionally
    /// `axis`), in the base frame: [`RotorData::check`], then the section's tilt
    /// ([`Self::check_tilt`]). With `tilt_deg = t` not 0 the rotor must have no `axis` and a
    /// hub off the base z axis; its axis is +z_b turned by `a = spin * t` about the radial
    /// unit vector `u = (x, y, 0) / |(x, y)|`: `cos(a) z + sin(a) u x z` (for the rotor on
    /// +x_b, `(0, -sin a, cos a)`).
    pub fn rotor_pose(&self, r: &RotorData) -> Result<([f64; 3], [f64; 3]), RobotDataError> {
        let (position, axis) = r.check()?;
        self.check_tilt()?;
        let tilt = self.tilt();
        if tilt == 0.0 {
            return Ok((position, axis));
        }
        if r.axis.is_some() {
            return Err(RobotDataError::RotorTiltUndefined {
                rotor: r.name.clone(),
                reason: "this one gives its `axis` (give the tilt by one or the other)",
            });
        }
        let radial = (position[0] * position[0] + position[1] * position[1]).sqrt();
        if radial <= 1e-9 {
            return Err(RobotDataError::RotorTiltUndefined {
                rotor: r.name.clone(),
                reason: "this one's hub lies on the base z axis",
            });
        }
        let (ux, uy) = (position[0] / radial, position[1] / radial);
        let (s, c) = (f64::from(r.spin) * tilt).to_radians().sin_cos();
        // u x z = (u_y, -u_x, 0).
        Ok((position, [s * uy, -s * ux, c]))
    }
}

/// A time constant (s) must be finite and >= 0: the error names `field`.
fn check_time_constant(field: &'static str, value: f64) -> Result<(), RobotDataError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(RobotDataError::ActuatorDynamics {
            field,
            value,
            expected: "a finite time constant >= 0 s",
        })
    }
}

impl RotorDynamicsData {
    /// Time constants finite and >= 0; `speed_max` finite and > 0.
    pub fn check(&self) -> Result<(), RobotDataError> {
        check_time_constant("rotors.dynamics.time_constant_up", self.time_constant_up)?;
        check_time_constant(
            "rotors.dynamics.time_constant_down",
            self.time_constant_down,
        )?;
        if !(self.speed_max.is_finite() && self.speed_max > 0.0) {
            return Err(RobotDataError::ActuatorDynamics {
                field: "rotors.dynamics.speed_max",
                value: self.speed_max,
                expected: "a finite speed > 0 rad/s",
            });
        }
        Ok(())
    }
}

impl ServosData {
    /// The time constant finite and >= 0.
    pub fn check(&self) -> Result<(), RobotDataError> {
        check_time_constant("servos.torque_time_constant", self.torque_time_constant)
    }
}

impl RobotData {
    /// Checks what lies outside the rotor section ([`RotorsData::check`]): a positive gravity,
    /// a positive servo torque and pinion radius, at least one finger joint, non-negative wind
    /// areas, and `[servos]` where given ([`ServosData::check`]).
    pub fn check_gravity_gripper_and_wind(&self) -> Result<(), RobotDataError> {
        if !(self.gravity.is_finite() && self.gravity > 0.0) {
            return Err(RobotDataError::Gravity {
                gravity: self.gravity,
            });
        }
        let g = &self.gripper;
        if !(g.servo_torque_max > 0.0 && g.pinion_radius > 0.0) {
            return Err(RobotDataError::GripperDrive {
                servo_torque_max: g.servo_torque_max,
                pinion_radius: g.pinion_radius,
            });
        }
        if g.joints.is_empty() {
            return Err(RobotDataError::NoGripperJoints);
        }
        self.wind.check()?;
        if let Some(s) = &self.servos {
            s.check()?;
        }
        Ok(())
    }
}
