//! What to record and how often: [`RecordOptions`] and its validation.

use crate::error::RecordError;

/// Rates and scales of a recording. Every rate is in Hz of simulation time and is capped by the
/// rate of the frames given: a rate above the frame rate logs every frame.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordOptions {
    /// Rate of the 3D state: link and payload transforms, thrust and wind arrows (Hz, > 0).
    pub transform_rate_hz: f64,
    /// Rate of every time series under `plots/` (Hz, > 0).
    pub scalar_rate_hz: f64,
    /// Rate at which the end-effector paths are extended and re-logged (Hz, > 0). Each update
    /// logs the whole accumulated strip, so keep this low.
    pub path_rate_hz: f64,
    /// Length of the thrust arrows per newton of rotor thrust (m/N, > 0).
    pub thrust_scale_m_per_n: f64,
    /// Length of the wind arrow per newton of wind force (m/N, > 0).
    pub wind_scale_m_per_n: f64,
    /// Name of the recording shown in the viewer (e.g. the scene's name); `None` for none.
    pub recording_name: Option<String>,
    /// Record the onboard estimator (a run with `sensing = "onboard"`): the estimated body
    /// pose and path beside the true path (`world/estimate/...`), each state's error and
    /// 3-sigma bounds (`plots/estimate/...`) and their viewer tabs, from the frames' onboard
    /// records. Off: none of it is in the recording, whatever the frames hold.
    pub estimate: bool,
    /// Record the rotor speeds, commanded and actual (`plots/rotor_speeds/...`, a run with
    /// `actuators = "dynamic"`), from the frames that have them, with their viewer tab. Off:
    /// none of it is in the recording.
    pub rotor_speeds: bool,
    /// Record the true lumped disturbance beside the observer's estimate
    /// (`plots/disturbance_true/...`, a run with `[outputs] disturbance = true`), from the
    /// frames that have it, in the disturbance tab. Off: none of it is in the recording.
    pub disturbance_true: bool,
    /// Record a contact task's forces (`plots/force/...`, a scene with `[force]`): the true and
    /// measured normal force, the set point and the wrist sensor's reading (force and torque,
    /// world frame), from the frames that have them, with their viewer tab. Off: none of it is
    /// in the recording.
    pub force: bool,
}

impl Default for RecordOptions {
    fn default() -> Self {
        Self {
            transform_rate_hz: 100.0,
            scalar_rate_hz: 1000.0,
            path_rate_hz: 10.0,
            thrust_scale_m_per_n: 0.05,
            wind_scale_m_per_n: 0.1,
            recording_name: None,
            estimate: false,
            rotor_speeds: false,
            disturbance_true: false,
            force: false,
        }
    }
}

impl RecordOptions {
    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), RecordError> {
        let fields = [
            ("transform_rate_hz", self.transform_rate_hz),
            ("scalar_rate_hz", self.scalar_rate_hz),
            ("path_rate_hz", self.path_rate_hz),
            ("thrust_scale_m_per_n", self.thrust_scale_m_per_n),
            ("wind_scale_m_per_n", self.wind_scale_m_per_n),
        ];
        for (field, value) in fields {
            if !(value.is_finite() && value > 0.0) {
                return Err(RecordError::InvalidOptions {
                    field,
                    detail: format!("must be a positive finite number, got {value}"),
                });
            }
        }
        Ok(())
    }
}
