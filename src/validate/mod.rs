//! `sphdem validate`: the reference cases of shared/reference/validation.md,
//! a Markdown report with one table of every check, and a PNG per case.
//!
//! The set-ups live in [`cases`]; the integration tests (tests/validate.rs)
//! call the same functions and assert the same tolerances.

pub mod cases;
pub mod cavity;
mod export;
pub mod ladder;

use crate::case::Case;
use crate::plot::{self, Figure, Legend, Series, Style};
use cases::CaseError;
pub use export::export;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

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

fn check(metric: &str, reference: &str, result: String, tolerance: &str, pass: bool) -> Check {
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
    fn new(name: &'static str, title: &str, setup: &str) -> Self {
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
    fn unstable(mut self, what: &str, e: &str) -> Self {
        self.checks.push(check(
            &format!("{what}: runs to the end"),
            "stable",
            format!("unstable: {}", e.lines().next().unwrap_or(e)),
            "stable",
            false,
        ));
        self
    }

    pub fn passed(&self) -> bool {
        self.checks.iter().all(|c| c.status != Status::Fail)
    }
}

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
    cases: fn(Set) -> Result<Vec<(String, Case)>, CaseError>,
}

/// Every case, in report order.
pub const CASES: &[CaseDef] = &[
    CaseDef {
        name: "hydrostatic",
        about: "tank at rest, pressure against rho g (H - z)",
        run: hydrostatic,
        cases: hydrostatic_cases,
    },
    CaseDef {
        name: "dam-break",
        about: "Martin & Moyce surge front",
        run: dam_break,
        cases: dam_break_cases,
    },
    CaseDef {
        name: "droplet",
        about: "cube to sphere under surface tension, zero g",
        run: droplet,
        cases: droplet_cases,
    },
    CaseDef {
        name: "drop-oscillation",
        about: "mode-2 period of a perturbed drop against Rayleigh",
        run: drop_oscillation,
        cases: drop_cases,
    },
    CaseDef {
        name: "dem-pair",
        about: "head-on steel-oxygen DEM pair: momentum, restitution against damping",
        run: dem_pair,
        cases: dem_pair_cases,
    },
    CaseDef {
        name: "poiseuille",
        about: "body-force-driven flow between plates against the series solution",
        run: poiseuille,
        cases: poiseuille_cases,
    },
    CaseDef {
        name: "density-ratio",
        about: "still gas over liquid at density ratios 1 to 7000, SPH-DEM against pure SPH",
        run: ladder::report,
        cases: ladder::cases,
    },
    CaseDef {
        name: "jet-cavity",
        about: "jet cavity against Banks & Chandrasekhara",
        run: cavity::jet_cavity,
        cases: jet_cavity_cases,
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
pub fn set_cases(set: Set, only: &[String]) -> Result<Vec<(String, Case)>, CaseError> {
    let mut out = Vec::new();
    for c in CASES
        .iter()
        .filter(|c| only.is_empty() || only.iter().any(|o| o == c.name))
    {
        out.extend((c.cases)(set)?);
    }
    Ok(out)
}

fn hydrostatic_cases(_: Set) -> Result<Vec<(String, Case)>, CaseError> {
    Ok(vec![("hydrostatic".into(), cases::hydrostatic_case())])
}

/// (particles across, scheme) of the dam breaks of `set`.
fn dam_break_runs(set: Set) -> &'static [(usize, &'static str)] {
    match set {
        Set::Quick => &[(20, "wcsph")],
        Set::Full => &[(10, "wcsph"), (20, "wcsph"), (20, "thesis")],
    }
}

fn dam_break_cases(set: Set) -> Result<Vec<(String, Case)>, CaseError> {
    Ok(dam_break_runs(set)
        .iter()
        .map(|&(across, scheme)| {
            let name = format!("dam-break-{}-{across}", scheme);
            (name, cases::dam_break_case(across, scheme))
        })
        .collect())
}

fn droplet_cases(_: Set) -> Result<Vec<(String, Case)>, CaseError> {
    Ok(vec![("droplet".into(), cases::droplet_case())])
}

/// Rayleigh periods the drop oscillates for in `set`.
fn drop_periods(set: Set) -> f64 {
    if set == Set::Quick { 2.0 } else { 3.0 }
}

fn drop_cases(set: Set) -> Result<Vec<(String, Case)>, CaseError> {
    let (case, _, _) = cases::drop_case(drop_periods(set))?;
    Ok(vec![("drop-oscillation".into(), case)])
}

/// (scheme, dem.damping) of the head-on pairs: the damping sweep in wcsph,
/// the thesis' damping in the thesis scheme.
fn pair_runs() -> Vec<(&'static str, f64)> {
    let dampings = [0.0, 1.0, 2.0, 5.0, 10.0, 20.0];
    let mut runs: Vec<_> = dampings.iter().map(|&eta| ("wcsph", eta)).collect();
    runs.push(("thesis", 5.0));
    runs
}

fn dem_pair_cases(_: Set) -> Result<Vec<(String, Case)>, CaseError> {
    Ok(pair_runs()
        .into_iter()
        .map(|(scheme, eta)| {
            let name = format!("dem-pair-{}-damping-{eta}", scheme);
            (name, cases::head_on_pair_case(scheme, eta))
        })
        .collect())
}

fn poiseuille_cases(_: Set) -> Result<Vec<(String, Case)>, CaseError> {
    Ok(vec![("poiseuille".into(), cases::poiseuille_case())])
}

fn jet_cavity_cases(set: Set) -> Result<Vec<(String, Case)>, CaseError> {
    Ok(cavity::cases(set))
}

pub fn case_names() -> Vec<&'static str> {
    CASES.iter().map(|c| c.name).collect()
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

fn pct(x: f64) -> String {
    format!("{:.2} %", 100.0 * x)
}

// ------------------------------------------------------------ case reports

/// Tolerances, shared with the tests.
pub mod tol {
    pub const HYDROSTATIC_L2: f64 = 0.03;
    pub const HYDROSTATIC_DENSITY: f64 = 0.01;
    pub const DAM_BREAK_FRONT: f64 = 0.10;
    pub const DROPLET_RADIUS: f64 = 0.10;
    pub const DROPLET_START: f64 = 1.15;
    pub const RAYLEIGH_PERIOD: f64 = 0.10;
    pub const MOMENTUM: f64 = 1e-12;
    /// |e_sphdem - e_model| for the restitution against the finely
    /// integrated contact law.
    pub const RESTITUTION: f64 = 0.03;
    pub const POISEUILLE: f64 = 0.05;
    /// Density-ratio ladder: largest interface drift, in spacings.
    pub const LADDER_DRIFT: f64 = 1.0;
    /// Spurious speeds below sqrt(2 g dx LADDER_HOP): kinetic energy that
    /// lifts a particle less than LADDER_HOP spacings.
    pub const LADDER_HOP: f64 = 1.0;
    /// Jet cavity: the mean depth may lie this fraction outside the
    /// Banks-Chandrasekhara band (K = 6.4 to 7.8) on either edge.
    pub const CAVITY_BAND: f64 = 0.25;
    /// Jet cavity: the oscillation frequency of published water models (Hz).
    pub const CAVITY_FREQUENCY: (f64, f64) = (3.0, 16.0);
}

fn hydrostatic(_: Set) -> CaseReport {
    let mut r = CaseReport::new(
        "hydrostatic",
        "Hydrostatic tank",
        "Water, 10 x 8 (periodic in y) x 20 particles of 10 mm, c0 = 20 m/s, wcsph with alpha = 0.1, open-top box. Gauge pressure of every particle against rho g (H - z), H the top particle plus half a spacing; the L2 error is the mean over 7 snapshots from 0.7 to 1.0 s.",
    );
    let h = match cases::hydrostatic() {
        Ok(h) => h,
        Err(e) => return r.unstable("tank", &e),
    };
    r.checks.push(check(
        "pressure L2 relative error",
        "1-2 % (Adami et al. 2012)",
        format!("{} (worst snapshot {})", pct(h.l2_mean), pct(h.l2_worst)),
        "< 3 %",
        h.l2_mean < tol::HYDROSTATIC_L2,
    ));
    r.checks.push(check(
        "max \\|rho/rho0 - 1\\|",
        "rho g H / (rho c0^2) = 0.5 %",
        pct(h.density_deviation),
        "< 1 %",
        h.density_deviation < tol::HYDROSTATIC_DENSITY,
    ));
    r.checks.push(check(
        "particles kept",
        &h.initial.to_string(),
        h.particles.to_string(),
        "exact",
        h.particles == h.initial,
    ));
    let mut fig = Figure::new(
        "Hydrostatic tank at t = 1 s",
        "depth below the free surface H - z (m)",
        "gauge pressure (Pa)",
    );
    let dmax = h.profile.iter().map(|p| p.0).fold(0.0, f64::max);
    fig.series.push(Series::new(
        "rho g (H - z)",
        Style::Line,
        0,
        vec![(0.0, 0.0), (dmax, h.rho_g * dmax)],
    ));
    fig.series
        .push(Series::new("sphdem particles", Style::Points, 1, h.profile));
    r.figure = Some(fig);
    r
}

fn dam_break(set: Set) -> CaseReport {
    let mut r = CaseReport::new(
        "dam-break",
        "Dam break (Martin & Moyce 1952)",
        "The `dam-break` example: a water column a = 57.15 mm wide and 2a high in a thin slab periodic across y, c0 = 20 m/s, alpha = 0.05. The front is the furthest particle with z < 0.2 a plus half a spacing; the error is the mean relative error of Z = x/a over the 11 experimental points with 1 <= T <= 3 (T = t sqrt(2 g / a)), without a gate-delay shift.",
    );
    let runs = dam_break_runs(set);
    let mut fig = Figure::new(
        "Dam break: surge front",
        "T = t sqrt(2 g / a)",
        "Z = x_front / a",
    );
    fig.series.push(Series::new(
        "Martin & Moyce (1952)",
        Style::Squares,
        0,
        cases::MARTIN_MOYCE.to_vec(),
    ));
    for (k, &(across, scheme)) in runs.iter().enumerate() {
        let what = format!("{scheme}, {across} across");
        match cases::dam_break(across, scheme) {
            Ok(d) => {
                r.checks.push(check(
                    &format!(
                        "front Z(T) mean relative error, {what} ({} particles)",
                        d.particles
                    ),
                    "Martin & Moyce",
                    pct(d.error),
                    "< 10 %",
                    d.error < tol::DAM_BREAK_FRONT,
                ));
                r.checks.push(check(
                    &format!("particles leaked, {what}"),
                    "0",
                    d.deleted.to_string(),
                    "exact",
                    d.deleted == 0,
                ));
                fig.series.push(Series::new(
                    format!("sphdem {what}"),
                    Style::Line,
                    k + 1,
                    d.track,
                ));
            }
            Err(e) => r = r.unstable(&what, &e),
        }
    }
    if set == Set::Quick {
        r.notes.push(
            "The quick set runs one resolution; `sphdem validate` (full) adds 10 particles across and the thesis scheme.".into(),
        );
    }
    r.notes.push(
        "SPH fronts lead the experiment early on (its gate takes time to open); published comparisons shift T by about +0.175, which is not done here.".into(),
    );
    fig.x_range = Some((0.0, 3.4));
    r.figure = Some(fig);
    r
}

fn droplet(_: Set) -> CaseReport {
    let mut r = CaseReport::new(
        "droplet",
        "Droplet: cube to sphere",
        "The `droplet` example: a 0.1 m cube of 20^3 particles, rho = 1000, sigma = 1 N/m, mu = 4 Pa s (strongly damped), c0 = 3 m/s, zero gravity, 1.5 s. Radius: the 99th percentile of the distances from the centroid, against the equal-volume R = L (3 / (4 pi))^(1/3) = 62.0 mm.",
    );
    let d = match cases::droplet() {
        Ok(d) => d,
        Err(e) => return r.unstable("droplet", &e),
    };
    r.checks.push(check(
        "start: radius / R (the cube's corners)",
        "1.203 (corner of a cube)",
        format!("{:.3}", d.start),
        "> 1.15",
        d.start > tol::DROPLET_START,
    ));
    r.checks.push(check(
        "end: radius / R at 1.5 s",
        "1",
        format!("{:.3}", d.end),
        "within 10 %",
        (d.end - 1.0).abs() < tol::DROPLET_RADIUS,
    ));
    r.checks.push(check(
        "mass",
        &format!("{} particles", d.initial),
        format!("{} particles", d.particles),
        "exact",
        d.particles == d.initial && d.mass_end == d.mass_initial,
    ));
    let mut fig = Figure::new(
        "Droplet: cube to sphere",
        "t (s)",
        "99th-percentile radius / equal-volume R",
    );
    fig.legend = Legend::UpperRight;
    let t_end = d.history.last().map(|p| p.0).unwrap_or(1.5);
    fig.series.push(Series::new(
        "sphere of equal volume",
        Style::Dashed,
        0,
        vec![(0.0, 1.0), (t_end, 1.0)],
    ));
    fig.series
        .push(Series::new("sphdem", Style::Line, 1, d.history));
    r.figure = Some(fig);
    r
}

fn drop_oscillation(set: Set) -> CaseReport {
    let periods = drop_periods(set);
    let mut r = CaseReport::new(
        "drop-oscillation",
        "Oscillating drop (Rayleigh mode 2)",
        &format!(
            "A drop of R = 50 mm (10 spacings per radius), rho = 1000, sigma = 1 N/m, mu = 0.1 Pa s (viscous decay 0.2 /s), c0 = 3 m/s, zero gravity, wcsph, released at rest as a prolate ellipsoid of equal volume with semi-axes R (1 + 0.1) and R / sqrt(1.1); {periods} Rayleigh periods. The period is measured from the zero crossings of <x^2> - (<y^2> + <z^2>) / 2 (successive crossings are half a period apart). Rayleigh: omega^2 = 8 sigma / (rho R^3)."
        ),
    );
    let d = match cases::drop_oscillation(periods) {
        Ok(d) => d,
        Err(e) => return r.unstable("drop", &e),
    };
    match d.period {
        Some(p) => r.checks.push(check(
            "mode-2 period",
            &format!("{:.4} s (Rayleigh)", d.rayleigh_period),
            format!(
                "{p:.4} s ({:+.1} %, {} crossings)",
                100.0 * (p / d.rayleigh_period - 1.0),
                d.crossings.len()
            ),
            "within 10 %",
            (p / d.rayleigh_period - 1.0).abs() < tol::RAYLEIGH_PERIOD,
        )),
        None => r.checks.push(check(
            "mode-2 period",
            &format!("{:.4} s (Rayleigh)", d.rayleigh_period),
            format!("no oscillation seen ({} crossings)", d.crossings.len()),
            "within 10 %",
            false,
        )),
    }
    r.notes.push(format!(
        "{} particles; equal-volume radius of the lattice {:.4} m.",
        d.particles, d.radius
    ));
    let mut fig = Figure::new(
        "Oscillating drop: x semi-axis",
        "t (s)",
        "a_x / R = sqrt(5 <x^2>) / R",
    );
    fig.legend = Legend::UpperRight;
    let t_end = d.history.last().map(|p| p.0).unwrap_or(0.0);
    // Rayleigh's oscillation about the sphere with the initial amplitude
    // (undamped: the viscous decay over the run is under 30 %).
    let a0 = d.history.first().map(|p| p.1).unwrap_or(1.1);
    let omega = 2.0 * std::f64::consts::PI / d.rayleigh_period;
    let rayleigh: Vec<(f64, f64)> = (0..=400)
        .map(|k| {
            let t = t_end * k as f64 / 400.0;
            (t, 1.0 + (a0 - 1.0) * (omega * t).cos())
        })
        .collect();
    fig.series
        .push(Series::new("Rayleigh mode 2", Style::Dashed, 0, rayleigh));
    fig.series
        .push(Series::new("sphdem", Style::Line, 1, d.history));
    r.figure = Some(fig);
    r
}

fn dem_pair(_: Set) -> CaseReport {
    let mut r = CaseReport::new(
        "dem-pair",
        "DEM contact: head-on steel-oxygen pair",
        "One steel particle (0.038 kg, at rest) and one oxygen particle (0.00038 kg) approaching at 7 m/s, thesis contact K = 5e5 N/m^1.5, contact distance 25 mm, zero gravity, dt = 0.5 ms, 60 steps. Restitution: the relative speed after the contact over 7 m/s. Its reference is sphdem's contact law (Hertz with damping eta v_n delta^0.25, never attractive) integrated finely for the same pair (RK4, 20,000 steps per contact): this checks the sub-stepping, not the law. The Tsuji et al. (1992) points and the same law without the no-pull clamp are plotted for comparison.",
    );
    let mut worst_drift: f64 = 0.0;
    let mut worst_e: f64 = 0.0;
    let mut sph = vec![];
    let mut seed_pts = vec![];
    let mut rows = vec![];
    let mut separated = true;
    let mut touched = true;
    for (scheme, eta) in pair_runs() {
        match cases::head_on_pair(scheme, eta) {
            Ok(p) => {
                worst_drift = worst_drift.max(p.momentum_drift);
                let model = cases::contact_restitution(eta, true);
                worst_e = worst_e.max((p.restitution - model).abs());
                separated &= p.final_gap > cases::PAIR_CONTACT && p.rebound_speed > 0.0;
                touched &= p.closest > 0.0 && p.closest < cases::PAIR_CONTACT;
                rows.push(format!(
                        "{scheme}, eta = {eta}: restitution {:.3} (model {model:.3}), closest approach {:.2} mm, {} contact sub-steps per step",
                        p.restitution,
                        1e3 * p.closest,
                        p.substeps
                    ));
                if scheme == "wcsph" {
                    sph.push((eta, p.restitution));
                } else {
                    seed_pts.push((eta, p.restitution));
                }
            }
            Err(e) => r = r.unstable(&format!("{scheme}, eta = {eta}"), &e),
        }
    }
    r.checks.push(check(
        "momentum drift / (m_gas v0), both schemes, every damping",
        "0",
        format!("{worst_drift:.1e}"),
        "< 1e-12",
        worst_drift < tol::MOMENTUM,
    ));
    r.checks.push(check(
        "restitution against the contact law, eta = 0 to 20",
        "finely integrated law",
        format!("worst \\|de\\| = {worst_e:.4}"),
        "\\|de\\| < 0.03",
        worst_e < tol::RESTITUTION,
    ));
    r.checks.push(check(
        "the pair touches, then separates",
        "closest < 25 mm, final gap > 25 mm",
        if touched && separated {
            "yes".into()
        } else {
            "no".into()
        },
        "every run",
        touched && separated,
    ));
    r.notes.extend(rows);
    let grid: Vec<f64> = (0..=40).map(|k| 20.0 * k as f64 / 40.0).collect();
    let mut fig = Figure::new(
        "Head-on steel-oxygen pair: restitution",
        "dem.damping eta (N s / m^1.25)",
        "restitution e",
    );
    fig.legend = Legend::UpperRight;
    fig.y_range = Some((0.0, 1.05));
    fig.series.push(Series::new(
        "contact law, never attractive (sphdem's)",
        Style::Line,
        0,
        grid.iter()
            .map(|&eta| (eta, cases::contact_restitution(eta, true)))
            .collect(),
    ));
    fig.series.push(Series::new(
        "same law with attraction (Tsuji's)",
        Style::Dashed,
        0,
        grid.iter()
            .map(|&eta| (eta, cases::contact_restitution(eta, false)))
            .collect(),
    ));
    fig.series.push(Series::new(
        "Tsuji et al. (1992) table",
        Style::Squares,
        5,
        cases::TSUJI
            .iter()
            .map(|&(alpha, e)| (cases::tsuji_damping(alpha), e))
            .collect(),
    ));
    fig.series
        .push(Series::new("sphdem wcsph", Style::Points, 1, sph));
    fig.series
        .push(Series::new("sphdem seed", Style::Points, 2, seed_pts));
    r.figure = Some(fig);
    r
}

fn poiseuille(_: Set) -> CaseReport {
    let mut r = CaseReport::new(
        "poiseuille",
        "Poiseuille flow between plates (Morris et al. 1997)",
        "Plates at z = 0 and L = 1 mm (no-slip wall particles, two layers), nu = 1e-6 m^2/s, body force 2e-4 m/s^2 along x, periodic in x and y (10 x 10 x 20 particles), c0 = 2.5e-3 m/s, wcsph without artificial viscosity, from rest. Layer-averaged u(z) against the series solution at t = 0.1, 0.2, 0.5 and 1 s; error: RMS over the 20 layers over the steady centre-line speed F L^2 / (8 nu) = 2.5e-5 m/s.",
    );
    let p = match cases::poiseuille() {
        Ok(p) => p,
        Err(e) => return r.unstable("Poiseuille", &e),
    };
    let list: Vec<String> = p
        .profiles
        .iter()
        .map(|(t, _, e)| format!("{t:.1} s: {}", pct(*e)))
        .collect();
    r.checks.push(check(
        "profile RMS error / u_c, worst of 4 times",
        "series solution",
        format!("{} ({})", pct(p.worst_error), list.join(", ")),
        "< 5 %",
        p.worst_error < tol::POISEUILLE,
    ));
    r.checks.push(check(
        "centre-line speed at 1 s",
        "series (2.5e-5 m/s steady)",
        format!("{:+.2} %", 100.0 * p.centre_error),
        "within 5 %",
        p.centre_error.abs() < tol::POISEUILLE,
    ));
    let mut fig = Figure::new("Poiseuille flow from rest", "z (mm)", "u (mm/s)");
    fig.legend = Legend::UpperRight;
    for (k, (t, prof, _)) in p.profiles.iter().enumerate() {
        let exact: Vec<(f64, f64)> = (0..=100)
            .map(|i| {
                let z = 1.0e-3 * i as f64 / 100.0;
                (1e3 * z, 1e3 * cases::poiseuille_exact(z, *t))
            })
            .collect();
        fig.series.push(Series::new(
            format!("series, t = {t:.1} s"),
            Style::Line,
            k + 1,
            exact,
        ));
        fig.series.push(Series::new(
            format!("sphdem, t = {t:.1} s"),
            Style::Points,
            k + 1,
            prof.iter().map(|&(z, u)| (1e3 * z, 1e3 * u)).collect(),
        ));
    }
    fig.y_range = Some((0.0, 1e3 * p.steady_centre * 1.45));
    r.figure = Some(fig);
    r
}
