//! The run folder: refusing one in use, checking it can be written,
//! clearing sphdem's own earlier outputs, and dropping snapshots a resumed
//! run writes again.

use super::RunError;
use crate::output::FORMAT_DIRS;
use std::path::Path;

/// Files sphdem writes at the top of a run folder.
const RUN_FILES: [&str; 5] = [
    "settings.toml",
    "diagnostics.csv",
    "diagnosis.txt",
    super::NOZZLES_FILE,
    super::checkpoint::FILE,
];

/// Refuses a non-empty existing folder unless `force`, and a folder sphdem
/// cannot write to before anything in it is touched; creates the layout.
pub fn prepare_output(out: &Path, force: bool) -> Result<(), RunError> {
    if out.exists() && !out.is_dir() {
        return Err(RunError::Output(format!(
            "{}: is a file, not a folder; choose another --out",
            out.display()
        )));
    }
    if out.exists() {
        let non_empty = std::fs::read_dir(out)
            .map(|mut d| d.next().is_some())
            .unwrap_or(true);
        if non_empty && !force {
            return Err(RunError::Output(format!(
                "{}: the output folder exists and is not empty; pass --force to overwrite it or --out to choose another",
                out.display()
            )));
        }
        if out.is_dir() {
            check_writable(out)?;
        }
        // Old snapshots would mix with the new run's: remove what sphdem
        // writes, nothing else.
        for dir in snapshot_dirs() {
            let _ = std::fs::remove_dir_all(out.join(dir));
        }
        for file in RUN_FILES {
            let _ = std::fs::remove_file(out.join(file));
        }
        // The pictures of the old run (`preview.png`, `sphdem render`'s
        // frames, `sphdem plot`'s figures) would describe another run.
        let _ = std::fs::remove_dir_all(out.join("render"));
        if let Ok(entries) = std::fs::read_dir(out) {
            for e in entries.flatten() {
                let name = e.file_name().to_string_lossy().into_owned();
                if name == "preview.png" || (name.starts_with("plot_") && name.ends_with(".png")) {
                    let _ = std::fs::remove_file(e.path());
                }
            }
        }
    }
    std::fs::create_dir_all(out).map_err(|e| {
        RunError::Output(format!(
            "{}: cannot create the output folder: {e}",
            out.display()
        ))
    })
}

/// The folders of per-snapshot files: each format's and the cavity profiles'.
fn snapshot_dirs() -> impl Iterator<Item = &'static str> {
    FORMAT_DIRS
        .into_iter()
        .map(|(_, d)| d)
        .chain([super::PROFILE_DIR])
}

/// Fails, naming the folder, when a file cannot be created in `dir` (a
/// read-only folder or file system), before a run removes or writes anything.
pub fn check_writable(dir: &Path) -> Result<(), RunError> {
    let probe = dir.join(format!(".sphdem-write-test-{}", std::process::id()));
    match std::fs::File::create(&probe) {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) => Err(RunError::Output(format!(
            "{}: cannot write to the output folder ({e}); nothing in it was changed",
            dir.display()
        ))),
    }
}

/// Removes the particle files of steps after `step` (a run stopped later than
/// its checkpoint left them); the resumed run writes its own.
pub(super) fn remove_snapshots_after(dir: &Path, step: u64) -> Result<(), RunError> {
    for sub in snapshot_dirs() {
        let Ok(entries) = std::fs::read_dir(dir.join(sub)) else {
            continue;
        };
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            // A run over several ranks writes each VTU snapshot's pieces
            // in a folder of the snapshot's name.
            let folder = e.path().is_dir();
            let stem = match name.rsplit_once('.') {
                Some((stem, _)) => stem,
                None if folder => name.as_str(),
                None => continue,
            };
            let later = stem
                .rsplit_once('_')
                .and_then(|(_, n)| n.parse::<u64>().ok())
                .is_some_and(|n| n > step);
            if later {
                let removed = match folder {
                    true => std::fs::remove_dir_all(e.path()),
                    false => std::fs::remove_file(e.path()),
                };
                removed
                    .map_err(|err| RunError::Output(format!("{}: {err}", e.path().display())))?;
            }
        }
    }
    Ok(())
}
