//! End-to-end: an unmanned sweep of the Table V campaign, sharded and merged, and the hazard
//! analysis report, through the real binary.

use std::fs;
use wakesim_e2e::*;

/// A small campaign: the shipped sweep with one Table V cell, both vortices, no turbulence,
/// VFR and 2 replicates (8 runs).
fn small() -> String {
    one_cell_campaign(2)
}

#[test]
fn sweep_shards_merge_and_analyze() {
    let d = tempfile::tempdir().unwrap();
    fs::write(d.path().join("small.toml"), small()).unwrap();
    // All runs on one machine, and the same runs as two shards.
    let o = wakesim(
        d.path(),
        &["sweep", "small.toml", "--jobs", "2", "--out", "one"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    for (i, dir) in ["s0", "s1"].iter().enumerate() {
        let shard = format!("{i}/2");
        let o = wakesim(
            d.path(),
            &["sweep", "small.toml", "--shard", &shard, "--out", dir],
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let results = fs::read_to_string(d.path().join("one/results.csv")).unwrap();
    assert_eq!(results.lines().count(), 9, "{results}");
    let header = results.lines().next().unwrap();
    for col in [
        "encounter_h_m",
        "vortex_met",
        "max_bank_deg",
        "max_roll_rate_dps",
        "max_wake_roll_accel_dps2",
        "roll_control_ratio",
        "alt_loss_m",
        "min_h_m",
        "outcome",
    ] {
        assert!(header.contains(col), "results.csv lacks {col}: {header}");
    }
    let o = wakesim(d.path(), &["merge", "s0", "s1", "--out", "merged"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The merged shards cover the same runs with the same results as one machine.
    let merged = fs::read_to_string(d.path().join("merged/results.csv")).unwrap();
    let body = |s: &str| s.lines().skip(1).map(str::to_string).collect::<Vec<_>>();
    assert_eq!(body(&merged), body(&results));
    assert_eq!(merged, results, "merged shards differ from one machine");
    let o = wakesim(
        d.path(),
        &["analyze", "one", "--out", "report", "--no-history"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let report_dir = d.path().join("report");
    let has_md = fs::read_dir(&report_dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .any(|e| e.path().extension().is_some_and(|x| x == "md"));
    let has_png = fs::read_dir(&report_dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .any(|e| e.path().extension().is_some_and(|x| x == "png"));
    assert!(has_md && has_png, "report lacks markdown or figures");
}

#[test]
fn bad_campaign_and_corrupt_results_are_clear_errors() {
    let d = tempfile::tempdir().unwrap();
    let text = format!("bogus_key_s = 1\n{}", small());
    fs::write(d.path().join("bad.toml"), text).unwrap();
    let o = wakesim(
        d.path(),
        &["sweep", "bad.toml", "--limit", "1", "--out", "x"],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("bad.toml") && stderr(&o).contains("bogus_key_s"),
        "{}",
        stderr(&o)
    );
    fs::write(d.path().join("small.toml"), small()).unwrap();
    let o = wakesim(
        d.path(),
        &["sweep", "small.toml", "--limit", "2", "--out", "r"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let p = d.path().join("r/results.csv");
    let t = fs::read_to_string(&p).unwrap();
    let lines: Vec<&str> = t.lines().collect();
    let mut broken = lines[0].to_string() + "\n";
    broken.push_str(&lines[1].replace(',', ";"));
    broken.push('\n');
    fs::write(&p, broken).unwrap();
    let o = wakesim(d.path(), &["analyze", "r", "--out", "rep"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("results.csv"), "{}", stderr(&o));
}

/// `campaign fly` of `two.toml` with the pilot model into `s`.
const PILOT_MODEL_FLY: [&str; 8] = [
    "campaign",
    "fly",
    "two.toml",
    "--pilot",
    "A",
    "--out",
    "s",
    "--pilot-model",
];

/// The two-run campaign flown by the pilot model into `s`. Its stdin is empty: the pilot model
/// needs no Enter presses and answers no questionnaire.
fn fly_two_runs_with_the_pilot_model(dir: &std::path::Path) -> std::process::Output {
    fs::write(dir.join("two.toml"), two_run_campaign()).unwrap();
    let o = wakesim_stdin(dir, &PILOT_MODEL_FLY, "", &[]);
    assert!(o.status.success(), "{}\n{}", stderr(&o), stdout(&o));
    o
}

#[test]
fn campaign_fly_with_the_pilot_model_stores_both_runs_unrated_and_resumes_done() {
    let d = tempfile::tempdir().unwrap();
    let o = fly_two_runs_with_the_pilot_model(d.path());
    assert!(
        stdout(&o).contains("Campaign complete: 2 runs flown by the pilot model, unrated"),
        "{}",
        stdout(&o)
    );
    assert!(!stdout(&o).contains("press Enter"), "{}", stdout(&o));
    for run in ["run-00000", "run-00001"] {
        let dir = d.path().join("s/runs").join(run);
        // No answers: the pilot model rates nothing; its class is the campaign's criteria'.
        assert!(!dir.join("answers.json").exists(), "{run}");
        let r: serde_json::Value =
            serde_json::from_slice(&fs::read(dir.join("result.json")).unwrap()).unwrap();
        assert!(r["answers"].is_null(), "{r}");
        assert!(r["result"]["hazard"].is_string(), "{r}");
    }
    // `analyze` reads them as unmanned runs (no boundary fitted to pilot ratings).
    let o = wakesim(d.path(), &["analyze", "s", "--out", "rep", "--no-history"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("2 runs from 1 directories"),
        "{}",
        stdout(&o)
    );
    assert!(!stdout(&o).contains(" rated runs"), "{}", stdout(&o));
    // Resuming a complete session flies nothing and asks nothing.
    let o = wakesim_stdin(d.path(), &PILOT_MODEL_FLY, "", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("2 done"), "{}", stdout(&o));
}

/// The same campaign run index flown by `sweep` and by `campaign fly --pilot-model` (one loop and
/// one set of end rules, `campaign::runner::fly_unmanned_sim`) gives the same outcome and metrics.
#[test]
fn sweep_and_campaign_fly_pilot_model_agree_run_by_run() {
    let d = tempfile::tempdir().unwrap();
    fs::write(d.path().join("two.toml"), two_run_campaign()).unwrap();
    let o = wakesim(d.path(), &["sweep", "two.toml", "--out", "sw"]);
    assert!(o.status.success(), "{}", stderr(&o));
    fly_two_runs_with_the_pilot_model(d.path());
    let results = fs::read_to_string(d.path().join("sw/results.csv")).unwrap();
    let mut lines = results.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        let index: u64 = f[col("index")].parse().unwrap();
        let dir = d.path().join(format!("s/runs/run-{index:05}"));
        let r: serde_json::Value =
            serde_json::from_slice(&fs::read(dir.join("result.json")).unwrap()).unwrap();
        let res = &r["result"];
        assert_eq!(
            res["outcome"].as_str(),
            Some(f[col("outcome")]),
            "run {index}: {r}"
        );
        assert_eq!(
            res["metrics"]["vortex_met"].as_bool(),
            Some(f[col("vortex_met")] == "true")
        );
        for m in [
            "encounter_h_m",
            "max_bank_deg",
            "max_roll_rate_dps",
            "max_wake_roll_accel_dps2",
            "roll_control_ratio",
            "alt_loss_m",
            "min_h_m",
            "time_to_wings_level_s",
        ] {
            let csv = f[col(m)];
            let json = &res["metrics"][m];
            if csv.is_empty() {
                assert!(json.is_null(), "run {index} {m}: {json} vs empty");
            } else {
                assert_eq!(
                    json.as_f64(),
                    Some(csv.parse::<f64>().unwrap()),
                    "run {index} {m}: result.json {json} vs results.csv {csv}"
                );
            }
        }
        // The time to wings level recomputed here from the run's recorded time series (first
        // row with a wake load, then the last row outside the campaign's 5 deg settle band).
        let ts = fs::read_to_string(dir.join("timeseries.csv")).unwrap();
        let mut rows = ts.lines();
        let names: Vec<&str> = rows.next().unwrap().split(',').collect();
        let at = |n: &str| names.iter().position(|h| *h == n).unwrap();
        let (t_i, phi_i) = (at("t_s"), at("phi_rad"));
        let loads: Vec<usize> = [
            "wake_l_n_m",
            "wake_m_n_m",
            "wake_n_n_m",
            "wake_fx_n",
            "wake_fy_n",
            "wake_fz_n",
        ]
        .iter()
        .map(|n| at(n))
        .collect();
        let mut contact: Option<f64> = None;
        let (mut left, mut back_in, mut last_out) = (false, None::<f64>, false);
        for r in rows {
            let v: Vec<&str> = r.split(',').collect();
            let t: f64 = v[t_i].parse().unwrap();
            if contact.is_none() && loads.iter().any(|&k| v[k].parse::<f64>().unwrap() != 0.0) {
                contact = Some(t);
            }
            if contact.is_some() {
                let out = v[phi_i].parse::<f64>().unwrap().to_degrees().abs() >= 5.0;
                if out {
                    left = true;
                    back_in = None;
                } else if back_in.is_none() {
                    back_in = Some(t);
                }
                last_out = out;
            }
        }
        let expected = match (contact, left, last_out) {
            (None, ..) | (Some(_), true, true) => None,
            (Some(_), false, _) => Some(0.0),
            (Some(t0), true, false) => back_in.map(|t| t - t0),
        };
        let csv = f[col("time_to_wings_level_s")];
        match expected {
            None => assert!(csv.is_empty(), "run {index}: {csv}, expected none"),
            Some(e) => {
                let got: f64 = csv.parse().unwrap();
                assert!(
                    (got - e).abs() < 1e-9,
                    "run {index}: {got} vs {e} from the time series"
                );
            }
        }
    }
}

/// Two real processes on one sweep directory, as a requeued cluster task meets its old copy: the
/// second is refused while the first runs; once the first is killed (the kernel drops its lock),
/// `--resume --wait` finishes the shard; `analyze` refuses the directory until it is complete.
#[test]
fn a_sweep_directory_is_locked_while_written_and_a_killed_sweep_resumes() {
    let d = tempfile::tempdir().unwrap();
    let mut first = std::process::Command::new(wakesim_bin())
        .current_dir(d.path())
        .args(["sweep", "table5", "--jobs", "1", "--out", "s"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let lock = d.path().join("s/sweep.lock");
    let t0 = std::time::Instant::now();
    while !fs::read_to_string(&lock).is_ok_and(|s| s.contains("pid")) {
        assert!(
            t0.elapsed().as_secs() < 60,
            "the first sweep never took its lock"
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let o = wakesim(d.path(), &["sweep", "table5", "--resume", "--out", "s"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("another sweep is writing"),
        "{}",
        stderr(&o)
    );
    let o = wakesim(d.path(), &["analyze", "s", "--out", "r", "--no-history"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        !d.path().join("r").exists(),
        "a refused analyze left output"
    );
    first.kill().unwrap();
    first.wait().unwrap();
    let o = wakesim(
        d.path(),
        &[
            "sweep", "table5", "--resume", "--wait", "--limit", "2", "--out", "s",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = wakesim(d.path(), &["analyze", "s", "--out", "r", "--no-history"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("missing"), "{}", stderr(&o));
}

/// `wakesim run` and `campaign fly --pilot-model` write their run directories with the one run
/// writer: the same files, and summaries that read into the one summary type (the pilot-model
/// run's with who flew it and the end rules' verdict, equal to its rated outcome).
#[test]
fn run_and_campaign_fly_pilot_model_write_the_same_run_directory() {
    let d = tempfile::tempdir().unwrap();
    let o = wakesim(d.path(), &["run", "--duration-s", "2", "--out", "r"]);
    assert!(o.status.success(), "{}", stderr(&o));
    fly_two_runs_with_the_pilot_model(d.path());
    let files = |dir: &std::path::Path| {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            // What the session adds after the flight: the pilot's answers and the rated result.
            .filter(|n| n != "answers.json" && n != "result.json")
            .collect();
        v.sort();
        v
    };
    let run_dir = d.path().join("r");
    let mut expected: Vec<String> = rundir::RUN_FILES.iter().map(|s| s.to_string()).collect();
    expected.sort();
    assert_eq!(files(&run_dir), expected);
    let run: sim::summary::Summary<campaign::Outcome> = rundir::read_summary(&run_dir).unwrap();
    assert_eq!((run.flown_by, run.decided_outcome), (None, None));
    for i in 0..2 {
        let dir = d.path().join(format!("s/runs/run-{i:05}"));
        assert_eq!(files(&dir), expected, "run {i}");
        let s: sim::summary::Summary<campaign::Outcome> = rundir::read_summary(&dir).unwrap();
        assert_eq!(
            s.flown_by.as_deref(),
            Some("pilot model (headless, --pilot-model)")
        );
        let rated: serde_json::Value =
            serde_json::from_slice(&fs::read(dir.join("result.json")).unwrap()).unwrap();
        assert_eq!(
            s.decided_outcome.map(|o| o.as_str()),
            rated["result"]["outcome"].as_str(),
            "run {i}"
        );
        assert_eq!(s.scenario_sha256.len(), 64);
        assert!(s.extra.contains_key("min_core_dist_m"), "encounter metrics");
        // The washout was computed: the cab's commands are recorded.
        let motion = fs::read_to_string(dir.join("motion.csv")).unwrap();
        assert_eq!(motion.lines().count() as u64, s.ticks + 1, "run {i}");
    }
}
