//! `sphdem validate`: the reference cases of shared/reference/validation.md,
//! a Markdown report with one table of every check, and a PNG per case.
//!
//! The set-ups live in [`cases`]; the integration tests (tests/validate.rs)
//! call the same functions and assert the same tolerances.

pub mod cases;
pub mod cavity;
mod export;
pub mod free_jet;
pub mod ladder;
pub mod lance;
pub mod mixing;
mod report;
pub mod stirring;
mod suite;
/// Tolerances, shared with the tests.
pub mod tol;

use cases::{NamedCases, RunFailure};
pub use export::export;
pub use report::{CaseReport, Check, Status, write_report};
use std::time::Instant;

/// Which set: `Quick` for CI (a few minutes on 2 cores), `Full` adds the
/// dam break's second resolution and the thesis scheme, and a longer drop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Set {
    Quick,
    Full,
}

pub struct CaseDef {
    pub name: &'static str,
    pub about: &'static str,
    run: fn(Set) -> CaseReport,
    /// The case files the set runs, named (`sphdem validate --export`).
    cases: fn(Set) -> Result<NamedCases, RunFailure>,
}

/// Every case, in report order.
pub const CASES: &[CaseDef] = &[
    CaseDef {
        name: "hydrostatic",
        about: "tank at rest, pressure against rho g (H - z)",
        run: suite::hydrostatic,
        cases: suite::hydrostatic_cases,
    },
    CaseDef {
        name: "dam-break",
        about: "Martin & Moyce surge front",
        run: suite::dam_break,
        cases: suite::dam_break_cases,
    },
    CaseDef {
        name: "droplet",
        about: "cube to sphere under surface tension, zero g",
        run: suite::droplet,
        cases: suite::droplet_cases,
    },
    CaseDef {
        name: "drop-oscillation",
        about: "mode-2 period of a perturbed drop against Rayleigh",
        run: suite::drop_oscillation,
        cases: suite::drop_cases,
    },
    CaseDef {
        name: "dem-pair",
        about: "head-on steel-oxygen DEM pair: momentum, restitution against damping",
        run: suite::dem_pair,
        cases: suite::dem_pair_cases,
    },
    CaseDef {
        name: "poiseuille",
        about: "body-force-driven flow between plates against the series solution",
        run: suite::poiseuille,
        cases: suite::poiseuille_cases,
    },
    CaseDef {
        name: "density-ratio",
        about: "still gas over liquid at density ratios 1 to 7000, SPH-DEM against pure SPH",
        run: ladder::report,
        cases: ladder::cases,
    },
    CaseDef {
        name: "free-jet",
        about: "free round jet: momentum flow, half-width and centre-line decay",
        run: free_jet::report,
        cases: free_jet::cases,
    },
    CaseDef {
        name: "jet-cavity",
        about: "jet cavity against Banks & Chandrasekhara",
        run: cavity::jet_cavity,
        cases: jet_cavity_cases,
    },
    CaseDef {
        name: "lance-cavities",
        about: "four inclined nozzles against Banks-Chandrasekhara per jet (full set only)",
        run: lance::report,
        cases: lance::cases,
    },
    CaseDef {
        name: "bottom-stirring",
        about: "a tuyere inside a bath: delivery, the plume's rise, degassing (full set only)",
        run: stirring::report,
        cases: stirring::cases,
    },
    CaseDef {
        name: "mixing",
        about: "95 % mixing time of a bottom-stirred water model against Mandal et al. (full set only)",
        run: mixing::report,
        cases: mixing::cases,
    },
];

/// Runs the cases of `set` (all of them, or only those named in `only`),
/// timing each. `progress` is called with each case's name before it runs.
pub fn run_cases(set: Set, only: &[String], mut progress: impl FnMut(&str)) -> Vec<CaseReport> {
    CASES
        .iter()
        .filter(|c| only.is_empty() || only.iter().any(|o| o == c.name))
        .map(|c| {
            progress(c.name);
            let start = Instant::now();
            let mut r = (c.run)(set);
            r.seconds = start.elapsed().as_secs_f64();
            r
        })
        .collect()
}

/// The cases of `set` (all of them, or only those named in `only`) as
/// case files, named, in report order.
pub fn set_cases(set: Set, only: &[String]) -> Result<NamedCases, RunFailure> {
    let mut out = Vec::new();
    for c in CASES
        .iter()
        .filter(|c| only.is_empty() || only.iter().any(|o| o == c.name))
    {
        out.extend((c.cases)(set)?);
    }
    Ok(out)
}

fn jet_cavity_cases(set: Set) -> Result<NamedCases, RunFailure> {
    Ok(cavity::cases(set))
}

pub fn case_names() -> Vec<&'static str> {
    CASES.iter().map(|c| c.name).collect()
}
