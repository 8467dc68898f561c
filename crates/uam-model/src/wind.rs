//! Wind disturbance (paper Eq. 35-37): a logarithm-free linear wind shear, dynamic pressure on
//! the attitude-dependent effective area, and a seeded gust process.
//!
//! Eq. 37 with `f1..f4` substituted:
//! `F_wx = 0.61 (V_wz0 z / z0)^2 (A_e1 |sin theta| + A_e2 cos theta) cos psi_w`,
//! `F_wy = 0.61 (V_wz0 z / z0)^2 (A_e1 |sin phi| + A_e2 cos phi) sin psi_w`, `F_wz = 0`.
//! The paper prints `sin`; its `|sin|` here keeps the exposed area non-negative for either tilt
//! direction (docs/modelling-choices.md). The speed at `z0` is
//! `V_wz0(t) = mean + gust(t)`, the gust a first-order Gauss-Markov (Ornstein-Uhlenbeck)
//! process with standard deviation `gust_std` and correlation time `gust_time_constant`,
//! sampled exactly at the step `dt` from a seeded [`Rng`].

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::error::ModelError;
use crate::math::EulerTrig;
use crate::rng::Rng;
use crate::robot_data::WindAreas;

/// The conversion from squared speed to pressure used by Eq. 36 (kg/m^3, about rho / 2).
pub const PRESSURE_COEFFICIENT: f64 = 0.61;

/// The largest `mean_speed` and `gust_std` (m/s, at the reference altitude): hurricane force
/// (Beaufort 12) begins at 32.7 m/s, and no multirotor of this size flies in it.
pub const MAX_WIND_SPEED: f64 = 35.0;

/// Wind settings of a scene.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WindConfig {
    /// Reference altitude z0 of the recorded speed (m).
    pub reference_altitude: f64,
    /// Constant part of V_wz0 (m/s).
    pub mean_speed: f64,
    /// Standard deviation of the gust part (m/s).
    pub gust_std: f64,
    /// Correlation time of the gust part (s).
    pub gust_time_constant: f64,
    /// Direction profile psi_w(t): `[time (s), angle (rad)]` points, linearly interpolated and
    /// held constant outside.
    #[serde(deserialize_with = "crate::fixed_len::exact_vec")]
    pub direction: Vec<[f64; 2]>,
}

impl WindConfig {
    /// Checks the settings; the error names the field.
    pub fn validate(&self) -> Result<(), ModelError> {
        let bad = |name: &str, detail: String| ModelError::InvalidParameter {
            name: format!("wind.{name}"),
            detail,
        };
        if !(self.reference_altitude.is_finite() && self.reference_altitude > 0.0) {
            return Err(bad(
                "reference_altitude",
                format!("{} m must be finite and > 0", self.reference_altitude),
            ));
        }
        for (name, v) in [("mean_speed", self.mean_speed), ("gust_std", self.gust_std)] {
            if !(v.is_finite() && (0.0..=MAX_WIND_SPEED).contains(&v)) {
                return Err(bad(
                    name,
                    format!(
                        "{v} m/s must be finite and >= 0, at most {MAX_WIND_SPEED} m/s (a physical bound, docs/scenes.md)"
                    ),
                ));
            }
        }
        if !(self.gust_time_constant.is_finite() && self.gust_time_constant > 0.0) {
            return Err(bad(
                "gust_time_constant",
                format!("{} s must be finite and > 0", self.gust_time_constant),
            ));
        }
        if self.direction.is_empty() {
            return Err(bad(
                "direction",
                "needs at least one [time, angle] point".into(),
            ));
        }
        if self.direction.iter().flatten().any(|x| !x.is_finite()) {
            return Err(bad("direction", "contains a non-finite number".into()));
        }
        if self.direction.windows(2).any(|w| w[1][0] <= w[0][0]) {
            return Err(bad("direction", "times must increase strictly".into()));
        }
        Ok(())
    }

    /// Wind direction psi_w (rad) at time `t` (s).
    pub fn direction_at(&self, t: f64) -> f64 {
        let d = &self.direction;
        if t <= d[0][0] {
            return d[0][1];
        }
        for w in d.windows(2) {
            if t <= w[1][0] {
                let s = (t - w[0][0]) / (w[1][0] - w[0][0]);
                return w[0][1] + s * (w[1][1] - w[0][1]);
            }
        }
        d[d.len() - 1][1]
    }
}

/// Eq. 35-37: wind force (N, world frame) on the platform at altitude `z` (m), pitch `theta`
/// and roll `phi` (rad), wind direction `psi_w` (rad) and speed `v0` (m/s) at `z0` (m).
pub fn wind_force(
    areas: &WindAreas,
    z0: f64,
    v0: f64,
    psi_w: f64,
    z: f64,
    theta: f64,
    phi: f64,
) -> Vector3<f64> {
    wind_force_at(areas, z0, v0, psi_w, z, theta.sin_cos(), phi.sin_cos())
}

/// [`wind_force`] with `(sin, cos)` of the pitch and of the roll already evaluated.
fn wind_force_at(
    areas: &WindAreas,
    z0: f64,
    v0: f64,
    psi_w: f64,
    z: f64,
    (s_theta, c_theta): (f64, f64),
    (s_phi, c_phi): (f64, f64),
) -> Vector3<f64> {
    let v = v0 * z.max(0.0) / z0; // Eq. 35
    let p = PRESSURE_COEFFICIENT * v * v; // Eq. 36 per unit area
    let (sw, cw) = psi_w.sin_cos();
    Vector3::new(
        p * (areas.area_1 * s_theta.abs() + areas.area_2 * c_theta) * cw,
        p * (areas.area_1 * s_phi.abs() + areas.area_2 * c_phi) * sw,
        0.0,
    )
}

/// A wind field evolving in time: direction profile plus mean and gust speed.
#[derive(Debug, Clone)]
pub struct Wind {
    config: WindConfig,
    areas: WindAreas,
    gust: f64,
    rng: Rng,
}

impl Wind {
    /// A wind field with the gust process seeded by `seed`; the gust starts at 0.
    pub fn new(config: WindConfig, areas: WindAreas, seed: u64) -> Result<Self, ModelError> {
        config.validate()?;
        Ok(Self {
            config,
            areas,
            gust: 0.0,
            rng: Rng::stream(seed, 0x57494E44),
        })
    }

    /// Advances the gust process by `dt` (s), exact discretisation of the OU process.
    pub fn advance(&mut self, dt: f64) {
        let a = (-dt / self.config.gust_time_constant).exp();
        let n = self.rng.standard_normal();
        self.gust = a * self.gust + self.config.gust_std * (1.0 - a * a).sqrt() * n;
    }

    /// Current speed V_wz0 at the reference altitude (m/s): mean + gust.
    pub fn speed(&self) -> f64 {
        self.config.mean_speed + self.gust
    }

    /// Direction psi_w (rad) at time `t`.
    pub fn direction(&self, t: f64) -> f64 {
        self.config.direction_at(t)
    }

    /// [`Self::force`] with the attitude's sines and cosines already evaluated.
    pub fn force_at(&self, t: f64, z: f64, attitude: &EulerTrig) -> Vector3<f64> {
        wind_force_at(
            &self.areas,
            self.config.reference_altitude,
            self.speed(),
            self.direction(t),
            z,
            attitude.theta,
            attitude.phi,
        )
    }

    /// Force (N, world) on the platform at time `t`, altitude `z`, pitch `theta`, roll `phi`.
    pub fn force(&self, t: f64, z: f64, theta: f64, phi: f64) -> Vector3<f64> {
        wind_force(
            &self.areas,
            self.config.reference_altitude,
            self.speed(),
            self.direction(t),
            z,
            theta,
            phi,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config() -> WindConfig {
        WindConfig {
            reference_altitude: 1.0,
            mean_speed: 3.0,
            gust_std: 1.0,
            gust_time_constant: 2.0,
            direction: vec![[0.0, 0.0], [10.0, 1.0]],
        }
    }

    #[test]
    fn level_force_is_pressure_times_frontal_area_along_the_wind() {
        let areas = WindAreas {
            area_1: 0.04,
            area_2: 0.01,
        };
        let f = wind_force(&areas, 1.0, 3.0, 0.0, 1.0, 0.0, 0.0);
        assert!((f.x - 0.61 * 9.0 * 0.01).abs() < 1e-15);
        assert!(f.y.abs() < 1e-15 && f.z == 0.0);
        // Eq. 35: twice the altitude, twice the speed, four times the force.
        let f2 = wind_force(&areas, 1.0, 3.0, 0.0, 2.0, 0.0, 0.0);
        assert!((f2.x / f.x - 4.0).abs() < 1e-12);
    }

    #[test]
    fn direction_is_interpolated_and_held() {
        let c = config();
        assert_eq!(c.direction_at(-1.0), 0.0);
        assert!((c.direction_at(5.0) - 0.5).abs() < 1e-15);
        assert_eq!(c.direction_at(20.0), 1.0);
    }

    #[test]
    fn gust_is_reproducible_and_has_the_requested_spread() {
        let areas = WindAreas {
            area_1: 0.0,
            area_2: 0.01,
        };
        let mut a = Wind::new(config(), areas, 5).unwrap();
        let mut b = Wind::new(config(), areas, 5).unwrap();
        let mut sum2 = 0.0;
        let n = 400_000;
        for _ in 0..n {
            a.advance(1e-2);
            b.advance(1e-2);
            assert_eq!(a.speed(), b.speed());
            sum2 += (a.speed() - 3.0).powi(2);
        }
        // 4000 s of a 2 s process: ~1000 independent samples, std error of the variance ~5 %.
        let std = (sum2 / n as f64).sqrt();
        assert!((std - 1.0).abs() < 0.15, "gust std {std}");
    }

    #[test]
    fn invalid_config_names_the_field() {
        let mut c = config();
        c.gust_time_constant = 0.0;
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains("gust_time_constant"), "{e}");
    }
}
