//! One process per run folder: an advisory lock on `DIR/.lock`, which
//! holds the owner's PID. The operating system drops the lock when its
//! process ends, however it ends, so a lock left by a killed run is simply
//! taken over.

use anyhow::{Context, Result, bail};
use std::fs::{File, OpenOptions, TryLockError};
use std::io::Write;
use std::path::Path;

/// The lock file's name in a run folder.
pub const LOCK_FILE: &str = ".lock";

/// Held while a process writes into a run folder; dropped, it frees it.
#[derive(Debug)]
pub struct RunLock {
    _file: File,
}

/// Takes the run folder `dir` (which must exist) for this process, or
/// refuses with the PID of the process that has it.
pub fn lock_run_dir(dir: &Path) -> Result<RunLock> {
    let path = dir.join(LOCK_FILE);
    let mut file = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .with_context(|| format!("opening {}", path.display()))?;
    match file.try_lock() {
        Ok(()) => {
            file.set_len(0)?;
            writeln!(file, "{}", std::process::id())
                .with_context(|| format!("writing {}", path.display()))?;
            Ok(RunLock { _file: file })
        }
        Err(TryLockError::WouldBlock) => {
            let holder = std::fs::read_to_string(&path).unwrap_or_default();
            bail!(
                "{} is in use by another wavesph process (PID {}): wait for it to finish or stop \
                 it, or write elsewhere with --out",
                dir.display(),
                holder.trim()
            )
        }
        Err(TryLockError::Error(e)) => {
            Err(e).with_context(|| format!("locking {}", path.display()))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_is_held_until_its_lock_is_dropped() {
        let tmp = tempfile::tempdir().unwrap();
        let first = lock_run_dir(tmp.path()).unwrap();
        let err = lock_run_dir(tmp.path()).unwrap_err().to_string();
        assert!(
            err.contains(&format!("PID {}", std::process::id())),
            "{err}"
        );
        drop(first);
        // Free again, and the file names the new holder.
        let _again = lock_run_dir(tmp.path()).unwrap();
        let pid = std::fs::read_to_string(tmp.path().join(LOCK_FILE)).unwrap();
        assert_eq!(pid.trim(), std::process::id().to_string());
    }
}
