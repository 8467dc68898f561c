//! The run loop: every control period, in this order,
//! **poll** (stop requests: a signal, a failed output) -> [`Episode::sense`] (**events** ->
//! **sense** -> **reference**) -> **control** -> [`Episode::act`] (**record** -> **actuate +
//! integrate** -> **check**), until the episode is over; then [`Episode::finish`].
//!
//! The state is recorded before the engine steps: a frame at time t holds the state at t and
//! the input applied over [t, t + dt). Nothing grows with the duration: frames go to the
//! observer (which streams them to files) and only online statistics stay in memory. Every
//! run ends with a [`Stop`](crate::run_types::Stop): completed, diverged, interrupted (the
//! observer asked to stop, e.g. on a signal) or error (the reference or an output failed), and
//! returns everything computed so far.

use uam_model::interface::{ControlOutput, Controller};

use crate::episode::{Episode, Observation};
use crate::run_types::{RunObserver, RunOutput, StopRequest};

/// Runs `episode` to its end with `controller`: [`run_with`] a control that cannot fail.
pub fn run(
    episode: Episode<'_>,
    controller: &mut dyn Controller,
    observer: &mut dyn RunObserver,
) -> RunOutput {
    run_with(episode, observer, |o| {
        Ok(controller.step(&o.measurement, &o.reference.reference))
    })
}

/// Runs `episode` to its end: every period the observer is polled (a request stops it there),
/// the period opened, `control` asked for its output (an `Err` stops it there, e.g. a Python
/// controller that raised), and the period closed with that output.
pub fn run_with(
    mut episode: Episode<'_>,
    observer: &mut dyn RunObserver,
    mut control: impl FnMut(&Observation) -> Result<ControlOutput, StopRequest>,
) -> RunOutput {
    while !episode.is_over() {
        // poll: stop requests (signals, failed outputs)
        if let Some(request) = observer.poll() {
            episode.request_stop(request);
            break;
        }
        // events, sense, reference
        let Some(o) = episode.sense(observer) else {
            break;
        };
        // control
        match control(&o) {
            // record, actuate + integrate, check
            Ok(c) => episode.act(&c, observer),
            Err(request) => {
                episode.request_stop(request);
                break;
            }
        }
    }
    episode.finish(observer)
}
