//! The Slurm job-array recipe of `docs/research.md`, run for real: a single-node Slurm (munge,
//! slurmctld, slurmd from Debian's `slurm-wlm` and `munge`) is started by the test as root, the
//! documented `sbatch` script flies a sweep as an array of shards, one task is requeued while it
//! runs, the documented merge runs as a dependent job, and the merged `results.csv` equals the
//! one-machine sweep byte for byte.
//!
//! Where Slurm cannot be started (not root, packages missing) the test says so and passes, unless
//! `WAKESIM_REQUIRE_SLURM` is set (CI sets it), where it fails.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};
use wakesim_e2e::*;

const TOOLS: [&str; 7] = [
    "munged",
    "slurmctld",
    "slurmd",
    "sbatch",
    "squeue",
    "scontrol",
    "sinfo",
];

/// Why Slurm cannot be started here, if it cannot.
fn missing_prerequisite() -> Option<String> {
    let uid = Command::new("id").arg("-u").output().ok()?;
    if String::from_utf8_lossy(&uid.stdout).trim() != "0" {
        return Some("the test starts slurmctld and slurmd and must run as root".into());
    }
    for t in TOOLS {
        let found = std::env::var_os("PATH")
            .map(|p| std::env::split_paths(&p).any(|d| d.join(t).is_file()))
            .unwrap_or(false);
        if !found {
            return Some(format!(
                "`{t}` is not installed (apt-get install slurm-wlm munge)"
            ));
        }
    }
    None
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// The daemons of one test cluster; stopped (and every job cancelled) on drop.
struct Cluster {
    dir: PathBuf,
    conf: PathBuf,
}

impl Cluster {
    fn start(dir: &Path) -> Cluster {
        // slurmd names itself by the short host name; the addresses are pinned to loopback so
        // the test does not depend on the machine's name resolving.
        let host = fs::read_to_string("/proc/sys/kernel/hostname")
            .unwrap()
            .trim()
            .split('.')
            .next()
            .unwrap()
            .to_string();
        for d in ["state", "spool", "log"] {
            fs::create_dir_all(dir.join(d)).unwrap();
        }
        let mut key = vec![0u8; 128];
        std::io::Read::read_exact(&mut fs::File::open("/dev/urandom").unwrap(), &mut key).unwrap();
        let keyf = dir.join("munge.key");
        fs::write(&keyf, key).unwrap();
        use std::os::unix::fs::PermissionsExt;
        fs::set_permissions(&keyf, fs::Permissions::from_mode(0o600)).unwrap();
        let d = dir.display();
        let st = Command::new("munged")
            .args([
                "--force",
                &format!("--key-file={d}/munge.key"),
                &format!("--socket={d}/munge.sock"),
                &format!("--pid-file={d}/munged.pid"),
                &format!("--log-file={d}/log/munged.log"),
                &format!("--seed-file={d}/munged.seed"),
            ])
            .status()
            .unwrap();
        assert!(st.success(), "munged did not start");
        let conf = dir.join("slurm.conf");
        fs::write(
            &conf,
            format!(
                "ClusterName=wakesimtest\nSlurmctldHost={host}(127.0.0.1)\nSlurmUser=root\nSlurmdUser=root\n\
                 SlurmctldPort={}\nSlurmdPort={}\nAuthType=auth/munge\nAuthInfo=socket={d}/munge.sock\n\
                 CredType=cred/munge\nStateSaveLocation={d}/state\nSlurmdSpoolDir={d}/spool\n\
                 SlurmctldPidFile={d}/slurmctld.pid\nSlurmdPidFile={d}/slurmd.pid\n\
                 SlurmctldLogFile={d}/log/slurmctld.log\nSlurmdLogFile={d}/log/slurmd.log\n\
                 ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n\
                 JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n\
                 SchedulerType=sched/builtin\nSelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n\
                 ReturnToService=2\nMpiDefault=none\nMinJobAge=600\n\
                 NodeName={host} NodeAddr=127.0.0.1 CPUs={cpus} State=UNKNOWN\n\
                 PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n",
                free_port(),
                free_port(),
                cpus = std::thread::available_parallelism().map_or(1, |n| n.get()),
            ),
        )
        .unwrap();
        let cluster = Cluster {
            dir: dir.to_path_buf(),
            conf,
        };
        for (daemon, args) in [("slurmctld", vec!["-c"]), ("slurmd", vec![])] {
            let st = Command::new(daemon)
                .args(&args)
                .arg("-f")
                .arg(&cluster.conf)
                .env("SLURM_CONF", &cluster.conf)
                .status()
                .unwrap();
            assert!(st.success(), "{daemon} did not start: {}", cluster.logs());
        }
        let t0 = Instant::now();
        loop {
            let o = cluster.cmd("sinfo", &["-h", "-o", "%T"]);
            if String::from_utf8_lossy(&o.stdout).trim() == "idle" {
                break;
            }
            assert!(
                t0.elapsed() < Duration::from_secs(60),
                "the node never came up: {}",
                cluster.logs()
            );
            std::thread::sleep(Duration::from_millis(250));
        }
        cluster
    }

    fn cmd(&self, tool: &str, args: &[&str]) -> std::process::Output {
        Command::new(tool)
            .args(args)
            .env("SLURM_CONF", &self.conf)
            .output()
            .unwrap()
    }

    fn logs(&self) -> String {
        ["slurmctld.log", "slurmd.log", "munged.log"]
            .iter()
            .map(|f| {
                let t = fs::read_to_string(self.dir.join("log").join(f)).unwrap_or_default();
                let tail: Vec<&str> = t.lines().rev().take(15).collect();
                format!(
                    "--- {f}\n{}",
                    tail.into_iter().rev().collect::<Vec<_>>().join("\n")
                )
            })
            .collect::<Vec<_>>()
            .join("\n")
    }

    /// The state of one array task (`JOB_TASK`), empty once it has left the queue.
    fn state(&self, job: &str) -> String {
        let o = self.cmd("squeue", &["-h", "-j", job, "-o", "%T"]);
        String::from_utf8_lossy(&o.stdout).trim().to_string()
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = self.cmd("scancel", &["--user=root"]);
        for pid in ["slurmd.pid", "slurmctld.pid", "munged.pid"] {
            if let Ok(p) = fs::read_to_string(self.dir.join(pid)) {
                let _ = Command::new("kill").arg(p.trim()).status();
            }
        }
    }
}

/// The documented sbatch script: the first bash block after "Slurm job array" in
/// `docs/research.md`, so the test runs what the docs say.
fn documented_recipe() -> (String, String) {
    let doc = include_str!("../docs/research.md");
    let from = doc
        .find("Slurm job array")
        .expect("docs/research.md lost its Slurm recipe");
    let blocks: Vec<&str> = doc[from..]
        .split("```bash\n")
        .skip(1)
        .take(2)
        .map(|b| &b[..b.find("```").unwrap()])
        .collect();
    (blocks[0].to_string(), blocks[1].to_string())
}

/// 48 runs: one Table V cell, both vortices, 12 replicates, no turbulence (12 runs a shard, so
/// that a task runs long enough to be caught mid-shard on a quiet, fast machine).
fn campaign() -> String {
    one_cell_campaign(12)
}

#[test]
fn the_documented_slurm_array_with_a_requeued_task_equals_one_machine_byte_for_byte() {
    if let Some(why) = missing_prerequisite() {
        if std::env::var_os("WAKESIM_REQUIRE_SLURM").is_some() {
            panic!("cannot start Slurm, and WAKESIM_REQUIRE_SLURM is set: {why}");
        }
        eprintln!("skipped: cannot start Slurm here: {why}");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let work = tmp.path().join("work");
    fs::create_dir_all(&work).unwrap();
    fs::write(work.join("small.toml"), campaign()).unwrap();
    let (array_script, merge_script) = documented_recipe();
    assert!(array_script.contains("#SBATCH --requeue"), "{array_script}");
    fs::write(work.join("sweep.sbatch"), &array_script).unwrap();
    let cluster = Cluster::start(&tmp.path().join("slurm"));

    // The reference: the same campaign on one machine.
    let o = wakesim(&work, &["sweep", "small.toml", "--out", "one"]);
    assert!(o.status.success(), "{}", stderr(&o));

    let bin_dir = wakesim_bin().parent().unwrap().to_path_buf();
    let path = format!(
        "{}:{}",
        bin_dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let export = format!("--export=ALL,CAMPAIGN=small.toml,OUT=sweeps/small,PATH={path}");
    // Four shards, one CPU each: command-line options override the script's #SBATCH lines.
    let o = cluster.cmd(
        "sbatch",
        &[
            "--parsable",
            "--array=0-3",
            "--cpus-per-task=1",
            &export,
            &format!("--chdir={}", work.display()),
            &format!("--output={}/task-%A_%a.log", work.display()),
            "sweep.sbatch",
        ],
    );
    assert!(
        o.status.success(),
        "sbatch: {}\n{}",
        stderr(&o),
        cluster.logs()
    );
    let job = stdout(&o).trim().to_string();

    // Requeue task 1 while it runs, once it has written part of its shard. On a machine fast
    // enough to finish the shard between two looks, requeue the finished task instead (Slurm
    // requeues a finished batch job too): its second copy then resumes a complete shard, which
    // must equally neither duplicate nor lose a run.
    let task1 = format!("{job}_1");
    let shard1 = work.join("sweeps/small/shard-1/results.csv");
    let t0 = Instant::now();
    loop {
        let rows = fs::read_to_string(&shard1)
            .map(|t| t.lines().count())
            .unwrap_or(0);
        let state = cluster.state(&task1);
        if rows >= 2 && (state == "RUNNING" || state.is_empty()) {
            if state.is_empty() {
                eprintln!("task 1 finished before it was seen running: requeued after the end");
            }
            break;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(300),
            "task 1 never ran: {state}\n{}",
            cluster.logs()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let o = cluster.cmd("scontrol", &["requeue", &task1]);
    assert!(o.status.success(), "requeue: {}", stderr(&o));
    let shown = cluster.cmd("scontrol", &["show", "job", &task1]);
    assert!(
        stdout(&shown).contains("Restarts=1"),
        "task 1 was not requeued: {}",
        stdout(&shown)
    );

    // The documented merge, as a job that runs when the array has succeeded.
    let merge_cmd = merge_script
        .lines()
        .find_map(|l| {
            let a = l.find('\'')?;
            let b = l.rfind('\'')?;
            (b > a).then(|| l[a + 1..b].to_string())
        })
        .expect("the docs' merge line quotes its command")
        .replace("sweeps/table5", "sweeps/small");
    let o = cluster.cmd(
        "sbatch",
        &[
            "--parsable",
            &format!("--dependency=afterok:{job}"),
            &export,
            &format!("--chdir={}", work.display()),
            &format!("--output={}/merge-%j.log", work.display()),
            "--wrap",
            &merge_cmd,
        ],
    );
    assert!(o.status.success(), "sbatch merge: {}", stderr(&o));
    let merge_job = stdout(&o).trim().to_string();
    let t0 = Instant::now();
    while !(cluster.state(&job).is_empty() && cluster.state(&merge_job).is_empty()) {
        assert!(
            t0.elapsed() < Duration::from_secs(600),
            "the jobs did not finish: {} / {}\n{}",
            cluster.state(&job),
            cluster.state(&merge_job),
            cluster.logs()
        );
        std::thread::sleep(Duration::from_millis(250));
    }
    let logs: String = fs::read_dir(&work)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".log"))
        .map(|e| fs::read_to_string(e.path()).unwrap_or_default())
        .collect();
    let merged = fs::read(work.join("sweeps/small/all/results.csv"))
        .unwrap_or_else(|e| panic!("no merged results ({e}); job logs:\n{logs}"));
    assert!(
        merged == fs::read(work.join("one/results.csv")).unwrap(),
        "the Slurm sweep differs from one machine; job logs:\n{logs}"
    );
    // The requeued task resumed its shard: it found rows its first copy had written.
    let task1_log = fs::read_to_string(work.join(format!("task-{job}_1.log"))).unwrap();
    let line = task1_log
        .lines()
        .find(|l| l.contains("shard 1/4"))
        .unwrap_or_else(|| panic!("task 1 printed no summary: {task1_log}"));
    assert!(
        line.contains("already done") && !line.contains(" 0 already done"),
        "the requeued task did not resume: {line}"
    );
    drop(cluster);
}
