//! Run directories (and every other output) are written into a hidden sibling and renamed into
//! place when complete, so an error, a full disk or a kill never leaves a directory or file that
//! looks like a finished result.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};

pub struct PendingDir {
    pub tmp: PathBuf,
    pub target: PathBuf,
    /// The target holds an earlier output of the same command, replaced on commit.
    replaces: bool,
    done: bool,
}

impl PendingDir {
    /// A new output directory: `target` must be absent or empty.
    pub fn create(target: &Path) -> Result<PendingDir> {
        Self::create_replacing(target, |_| false)
    }

    /// An output directory that replaces an earlier output of the same command: `target` may
    /// exist if every entry in it is a file `owns` names (for example `safe.csv`, `bode_*.png`);
    /// anything else in it (a user's file, another command's output) refuses the command.
    pub fn create_replacing(target: &Path, owns: impl Fn(&str) -> bool) -> Result<PendingDir> {
        let mut replaces = false;
        if target.exists() {
            let entries: Vec<_> = std::fs::read_dir(target)
                .with_context(|| {
                    format!(
                        "{}: exists and is not a readable directory",
                        target.display()
                    )
                })?
                .filter_map(|e| e.ok())
                .collect();
            let foreign = entries.iter().find(|e| {
                !(e.file_type().map(|t| t.is_file()).unwrap_or(false)
                    && owns(&e.file_name().to_string_lossy()))
            });
            if let Some(f) = foreign {
                bail!(
                    "{} already exists and holds {}, which this command does not write: choose another --out or remove it",
                    target.display(),
                    f.file_name().to_string_lossy()
                );
            }
            replaces = !entries.is_empty();
        }
        let parent = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        std::fs::create_dir_all(parent)
            .with_context(|| format!("cannot create {}", parent.display()))?;
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .unwrap_or_else(|| "run".into());
        remove_abandoned_partials(parent);
        let tmp = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if tmp.exists() {
            std::fs::remove_dir_all(&tmp).ok();
        }
        std::fs::create_dir_all(&tmp)
            .with_context(|| format!("cannot create {}", tmp.display()))?;
        Ok(PendingDir {
            tmp,
            target: target.to_path_buf(),
            replaces,
            done: false,
        })
    }

    /// A file inside the pending directory.
    pub fn path(&self, file: &str) -> PathBuf {
        self.tmp.join(file)
    }

    pub fn commit(mut self) -> Result<PathBuf> {
        if self.target.exists() {
            if self.replaces {
                std::fs::remove_dir_all(&self.target)
            } else {
                std::fs::remove_dir(&self.target)
            }
            .with_context(|| format!("cannot replace {}", self.target.display()))?;
        }
        std::fs::rename(&self.tmp, &self.target).with_context(|| {
            format!(
                "cannot move {} to {}",
                self.tmp.display(),
                self.target.display()
            )
        })?;
        self.done = true;
        Ok(self.target.clone())
    }
}

/// One output file written whole or not at all: into a hidden `.NAME.partial-PID` beside it,
/// synced, then renamed over the target. Dropped before `commit`, the partial file is removed.
pub struct StagedFile {
    tmp: PathBuf,
    target: PathBuf,
    file: Option<std::io::BufWriter<std::fs::File>>,
}

impl StagedFile {
    pub fn create(target: &Path) -> Result<StagedFile> {
        if target.is_dir() {
            bail!("{} is a directory: expected a file name", target.display());
        }
        let parent = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        if !parent.is_dir() {
            std::fs::create_dir_all(parent)
                .with_context(|| format!("cannot create {}", parent.display()))?;
        }
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().to_string())
            .with_context(|| format!("{}: expected a file name", target.display()))?;
        let tmp = parent.join(format!(".{name}.partial-{}", std::process::id()));
        let file = std::fs::File::create(&tmp)
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        Ok(StagedFile {
            tmp,
            target: target.to_path_buf(),
            file: Some(std::io::BufWriter::new(file)),
        })
    }

    pub fn writer(&mut self) -> &mut std::io::BufWriter<std::fs::File> {
        self.file
            .as_mut()
            .expect("a staged file is open until commit")
    }

    pub fn commit(mut self) -> Result<()> {
        let w = self.file.take().expect("a staged file is committed once");
        let f = w
            .into_inner()
            .map_err(|e| e.into_error())
            .with_context(|| format!("cannot write {}", self.target.display()))?;
        f.sync_all()
            .with_context(|| format!("cannot write {}", self.target.display()))?;
        std::fs::rename(&self.tmp, &self.target)
            .with_context(|| format!("cannot write {}", self.target.display()))
    }
}

impl Drop for StagedFile {
    fn drop(&mut self) {
        if self.file.is_some() {
            self.file = None;
            std::fs::remove_file(&self.tmp).ok();
        }
    }
}

/// Write a file whole or not at all (see `StagedFile`).
pub fn write_file_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    use std::io::Write;
    let mut f = StagedFile::create(path)?;
    f.writer()
        .write_all(bytes)
        .with_context(|| format!("cannot write {}", path.display()))?;
    f.commit()
}

/// Remove the hidden `.NAME.partial-PID` directories that a killed or crashed run left in
/// `parent` (their process no longer exists), so interrupted runs do not pile up. Only where
/// `/proc` tells which processes live; a directory of a live process is never touched.
fn remove_abandoned_partials(parent: &Path) {
    let proc = Path::new("/proc");
    if !proc.join("self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        let Some(pid) = partial_pid(&name) else {
            continue;
        };
        if pid != std::process::id() && !proc.join(pid.to_string()).exists() {
            std::fs::remove_dir_all(e.path()).ok();
        }
    }
}

/// The process id in a `.NAME.partial-PID` name.
fn partial_pid(name: &str) -> Option<u32> {
    let rest = name.strip_prefix('.')?;
    let (_, pid) = rest.rsplit_once(".partial-")?;
    pid.parse().ok()
}

impl Drop for PendingDir {
    fn drop(&mut self) {
        if !self.done {
            std::fs::remove_dir_all(&self.tmp).ok();
        }
    }
}

/// UTC now as (year, month, day, hour, minute, second), from the system clock (names and
/// time stamps only; never in results). Howard Hinnant's civil-from-days.
pub fn utc_now_parts() -> (i64, i64, i64, u64, u64, u64) {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let (days, rem) = (secs / 86_400, secs % 86_400);
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + if m <= 2 { 1 } else { 0 };
    (y, m, d, rem / 3600, (rem / 60) % 60, rem % 60)
}

/// `runs/PREFIX-YYYYMMDD-HHMMSS` in UTC.
pub fn default_run_dir(prefix: &str) -> PathBuf {
    let (y, m, d, hh, mm, ss) = utc_now_parts();
    PathBuf::from("runs").join(format!("{prefix}-{y:04}{m:02}{d:02}-{hh:02}{mm:02}{ss:02}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dead_run_s_partial_directory_is_removed_by_the_next_run() {
        assert_eq!(partial_pid(".run-1.partial-4242"), Some(4242));
        assert_eq!(partial_pid(".a.partial-b.partial-7"), Some(7));
        assert_eq!(partial_pid("run.partial-7"), None);
        assert_eq!(partial_pid(".run.partial-x"), None);
        let root = std::env::temp_dir().join(format!("wakesim-outdir-{}", std::process::id()));
        std::fs::create_dir_all(&root).unwrap();
        // pid_max on Linux is at most 2^22: this process cannot exist.
        let dead = root.join(".old-run.partial-4194305");
        std::fs::create_dir_all(dead.join("inner")).unwrap();
        // A live process's (this one's parent's) partial directory is kept.
        let live = root.join(format!(
            ".other.partial-{}",
            std::os::unix::process::parent_id()
        ));
        std::fs::create_dir_all(&live).unwrap();
        let keep = root.join(".hidden-notes");
        std::fs::create_dir_all(&keep).unwrap();
        let p = PendingDir::create(&root.join("new-run")).unwrap();
        let (dead_gone, live_kept, keep_kept) = (!dead.exists(), live.exists(), keep.exists());
        drop(p);
        std::fs::remove_dir_all(&root).ok();
        assert!(dead_gone, "the dead run's partial directory is still there");
        assert!(live_kept && keep_kept);
    }

    #[test]
    fn outputs_appear_whole_or_not_at_all() {
        use std::io::Write;
        let root = std::env::temp_dir().join(format!("wakesim-staged-{}", std::process::id()));
        std::fs::create_dir_all(&root).unwrap();
        let target = root.join("out.csv");
        // Dropped before commit (an error half way): nothing, not even the hidden file.
        {
            let mut f = StagedFile::create(&target).unwrap();
            f.writer().write_all(b"half").unwrap();
        }
        let left: Vec<_> = std::fs::read_dir(&root).unwrap().collect();
        assert!(left.is_empty() && !target.exists(), "{left:?}");
        write_file_atomic(&target, b"a,b\n").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"a,b\n");
        // A directory replaces an earlier output of its own kind, never anything else.
        let dir = root.join("safe");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("safe.csv"), "old").unwrap();
        let owns = |n: &str| n == "safe.csv";
        let p = PendingDir::create_replacing(&dir, owns).unwrap();
        std::fs::write(p.path("safe.csv"), "new").unwrap();
        p.commit().unwrap();
        assert_eq!(
            std::fs::read_to_string(dir.join("safe.csv")).unwrap(),
            "new"
        );
        std::fs::write(dir.join("mine.txt"), "keep").unwrap();
        let e = PendingDir::create_replacing(&dir, owns).err().unwrap();
        assert!(e.to_string().contains("mine.txt"), "{e}");
        assert!(PendingDir::create(&dir).is_err());
        let kept = std::fs::read_to_string(dir.join("mine.txt")).unwrap();
        std::fs::remove_dir_all(&root).ok();
        assert_eq!(kept, "keep");
    }
}
