//! The one registration point of the estimators: [`new_estimator`] makes the one a scene's
//! `[estimator] type` names ([`EstimatorKind`]) behind [`StateEstimator`].

use uam_model::onboard::SensorsConfig;
use uam_model::readings::StateEstimator;

use crate::config::{EstimatorConfig, EstimatorKind};
use crate::error::EstimateError;
use crate::onboard::{InitialState, OnboardEstimator};

/// The estimator `config.kind` names, with `config`, starting from `initial`, for the onboard
/// sensors `sensors` read every `period` s, under gravity `gravity` (m/s^2, along -z). A kind
/// not compiled into this build is refused ([`EstimatorConfig::validate`]). With a ground
/// pre-roll (`config.pre_roll` > 0) the caller starts the estimator at the pre-roll's start
/// (`initial.time = -pre_roll`) and feeds it the sensors at rest until the run's `t = 0`,
/// when the vehicle is airborne.
pub fn new_estimator(
    config: &EstimatorConfig,
    initial: &InitialState,
    sensors: &SensorsConfig,
    period: f64,
    gravity: f64,
) -> Result<Box<dyn StateEstimator>, EstimateError> {
    config.validate()?;
    match config.kind {
        EstimatorKind::Eskf => Ok(Box::new(OnboardEstimator::new(config, initial, gravity)?)),
        EstimatorKind::Px4Ekf2 => px4_ekf2(config, initial, sensors, period, gravity),
    }
}

#[cfg(feature = "px4-ekf2")]
fn px4_ekf2(
    config: &EstimatorConfig,
    initial: &InitialState,
    sensors: &SensorsConfig,
    period: f64,
    gravity: f64,
) -> Result<Box<dyn StateEstimator>, EstimateError> {
    use crate::px4::{Px4Ekf2, Px4Sensors};
    let mut setup = Px4Sensors::of_sensors(sensors, period, gravity);
    if config.pre_roll > 0.0 {
        // The scene's ground pre-roll (the real sensors' samples, with a stationary sample
        // that tells EKF2 the vehicle rests) replaces EKF2's own of exact samples.
        setup.pre_roll = 0.0;
    }
    Ok(Box::new(Px4Ekf2::new(config, initial, &setup)?))
}

#[cfg(not(feature = "px4-ekf2"))]
fn px4_ekf2(
    config: &EstimatorConfig,
    _: &InitialState,
    _: &SensorsConfig,
    _: f64,
    _: f64,
) -> Result<Box<dyn StateEstimator>, EstimateError> {
    // `validate` refused it already; the same error again rather than a panic.
    config.kind.check(false)?;
    unreachable!("EstimatorKind::check(false) refuses px4-ekf2")
}
