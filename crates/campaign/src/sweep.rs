//! Sweeps: every run of a campaign (or of one shard of it) flown by the pilot model on a rayon
//! pool, each row appended to `results.csv` and flushed to the kernel as soon as its run ends,
//! so a killed sweep loses at most the runs in flight. `--resume` reads the rows back, verifies
//! each (CRC, fields, and that its conditions are the campaign's run of that index), drops a last
//! line cut off mid-write, and flies only what is missing. A complete shard's file is rewritten
//! sorted by run index; `merge` joins shards and checks that none is missing or repeated.
//!
//! A run's result depends only on the campaign, the pilot file, the base scenario and the run's
//! index (its seed is derived from the campaign seed and the index), so any sharding and any
//! number of workers give the same rows, and the merged file is byte-identical.
//!
//! Directory layout: `campaign.toml`, `pilot.toml` and `scenario.toml` (the inputs, verbatim and
//! resolved), `sweep.json` (their hashes, the run count and the shard), `results.csv`.

use crate::config::CampaignConfig;
use crate::error::{CampaignError, Result};
use crate::matrix;
use crate::results::{self, ParsedResults, ParsedRow};
use crate::runner::{RunResult, RunSetup, fly_unmanned};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use sim::summary::sha256_hex;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

pub const RESULTS_FILE: &str = "results.csv";
/// With Parquet output: `results.csv` again, typed, units in the schema; written when the
/// shard is complete, so its presence marks a finished shard.
pub const RESULTS_PARQUET_FILE: &str = "results.parquet";
/// The lock a sweep holds on its directory while it writes there (an advisory `flock`, released
/// by the kernel when the process ends, however it ends). Left in place afterwards: removing it
/// would race with the next sweep that opens it.
/// The most workers one sweep starts: each is a thread with its own simulation, and far more
/// threads than cores only costs memory.
pub const MAX_JOBS: usize = 1024;
pub const LOCK_FILE: &str = "sweep.lock";
pub const MANIFEST_FILE: &str = "sweep.json";
pub const CAMPAIGN_FILE: &str = "campaign.toml";
pub const PILOT_FILE: &str = "pilot.toml";
pub const SCENARIO_FILE: &str = "scenario.toml";

/// Shard `index` of `count` (0-based): the runs whose index modulo `count` is `index`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl Shard {
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parse `I/N` (0 <= I < N), as Slurm's `$SLURM_ARRAY_TASK_ID/$N` or Kubernetes'
    /// `$JOB_COMPLETION_INDEX/$N` give it.
    pub fn parse(s: &str) -> Result<Shard> {
        let bad = || CampaignError::value("--shard", "shard", "I/N with 0 <= I < N (e.g. 3/8)", s);
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index = i.trim().parse::<u64>().map_err(|_| bad())?;
        let count = n.trim().parse::<u64>().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    pub fn contains(&self, run_index: u64) -> bool {
        run_index % self.count == self.index
    }
}

/// What a sweep directory is: its inputs' hashes, the run count and the shard.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    pub campaign: String,
    pub campaign_sha256: String,
    pub pilot_sha256: String,
    pub scenario_sha256: String,
    /// Runs in the whole campaign.
    pub runs: u64,
    pub shard: Shard,
}

/// The inputs of a sweep: the setup and the texts it was made from (copied into the directory).
pub struct SweepInputs<'a> {
    pub setup: &'a RunSetup,
    pub campaign_text: &'a str,
    pub pilot_text: &'a str,
}

impl SweepInputs<'_> {
    fn scenario_text(&self) -> String {
        self.setup.base.to_toml()
    }

    fn manifest(&self, shard: Shard) -> Manifest {
        Manifest {
            campaign: self.setup.campaign.name.clone(),
            campaign_sha256: sha256_hex(self.campaign_text),
            pilot_sha256: sha256_hex(self.pilot_text),
            scenario_sha256: sha256_hex(&self.scenario_text()),
            runs: self.setup.plans.len() as u64,
            shard,
        }
    }
}

#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// Worker threads (0: one per core).
    pub jobs: usize,
    pub shard: Shard,
    /// Continue a sweep in an existing directory.
    pub resume: bool,
    /// Fly at most this many runs in this call, then stop (a test's "kill", or a time slice).
    pub limit: Option<u64>,
    /// When another sweep holds the directory's lock, wait for it to end instead of refusing.
    pub wait_for_lock: bool,
    /// When the shard is complete, also write `results.parquet`.
    pub parquet: bool,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            jobs: 0,
            shard: Shard::ALL,
            resume: false,
            limit: None,
            wait_for_lock: false,
            parquet: false,
        }
    }
}

/// What a sweep call did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SweepReport {
    /// Runs in this shard.
    pub shard_runs: u64,
    /// Found done on resume.
    pub already_done: u64,
    /// Flown by this call.
    pub flown: u64,
    /// A cut-off last line was dropped on resume.
    pub dropped_partial_line: bool,
    /// Every run of the shard is in the file (then sorted by index).
    pub complete: bool,
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| CampaignError::io(path, e))
}

fn write(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).map_err(|e| CampaignError::io(path, e))
}

/// Write a file whole or not at all (temporary file, then rename).
fn write_atomic(path: &Path, text: &str) -> Result<()> {
    let tmp = path.with_extension("tmp");
    {
        let mut f = std::fs::File::create(&tmp).map_err(|e| CampaignError::io(&tmp, e))?;
        f.write_all(text.as_bytes())
            .map_err(|e| CampaignError::io(&tmp, e))?;
        f.sync_all().map_err(|e| CampaignError::io(&tmp, e))?;
    }
    std::fs::rename(&tmp, path).map_err(|e| CampaignError::io(path, e))
}

pub fn read_manifest(dir: &Path) -> Result<Manifest> {
    let p = dir.join(MANIFEST_FILE);
    let text = read(&p)?;
    serde_json::from_str(&text).map_err(|e| CampaignError::Parse {
        origin: p.display().to_string(),
        message: e.to_string(),
    })
}

/// Rows of a results file checked against the campaign: CRC and fields (by `results::parse`),
/// each run's conditions equal to the campaign's run of that index, each index in `shard`, none
/// twice. `strict`: a cut-off last line is an error instead of being reported.
pub fn verified_rows(
    setup: &RunSetup,
    text: &str,
    origin: &str,
    shard: Shard,
    strict: bool,
) -> Result<ParsedResults> {
    let parsed = results::parse(text, origin)?;
    if strict && parsed.partial_tail {
        return Err(CampaignError::row(
            origin,
            text.lines().count().max(1),
            "row",
            "the last line is cut off: the sweep was killed mid-write (resume it with --resume to finish the shard)",
        ));
    }
    let mut seen: Vec<Option<usize>> = vec![None; setup.plans.len()];
    for r in &parsed.rows {
        let i = r.result.plan.index;
        let Some(plan) = setup.plan(i) else {
            return Err(CampaignError::row(
                origin,
                r.line,
                "index",
                format!(
                    "run {i} is not in the campaign ({} runs)",
                    setup.plans.len()
                ),
            ));
        };
        if !shard.contains(i) {
            return Err(CampaignError::row(
                origin,
                r.line,
                "index",
                format!("run {i} is not in shard {}/{}", shard.index, shard.count),
            ));
        }
        if *plan != r.result.plan {
            return Err(CampaignError::row(
                origin,
                r.line,
                "index",
                format!(
                    "the conditions of run {i} are not the campaign's (another campaign, or an edited file)"
                ),
            ));
        }
        if let Some(first) = seen[i as usize] {
            return Err(CampaignError::row(
                origin,
                r.line,
                "index",
                format!("run {i} repeated (first on line {first})"),
            ));
        }
        seen[i as usize] = Some(r.line);
    }
    Ok(parsed)
}

/// The exclusive lock of a sweep directory, held for the whole of one `sweep` call: two sweeps
/// (two `--resume`, or a requeued cluster task beside its old copy) never write one directory
/// at once, so no run is flown twice and none is lost.
#[derive(Debug)]
pub struct SweepLock {
    _file: std::fs::File,
}

impl SweepLock {
    /// Take the lock of `dir` (created if needed). With `wait`, block until the holder ends;
    /// without, refuse at once, naming the holder.
    pub fn acquire(dir: &Path, wait: bool) -> Result<SweepLock> {
        std::fs::create_dir_all(dir).map_err(|e| CampaignError::io(dir, e))?;
        let path = dir.join(LOCK_FILE);
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| CampaignError::io(&path, e))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) if wait => {
                eprintln!(
                    "waiting for the sweep that holds {} ({})",
                    path.display(),
                    holder_of(&path)
                );
                file.lock().map_err(|e| CampaignError::io(&path, e))?;
            }
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(CampaignError::Locked {
                    path: path.display().to_string(),
                    holder: holder_of(&path),
                });
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(CampaignError::io(&path, e)),
        }
        // Who holds it, for the message another sweep gives.
        let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
            .map(|h| h.trim().to_string())
            .unwrap_or_default();
        let who = format!("pid {} on host `{host}`\n", std::process::id());
        file.set_len(0).map_err(|e| CampaignError::io(&path, e))?;
        file.write_all(who.as_bytes())
            .map_err(|e| CampaignError::io(&path, e))?;
        Ok(SweepLock { _file: file })
    }
}

fn holder_of(path: &Path) -> String {
    std::fs::read_to_string(path)
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "holder unknown".into())
}

/// Refuse to read a sweep directory that a sweep is writing now (a shared lock that fails while
/// the sweep's exclusive one is held). A directory without a lock file was written before locks.
pub fn refuse_if_locked(dir: &Path) -> Result<()> {
    let path = dir.join(LOCK_FILE);
    let Ok(file) = std::fs::File::open(&path) else {
        return Ok(());
    };
    match file.try_lock_shared() {
        Ok(()) => Ok(()),
        Err(std::fs::TryLockError::WouldBlock) => Err(CampaignError::Locked {
            path: path.display().to_string(),
            holder: holder_of(&path),
        }),
        Err(std::fs::TryLockError::Error(e)) => Err(CampaignError::io(&path, e)),
    }
}

/// Per plan index, whether `rows` hold its run (what a resume skips, what `analyze` misses).
fn done_flags(setup: &RunSetup, rows: &[ParsedRow]) -> Vec<bool> {
    let mut done = vec![false; setup.plans.len()];
    for r in rows {
        if let Some(d) = done.get_mut(r.result.plan.index as usize) {
            *d = true;
        }
    }
    done
}

/// Refuse a sweep directory whose shard lacks runs (stopped, or still running).
pub fn require_complete(
    dir: &Path,
    setup: &RunSetup,
    shard: Shard,
    rows: &[ParsedRow],
) -> Result<()> {
    let done = done_flags(setup, rows);
    let missing: Vec<u64> = setup
        .plans
        .iter()
        .filter(|p| shard.contains(p.index) && !done[p.index as usize])
        .map(|p| p.index)
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    let runs = setup
        .plans
        .iter()
        .filter(|p| shard.contains(p.index))
        .count() as u64;
    let mut list: Vec<String> = missing.iter().take(12).map(|i| i.to_string()).collect();
    if missing.len() > 12 {
        list.push("...".into());
    }
    Err(CampaignError::Incomplete {
        dir: dir.display().to_string(),
        missing: missing.len() as u64,
        runs,
        shard: format!("{}/{}", shard.index, shard.count),
        list: list.join(", "),
    })
}

/// Prepare (or, resuming, check) a sweep directory.
fn prepare_dir(inputs: &SweepInputs, dir: &Path, shard: Shard, resume: bool) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| CampaignError::io(dir, e))?;
    let manifest = inputs.manifest(shard);
    let mpath = dir.join(MANIFEST_FILE);
    let results_path = dir.join(RESULTS_FILE);
    if mpath.exists() || results_path.exists() {
        if !resume {
            return Err(CampaignError::Mismatch(format!(
                "{} already holds a sweep: add --resume to continue it, or choose another --out",
                dir.display()
            )));
        }
        let old = read_manifest(dir)?;
        if old != manifest {
            return Err(CampaignError::Mismatch(format!(
                "{}: the sweep there is of other inputs (campaign `{}`, shard {}/{}, or a changed campaign, pilot or scenario file): \
                 resume it with the same files, or choose another --out",
                mpath.display(),
                old.campaign,
                old.shard.index,
                old.shard.count
            )));
        }
        return Ok(());
    }
    write(&dir.join(CAMPAIGN_FILE), inputs.campaign_text)?;
    write(&dir.join(PILOT_FILE), inputs.pilot_text)?;
    write(&dir.join(SCENARIO_FILE), &inputs.scenario_text())?;
    write_atomic(&results_path, &results::header())?;
    let json = serde_json::to_string_pretty(&manifest)
        .map_err(|e| CampaignError::Mismatch(e.to_string()))?;
    write_atomic(&mpath, &(json + "\n"))
}

/// Run (or resume) a sweep into `dir`. `progress(done, total)` is called from the workers after
/// each row is written.
pub fn sweep(
    inputs: &SweepInputs,
    dir: &Path,
    opts: &SweepOptions,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<SweepReport> {
    if opts.jobs > MAX_JOBS {
        return Err(CampaignError::Mismatch(format!(
            "jobs {}: expected 1 to {MAX_JOBS} workers (one per core is fastest)",
            opts.jobs
        )));
    }
    let setup = inputs.setup;
    // Held to the end of this call, the final sort included.
    let _lock = SweepLock::acquire(dir, opts.wait_for_lock)?;
    prepare_dir(inputs, dir, opts.shard, opts.resume)?;
    let results_path = dir.join(RESULTS_FILE);
    let origin = results_path.display().to_string();
    let text = read(&results_path)?;
    let parsed = verified_rows(setup, &text, &origin, opts.shard, false)?;
    if parsed.partial_tail {
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(&results_path)
            .map_err(|e| CampaignError::io(&results_path, e))?;
        let keep = if parsed.complete_len == 0 {
            0
        } else {
            parsed.complete_len as u64
        };
        f.set_len(keep)
            .map_err(|e| CampaignError::io(&results_path, e))?;
        if keep == 0 {
            drop(f);
            write_atomic(&results_path, &results::header())?;
        }
    }
    let done = done_flags(setup, &parsed.rows);
    let shard_plans: Vec<_> = setup
        .plans
        .iter()
        .filter(|p| opts.shard.contains(p.index))
        .collect();
    let shard_runs = shard_plans.len() as u64;
    let already_done = parsed.rows.len() as u64;
    let todo: Vec<_> = shard_plans
        .into_iter()
        .filter(|p| !done[p.index as usize])
        .collect();
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(&results_path)
        .map_err(|e| CampaignError::io(&results_path, e))?;
    let sink = Mutex::new(file);
    let started = AtomicU64::new(0);
    let written = AtomicU64::new(already_done);
    let stop = AtomicBool::new(false);
    let limit = opts.limit.unwrap_or(u64::MAX);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs)
        .build()
        .map_err(|e| {
            CampaignError::Mismatch(format!("cannot start {} worker threads: {e}", opts.jobs))
        })?;
    let outcome: Result<()> = pool.install(|| {
        todo.par_iter().try_for_each(|plan| -> Result<()> {
            if stop.load(Ordering::Relaxed) || started.fetch_add(1, Ordering::SeqCst) >= limit {
                stop.store(true, Ordering::Relaxed);
                return Ok(());
            }
            let r = fly_unmanned(setup, plan, None).map_err(|e| {
                stop.store(true, Ordering::Relaxed);
                CampaignError::Mismatch(format!("run {}: {e}", plan.index))
            })?;
            let line = results::row(&r);
            {
                let mut f = sink
                    .lock()
                    .map_err(|_| CampaignError::Mismatch("results writer poisoned".into()))?;
                // One write per row: a kill leaves whole rows plus at most one cut-off line.
                f.write_all(line.as_bytes())
                    .map_err(|e| CampaignError::io(&results_path, e))?;
            }
            let n = written.fetch_add(1, Ordering::SeqCst) + 1;
            progress(n, shard_runs);
            Ok(())
        })
    });
    outcome?;
    let file = sink
        .into_inner()
        .map_err(|_| CampaignError::Mismatch("results writer poisoned".into()))?;
    file.sync_all()
        .map_err(|e| CampaignError::io(&results_path, e))?;
    drop(file);
    let total_written = written.load(Ordering::SeqCst);
    let complete = total_written == shard_runs;
    if complete {
        // Sort the shard's rows by index (rows came in completion order).
        let text = read(&results_path)?;
        let parsed = verified_rows(setup, &text, &origin, opts.shard, true)?;
        let mut rows: Vec<RunResult> = parsed.rows.into_iter().map(|r| r.result).collect();
        write_atomic(&results_path, &results::sorted_text(&mut rows))?;
        if opts.parquet {
            write_parquet(dir, &rows, &inputs.manifest(opts.shard))?;
        }
    }
    Ok(SweepReport {
        shard_runs,
        already_done,
        flown: total_written - already_done,
        dropped_partial_line: parsed.partial_tail,
        complete,
    })
}

/// The file metadata of a `results.parquet`: what it is and the manifest of its sweep.
fn parquet_metadata(manifest: &Manifest) -> String {
    serde_json::json!({ "kind": "wakesim results", "manifest": manifest }).to_string()
}

/// Write `results.parquet` of these rows (sorted by index).
fn write_parquet(dir: &Path, rows: &[RunResult], manifest: &Manifest) -> Result<()> {
    let table = results::table(rows, parquet_metadata(manifest));
    Ok(columnar::write_table(
        &dir.join(RESULTS_PARQUET_FILE),
        &table,
    )?)
}

/// Check a shard's `results.parquet` against its verified `results.csv` rows (sorted).
fn check_parquet(dir: &Path, rows: &[RunResult], manifest: &Manifest) -> Result<()> {
    let path = dir.join(RESULTS_PARQUET_FILE);
    let found = columnar::read_table(&path)?;
    let expected = results::table(rows, parquet_metadata(manifest));
    if found != expected {
        return Err(CampaignError::Mismatch(format!(
            "{}: does not hold the rows of {} (an edited or foreign file): delete it and \
             resume the shard with --parquet to write it again",
            path.display(),
            dir.join(RESULTS_FILE).display()
        )));
    }
    Ok(())
}

/// What `merge` found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MergeReport {
    pub runs: u64,
    pub inputs: usize,
}

/// Join shard directories into `out` (sorted `results.csv`, the inputs and a manifest of the
/// whole campaign), checking that they are shards of the same sweep and that no run is missing
/// or repeated. Every row is verified against its run, rebuilt from the directory's own files.
/// Parquet shards (`results.parquet`) are checked against their rows, and the merged directory
/// gets one when any shard had one or `parquet` asks for it.
pub fn merge(dirs: &[PathBuf], out: &Path, parquet: bool) -> Result<MergeReport> {
    let Some(first) = dirs.first() else {
        return Err(CampaignError::Mismatch(
            "merge: no shard directories given".into(),
        ));
    };
    refuse_out_among_inputs(dirs, out)?;
    let m0 = read_manifest(first)?;
    let setup = setup_from_dir(first)?;
    if setup.plans.len() as u64 != m0.runs {
        return Err(CampaignError::Mismatch(format!(
            "{}: the manifest says {} runs, the campaign has {}",
            first.display(),
            m0.runs,
            setup.plans.len()
        )));
    }
    let mut owner: Vec<Option<(usize, usize)>> = vec![None; setup.plans.len()];
    let mut any_parquet = parquet;
    let mut all = Vec::with_capacity(setup.plans.len());
    for (k, d) in dirs.iter().enumerate() {
        let m = read_manifest(d)?;
        if (
            m.campaign_sha256.as_str(),
            m.pilot_sha256.as_str(),
            m.scenario_sha256.as_str(),
            m.runs,
        ) != (
            m0.campaign_sha256.as_str(),
            m0.pilot_sha256.as_str(),
            m0.scenario_sha256.as_str(),
            m0.runs,
        ) {
            return Err(CampaignError::Mismatch(format!(
                "{} is a sweep of other inputs than {} (campaign, pilot or scenario file differ)",
                d.display(),
                first.display()
            )));
        }
        refuse_if_locked(d)?;
        let path = d.join(RESULTS_FILE);
        let origin = path.display().to_string();
        let parsed = verified_rows(&setup, &read(&path)?, &origin, m.shard, true)?;
        if d.join(RESULTS_PARQUET_FILE).exists() {
            let mut rows: Vec<RunResult> = parsed.rows.iter().map(|r| r.result.clone()).collect();
            rows.sort_by_key(|r| r.plan.index);
            check_parquet(d, &rows, &m)?;
            any_parquet = true;
        }
        for r in parsed.rows {
            let i = r.result.plan.index as usize;
            if let Some((kk, line)) = owner[i] {
                return Err(CampaignError::row(
                    &origin,
                    r.line,
                    "index",
                    format!(
                        "run {i} repeated: also in {}:{line}",
                        dirs[kk].join(RESULTS_FILE).display()
                    ),
                ));
            }
            owner[i] = Some((k, r.line));
            all.push(r.result);
        }
    }
    let missing: Vec<usize> = owner
        .iter()
        .enumerate()
        .filter(|(_, o)| o.is_none())
        .map(|(i, _)| i)
        .collect();
    if !missing.is_empty() {
        let list: Vec<String> = missing.iter().take(12).map(|i| i.to_string()).collect();
        return Err(CampaignError::Mismatch(format!(
            "merge: {} of {} runs missing (runs {}{}): a shard is absent or unfinished",
            missing.len(),
            setup.plans.len(),
            list.join(", "),
            if missing.len() > 12 { ", ..." } else { "" }
        )));
    }
    // Everything is written into a hidden sibling and renamed into place at the end, so a
    // failed merge (a full disk) leaves no directory that looks like a merged result.
    let staged = MergeOutput::stage(out)?;
    for f in [CAMPAIGN_FILE, PILOT_FILE, SCENARIO_FILE] {
        write(&staged.tmp.join(f), &read(&first.join(f))?)?;
    }
    let manifest = Manifest {
        shard: Shard::ALL,
        ..m0
    };
    let json = serde_json::to_string_pretty(&manifest)
        .map_err(|e| CampaignError::Mismatch(e.to_string()))?;
    write(&staged.tmp.join(MANIFEST_FILE), &(json + "\n"))?;
    write(
        &staged.tmp.join(RESULTS_FILE),
        &results::sorted_text(&mut all),
    )?;
    if any_parquet {
        write_parquet(&staged.tmp, &all, &manifest)?;
    }
    staged.commit()?;
    Ok(MergeReport {
        runs: setup.plans.len() as u64,
        inputs: dirs.len(),
    })
}

/// The files a merged directory holds: an existing `--out` may be replaced only if it holds
/// nothing else (an earlier merge), never a shard's own files or anything a user put there.
const MERGED_FILES: [&str; 6] = [
    CAMPAIGN_FILE,
    PILOT_FILE,
    SCENARIO_FILE,
    MANIFEST_FILE,
    RESULTS_FILE,
    RESULTS_PARQUET_FILE,
];

/// `merge --out` must never write into one of its inputs (nor into a directory inside one, nor
/// above one).
fn refuse_out_among_inputs(dirs: &[PathBuf], out: &Path) -> Result<()> {
    let canon = |p: &Path| std::fs::canonicalize(p).ok();
    let out_c = match canon(out) {
        Some(c) => c,
        // Not there yet: compare its parent's real path joined with its name.
        None => {
            let parent = out
                .parent()
                .filter(|p| !p.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            match (canon(parent), out.file_name()) {
                (Some(p), Some(n)) => p.join(n),
                _ => return Ok(()),
            }
        }
    };
    for d in dirs {
        if let Some(dc) = canon(d)
            && (out_c.starts_with(&dc) || dc.starts_with(&out_c))
        {
            return Err(CampaignError::Mismatch(format!(
                "merge --out {}: it is (or holds, or lies inside) the input {}; a merge never \
                 writes over its shards: choose a new directory",
                out.display(),
                d.display()
            )));
        }
    }
    Ok(())
}

/// A merge's output, written into a hidden sibling of `--out` and renamed into place.
struct MergeOutput {
    tmp: PathBuf,
    out: PathBuf,
    done: bool,
}

impl MergeOutput {
    fn stage(out: &Path) -> Result<MergeOutput> {
        if out.exists() {
            let entries = std::fs::read_dir(out).map_err(|e| CampaignError::io(out, e))?;
            for e in entries {
                let e = e.map_err(|e| CampaignError::io(out, e))?;
                let name = e.file_name().to_string_lossy().to_string();
                if !MERGED_FILES.contains(&name.as_str()) {
                    return Err(CampaignError::Mismatch(format!(
                        "merge --out {}: it exists and holds {name}, which no merge writes; \
                         choose a new directory or remove it",
                        out.display()
                    )));
                }
            }
        }
        let parent = out
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        std::fs::create_dir_all(parent).map_err(|e| CampaignError::io(parent, e))?;
        let name = out
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_else(|| "merged".into());
        let tmp = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if tmp.exists() {
            std::fs::remove_dir_all(&tmp).map_err(|e| CampaignError::io(&tmp, e))?;
        }
        std::fs::create_dir(&tmp).map_err(|e| CampaignError::io(&tmp, e))?;
        Ok(MergeOutput {
            tmp,
            out: out.to_path_buf(),
            done: false,
        })
    }

    /// Replace `--out` (empty, absent, or an earlier merge) by the staged directory.
    fn commit(mut self) -> Result<()> {
        for f in MERGED_FILES {
            let p = self.tmp.join(f);
            if p.exists() {
                std::fs::File::open(&p)
                    .and_then(|f| f.sync_all())
                    .map_err(|e| CampaignError::io(&p, e))?;
            }
        }
        if self.out.exists() {
            std::fs::remove_dir_all(&self.out).map_err(|e| CampaignError::io(&self.out, e))?;
        }
        std::fs::rename(&self.tmp, &self.out).map_err(|e| CampaignError::io(&self.out, e))?;
        self.done = true;
        Ok(())
    }
}

impl Drop for MergeOutput {
    fn drop(&mut self) {
        if !self.done {
            std::fs::remove_dir_all(&self.tmp).ok();
        }
    }
}

/// The run setup of a sweep directory, from its own (resolved) files.
pub fn setup_from_dir(dir: &Path) -> Result<RunSetup> {
    let campaign = campaign_of(dir)?;
    let pp = dir.join(PILOT_FILE);
    let pilot = crate::pilot::PilotConfig::from_toml(&read(&pp)?, &pp.display().to_string())?;
    let sp = dir.join(SCENARIO_FILE);
    let base = sim::Scenario::from_toml(&read(&sp)?, &sp.display().to_string())?;
    RunSetup::new(campaign, base, pilot, None)
}

/// Campaign of a sweep directory (for tools that only need the matrix).
pub fn campaign_of(dir: &Path) -> Result<CampaignConfig> {
    let p = dir.join(CAMPAIGN_FILE);
    CampaignConfig::from_toml(&read(&p)?, &p.display().to_string())
}

/// Number of runs of a campaign (without building a setup).
pub fn run_count(c: &CampaignConfig) -> u64 {
    matrix::plans(c).len() as u64
}
