//! The report's machinery: the rows of its table, one case's outcome, and
//! the Markdown and PNG files written from them.

use super::Set;
use crate::plot::{self, Figure};
use std::fmt::Write as _;
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Pass,
    Fail,
    /// Reported, not judged: a baseline shown for comparison, or a measured
    /// figure without a target it could miss.
    Info,
}

impl Status {
    pub fn of(pass: bool) -> Self {
        if pass { Status::Pass } else { Status::Fail }
    }
    fn word(self) -> &'static str {
        match self {
            Status::Pass => "pass",
            Status::Fail => "**FAIL**",
            Status::Info => "info",
        }
    }
}

/// One row of the report's table.
#[derive(Clone, Debug)]
pub struct Check {
    pub metric: String,
    pub reference: String,
    pub result: String,
    pub tolerance: String,
    pub status: Status,
}

pub(super) fn check(
    metric: &str,
    reference: &str,
    result: String,
    tolerance: &str,
    pass: bool,
) -> Check {
    Check {
        metric: metric.into(),
        reference: reference.into(),
        result,
        tolerance: tolerance.into(),
        status: Status::of(pass),
    }
}

/// One case's outcome: its checks, a figure, and what the reader should know.
#[derive(Clone, Debug)]
pub struct CaseReport {
    /// Short name: the `--case` argument and the PNG's file stem.
    pub name: &'static str,
    pub title: String,
    pub setup: String,
    pub checks: Vec<Check>,
    pub figure: Option<Figure>,
    pub notes: Vec<String>,
    pub seconds: f64,
}

impl CaseReport {
    pub(super) fn new(name: &'static str, title: &str, setup: &str) -> Self {
        Self {
            name,
            title: title.into(),
            setup: setup.into(),
            checks: vec![],
            figure: None,
            notes: vec![],
            seconds: 0.0,
        }
    }

    /// A case that became unstable: one failing row with the diagnosis.
    pub(super) fn unstable(mut self, what: &str, e: &str) -> Self {
        self.checks.push(check(
            &format!("{what}: runs to the end"),
            "stable",
            format!("unstable: {}", e.lines().next().unwrap_or(e)),
            "stable",
            false,
        ));
        self
    }

    /// A full-set case in the quick set: one row for information, `what`
    /// not run.
    pub(super) fn not_run(mut self, what: &str) -> Self {
        self.checks.push(Check {
            metric: what.into(),
            reference: "-".into(),
            result: "not run".into(),
            tolerance: "full set only".into(),
            status: Status::Info,
        });
        self
    }

    pub fn passed(&self) -> bool {
        self.checks.iter().all(|c| c.status != Status::Fail)
    }
}

/// Writes `out/report.md` and `out/<case>.png`; returns the report's path.
pub fn write_report(
    reports: &[CaseReport],
    set: Set,
    seconds: f64,
    out: &Path,
) -> Result<std::path::PathBuf, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut md = String::new();
    let count = |s: Status| {
        reports
            .iter()
            .flat_map(|r| &r.checks)
            .filter(|c| c.status == s)
            .count()
    };
    let (pass, fail) = (count(Status::Pass), count(Status::Fail));
    writeln!(md, "# sphdem validation report\n").unwrap();
    writeln!(
        md,
        "sphdem {}, `sphdem validate{}`, {} threads, {:.0} s wall time.\n",
        env!("CARGO_PKG_VERSION"),
        if set == Set::Quick { " --quick" } else { "" },
        rayon::current_num_threads(),
        seconds
    )
    .unwrap();
    let info = match count(Status::Info) {
        0 => String::new(),
        n => format!("; {n} rows for information only (not judged)"),
    };
    writeln!(
        md,
        "**{pass} checks passed, {fail} failed**{info}. References: `shared/reference/validation.md`.\n"
    )
    .unwrap();
    if fail > 0 {
        let failed: Vec<_> = reports
            .iter()
            .filter(|r| !r.passed())
            .map(|r| r.name)
            .collect();
        writeln!(md, "Cases that missed a target: {}.\n", failed.join(", ")).unwrap();
    }
    md.push_str("| case | metric | reference | result | tolerance | pass/fail |\n");
    md.push_str("|---|---|---|---|---|---|\n");
    for r in reports {
        for c in &r.checks {
            writeln!(
                md,
                "| {} | {} | {} | {} | {} | {} |",
                r.name,
                c.metric,
                c.reference,
                c.result,
                c.tolerance,
                c.status.word()
            )
            .unwrap();
        }
    }
    md.push('\n');
    for r in reports {
        writeln!(md, "## {} (`{}`)\n", r.title, r.name).unwrap();
        writeln!(md, "{}\n", r.setup).unwrap();
        if r.seconds > 0.0 {
            writeln!(md, "Run time {:.1} s.\n", r.seconds).unwrap();
        }
        for n in &r.notes {
            writeln!(md, "* {n}").unwrap();
        }
        if !r.notes.is_empty() {
            md.push('\n');
        }
        if let Some(fig) = &r.figure {
            let file = format!("{}.png", r.name);
            plot::render(fig, &out.join(&file))?;
            writeln!(md, "![{}]({file})\n", r.title).unwrap();
        }
    }
    let path = out.join("report.md");
    crate::io::write_atomic(&path, |w| std::io::Write::write_all(w, md.as_bytes()))
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(path)
}

pub(super) fn pct(x: f64) -> String {
    format!("{:.2} %", 100.0 * x)
}
