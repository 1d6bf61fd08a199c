//! One run owns its output folder.
//!
//! - **A lock**: a run holds an operating-system lock on `OUT/.talus.lock` for as long as it
//!   runs (the file also says who holds it). A second run into the same folder is refused,
//!   naming the folder and the holder. The lock goes with the process, so a killed run never
//!   leaves a stale one behind.
//! - **No mixing**: a new run refuses a folder that holds another run's results (a `--resume`
//!   continues them; `--overwrite` first removes talus' own files — snapshots, collections,
//!   time series, summary, case, checkpoint, `talus plot`'s figures — and nothing else).

use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

/// How a run means to use its folder.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Claim {
    /// A new run: the folder must not hold results, unless `overwrite` (then they are removed).
    Fresh { overwrite: bool },
    /// Continue the run whose results the folder holds.
    Resume,
}

/// The held lock on an output folder (released when dropped, or when the process ends).
#[derive(Debug)]
pub struct FolderLock {
    _file: File,
    pub dir: PathBuf,
}

const LOCK: &str = ".talus.lock";

/// Whether `name` is a file talus writes into an output folder.
pub fn is_output_file(name: &str) -> bool {
    let numbered = |prefix: &str| {
        name.strip_prefix(prefix)
            .and_then(|r| r.strip_suffix(".vtu"))
            .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
    };
    matches!(name, "summary.json" | "case.toml" | "checkpoint.bin" | "time_series.csv" | "particles.pvd" | "grid.pvd" | "grid.vtu")
        || numbered("particles_")
        || numbered("grid_")
        // `talus plot`'s figures (src/plot/report.rs).
        || name.strip_suffix(".png").or_else(|| name.strip_suffix(".svg")).is_some_and(|stem| {
            matches!(stem, "energy" | "runout" | "heights" | "corner_angle" | "deposit_top" | "radial_profile") || stem.starts_with("configurations_")
        })
        || (name.starts_with('.') && name.ends_with(".tmp"))
}

fn output_files(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        if entry.file_type()?.is_file() && entry.file_name().to_str().is_some_and(is_output_file) {
            found.push(entry.path());
        }
    }
    found.sort();
    Ok(found)
}

/// Take `dir` for a run (creating it if needed); the error says why not, naming the folder.
pub fn claim(dir: &Path, how: Claim, holder: &str) -> Result<FolderLock, String> {
    let shown = dir.display();
    std::fs::create_dir_all(dir).map_err(|e| format!("{shown}: cannot create the output folder: {e}"))?;
    let path = dir.join(LOCK);
    let mut file = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(|e| format!("{}: cannot open the folder's lock: {e}", path.display()))?;
    if let Err(e) = file.try_lock() {
        let mut who = String::new();
        let _ = file.read_to_string(&mut who);
        let who = who.trim();
        return Err(match e {
            std::fs::TryLockError::WouldBlock => format!(
                "{shown}: another talus run is writing into this folder ({}); wait for it to end or choose another --out",
                if who.is_empty() { "holder unknown" } else { who }
            ),
            std::fs::TryLockError::Error(e) => format!("{}: cannot lock the output folder: {e}", path.display()),
        });
    }
    if let Claim::Fresh { overwrite } = how {
        let files = output_files(dir).map_err(|e| format!("{shown}: {e}"))?;
        if !files.is_empty() {
            if !overwrite {
                return Err(format!(
                    "{shown} holds the results of an earlier run ({} files, e.g. {}); continue it with --resume, \
                     replace it with --overwrite, or choose another --out",
                    files.len(),
                    files[0].file_name().unwrap().to_string_lossy()
                ));
            }
            for f in &files {
                std::fs::remove_file(f).map_err(|e| format!("{}: cannot remove it: {e}", f.display()))?;
            }
        }
    }
    // Say who holds the lock (for the message a second run prints).
    let _ = file
        .set_len(0)
        .and_then(|_| file.rewind())
        .and_then(|_| writeln!(file, "process {} on {}, {holder}", std::process::id(), hostname()));
    Ok(FolderLock { _file: file, dir: dir.to_path_buf() })
}

fn hostname() -> String {
    std::fs::read_to_string("/etc/hostname").map(|s| s.trim().to_string()).unwrap_or_else(|_| "this machine".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("talus-folder-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn a_second_claim_is_refused_while_the_first_holds() {
        let d = tmp("lock");
        let first = claim(&d, Claim::Fresh { overwrite: false }, "case a.toml").unwrap();
        let e = claim(&d, Claim::Resume, "case b.toml").unwrap_err();
        assert!(e.contains("another talus run") && e.contains("case a.toml") && e.contains(&d.display().to_string()), "{e}");
        drop(first);
        assert!(claim(&d, Claim::Resume, "case b.toml").is_ok());
        std::fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn earlier_results_are_refused_or_removed_but_nothing_else() {
        let d = tmp("results");
        std::fs::create_dir_all(&d).unwrap();
        for f in [
            "summary.json",
            "particles_00003.vtu",
            "grid.vtu",
            "energy.png",
            "configurations_pressure.svg",
            "notes.txt",
            "particles_final.vtu",
            "photo.png",
        ] {
            std::fs::write(d.join(f), "x").unwrap();
        }
        let e = claim(&d, Claim::Fresh { overwrite: false }, "").unwrap_err();
        assert!(e.contains("5 files") && e.contains("--overwrite") && e.contains("--resume"), "{e}");
        assert!(claim(&d, Claim::Resume, "").is_ok());
        claim(&d, Claim::Fresh { overwrite: true }, "").unwrap();
        let mut left: Vec<String> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
        left.sort();
        // A user's own files stay, including one that only looks like a snapshot.
        assert_eq!(left, [".talus.lock", "notes.txt", "particles_final.vtu", "photo.png"]);
        std::fs::remove_dir_all(&d).ok();
    }
}
