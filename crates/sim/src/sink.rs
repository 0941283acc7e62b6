//! Where each tick's motion command goes: the motion platform's link (the binary's UDP sender),
//! or a test's observer. The loop that steps the simulation calls it right after the step, so a
//! packet leaves from the simulation thread, never from a thread that writes files.

/// Receives the motion washout's output of every tick that has one.
pub trait MotionSink {
    fn send(&mut self, motion: &washout::MotionOutput);
}

/// Stepping a `Sim` for a fixed number of ticks with scripted controls: the loop of
/// `wakesim run` and `replay`.
pub mod scripted {
    use super::MotionSink;
    use crate::inputs::InputSchedule;
    use crate::record::Sample;
    use crate::runner::Sim;
    use flight::PilotControls;

    /// Fly `ticks` ticks (or until a crash) with the controls of `schedule` (trim without one).
    /// After each step the motion command goes to `motion` and the tick to `record`; an error of
    /// `record` ends the run.
    pub fn fly<E>(
        sim: &mut Sim,
        schedule: Option<&InputSchedule>,
        ticks: u64,
        mut motion: Option<&mut dyn MotionSink>,
        mut record: impl FnMut(u64, &PilotControls, &Sample) -> Result<(), E>,
    ) -> Result<(), E> {
        let trim = sim.trim_controls();
        let mut player = schedule.map(|s| s.player(sim.dt_s()));
        for tick in 0..ticks {
            let c = match &mut player {
                Some(p) => p.controls(tick, &trim),
                None => trim,
            };
            let sample = sim.step(&c);
            if let (Some(m), Some(sink)) = (&sample.motion, motion.as_deref_mut()) {
                sink.send(m);
            }
            record(tick, &c, &sample)?;
            if sim.aircraft.is_crashed() {
                break;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The test's own observer: the ticks of the commands it was handed.
    #[derive(Default)]
    struct Seen(Vec<u64>);

    impl MotionSink for Seen {
        fn send(&mut self, m: &washout::MotionOutput) {
            self.0.push(m.tick);
        }
    }

    #[test]
    fn the_run_loop_hands_each_ticks_motion_command_to_the_sink_once_right_after_the_step() {
        let sc = crate::presets::scenario("approach").unwrap();
        assert!(
            sc.washout_data.is_some(),
            "the approach carries the S.01 washout"
        );
        let mut sim = crate::Sim::new(sc).unwrap();
        let mut sink = Seen::default();
        let mut recorded = Vec::new();
        scripted::fly(&mut sim, None, 50, Some(&mut sink), |tick, _, s| {
            recorded.push((tick, s.motion.map(|m| m.tick)));
            Ok::<_, ()>(())
        })
        .unwrap();
        assert_eq!(sink.0, (0..50).collect::<Vec<u64>>());
        // The sink saw each tick's command before the recorder got the tick.
        assert!(recorded.iter().all(|(t, m)| *m == Some(*t)), "{recorded:?}");
    }
}
