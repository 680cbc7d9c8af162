//! The reports of the small cases (the hydrostatic tank, the dam break, the
//! droplet, the oscillating drop, the DEM pair, Poiseuille flow) and the
//! case files each runs.

use super::cases::{self, NamedCases, RunFailure};
use super::report::{CaseReport, Check, Status, check, pct};
use super::{Set, tol};
use crate::plot::{Figure, Legend, Series, Style};

pub(super) fn hydrostatic_cases(_: Set) -> Result<NamedCases, RunFailure> {
    Ok(vec![("hydrostatic".into(), cases::hydrostatic_case())])
}

/// The dam breaks of `set`.
fn dam_break_runs(set: Set) -> Vec<cases::DamBreakRun> {
    let run = |across, scheme, alpha| cases::DamBreakRun {
        across,
        scheme,
        alpha,
    };
    // wcsph at two resolutions, so the quick set (CI) judges the
    // convergence too; the thesis scheme with wcsph's dissipation, which it
    // lacks as written, at 10 across (its 20 across takes a minute: the
    // full set judges its convergence).
    let (wcsph, thesis): (&[usize], &[usize]) = if set == Set::Full {
        (&[10, 20, 40], &[10, 20, 40])
    } else {
        (&[10, 20], &[10])
    };
    let mut runs: Vec<_> = (wcsph.iter().map(|&n| run(n, "wcsph", 0.05)))
        .chain(thesis.iter().map(|&n| run(n, "thesis", 0.05)))
        .collect();
    if set == Set::Full {
        runs.push(run(20, "thesis", 0.0));
    }
    runs
}

pub(super) fn dam_break_cases(set: Set) -> Result<NamedCases, RunFailure> {
    Ok(dam_break_runs(set)
        .into_iter()
        .map(|run| (run.name(), cases::dam_break_case(run)))
        .collect())
}

pub(super) fn droplet_cases(_: Set) -> Result<NamedCases, RunFailure> {
    Ok(vec![("droplet".into(), cases::droplet_case())])
}

/// Rayleigh periods the drop oscillates for in `set`.
fn drop_periods(set: Set) -> f64 {
    if set == Set::Quick { 2.0 } else { 3.0 }
}

pub(super) fn drop_cases(set: Set) -> Result<NamedCases, RunFailure> {
    let (case, _) = cases::drop_case(drop_periods(set))?;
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

pub(super) fn dem_pair_cases(_: Set) -> Result<NamedCases, RunFailure> {
    Ok(pair_runs()
        .into_iter()
        .map(|(scheme, eta)| {
            let name = format!("dem-pair-{}-damping-{eta}", scheme);
            (name, cases::head_on_pair_case(scheme, eta))
        })
        .collect())
}

pub(super) fn poiseuille_cases(_: Set) -> Result<NamedCases, RunFailure> {
    Ok(vec![("poiseuille".into(), cases::poiseuille_case())])
}

pub(super) fn hydrostatic(_: Set) -> CaseReport {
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

pub(super) fn dam_break(set: Set) -> CaseReport {
    let mut r = CaseReport::new(
        "dam-break",
        "Dam break (Martin & Moyce 1952)",
        "The `dam-break` example: a water column a = 57.15 mm wide and 2a high in a thin slab periodic across y, c0 = 20 m/s, alpha = 0.05. The front is the furthest particle with z < 0.2 a plus half a spacing; the error is the mean relative error of Z = x/a over the 11 experimental points with 1 <= T <= 3 (T = t sqrt(2 g / a)), without a gate-delay shift; also reported with it (the experiment at T against sphdem at T - 0.175).",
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
    // Each scheme's (particles across, fronts at the compared points, error
    // with the gate delay), coarse to fine.
    type Resolutions = Vec<(usize, Vec<f64>, f64)>;
    let mut by_scheme: Vec<(String, Resolutions)> = vec![];
    for (k, &run) in runs.iter().enumerate() {
        let what = format!("{}, {} across", run.label(), run.across);
        match cases::dam_break(run) {
            Ok(d) => {
                let fronts = d.compared.iter().map(|c| c.2).collect();
                let label = run.label();
                match by_scheme.iter_mut().find(|(l, _)| *l == label) {
                    Some((_, runs)) => runs.push((run.across, fronts, d.error_delayed)),
                    None => by_scheme.push((label, vec![(run.across, fronts, d.error_delayed)])),
                }
                r.checks.push(Check {
                    metric: format!(
                        "front error with the gate delay (sphdem at T - {}), {what}",
                        cases::GATE_DELAY
                    ),
                    reference: "Martin & Moyce, gate release delay".into(),
                    result: pct(d.error_delayed),
                    tolerance: "-".into(),
                    status: Status::Info,
                });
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
    // Without the delay the finer runs lead the gate-delayed experiment
    // more (the artificial viscosity alpha h c falls with h); with it the
    // error must fall as the spacing halves.
    for (label, runs) in by_scheme.iter().filter(|(_, runs)| runs.len() >= 2) {
        let listed: Vec<String> = runs
            .iter()
            .map(|(across, _, e)| format!("{across} across: {}", pct(*e)))
            .collect();
        r.checks.push(check(
            &format!("{label} front error with the gate delay, as the spacing halves"),
            "falls (convergence towards the experiment)",
            listed.join(", "),
            "falling",
            runs.windows(2).all(|w| w[1].2 < w[0].2),
        ));
        // Self-convergence of the front itself: reported, since with alpha
        // fixed the model's viscosity changes with the spacing.
        let changes: Vec<String> = runs
            .windows(2)
            .map(|w| {
                let (coarse, fine) = (&w[0], &w[1]);
                let change = coarse
                    .1
                    .iter()
                    .zip(&fine.1)
                    .map(|(c, f)| (f - c).abs() / f)
                    .sum::<f64>()
                    / fine.1.len() as f64;
                format!("{} to {}: {}", coarse.0, fine.0, pct(change))
            })
            .collect();
        r.checks.push(Check {
            metric: format!("{label} front: change from one resolution to the next (mean |Z_fine - Z_coarse| / Z_fine)"),
            reference: "self-convergence (alpha fixed: the artificial viscosity alpha h c falls with h)".into(),
            result: changes.join(", "),
            tolerance: "-".into(),
            status: Status::Info,
        });
    }
    if set == Set::Quick {
        r.notes.push(
            "The quick set runs wcsph at 10 and 20 particles across and the thesis scheme with alpha = 0.05 at 10; `sphdem validate` (full) adds 40 across, the thesis scheme's 20 and 40, and the thesis scheme as written (no artificial viscosity) at 20.".into(),
        );
    }
    r.notes.push(
        "SPH fronts lead the experiment early on (its gate takes time to open; published comparisons shift T by about +0.175). With alpha fixed the artificial viscosity alpha h c falls with the spacing, so a finer run leads it more: without the shift the error grows with resolution (full set: 3.79, 5.52, 8.96 % at 10, 20, 40 across), with it the error falls (4.84, 3.68, 1.90 %).".into(),
    );
    r.notes.push(
        "The thesis scheme as written has no dissipation but the water's own viscosity: its front runs 17-42 % ahead (23.5 % at 20 across). With the artificial viscosity wcsph uses (alpha = 0.05, `simulation.artificial_viscosity`, off by default in that scheme) its error is 3.43, 3.89, 6.32 % at 10, 20, 40 across, and with the gate delay 9.47, 4.85, 2.86 %.".into(),
    );
    fig.x_range = Some((0.0, 3.4));
    r.figure = Some(fig);
    r
}

pub(super) fn droplet(_: Set) -> CaseReport {
    let mut r = CaseReport::new(
        "droplet",
        "Droplet: cube to sphere",
        "The `droplet` example: a 0.1 m cube of 20^3 particles, rho = 1000, sigma = 1 N/m, mu = 0.1 Pa s (Ohnesorge 0.013; 0.4 Pa s at stop 38, 4 until then), c0 = 3 m/s, h = 3 dx, zero gravity, 1.5 s. Radius: the 99th percentile of the distances from the centroid, against the equal-volume R = L (3 / (4 pi))^(1/3) = 62.0 mm.",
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

pub(super) fn drop_oscillation(set: Set) -> CaseReport {
    let periods = drop_periods(set);
    let mut r = CaseReport::new(
        "drop-oscillation",
        "Oscillating drop (Rayleigh mode 2)",
        &format!(
            "A drop of R = 50 mm (10 spacings per radius), rho = 1000, sigma = 1 N/m, mu = 0.1 Pa s (viscous decay 5 nu / R^2 = 0.2 /s), c0 = 3 m/s, h = 3 dx, zero gravity, wcsph, released at rest as a prolate ellipsoid of equal volume with semi-axes R (1 + 0.1) and R / sqrt(1.1); {periods} Rayleigh periods. The period is measured from the zero crossings of <x^2> - (<y^2> + <z^2>) / 2 (successive crossings are half a period apart); the decay from the swing of sqrt(5 <x^2>) / R in the second period against the first. Rayleigh: omega^2 = 8 sigma / (rho R^3)."
        ),
    );
    let d = match cases::drop_oscillation(periods) {
        Ok(d) => d,
        Err(e) => return r.unstable("drop", &e),
    };
    let within = format!("within {:.0} %", 100.0 * tol::RAYLEIGH_PERIOD);
    match d.period {
        Some(p) => r.checks.push(check(
            "mode-2 period",
            &format!("{:.4} s (Rayleigh)", d.rayleigh_period),
            format!(
                "{p:.4} s ({:+.1} %, {} crossings)",
                100.0 * (p / d.rayleigh_period - 1.0),
                d.crossings.len()
            ),
            &within,
            (p / d.rayleigh_period - 1.0).abs() < tol::RAYLEIGH_PERIOD,
        )),
        None => r.checks.push(check(
            "mode-2 period",
            &format!("{:.4} s (Rayleigh)", d.rayleigh_period),
            format!("no oscillation seen ({} crossings)", d.crossings.len()),
            &within,
            false,
        )),
    }
    let (first, second) = (d.swing(0.0, 1.0), d.swing(1.0, 2.0));
    let decay = d.viscous_decay();
    r.checks.push(check(
        "mode-2 swing, 2nd period / 1st",
        &format!("{decay:.3} (Lamb's viscous decay)"),
        format!("{:.3} ({first:.3} -> {second:.3})", second / first),
        &format!("within {}", tol::VISCOUS_DECAY),
        (second / first - decay).abs() < tol::VISCOUS_DECAY,
    ));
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

pub(super) fn dem_pair(_: Set) -> CaseReport {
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
    r.figure = Some(pair_figure(sph, seed_pts));
    r
}

/// Restitution against damping: the contact law with and without the
/// no-pull clamp, Tsuji's table, and the runs of both schemes.
fn pair_figure(sph: Vec<(f64, f64)>, seed_pts: Vec<(f64, f64)>) -> Figure {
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
    fig
}

pub(super) fn poiseuille(_: Set) -> CaseReport {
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
