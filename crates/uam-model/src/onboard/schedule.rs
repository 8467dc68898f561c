//! When a periodic, delayed sensor takes a sample and when the sample arrives, on the control
//! grid: a sample is taken in the control period where `floor(t * rate)` increments (and in
//! the first period, `t = 0`), and delivered in the first period whose time is
//! `>= taken + latency`. Both comparisons allow [`TIME_TOLERANCE`] for the rounding of
//! `k * dt`.

use std::collections::VecDeque;

use crate::error::ModelError;

/// Slack in the schedule's time comparisons (s): far below any control period, far above the
/// rounding of `k * dt`.
pub const TIME_TOLERANCE: f64 = 1e-9;

/// The sampling grid and the delay line of one sensor whose samples are of type `T`.
#[derive(Debug, Clone)]
pub(crate) struct Schedule<T> {
    rate: f64,
    latency: f64,
    last_index: Option<i64>,
    pending: VecDeque<(f64, T)>,
}

impl<T> Schedule<T> {
    /// A sensor sampling at `rate` (Hz) whose samples arrive `latency` (s) after they are taken.
    pub(crate) fn new(rate: f64, latency: f64) -> Self {
        Self {
            rate,
            latency,
            last_index: None,
            pending: VecDeque::new(),
        }
    }

    /// Whether the period starting at `time` (s) takes a sample. Call once per period, in
    /// time order.
    pub(crate) fn due(&mut self, time: f64) -> bool {
        let index = (time * self.rate + TIME_TOLERANCE * self.rate).floor() as i64;
        let due = self.last_index.is_none_or(|last| index > last);
        if due {
            self.last_index = Some(index);
        }
        due
    }

    /// Puts a sample taken at `taken` (s) on the delay line.
    pub(crate) fn push(&mut self, taken: f64, sample: T) {
        self.pending.push_back((taken, sample));
    }

    /// The oldest sample whose arrival time has come at `time` (s), with when it was taken.
    /// Samples are taken at most once a period and the latency is fixed, so at most one
    /// arrives per period.
    pub(crate) fn arrived(&mut self, time: f64) -> Option<(f64, T)> {
        let (taken, _) = self.pending.front()?;
        if time + TIME_TOLERANCE >= taken + self.latency {
            self.pending.pop_front()
        } else {
            None
        }
    }
}

/// Checks a sensor's `rate` (Hz: finite, > 0, at most the control rate `1 / control_dt`) and
/// `latency` (s: finite, >= 0, shorter than the run's `duration`); `prefix` names the table
/// (`sensors.mocap`).
pub(crate) fn validate_timing(
    prefix: &str,
    rate: f64,
    latency: f64,
    duration: f64,
    control_dt: f64,
) -> Result<(), ModelError> {
    let control_rate = 1.0 / control_dt;
    if !(rate.is_finite() && rate > 0.0) {
        return Err(invalid(
            prefix,
            "rate",
            format!("{rate} Hz must be finite and > 0"),
        ));
    }
    if rate > control_rate * (1.0 + 1e-9) {
        return Err(invalid(
            prefix,
            "rate",
            format!(
                "{rate} Hz is faster than the control rate {control_rate} Hz (samples are taken on the control grid)"
            ),
        ));
    }
    if !(latency.is_finite() && latency >= 0.0) {
        return Err(invalid(
            prefix,
            "latency",
            format!("{latency} s must be finite and >= 0"),
        ));
    }
    if latency >= duration {
        return Err(invalid(
            prefix,
            "latency",
            format!(
                "{latency} s is not shorter than the run ({duration} s): no sample would arrive"
            ),
        ));
    }
    Ok(())
}

/// Checks that a standard deviation (or density) is finite, >= 0 and at most `max` (one of
/// [`super::bounds`]), `unit` naming its unit in the message.
pub(crate) fn validate_std(
    prefix: &str,
    field: &str,
    value: f64,
    max: f64,
    unit: &str,
) -> Result<(), ModelError> {
    if value.is_finite() && (0.0..=max).contains(&value) {
        Ok(())
    } else {
        Err(invalid(
            prefix,
            field,
            format!(
                "{value} must be finite and >= 0, at most {max} {unit} (a physical bound, docs/scenes.md)"
            ),
        ))
    }
}

/// [`ModelError::InvalidParameter`] naming `prefix.field`.
pub(crate) fn invalid(prefix: &str, field: &str, detail: String) -> ModelError {
    ModelError::InvalidParameter {
        name: format!("{prefix}.{field}"),
        detail,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sensor_at_the_control_rate_samples_every_period_and_delays_by_whole_periods() {
        let dt = 1e-3;
        let mut s = Schedule::new(1000.0, 3e-3);
        let mut arrivals = Vec::new();
        for k in 0..20 {
            let t = k as f64 * dt;
            assert!(s.due(t), "period {k}");
            s.push(t, k);
            if let Some((taken, sample)) = s.arrived(t) {
                arrivals.push((k, sample, taken));
            }
        }
        assert_eq!(arrivals.len(), 17);
        for (k, sample, _) in arrivals {
            assert_eq!(k - sample, 3);
        }
    }
}
