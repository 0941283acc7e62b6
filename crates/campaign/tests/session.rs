//! `campaign fly` sessions: answers stored per run, stop and resume where it left off, and the
//! metrics of a recorded run equal to the simulation's own.

mod common;

use campaign::HazardClass;
use campaign::Outcome;
use campaign::metrics::{Metrics, metrics_from_timeseries};
use campaign::questionnaire::{Answers, ContinueOrAbort, Rating};
use campaign::runner::{fly_unmanned_observed, scenario_for};
use campaign::session::{FlySession, RunState, rated_runs};
use rundir::{RunInfo, RunWriter};
use std::path::Path;

/// What the cockpit would do: fly the run (here with the pilot model) and write its directory
/// with the one run writer, without the end rules' verdict (a pilot's run has none).
fn fly_into(setup: &campaign::RunSetup, plan: &campaign::RunPlan, dir: &Path) -> sim::Sim {
    let sc = scenario_for(setup, plan).unwrap();
    std::fs::create_dir_all(dir).unwrap();
    let mut w = RunWriter::create(dir, &sc.to_toml(), 1).unwrap();
    let flown = fly_unmanned_observed(setup, plan, sc, |tick, dt_s, c, s| {
        Ok(w.record(tick, dt_s, c, s)?)
    })
    .unwrap();
    w.finish(RunInfo::of(&flown.sim), None::<Outcome>, Default::default())
        .unwrap();
    flown.sim
}

fn answers(hazardous: bool, run_index: u64) -> Answers {
    Answers {
        pilot: "A".into(),
        run_index,
        answered_utc: "2026-01-01T00:00:00Z".into(),
        flown_by: "pilot".into(),
        answered_by: "pilot".into(),
        description: "a roll".into(),
        continue_or_abort: ContinueOrAbort::Continued,
        hazardous,
        primary_hazard: None,
        comments: String::new(),
        rating: Rating {
            aircraft_control: 2,
            demands_on_pilot: 2,
            aircraft_excursions: 2,
            hazard: 2,
        },
    }
}

#[test]
fn a_session_stores_answers_and_resumes_where_it_left_off() {
    let mut c = common::small_campaign(7);
    c.timing.max_duration_s = 20.0;
    let text = toml::to_string(&c).unwrap();
    let setup = common::setup(c);
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("session");
    let mut s = FlySession::open(&dir, &setup, &text, common::PILOT, "A").unwrap();
    let (p0, st) = s.next().unwrap();
    assert_eq!((p0.index, st), (0, RunState::ToFly));
    let d0 = s.prepare_run_dir(p0.index).unwrap();
    fly_into(&setup, &p0, &d0);
    let r0 = s.complete(&p0, &answers(true, p0.index)).unwrap();
    assert_eq!(r0.result.hazard, HazardClass::Hazardous);
    assert!(d0.join("answers.json").exists() && d0.join("result.json").exists());

    // Run 1 flown, then the session stops before the questionnaire is answered.
    let (p1, _) = s.next().unwrap();
    assert_eq!(p1.index, 1);
    let d1 = s.prepare_run_dir(p1.index).unwrap();
    fly_into(&setup, &p1, &d1);
    drop(s);

    // Resumed: run 1 is to be rated, not flown again.
    let mut s = FlySession::open(&dir, &setup, &text, common::PILOT, "A").unwrap();
    assert_eq!(s.progress.completed, vec![0]);
    assert_eq!(s.next().unwrap(), (p1, RunState::ToRate));
    s.complete(&p1, &answers(false, p1.index)).unwrap();
    let (p2, st) = s.next().unwrap();
    assert_eq!((p2.index, st), (2, RunState::ToFly));
    // A directory of a flight cut off (no summary) is cleared before flying again.
    std::fs::create_dir_all(s.run_dir(2)).unwrap();
    std::fs::write(s.run_dir(2).join("timeseries.csv"), "partial").unwrap();
    assert_eq!(s.next().unwrap().1, RunState::ToFly);
    s.prepare_run_dir(2).unwrap();
    assert!(!s.run_dir(2).exists());

    let rated = rated_runs(&dir).unwrap();
    assert_eq!(rated.len(), 2);
    assert_eq!(rated[0].answers.as_ref().unwrap().run_index, 0);
    assert_eq!(rated[1].result.hazard, HazardClass::Nonhazardous);

    // Another pilot, or another campaign, cannot continue this session.
    assert!(FlySession::open(&dir, &setup, &text, common::PILOT, "B").is_err());
    assert!(
        FlySession::open(
            &dir,
            &setup,
            &(text.clone() + "\n# edited\n"),
            common::PILOT,
            "A"
        )
        .is_err()
    );
}

/// `analyze` reads only a pilot's ratings as ratings: a run answered by script is left out of
/// the runs (every figure, fit and count) and named; a pilot-model run stored unrated is an
/// unmanned run classified by the campaign's criteria.
#[test]
fn scripted_answers_are_left_out_of_the_analysis_and_pilot_model_runs_are_unmanned() {
    let mut c = common::small_campaign(7);
    c.timing.max_duration_s = 20.0;
    let text = toml::to_string(&c).unwrap();
    let setup = common::setup(c);
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("session");
    let mut s = FlySession::open(&dir, &setup, &text, common::PILOT, "A").unwrap();
    for k in 0..3u64 {
        let (p, _) = s.next().unwrap();
        let d = s.prepare_run_dir(p.index).unwrap();
        match k {
            0 => {
                fly_into(&setup, &p, &d);
                s.complete(&p, &answers(true, p.index)).unwrap();
            }
            1 => {
                fly_into(&setup, &p, &d);
                let scripted = Answers {
                    answered_by: "script".into(),
                    ..answers(true, p.index)
                };
                s.complete(&p, &scripted).unwrap();
            }
            _ => {
                std::fs::create_dir_all(&d).unwrap();
                campaign::runner::fly_unmanned_into(&setup, &p, &d, "pilot model").unwrap();
                let r = s.complete_unrated(&p).unwrap();
                assert!(r.answers.is_none() && !r.is_pilot_rating());
                assert!(!d.join("answers.json").exists());
            }
        }
    }
    let loaded = campaign::analysis::load_dir(&dir).unwrap();
    let got: Vec<(u64, bool, &str)> = loaded
        .runs
        .iter()
        .map(|r| (r.result.plan.index, r.rated, r.source.as_str()))
        .collect();
    assert_eq!(got, vec![(0, true, "pilot A"), (2, false, "pilot model")]);
    assert_eq!(loaded.not_rated_by_pilot, vec![1]);
    assert!(loaded.left_out_note().unwrap().contains("run index 1"));
    // The pilot-model run's class is the sweep's (the campaign's criteria on its outcome).
    let sweep = campaign::fly_unmanned(&setup, &setup.plans[2], None).unwrap();
    assert_eq!(loaded.runs[1].result.hazard, sweep.hazard);
    assert_eq!(loaded.runs[1].result.outcome, sweep.outcome);
}

#[test]
fn metrics_of_a_recorded_run_equal_the_simulations() {
    let setup = common::setup(common::small_campaign(3));
    let plan = *setup.plans.iter().find(|p| p.encounter.is_some()).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let sim = fly_into(&setup, &plan, tmp.path());
    let sc = sim::Scenario::from_toml(
        &std::fs::read_to_string(tmp.path().join("scenario.toml")).unwrap(),
        "s",
    )
    .unwrap();
    let ts = std::fs::read_to_string(tmp.path().join("timeseries.csv")).unwrap();
    let replayed = metrics_from_timeseries(&sc, &ts, "timeseries.csv").unwrap();
    let direct = Metrics::from_sim(&sim.metrics);
    assert!(direct.max_wake_roll_accel_dps2.is_some(), "{direct:?}");
    assert_eq!(replayed.encounter_h_m, direct.encounter_h_m);
    assert_eq!(replayed.max_bank_deg, direct.max_bank_deg);
    assert_eq!(replayed.max_roll_rate_dps, direct.max_roll_rate_dps);
    assert_eq!(replayed.alt_loss_m, direct.alt_loss_m);
    assert_eq!(replayed.min_h_m, direct.min_h_m);
    let (a, b) = (
        replayed.max_wake_roll_accel_dps2.unwrap(),
        direct.max_wake_roll_accel_dps2.unwrap(),
    );
    assert!((a - b).abs() <= 1e-9 * b.abs(), "{a} {b}");
    let (a, b) = (
        replayed.roll_control_ratio.unwrap(),
        direct.roll_control_ratio.unwrap(),
    );
    assert!((a - b).abs() <= 1e-3 * b.abs(), "{a} {b}");
}

/// A crash keeps its typed reason through `summary.json`: the writer stores it, the session
/// reads it back into the summary type, and `outcome_of` decides on its kind; a summary from
/// before the typed reason (plain text) reads the same.
#[test]
fn a_crash_reason_round_trips_through_the_summary_and_decides_the_outcome() {
    use campaign::session::outcome_of;
    use flight::{CrashReason, FlightStatus};
    let tmp = tempfile::tempdir().unwrap();
    // Fly the approach into the ground with the gear coming up: a crash however it meets the
    // ground (gear not down, or an airframe point).
    let mut sim = sim::Sim::new(sim::presets::scenario("approach").unwrap()).unwrap();
    let schedule =
        sim::InputSchedule::parse("t_s,column,gear_down\n0,-0.5,0\n", "dive.csv").unwrap();

    let mut w = RunWriter::create(tmp.path(), &sim.scenario.to_toml(), 10).unwrap();
    let dt_s = sim.dt_s();
    sim::sink::scripted::fly(&mut sim, Some(&schedule), 200 * 120, None, |t, c, s| {
        w.record(t, dt_s, c, s)
    })
    .unwrap();
    let FlightStatus::Crashed { tick, reason } = sim.aircraft.status.clone() else {
        panic!("the dive did not crash: {:?}", sim.aircraft.status);
    };
    assert!(!reason.is_divergence(), "{reason}");
    w.finish(RunInfo::of(&sim), None::<Outcome>, Default::default())
        .unwrap();
    let text = std::fs::read_to_string(tmp.path().join("summary.json")).unwrap();
    assert!(text.contains(&format!("crashed: {reason}")), "{text}");
    let back: sim::summary::Summary<Outcome> = rundir::read_summary(tmp.path()).unwrap();
    assert_eq!(back.status, sim.aircraft.status, "typed and exact");
    assert_eq!(back.decided_outcome, None);
    assert_eq!(outcome_of(&back, &answers(true, 0)), Outcome::GroundImpact);

    // A divergence is loss of control.
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["status"]["Crashed"]["reason"] = serde_json::to_value(CrashReason::Diverged).unwrap();
    let diverged: sim::summary::Summary<Outcome> =
        sim::summary::Summary::from_json(&v.to_string()).unwrap();
    assert_eq!(
        outcome_of(&diverged, &answers(true, 0)),
        Outcome::LossOfControl
    );

    // Summaries written before the typed reason carried its text.
    v["status"]["Crashed"]["reason"] = "diverged: the state left the range the model covers".into();
    let old: sim::summary::Summary<Outcome> =
        sim::summary::Summary::from_json(&v.to_string()).unwrap();
    assert_eq!(
        old.status,
        FlightStatus::Crashed {
            tick,
            reason: CrashReason::Diverged
        }
    );
    v["status"]["Crashed"]["reason"] = reason.to_string().into();
    let old: sim::summary::Summary<Outcome> =
        sim::summary::Summary::from_json(&v.to_string()).unwrap();
    assert_eq!(outcome_of(&old, &answers(true, 0)), Outcome::GroundImpact);
    v["status"]["Crashed"]["reason"] = "hit by a bird".into();
    let e = sim::summary::Summary::<Outcome>::from_json(&v.to_string()).unwrap_err();
    assert!(e.to_string().contains("hit by a bird"), "{e}");
}
