//! Sweeps shard, resume and merge without changing a bit of the results.

mod common;

use campaign::CampaignError;
use campaign::runner::RunSetup;
use campaign::sweep::{self, Shard, SweepInputs, SweepOptions};
use std::path::{Path, PathBuf};

fn inputs<'a>(setup: &'a RunSetup, campaign_text: &'a str) -> SweepInputs<'a> {
    SweepInputs {
        setup,
        campaign_text,
        pilot_text: common::PILOT,
    }
}

fn small() -> (RunSetup, String) {
    let c = common::small_campaign(42);
    let text = toml::to_string(&c).unwrap();
    (common::setup(c), text)
}

fn results(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("results.csv")).unwrap()
}

fn no_progress(_: u64, _: u64) {}

/// `results.parquet` holds what `results.csv` holds: every cell, typed, empty cells null, with
/// the units of the suffix scheme in the schema.
fn parquet_holds_the_csv_rows(dir: &Path) {
    let t = columnar::read_table(&dir.join(sweep::RESULTS_PARQUET_FILE)).unwrap();
    let csv = results(dir);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let names: Vec<&str> = t.columns.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, header);
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(t.rows(), rows.len());
    for (k, c) in t.columns.iter().enumerate() {
        for (i, r) in rows.iter().enumerate() {
            let cell = r[k];
            let ok = match &c.values {
                columnar::Values::F64(v) => {
                    v[i].map(|x| x.to_bits()) == cell.parse::<f64>().ok().map(f64::to_bits)
                }
                columnar::Values::U64(v) => v[i] == cell.parse::<u64>().ok(),
                columnar::Values::Bool(v) => v[i] == cell.parse::<bool>().ok(),
                columnar::Values::Text(v) => {
                    v[i].as_deref() == Some(cell).filter(|s| !s.is_empty())
                }
            };
            assert!(ok, "{}: row {i}: `{cell}` against {:?}", c.name, c.values);
        }
    }
    assert_eq!(
        t.column("gamma0_m2ps").unwrap().unit.as_deref(),
        Some("m^2/s")
    );
    assert_eq!(
        t.column("max_roll_rate_dps").unwrap().unit.as_deref(),
        Some("deg/s")
    );
    assert_eq!(t.column("outcome").unwrap().unit, None);
    assert!(
        t.file_metadata.contains("\"kind\":\"wakesim results\""),
        "{}",
        t.file_metadata
    );
}

#[test]
fn one_machine_and_n_shards_give_identical_merged_results() {
    let (setup, text) = small();
    let n = setup.plans.len();
    assert!(n >= 10, "{n} runs");
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    let rep = sweep::sweep(
        &inputs(&setup, &text),
        &whole,
        &SweepOptions {
            jobs: 2,
            parquet: true,
            ..Default::default()
        },
        &no_progress,
    )
    .unwrap();
    assert!(rep.complete && rep.flown == n as u64, "{rep:?}");
    let shards: Vec<PathBuf> = (0..3)
        .map(|i| tmp.path().join(format!("shard{i}")))
        .collect();
    for (i, d) in shards.iter().enumerate() {
        let opts = SweepOptions {
            jobs: 1,
            shard: Shard {
                index: i as u64,
                count: 3,
            },
            parquet: true,
            ..Default::default()
        };
        let rep = sweep::sweep(&inputs(&setup, &text), d, &opts, &no_progress).unwrap();
        assert!(rep.complete);
    }
    let merged = tmp.path().join("merged");
    let m = sweep::merge(&shards, &merged, false).unwrap();
    assert_eq!(m.runs, n as u64);
    assert_eq!(results(&whole), results(&merged));
    // The Parquet shards merge to the one machine's file, byte for byte.
    let pq = |d: &Path| std::fs::read(d.join(sweep::RESULTS_PARQUET_FILE)).unwrap();
    assert_eq!(pq(&whole), pq(&merged));
    parquet_holds_the_csv_rows(&whole);
    // A shard's Parquet file that disagrees with its results.csv is refused by merge.
    let t = columnar::read_table(&shards[1].join(sweep::RESULTS_PARQUET_FILE)).unwrap();
    let mut edited = t.clone();
    if let columnar::Values::F64(v) = &mut edited.column_mut("max_bank_deg").unwrap().values {
        v[0] = Some(v[0].unwrap_or(0.0) + 1.0);
    }
    columnar::write_table(&shards[1].join(sweep::RESULTS_PARQUET_FILE), &edited).unwrap();
    let e = sweep::merge(&shards, &tmp.path().join("bad"), false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("results.parquet") && e.contains("shard1"), "{e}");
    // --out is never one of the inputs (nor inside or above one); the shard is left as it was.
    columnar::write_table(&shards[1].join(sweep::RESULTS_PARQUET_FILE), &t).unwrap();
    let before = results(&shards[0]);
    for out in [
        shards[0].clone(),
        shards[0].join("sub"),
        tmp.path().to_path_buf(),
    ] {
        let e = sweep::merge(&shards, &out, false).unwrap_err().to_string();
        assert!(
            e.contains("never") && e.contains("writes over its shards"),
            "{e}"
        );
    }
    assert_eq!(results(&shards[0]), before);
    assert!(!shards[0].join("sub").exists());
    // An earlier merge is replaced whole; a directory holding anything else is refused and kept.
    std::fs::write(merged.join(sweep::RESULTS_FILE), "stale").unwrap();
    sweep::merge(&shards, &merged, true).unwrap();
    assert_eq!(results(&whole), results(&merged));
    assert_eq!(pq(&whole), pq(&merged));
    let foreign = tmp.path().join("notes");
    std::fs::create_dir(&foreign).unwrap();
    std::fs::write(foreign.join("todo.txt"), "mine").unwrap();
    let e = sweep::merge(&shards, &foreign, false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("todo.txt"), "{e}");
    assert_eq!(
        std::fs::read_to_string(foreign.join("todo.txt")).unwrap(),
        "mine"
    );
    // No hidden staging directory is left behind by the failed or finished merges.
    let hidden: Vec<_> = std::fs::read_dir(tmp.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "{hidden:?}");
    // Merging the single machine's directory changes nothing either.
    let again = tmp.path().join("again");
    sweep::merge(std::slice::from_ref(&whole), &again, false).unwrap();
    assert_eq!(results(&whole), results(&again));
    // Sorted by index, one row per run, header first.
    let text = results(&whole);
    let idx: Vec<u64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(idx, (0..n as u64).collect::<Vec<_>>());
    // The shards really are disjoint parts.
    let rows_in = |d: &Path| results(d).lines().count() - 1;
    assert_eq!(shards.iter().map(|d| rows_in(d)).sum::<usize>(), n);
}

#[test]
fn a_killed_sweep_resumes_to_the_same_file() {
    let (setup, text) = small();
    let tmp = tempfile::tempdir().unwrap();
    let reference = tmp.path().join("ref");
    sweep::sweep(
        &inputs(&setup, &text),
        &reference,
        &SweepOptions::default(),
        &no_progress,
    )
    .unwrap();

    // Stop after 4 runs (the library-level limit), then cut the file in the middle of a row as a
    // kill during a write would.
    let dir = tmp.path().join("killed");
    let rep = sweep::sweep(
        &inputs(&setup, &text),
        &dir,
        &SweepOptions {
            jobs: 2,
            limit: Some(4),
            ..Default::default()
        },
        &no_progress,
    )
    .unwrap();
    assert_eq!((rep.flown, rep.complete), (4, false));
    let partial = results(&dir);
    assert_eq!(partial.lines().count(), 5);
    let last_row = results(&reference).lines().nth(7).unwrap().to_string();
    let cut = format!("{partial}{}", &last_row[..last_row.len() / 2]);
    std::fs::write(dir.join("results.csv"), cut).unwrap();

    // Without --resume the directory is refused.
    let e = sweep::sweep(
        &inputs(&setup, &text),
        &dir,
        &SweepOptions::default(),
        &no_progress,
    )
    .unwrap_err();
    assert!(e.to_string().contains("--resume"), "{e}");

    let opts = SweepOptions {
        jobs: 2,
        resume: true,
        ..Default::default()
    };
    let rep = sweep::sweep(&inputs(&setup, &text), &dir, &opts, &no_progress).unwrap();
    assert!(rep.complete && rep.dropped_partial_line, "{rep:?}");
    assert_eq!(rep.already_done, 4);
    assert_eq!(rep.flown, setup.plans.len() as u64 - 4);
    assert_eq!(results(&dir), results(&reference));

    // Resuming a finished sweep flies nothing and changes nothing.
    let rep = sweep::sweep(&inputs(&setup, &text), &dir, &opts, &no_progress).unwrap();
    assert_eq!((rep.flown, rep.complete), (0, true));
    assert_eq!(results(&dir), results(&reference));
}

#[test]
fn a_corrupted_row_is_an_error_naming_file_line_and_field() {
    let (setup, text) = small();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("s");
    sweep::sweep(
        &inputs(&setup, &text),
        &dir,
        &SweepOptions::default(),
        &no_progress,
    )
    .unwrap();
    let good = results(&dir);
    let mut lines: Vec<String> = good.lines().map(String::from).collect();
    // Change one digit of the max bank angle of line 4: the CRC no longer matches.
    let fields: Vec<&str> = lines[3].split(',').collect();
    let bank = fields[14];
    let changed = if bank.starts_with('9') {
        bank.replacen('9', "8", 1)
    } else {
        format!("9{}", &bank[1..])
    };
    let mut f: Vec<String> = fields.iter().map(|s| s.to_string()).collect();
    f[14] = changed;
    lines[3] = f.join(",");
    std::fs::write(dir.join("results.csv"), lines.join("\n") + "\n").unwrap();
    let opts = SweepOptions {
        resume: true,
        ..Default::default()
    };
    let e = sweep::sweep(&inputs(&setup, &text), &dir, &opts, &no_progress).unwrap_err();
    match &e {
        CampaignError::Row {
            origin,
            line,
            field,
            ..
        } => {
            assert!(origin.ends_with("results.csv"), "{origin}");
            assert_eq!((*line, field.as_str()), (4, "crc32"));
        }
        other => panic!("{other}"),
    }
    // A row whose field is not a number (with a matching CRC) names that field.
    let body = "0,1,true,left,abc,15,0,300,none,vfr,0,5,,true,1,1,,,0,10,4,continued,hazardous,1";
    let row = format!("{body},{:08x}", crc32fast::hash(body.as_bytes()));
    let text2 = format!("{}{row}\n", campaign::results::header());
    let e = campaign::results::parse(&text2, "r.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("r.csv:2") && e.contains("gamma0_m2ps"), "{e}");
}

#[test]
fn merge_finds_missing_and_repeated_runs() {
    let (setup, text) = small();
    let tmp = tempfile::tempdir().unwrap();
    let shard = |i: u64, n: u64| {
        let d = tmp.path().join(format!("s{i}of{n}"));
        let opts = SweepOptions {
            shard: Shard { index: i, count: n },
            ..Default::default()
        };
        sweep::sweep(&inputs(&setup, &text), &d, &opts, &no_progress).unwrap();
        d
    };
    let (a, b) = (shard(0, 2), shard(1, 2));
    let e = sweep::merge(std::slice::from_ref(&a), &tmp.path().join("m1"), false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing"), "{e}");
    let e = sweep::merge(
        &[a.clone(), b.clone(), a.clone()],
        &tmp.path().join("m2"),
        false,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("repeated"), "{e}");
    sweep::merge(&[b, a.clone()], &tmp.path().join("m3"), false).unwrap();
    // Shards of another campaign do not merge.
    let mut other = common::small_campaign(43);
    other.name = "other".into();
    let other_text = toml::to_string(&other).unwrap();
    let other_setup = common::setup(other);
    let d = tmp.path().join("other");
    sweep::sweep(
        &inputs(&other_setup, &other_text),
        &d,
        &SweepOptions {
            shard: Shard { index: 1, count: 2 },
            ..Default::default()
        },
        &no_progress,
    )
    .unwrap();
    let e = sweep::merge(&[a, d], &tmp.path().join("m4"), false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("other inputs"), "{e}");
}

#[test]
fn shard_syntax() {
    assert_eq!(Shard::parse("3/8").unwrap(), Shard { index: 3, count: 8 });
    for bad in ["8/8", "1", "a/2", "1/0", "-1/2"] {
        assert!(Shard::parse(bad).is_err(), "{bad}");
    }
}

#[test]
fn a_second_sweep_on_a_locked_directory_is_refused_or_waits_and_no_run_is_flown_twice() {
    let (setup, text) = small();
    let n = setup.plans.len() as u64;
    let tmp = tempfile::tempdir().unwrap();
    let reference = tmp.path().join("reference");
    sweep::sweep(
        &inputs(&setup, &text),
        &reference,
        &SweepOptions::default(),
        &no_progress,
    )
    .unwrap();
    let dir = tmp.path().join("s");
    // A sweep stopped part-way, as a cluster task is before it is requeued.
    let stopped = SweepOptions {
        jobs: 1,
        limit: Some(3),
        ..Default::default()
    };
    sweep::sweep(&inputs(&setup, &text), &dir, &stopped, &no_progress).unwrap();
    // Its directory is not a result yet.
    let Err(e) = campaign::analysis::load_dir(&dir) else {
        panic!("an unfinished sweep was loaded")
    };
    assert!(
        matches!(e, CampaignError::Incomplete { missing, .. } if missing == n - 3),
        "{e}"
    );
    assert!(e.to_string().contains("--resume"), "{e}");

    // The old copy still runs: it holds the lock.
    let held = sweep::SweepLock::acquire(&dir, false).unwrap();
    let resume = SweepOptions {
        jobs: 1,
        resume: true,
        ..Default::default()
    };
    let e = sweep::sweep(&inputs(&setup, &text), &dir, &resume, &no_progress).unwrap_err();
    assert!(matches!(e, CampaignError::Locked { .. }), "{e}");
    assert!(e.to_string().contains("--wait"), "{e}");
    assert!(e.to_string().contains("pid"), "names the holder: {e}");
    // Readers refuse a directory being written.
    assert!(matches!(
        campaign::analysis::load_dir(&dir),
        Err(CampaignError::Locked { .. })
    ));
    assert!(matches!(
        sweep::merge(std::slice::from_ref(&dir), &tmp.path().join("m"), false).unwrap_err(),
        CampaignError::Locked { .. }
    ));
    assert_eq!(
        results(&dir).lines().count(),
        4,
        "the refused sweep wrote nothing"
    );

    // With --wait the requeued copy starts when the old one ends, and finishes the shard.
    let waiting = SweepOptions {
        wait_for_lock: true,
        ..resume.clone()
    };
    let (s2, t2) = (setup.clone(), text.clone());
    let dir2 = dir.clone();
    let waiter = std::thread::spawn(move || {
        sweep::sweep(&inputs(&s2, &t2), &dir2, &waiting, &no_progress).unwrap()
    });
    std::thread::sleep(std::time::Duration::from_millis(300));
    assert!(
        !waiter.is_finished(),
        "the waiting sweep started under the lock"
    );
    assert_eq!(results(&dir).lines().count(), 4);
    drop(held);
    let rep = waiter.join().unwrap();
    assert_eq!(
        (rep.already_done, rep.flown, rep.complete),
        (3, n - 3, true)
    );
    // Every run once, bit for bit the one-machine result; a second waiting resume flies none.
    assert_eq!(results(&dir), results(&reference));
    let again = SweepOptions {
        wait_for_lock: true,
        ..resume
    };
    let rep = sweep::sweep(&inputs(&setup, &text), &dir, &again, &no_progress).unwrap();
    assert_eq!(rep.flown, 0);
    assert_eq!(results(&dir), results(&reference));
    campaign::analysis::load_dir(&dir).unwrap();
}

#[test]
fn two_fresh_sweeps_at_once_never_both_succeed_with_a_run_missing() {
    let (setup, text) = small();
    let n = setup.plans.len();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("s");
    let results_of: Vec<_> = (0..2)
        .map(|_| {
            let (s, t, d) = (setup.clone(), text.clone(), dir.clone());
            std::thread::spawn(move || {
                sweep::sweep(
                    &inputs(&s, &t),
                    &d,
                    &SweepOptions {
                        jobs: 1,
                        ..Default::default()
                    },
                    &no_progress,
                )
            })
        })
        .collect::<Vec<_>>()
        .into_iter()
        .map(|h| h.join().unwrap())
        .collect();
    let ok = results_of.iter().filter(|r| r.is_ok()).count();
    assert_eq!(ok, 1, "exactly one of two racing sweeps may succeed");
    for r in &results_of {
        if let Err(e) = r {
            assert!(
                matches!(e, CampaignError::Locked { .. } | CampaignError::Mismatch(_)),
                "{e}"
            );
        }
    }
    assert_eq!(results(&dir).lines().count(), n + 1);
    campaign::analysis::load_dir(&dir).unwrap();
}
