//! A fixed-rate loop over any [`Clock`]: the thread that calls it is the caller's business.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use crate::clock::Clock;
use crate::pacer::Pacer;

/// What the loop body sees at each wake-up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Wake {
    /// Steps to run now (0 while paused or after an early wake-up). The body owns the sim
    /// tick and advances it by exactly this many steps.
    pub steps: u32,
    /// Clock time of this wake-up.
    pub now: Duration,
    /// Whether the pacer is paused (inputs can still be read and the screen updated).
    pub paused: bool,
    /// Slips counted so far, this wake-up's included: the pacer's own count (the one
    /// `Pacer::summary` reports), so a status display never has to re-derive it.
    pub slips: u64,
}

/// What the loop body asks for after a wake-up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoopControl {
    /// Carry on.
    Continue,
    /// Pause: no steps until `Resume`, no catch-up burst after it.
    Pause,
    /// Resume after a pause.
    Resume,
    /// Re-base the schedule at the current time (scenario reset, next run).
    Reset,
    /// Leave the loop.
    Stop,
}

/// Why [`run_fixed_rate`] returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunOutcome {
    /// The stop flag was raised.
    StopFlag,
    /// The body returned [`LoopControl::Stop`].
    Stopped,
}

/// Run `body` once per wake-up on `pacer`'s schedule until `stop` is raised or the body
/// returns [`LoopControl::Stop`].
///
/// Each iteration reads `clock.now()`, asks the pacer for the step count, calls the body,
/// applies its request, and sleeps until the next absolute deadline. `stop` is checked once per
/// wake-up, so another thread can end the loop within one step period.
pub fn run_fixed_rate<F>(
    clock: &dyn Clock,
    pacer: &mut Pacer,
    stop: &AtomicBool,
    mut body: F,
) -> RunOutcome
where
    F: FnMut(Wake) -> LoopControl,
{
    loop {
        if stop.load(Ordering::Acquire) {
            return RunOutcome::StopFlag;
        }
        let now = clock.now();
        let steps = pacer.poll(now);
        let wake = Wake {
            steps,
            now,
            paused: pacer.is_paused(),
            slips: pacer.slips(),
        };
        match body(wake) {
            LoopControl::Continue => {}
            LoopControl::Pause => pacer.pause(clock.now()),
            LoopControl::Resume => pacer.resume(clock.now()),
            LoopControl::Reset => pacer.reset(clock.now()),
            LoopControl::Stop => return RunOutcome::Stopped,
        }
        clock.sleep_until(pacer.next_deadline());
    }
}
