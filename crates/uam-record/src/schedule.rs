//! Down-sampling of the frame stream to a fixed rate of simulation time.
//!
//! A frame at time `t` is due when it is the first frame in its period
//! `k = floor((t - t0) * rate)`, `t0` being the first frame's time. With frames at 1 kHz and a
//! rate of 100 Hz this keeps every tenth frame; with a rate above the frame rate it keeps every
//! frame. A run of `T` seconds gives `floor(T * rate) + 1` samples (both ends included).

/// Relative slack on the period index, so that `t = k / rate` computed in floating point still
/// falls into period `k`.
const SLACK: f64 = 1e-6;

/// Decides which frames are due at one rate.
#[derive(Debug, Clone)]
pub(crate) struct Schedule {
    rate_hz: f64,
    start: Option<f64>,
    next_period: i64,
}

impl Schedule {
    /// A schedule at `rate_hz` (Hz of simulation time, positive).
    pub(crate) fn new(rate_hz: f64) -> Self {
        Self {
            rate_hz,
            start: None,
            next_period: 0,
        }
    }

    /// Whether the frame at `time` (s) is due; marks its period as done if so. Times must not
    /// decrease between calls.
    pub(crate) fn due(&mut self, time: f64) -> bool {
        let start = *self.start.get_or_insert(time);
        let period = ((time - start) * self.rate_hz + SLACK).floor() as i64;
        if period >= self.next_period {
            self.next_period = period + 1;
            true
        } else {
            false
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_one_frame_per_period_and_both_ends() {
        let mut s = Schedule::new(100.0);
        let n = (0..=2000).filter(|&i| s.due(i as f64 * 1e-3)).count();
        assert_eq!(n, 201);
    }

    #[test]
    fn a_rate_above_the_frame_rate_keeps_every_frame() {
        let mut s = Schedule::new(5000.0);
        let n = (0..1000).filter(|&i| s.due(0.5 + i as f64 * 1e-3)).count();
        assert_eq!(n, 1000);
    }
}
