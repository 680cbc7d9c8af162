//! `sphdem validate`: the reference cases, their report, or their case files.

use super::{Failure, set_threads};
use clap::Args;
use sphdem::validate::{self, Set, Status};
use std::path::{Path, PathBuf};

#[derive(Args)]
pub struct ValidateArgs {
    /// The reduced set meant for CI (a few minutes on 2 cores).
    #[arg(long)]
    quick: bool,
    /// Report folder (default runs/validate); report.md and the PNGs
    /// there are replaced.
    #[arg(long, default_value = "runs/validate")]
    out: PathBuf,
    /// Exit with code 4 when any check misses its tolerance.
    #[arg(long)]
    strict: bool,
    /// Run only this case (repeatable; see the list in README.md).
    #[arg(long = "case", value_name = "NAME")]
    cases: Vec<String>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Write the case files the set runs into DIR (TOML, and CSV for
    /// their initial particles) instead of running them.
    #[arg(long, value_name = "DIR")]
    export: Option<PathBuf>,
}

pub fn validate(a: ValidateArgs) -> Result<(), Failure> {
    set_threads(a.threads)?;
    run(a.quick, &a.out, a.strict, &a.cases, a.export.as_deref())
}

fn run(
    quick: bool,
    out: &Path,
    strict: bool,
    only: &[String],
    export: Option<&Path>,
) -> Result<(), Failure> {
    let names = validate::case_names();
    if let Some(bad) = only.iter().find(|c| !names.contains(&c.as_str())) {
        return Err(Failure::BadInput(format!(
            "unknown validation case `{bad}` (cases: {})",
            names.join(", ")
        )));
    }
    let set = if quick { Set::Quick } else { Set::Full };
    if let Some(dir) = export {
        for path in validate::export(set, only, dir).map_err(Failure::Other)? {
            println!("{}", path.display());
        }
        return Ok(());
    }
    let start = std::time::Instant::now();
    let reports = validate::run_cases(set, only, |name| eprintln!("validate: {name} ..."));
    let seconds = start.elapsed().as_secs_f64();
    let path = validate::write_report(&reports, set, seconds, out).map_err(Failure::Other)?;
    let checks = || reports.iter().flat_map(|r| &r.checks);
    let failed = checks().filter(|c| c.status == Status::Fail).count();
    let passed = checks().filter(|c| c.status == Status::Pass).count();
    for r in &reports {
        for c in &r.checks {
            if c.status == Status::Fail {
                eprintln!(
                    "FAIL {}: {}: {} (tolerance {})",
                    r.name, c.metric, c.result, c.tolerance
                );
            }
        }
    }
    eprintln!(
        "validate: {passed} checks passed, {failed} failed in {seconds:.0} s; report {}",
        path.display()
    );
    if strict && failed > 0 {
        return Err(Failure::ChecksFailed(format!(
            "{failed} validation checks missed their tolerance (see {})",
            path.display()
        )));
    }
    Ok(())
}
