//! PX4's EKF2 parameters a scene may set (`[estimator.px4]`, by PX4's own names): each one set
//! overrides PX4's default and the value uam derives from the scene's sensors (see the `px4`
//! module). Read only with `type = "px4-ekf2"`; known in every build, so that a scene is
//! checked the same way with or without the cargo feature.

use serde::{Deserialize, Serialize};

use crate::error::EstimateError;

/// The largest value any of these parameters takes (noises in their units, gates in standard
/// deviations): far beyond any PX4 ships, below what would overflow its f32 arithmetic.
pub const MAX_PARAMETER: f64 = 1000.0;

/// The most satellites `EKF2_REQ_NSATS` may require (`[sensors.gnss]` reports at most 64).
pub const MAX_REQUIRED_SATELLITES: u32 = 64;

macro_rules! px4_params {
    ($($(#[$doc:meta])* $field:ident => $name:literal,)*) => {
        /// PX4's EKF2 parameters a scene may set (see the module doc); `None`: not set.
        #[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
        #[serde(deny_unknown_fields, default)]
        pub struct Px4Params {
            $(
                $(#[$doc])*
                #[serde(rename = $name, skip_serializing_if = "Option::is_none")]
                pub $field: Option<f64>,
            )*
            /// `EKF2_REQ_NSATS`: the satellites a fix needs before GNSS is used (PX4: 6).
            #[serde(rename = "EKF2_REQ_NSATS", skip_serializing_if = "Option::is_none")]
            pub req_nsats: Option<u32>,
        }

        impl Px4Params {
            /// Every real-valued parameter: its PX4 name and value, in this list's order.
            pub fn values(&self) -> [(&'static str, Option<f64>); px4_params!(@count $($field)*)] {
                [$(($name, self.$field)),*]
            }
        }
    };
    (@count) => { 0 };
    (@count $head:ident $($tail:ident)*) => { 1 + px4_params!(@count $($tail)*) };
}

px4_params! {
    /// `EKF2_GYR_NOISE` (rad/s; PX4: 0.015).
    gyr_noise => "EKF2_GYR_NOISE",
    /// `EKF2_ACC_NOISE` (m/s^2; PX4: 0.35).
    acc_noise => "EKF2_ACC_NOISE",
    /// `EKF2_GYR_B_NOISE` (rad/s^2; PX4: 0.001).
    gyr_b_noise => "EKF2_GYR_B_NOISE",
    /// `EKF2_ACC_B_NOISE` (m/s^3; PX4: 0.003).
    acc_b_noise => "EKF2_ACC_B_NOISE",
    /// `EKF2_GBIAS_INIT` (rad/s; uam: the IMU's turn-on bias std).
    gbias_init => "EKF2_GBIAS_INIT",
    /// `EKF2_ABIAS_INIT` (m/s^2; uam: the IMU's turn-on bias std).
    abias_init => "EKF2_ABIAS_INIT",
    /// `EKF2_BARO_NOISE` (m; uam: the barometer's noise std).
    baro_noise => "EKF2_BARO_NOISE",
    /// `EKF2_BARO_GATE` (SD; PX4: 5).
    baro_gate => "EKF2_BARO_GATE",
    /// `EKF2_GPS_P_NOISE` (m; uam: the receiver's horizontal std).
    gps_p_noise => "EKF2_GPS_P_NOISE",
    /// `EKF2_GPS_V_NOISE` (m/s; uam: the receiver's velocity std).
    gps_v_noise => "EKF2_GPS_V_NOISE",
    /// `EKF2_GPS_P_GATE` (SD; PX4: 5).
    gps_p_gate => "EKF2_GPS_P_GATE",
    /// `EKF2_GPS_V_GATE` (SD; PX4: 5).
    gps_v_gate => "EKF2_GPS_V_GATE",
    /// `EKF2_REQ_PDOP`: the largest PDOP a fix may have before GNSS is used (PX4: 2.5).
    req_pdop => "EKF2_REQ_PDOP",
    /// `EKF2_REQ_EPH`: the largest horizontal accuracy a fix may declare (m; PX4: 3).
    req_eph => "EKF2_REQ_EPH",
    /// `EKF2_REQ_EPV`: the largest vertical accuracy a fix may declare (m; PX4: 5).
    req_epv => "EKF2_REQ_EPV",
    /// `EKF2_MAG_NOISE` (gauss; PX4: 0.05).
    mag_noise => "EKF2_MAG_NOISE",
    /// `EKF2_MAG_GATE` (SD; PX4: 3).
    mag_gate => "EKF2_MAG_GATE",
    /// `EKF2_HEAD_NOISE` (rad; PX4: 0.3).
    head_noise => "EKF2_HEAD_NOISE",
    /// `EKF2_EVP_NOISE` (m; PX4: 0.1).
    evp_noise => "EKF2_EVP_NOISE",
    /// `EKF2_EVA_NOISE` (rad; PX4: 0.1).
    eva_noise => "EKF2_EVA_NOISE",
    /// `EKF2_EVP_GATE` (SD; PX4: 5).
    evp_gate => "EKF2_EVP_GATE",
}

impl Px4Params {
    /// Whether no parameter is set.
    pub fn is_empty(&self) -> bool {
        self.req_nsats.is_none() && self.values().iter().all(|(_, v)| v.is_none())
    }

    /// Checks every set parameter; the error names it (`estimator.px4.EKF2_MAG_NOISE`).
    pub fn validate(&self) -> Result<(), EstimateError> {
        for (name, value) in self.values() {
            if let Some(v) = value
                && !(v.is_finite() && v > 0.0 && v <= MAX_PARAMETER)
            {
                return Err(EstimateError::InvalidConfig {
                    field: format!("estimator.px4.{name}"),
                    problem: format!("{v} must be finite and in (0, {MAX_PARAMETER}]"),
                });
            }
        }
        if let Some(n) = self.req_nsats
            && n > MAX_REQUIRED_SATELLITES
        {
            return Err(EstimateError::InvalidConfig {
                field: "estimator.px4.EKF2_REQ_NSATS".into(),
                problem: format!("{n} must be in [0, {MAX_REQUIRED_SATELLITES}]"),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_reads_by_pxs_names_and_refuses_unknown_ones() {
        let p: Px4Params = toml::from_str("EKF2_MAG_NOISE = 0.01\nEKF2_REQ_NSATS = 4\n").unwrap();
        assert_eq!(p.mag_noise, Some(0.01));
        assert_eq!(p.req_nsats, Some(4));
        assert!(!p.is_empty());
        assert!(Px4Params::default().is_empty());
        let e = toml::from_str::<Px4Params>("EKF2_MAG_NOSE = 0.01\n").unwrap_err();
        assert!(e.to_string().contains("EKF2_MAG_NOSE"), "{e}");
        // Every name once.
        let names: Vec<&str> = p.values().iter().map(|(n, _)| *n).collect();
        let mut unique = names.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), names.len());
        assert!(names.iter().all(|n| n.starts_with("EKF2_")));
    }

    #[test]
    fn a_bad_value_is_named() {
        let p = Px4Params {
            gps_p_gate: Some(-1.0),
            ..Px4Params::default()
        };
        let e = p.validate().unwrap_err().to_string();
        assert!(e.starts_with("estimator.px4.EKF2_GPS_P_GATE:"), "{e}");
        let p = Px4Params {
            req_nsats: Some(65),
            ..Px4Params::default()
        };
        let e = p.validate().unwrap_err().to_string();
        assert!(e.starts_with("estimator.px4.EKF2_REQ_NSATS:"), "{e}");
    }
}
