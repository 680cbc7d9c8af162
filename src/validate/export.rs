//! `sphdem validate --export DIR`: the case files a set runs, to run by
//! hand (`sphdem run DIR/<name>.toml`) and open in ParaView.

use super::{Set, set_cases};
use std::path::{Path, PathBuf};

/// Writes each case of `set` (or of the cases named in `only`) as
/// `dir/<name>.toml`, with the particles of its k-th `[[initial]]` table
/// in `dir/<name>-<k>.csv`; returns the case files' paths.
pub fn export(set: Set, only: &[String], dir: &Path) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut written = Vec::new();
    for (name, mut case) in set_cases(set, only)? {
        for (k, init) in case.initial.iter_mut().enumerate() {
            let file = format!("{name}-{k}.csv");
            crate::io::write_rows_csv(&dir.join(&file), &init.rows).map_err(|e| e.to_string())?;
            init.file = PathBuf::from(file);
        }
        let path = dir.join(format!("{name}.toml"));
        let text = case.resolved_toml();
        crate::io::write_atomic(&path, |w| std::io::Write::write_all(w, text.as_bytes()))
            .map_err(|e| e.to_string())?;
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every exported case reads back to the case the suite runs: the same
    /// settings and the same initial particles, bit for bit.
    #[test]
    fn exported_cases_read_back_to_the_suites_cases() {
        let dir = std::env::temp_dir().join(format!("sphdem-export-{}", std::process::id()));
        let paths = export(Set::Quick, &[], &dir).unwrap();
        let cases = set_cases(Set::Quick, &[]).unwrap();
        assert_eq!(paths.len(), cases.len());
        for (path, (name, case)) in paths.iter().zip(&cases) {
            let back = crate::case::load(path, &[]).unwrap();
            let settings = |c: &crate::case::Case| {
                let mut c = c.clone();
                for init in &mut c.initial {
                    init.file = PathBuf::new();
                }
                c.resolved_toml()
            };
            assert_eq!(settings(&back), settings(case), "{name}");
            for (a, b) in back.initial.iter().zip(&case.initial) {
                assert!(a.rows.len() == b.rows.len(), "{name}");
                for (ra, rb) in a.rows.iter().zip(&b.rows) {
                    assert_eq!((ra.pos, ra.vel, ra.density), (rb.pos, rb.vel, rb.density));
                }
            }
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}
