//! The sequencing rules of a window session, pure so they are tested without a window: how a
//! flight ended, what that means for the session (plain `wakesim fly` or a campaign), and where
//! each flight records.

use std::path::{Path, PathBuf};

/// Why a flight ended: `summary.json`'s `ended_by`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndedBy {
    /// `--duration-s`, or a campaign run's time limit.
    Duration,
    /// The `--inputs` file ran out.
    InputsEnd,
    /// The aircraft crashed (ground impact, divergence).
    Crash,
    /// The reset key (or button, or `--reset-after-s`).
    Reset,
    /// The next-run key (or button).
    NextRun,
    /// The quit key (Escape).
    Quit,
    /// The cockpit window was closed.
    WindowClosed,
}

impl EndedBy {
    pub fn as_str(self) -> &'static str {
        match self {
            EndedBy::Duration => "duration",
            EndedBy::InputsEnd => "inputs_end",
            EndedBy::Crash => "crash",
            EndedBy::Reset => "reset",
            EndedBy::NextRun => "next_run",
            EndedBy::Quit => "quit",
            EndedBy::WindowClosed => "window_closed",
        }
    }
}

/// Who decides what is flown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SessionKind {
    /// `wakesim fly`: one scenario, flown again after each reset.
    Plain,
    /// `wakesim campaign fly`: one flight per campaign run.
    Campaign,
}

/// What the session does after a flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Then {
    /// Fly the same scenario (the same campaign run) again from its trimmed initial state.
    Restart,
    /// The run is over: the campaign asks its questionnaire, then flies the next run.
    RunDone,
    /// Close the window and end the session.
    End,
}

/// The session's reaction to the end of a flight.
///
/// Plain: reset and next run both restart (there is no next run to go to), everything else ends
/// the session as before (a scripted demo flies once; a crash ends it). Campaign: reset restarts
/// the run, next run / time limit / end of inputs / crash end the run (questionnaire), quit and
/// closing the window stop the session (the run is rated on resume, as any flown, unrated run).
pub fn then(kind: SessionKind, ended_by: EndedBy) -> Then {
    use EndedBy::*;
    match (kind, ended_by) {
        (_, Reset) => Then::Restart,
        (SessionKind::Plain, NextRun) => Then::Restart,
        (SessionKind::Plain, _) => Then::End,
        (SessionKind::Campaign, NextRun | Duration | InputsEnd | Crash) => Then::RunDone,
        (SessionKind::Campaign, Quit | WindowClosed) => Then::End,
    }
}

/// `path` with `-suffix` appended to its last component (`runs/rec` -> `runs/rec-2`).
fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "run".into());
    path.with_file_name(format!("{name}-{suffix}"))
}

/// Where flight `n` (from 1) of a `--record DIR` session records: `DIR`, then `DIR-2`, `DIR-3`.
pub fn record_dir(record: &Path, n: u32) -> PathBuf {
    if n <= 1 {
        record.to_path_buf()
    } else {
        with_suffix(record, &n.to_string())
    }
}

/// `path`, or `path-2`, `path-3`, ... the first for which `taken` is false (two time-stamped
/// flights in the same second must not share a folder).
pub fn first_free(path: &Path, taken: impl Fn(&Path) -> bool) -> PathBuf {
    if !taken(path) {
        return path.to_path_buf();
    }
    (2u32..)
        .map(|k| with_suffix(path, &k.to_string()))
        .find(|p| !taken(p))
        .unwrap_or_else(|| path.to_path_buf())
}

/// Where a campaign run's flight that the pilot reset is kept (complete, replayable, not rated):
/// beside the run's directory, `run-NNNNN-reset-K` for the first free K.
pub fn campaign_reset_dir(run_dir: &Path, taken: impl Fn(&Path) -> bool) -> PathBuf {
    (1u32..)
        .map(|k| with_suffix(run_dir, &format!("reset-{k}")))
        .find(|p| !taken(p))
        .unwrap_or_else(|| with_suffix(run_dir, "reset"))
}

/// True when `p` exists and is not an empty directory (where a recording must not go).
pub fn occupied(p: &Path) -> bool {
    p.exists()
        && std::fs::read_dir(p)
            .map(|mut d| d.next().is_some())
            .unwrap_or(true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn record_dirs_are_dir_then_numbered() {
        let d = Path::new("out/rec");
        assert_eq!(record_dir(d, 1), PathBuf::from("out/rec"));
        assert_eq!(record_dir(d, 2), PathBuf::from("out/rec-2"));
        assert_eq!(record_dir(d, 3), PathBuf::from("out/rec-3"));
        assert_eq!(record_dir(Path::new("rec/"), 2), PathBuf::from("rec-2"));
    }

    #[test]
    fn first_free_skips_taken_names() {
        let taken: HashSet<PathBuf> = ["runs/fly-1", "runs/fly-1-2"]
            .iter()
            .map(PathBuf::from)
            .collect();
        let t = |p: &Path| taken.contains(p);
        assert_eq!(
            first_free(Path::new("runs/fly-1"), t),
            PathBuf::from("runs/fly-1-3")
        );
        assert_eq!(
            first_free(Path::new("runs/fly-2"), t),
            PathBuf::from("runs/fly-2")
        );
        let taken = |p: &Path| p == Path::new("s/runs/run-00003-reset-1");
        assert_eq!(
            campaign_reset_dir(Path::new("s/runs/run-00003"), taken),
            PathBuf::from("s/runs/run-00003-reset-2")
        );
    }

    #[test]
    fn plain_fly_restarts_on_reset_and_next_run_and_ends_otherwise() {
        use EndedBy::*;
        for e in [Reset, NextRun] {
            assert_eq!(then(SessionKind::Plain, e), Then::Restart, "{e:?}");
        }
        for e in [Duration, InputsEnd, Crash, Quit, WindowClosed] {
            assert_eq!(then(SessionKind::Plain, e), Then::End, "{e:?}");
        }
    }

    #[test]
    fn campaign_restarts_the_run_on_reset_and_moves_on_after_it() {
        use EndedBy::*;
        assert_eq!(then(SessionKind::Campaign, Reset), Then::Restart);
        for e in [NextRun, Duration, InputsEnd, Crash] {
            assert_eq!(then(SessionKind::Campaign, e), Then::RunDone, "{e:?}");
        }
        for e in [Quit, WindowClosed] {
            assert_eq!(then(SessionKind::Campaign, e), Then::End, "{e:?}");
        }
    }

    #[test]
    fn end_reasons_have_stable_names() {
        let names: Vec<&str> = [
            EndedBy::Duration,
            EndedBy::InputsEnd,
            EndedBy::Crash,
            EndedBy::Reset,
            EndedBy::NextRun,
            EndedBy::Quit,
            EndedBy::WindowClosed,
        ]
        .iter()
        .map(|e| e.as_str())
        .collect();
        assert_eq!(
            names,
            [
                "duration",
                "inputs_end",
                "crash",
                "reset",
                "next_run",
                "quit",
                "window_closed"
            ]
        );
    }
}
