//! A command delay of whole control periods: what reaches the actuators in period `k` is the
//! command of period `k - N`.
//!
//! A ring of the last `N` commands. Before `N` commands have gone in, the line holds the first
//! one (the actuators start as if that command had been held for ever: a run starting in hover
//! starts on its hover command, not on zero). `N = 0` passes each command through unchanged.

/// A delay line of `N` periods for values of type `T`.
#[derive(Debug, Clone, PartialEq)]
pub struct CommandDelay<T> {
    periods: usize,
    ring: Vec<T>,
    /// The slot holding the oldest value.
    next: usize,
}

impl<T: Copy> CommandDelay<T> {
    /// A delay of `periods` control periods, empty until the first [`Self::push`].
    pub fn new(periods: usize) -> Self {
        Self {
            periods,
            ring: Vec::with_capacity(periods),
            next: 0,
        }
    }

    /// The delay (control periods).
    pub fn periods(&self) -> usize {
        self.periods
    }

    /// Puts this period's command in; the command `N` periods old comes out.
    pub fn push(&mut self, command: T) -> T {
        if self.periods == 0 {
            return command;
        }
        if self.ring.is_empty() {
            self.ring.resize(self.periods, command);
        }
        let out = std::mem::replace(&mut self.ring[self.next], command);
        self.next = (self.next + 1) % self.periods;
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_is_the_input_n_periods_earlier() {
        for n in [0usize, 1, 3, 7] {
            let mut d = CommandDelay::new(n);
            let input: Vec<i32> = (0..40).map(|k| k * k + 5).collect();
            for (k, &c) in input.iter().enumerate() {
                let expected = input[k.saturating_sub(n)];
                assert_eq!(d.push(c), expected, "N = {n}, period {k}");
            }
        }
    }
}
