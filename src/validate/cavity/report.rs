//! The report of case 7: the checks of every blow and of the trends, the
//! notes, and the figures.

use super::{
    BAND_METRIC, BATH_DEPTH, Blow, F_SEARCH_MAX, FALL_METRIC, FREQUENCY_METRIC, FULL_BLOW,
    HIGHEST_METRIC, K_BAND, MONOTONE_WINDOW, QUICK_BLOW, RHO_WATER, SPACING, SWEEP,
    TANK_HALF_WIDTH, blow_time, sweep,
};
use crate::physics::sloshing;
use crate::plot::{Figure, Legend, Series, Style};
use crate::sources;
use crate::validate::report::{CaseReport, Check, Status, check};
use crate::validate::{Set, tol};

fn mm(x: f64) -> String {
    format!("{:.1} mm", 1e3 * x)
}

/// The report of case 7.
pub fn jet_cavity(set: Set) -> CaseReport {
    let end = blow_time(set);
    let r = CaseReport::new(
        "jet-cavity",
        "Jet cavity (Banks & Chandrasekhara 1963)",
        &format!(
            "Water {depth:.2} m deep in a {width:.2} m square open tank ({dx:.0} mm particles, h = 2.5 spacings, c0 = 15 m/s), one vertical nozzle one particle wide, a gas of density 10 kg/m^3 (k = 400, so that 15 m/s carries the momentum flow of the water-model experiments) spreading as a free round jet (the lance's default: Gaussian angles of 0.0565 rad per axis, spreading rate 0.094, Hussein et al. 1994; see the free-jet case), DEM contact water-gas (K = 5e4, eta = 2). Lance heights 0.12, 0.18 and 0.24 m at 15 m/s, and 0.18 m at 25 m/s (2.8 times the momentum flow). Each blow lasts {end} s; the cavity depth (still level minus the cavity's deepest point: the lowest uncovered water particle within a spacing of the axis, plus half a spacing) is taken after every step and time-averaged over {half} to {end} s. Banks-Chandrasekhara: J = M / (rho_l g h^3) = pi / (2 K^2) (n/h) (1 + n/h)^2, K = 6.4 to 7.8; target: the mean depth inside the band, allowing 25 % on either edge, at every lance height. Oscillation: the peak of the periodogram of the depth over the averaging window, mean removed, searched up to {fmax} Hz, against the 3-16 Hz of published water models. Run time on the 2-core development machine: quick set (0.5 s blows) 174 s, full set (2 s blows) in the report's own line.",
            depth = BATH_DEPTH,
            width = 2.0 * TANK_HALF_WIDTH,
            dx = 1e3 * SPACING,
            half = 0.5 * end,
            fmax = F_SEARCH_MAX,
        ),
    );
    let mut blows = vec![];
    for (&(h, u), b) in SWEEP.iter().zip(sweep(set)) {
        match b {
            Ok(b) => blows.push(b),
            Err(e) => return r.unstable(&format!("lance {h} m, {u} m/s"), &e),
        }
    }
    report(r, &blows, set)
}

/// The checks, notes and figures of the sweep's blows, added to `r`.
pub(super) fn report(mut r: CaseReport, blows: &[Blow], set: Set) -> CaseReport {
    band_checks(&mut r.checks, blows);
    frequency_checks(&mut r.checks, blows);
    depth_checks(&mut r.checks, blows);
    mass_checks(&mut r.checks, blows);
    notes(&mut r.notes, blows, set);
    sloshing_rows(&mut r.checks, blows);
    splash_rows(&mut r.checks, blows);
    let mut fig = figure(blows);
    let mut series = series_figure(blows);
    series.below = Some(Box::new(spectrum_figure(blows)));
    fig.below = Some(Box::new(series));
    r.figure = Some(fig);
    r
}

/// The mean depth of every blow against the Banks-Chandrasekhara band.
fn band_checks(checks: &mut Vec<Check>, blows: &[Blow]) {
    for b in blows {
        let what = format!("lance {:.2} m, {} m/s", b.height, b.speed);
        checks.push(check(
            &format!("{BAND_METRIC}, {what} (J = {:.3})", b.momentum_number),
            &format!(
                "{}-{} (K = {}-{})",
                mm(b.band.0),
                mm(b.band.1),
                K_BAND.0,
                K_BAND.1
            ),
            format!(
                "{} +- {}: {:.2} of the band",
                mm(b.mean_depth),
                mm(b.depth_error),
                b.band_ratio()
            ),
            "inside +- 25 %",
            b.in_band(),
        ));
    }
}

/// A splash measure's name, its value for a blow, its unit.
type SplashMeasure = (&'static str, fn(&Blow) -> f64, &'static str);

/// Splash against the blowing number, every blow and the trend: judged
/// on the trend by the reader (Subagyo et al. 2003 measured droplet
/// generation, which this resolution cannot form below a spacing).
fn splash_rows(checks: &mut Vec<Check>, blows: &[Blow]) {
    let reference =
        "none well below N_B = 1, rising with N_B (Subagyo, Brooks, Coley & Irons 2003)";
    for b in blows {
        checks.push(Check {
            metric: format!(
                "splash against the blowing number, lance {:.2} m, {} m/s",
                b.height, b.speed
            ),
            reference: reference.into(),
            result: format!(
                "N_B = {:.1}: detached water {:.1} g, ejection rate {:.1} g/s ({} spacings above the still level)",
                b.blowing_number,
                1e3 * b.splash_mass,
                1e3 * b.ejection_rate,
                crate::measures::SPLASH_HEIGHT
            ),
            tolerance: "none: judged on the trend".into(),
            status: Status::Info,
        });
    }
    let mut by_number: Vec<&Blow> = blows.iter().collect();
    by_number.sort_by(|x, y| x.blowing_number.total_cmp(&y.blowing_number));
    let measures: [SplashMeasure; 2] = [
        ("detached water", |b| 1e3 * b.splash_mass, "g"),
        ("ejection rate", |b| 1e3 * b.ejection_rate, "g/s"),
    ];
    for (name, value, unit) in measures {
        let rising = by_number.windows(2).all(|w| value(w[1]) >= value(w[0]));
        checks.push(Check {
            metric: format!("{name} rises with the blowing number"),
            reference: reference.into(),
            result: format!(
                "{}: {}",
                if rising { "rising" } else { "not rising" },
                by_number
                    .iter()
                    .map(|b| format!("{:.1} {unit} at N_B = {:.1}", value(b), b.blowing_number))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            tolerance: "none: judged on the trend".into(),
            status: Status::Info,
        });
    }
}

/// The cavity's oscillation frequency of every blow, judged only where
/// the window is long enough to tell it from a drift.
fn frequency_checks(checks: &mut Vec<Check>, blows: &[Blow]) {
    for b in blows {
        let what = format!("lance {:.2} m, {} m/s", b.height, b.speed);
        let (lo, hi) = tol::CAVITY_FREQUENCY;
        let span = b.window.1 - b.window.0;
        let result = match b.frequency {
            Some(f) => format!("{f:.1} Hz (depth RMS {})", mm(b.depth_rms)),
            None => "no oscillation".into(),
        };
        // Two periods of the band's lowest frequency must fit the window,
        // or a 3 Hz oscillation could not be told from a drift.
        if 2.0 / span <= lo {
            checks.push(check(
                &format!("{FREQUENCY_METRIC}, {what}"),
                "3-16 Hz (published water models)",
                result,
                "3-16 Hz",
                b.frequency.is_some_and(|f| (lo..=hi).contains(&f)),
            ));
        } else {
            checks.push(Check {
                metric: format!("{FREQUENCY_METRIC}, {what}"),
                reference: "3-16 Hz (published water models)".into(),
                result,
                tolerance: format!(
                    "none: a {span:.2} s window resolves 2 periods only above {:.1} Hz",
                    2.0 / span
                ),
                status: Status::Info,
            });
        }
    }
}

/// The trends of the depth with lance height and jet momentum, and that
/// the jet digs a cavity at all.
fn depth_checks(checks: &mut Vec<Check>, blows: &[Blow]) {
    let depth = |h: f64, u: f64| {
        blows
            .iter()
            .find(|b| (b.height - h).abs() < 1e-6 && b.speed == u)
            .map(|b| b.mean_depth)
    };
    // The trends of section 6: monotone in lance height and in momentum.
    let by_height: Vec<f64> = [0.12, 0.18, 0.24]
        .iter()
        .filter_map(|&h| depth(h, 15.0))
        .collect();
    let listed = by_height
        .iter()
        .map(|&d| mm(d))
        .collect::<Vec<_>>()
        .join(", ");
    let highest_shallowest =
        by_height.len() == 3 && by_height[2] < by_height[0] && by_height[2] < by_height[1];
    checks.push(check(
        &format!("{HIGHEST_METRIC} (0.12, 0.18, 0.24 m at 15 m/s)"),
        "monotone (Banks-Chandrasekhara)",
        listed.clone(),
        "0.24 m shallower than 0.12 and 0.18 m",
        highest_shallowest,
    ));
    // 0.12 against 0.18 m: Banks-Chandrasekhara says 25-33 % deeper; the
    // sweep gives 0-30 %, and over a 0.25 s window the seed of the jet's
    // spread alone changes its sign (docs/validation.md). Asserted only on
    // the full set's window.
    let falls = by_height.len() == 3 && by_height[0] > by_height[1] && by_height[1] > by_height[2];
    let metric = format!("{FALL_METRIC} (0.12 > 0.18 > 0.24 m at 15 m/s)");
    let span = blows.first().map_or(0.0, |b| b.window.1 - b.window.0);
    if span >= MONOTONE_WINDOW {
        checks.push(check(
            &metric,
            "monotone (Banks-Chandrasekhara)",
            listed,
            "strictly falling",
            falls,
        ));
    } else {
        checks.push(Check {
            metric,
            reference: "monotone (Banks-Chandrasekhara)".into(),
            result: format!(
                "{listed}: {}",
                if falls { "falling" } else { "not falling" }
            ),
            tolerance: format!(
                "none: over a {span:.2} s window the 0.12-0.18 m step lies within the scatter of the jet's random spread; the full set asserts it"
            ),
            status: Status::Info,
        });
    }
    let (slow, fast) = (depth(0.18, 15.0), depth(0.18, 25.0));
    checks.push(check(
        "depth grows with jet momentum (0.18 m, 15 to 25 m/s, 2.8 x M)",
        "monotone (Banks-Chandrasekhara)",
        match (slow, fast) {
            (Some(s), Some(f)) => format!("{} -> {}", mm(s), mm(f)),
            _ => "-".into(),
        },
        "deeper",
        matches!((slow, fast), (Some(s), Some(f)) if f > s),
    ));
    let deepest = blows.iter().map(|b| b.mean_depth).fold(0.0, f64::max);
    checks.push(check(
        "the jet digs a cavity: deepest mean depth",
        "> one water spacing (15 mm)",
        mm(deepest),
        "> 15 mm",
        deepest > SPACING,
    ));
}

/// The particle accounting, and where the gas and the water leave.
fn mass_checks(checks: &mut Vec<Check>, blows: &[Blow]) {
    let accounting = blows.iter().all(|b| b.accounting);
    checks.push(check(
        "initial + seeded - deleted = present, every phase, every step",
        "exact",
        if accounting { "exact" } else { "violated" }.into(),
        "exact",
        accounting,
    ));
    let through_top = blows.iter().all(|b| b.gas_deleted > 0);
    let leaked: u64 = blows.iter().map(|b| b.water_leaked).sum();
    checks.push(check(
        "gas leaves through the open top; water through the walls",
        "gas deleted > 0; 0 water",
        format!(
            "gas deleted {}; water leaked {leaked}",
            blows
                .iter()
                .map(|b| b.gas_deleted.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        "exact",
        through_top && leaked == 0,
    ));
}

/// A line per blow, and what the quick set leaves out.
fn notes(notes: &mut Vec<String>, blows: &[Blow], set: Set) {
    for b in blows {
        notes.push(format!(
            "lance {:.2} m, {} m/s: M = {:.3} N, J = {:.4}, {} water particles, {} steps, gas seeded {} and deleted {}; depth RMS {} about the mean.",
            b.height,
            b.speed,
            b.momentum_flow,
            b.momentum_number,
            b.water_particles,
            b.steps,
            b.gas_seeded,
            b.gas_deleted,
            mm(b.depth_rms)
        ));
    }
    if set == Set::Quick {
        notes.push(format!(
            "The quick set blows {QUICK_BLOW} s and averages over {} s, where the experiments average over a second or more; `sphdem validate` (full) blows {FULL_BLOW} s.",
            0.5 * QUICK_BLOW
        ));
    }
}

/// Mean depth against the Banks-Chandrasekhara depth at K = 7 (the band's
/// middle), with the band's edges and the 25 % allowance as lines of the
/// same abscissa, and the depth series, shifted to stay apart, underneath.
fn figure(blows: &[Blow]) -> Figure {
    let mut fig = Figure::new(
        "Jet cavity: depth against Banks-Chandrasekhara",
        "lance height above the still bath (m)",
        "cavity depth (mm)",
    );
    fig.legend = Legend::UpperRight;
    let curve = |u: f64, k: f64| -> Vec<(f64, f64)> {
        let m = blows.iter().find(|b| b.speed == u).map(|b| b.momentum_flow);
        let Some(m) = m else { return vec![] };
        (0..=40)
            .map(|i| {
                let h = 0.1 + 0.16 * i as f64 / 40.0;
                let j = sources::momentum_number(m, RHO_WATER, 9.81, h);
                (h, 1e3 * sources::banks_chandrasekhara_depth(j, k, h))
            })
            .collect()
    };
    let scaled = |pts: Vec<(f64, f64)>, s: f64| pts.into_iter().map(|(x, y)| (x, s * y)).collect();
    for (c, u) in [(1, 15.0), (2, 25.0)] {
        fig.series.push(Series::new(
            format!("B-C, {u} m/s, K = {}", K_BAND.1),
            Style::Line,
            c,
            curve(u, K_BAND.1),
        ));
        fig.series.push(Series::new(
            format!("B-C, {u} m/s, K = {}", K_BAND.0),
            Style::Line,
            c,
            curve(u, K_BAND.0),
        ));
        fig.series.push(Series::new(
            format!("K = {} less 25 %", K_BAND.0),
            Style::Dashed,
            c,
            scaled(curve(u, K_BAND.0), 1.0 - tol::CAVITY_BAND),
        ));
        fig.series.push(Series::new(
            format!("sphdem, {u} m/s (mean over the second half)"),
            Style::Squares,
            c,
            blows
                .iter()
                .filter(|b| b.speed == u)
                .map(|b| (b.height, 1e3 * b.mean_depth))
                .collect(),
        ));
    }
    fig.x_range = Some((0.1, 0.26));
    fig
}

/// The depth over time of every blow, with its mean over the window.
pub fn series_figure(blows: &[Blow]) -> Figure {
    let mut fig = Figure::new("Jet cavity: depth over time", "t (s)", "cavity depth (mm)");
    fig.legend = Legend::UpperLeft;
    for (k, b) in blows.iter().enumerate() {
        fig.series.push(Series::new(
            format!("{:.2} m, {} m/s", b.height, b.speed),
            Style::Line,
            k + 1,
            b.series.iter().map(|&(t, d)| (t, 1e3 * d)).collect(),
        ));
        fig.series.push(Series::new(
            format!("mean {}", mm(b.mean_depth)),
            Style::Dashed,
            k + 1,
            vec![
                (b.window.0, 1e3 * b.mean_depth),
                (b.window.1, 1e3 * b.mean_depth),
            ],
        ));
    }
    fig
}

/// The tank's sloshing modes that a central jet excites (m and n even),
/// lowest first, up to `F_SEARCH_MAX`.
fn tank_modes() -> Vec<sloshing::Mode> {
    let side = 2.0 * TANK_HALF_WIDTH;
    sloshing::rectangular(side, side, BATH_DEPTH, 9.81, F_SEARCH_MAX)
}

/// Information rows: the tank's sloshing frequencies, and the mode nearest
/// each blow's dominant frequency, so that sloshing and cavity oscillation
/// can be told apart.
fn sloshing_rows(checks: &mut Vec<Check>, blows: &[Blow]) {
    let modes = tank_modes();
    let list: Vec<String> = modes
        .iter()
        .take(4)
        .map(|((m, n), f)| format!("({m}, {n}) {f:.2} Hz"))
        .collect();
    checks.push(Check {
        metric: "tank sloshing modes a central jet excites (m, n even)".into(),
        reference: "omega^2 = g k tanh(k H), k = pi sqrt(m^2 + n^2) / L (linear theory)".into(),
        result: list.join(", "),
        tolerance: "none: for telling sloshing from cavity oscillation".into(),
        status: Status::Info,
    });
    for b in blows {
        let Some(f) = b.frequency else { continue };
        let Some(((m, n), fm)) = modes
            .iter()
            .min_by(|a, b| (a.1 - f).abs().total_cmp(&(b.1 - f).abs()))
        else {
            continue;
        };
        checks.push(Check {
            metric: format!(
                "dominant frequency against the nearest sloshing mode, lance {:.2} m, {} m/s",
                b.height, b.speed
            ),
            reference: format!("({m}, {n}) at {fm:.2} Hz"),
            result: format!("{f:.2} Hz ({:+.0} %)", 100.0 * (f / fm - 1.0)),
            tolerance: "none: reported, not judged".into(),
            status: Status::Info,
        });
    }
}

/// The amplitude spectrum of each blow's depth over its window, with the
/// tank's sloshing frequencies as vertical lines.
fn spectrum_figure(blows: &[Blow]) -> Figure {
    let marks: Vec<(String, f64)> = tank_modes()
        .into_iter()
        .take(4)
        .map(|((m, n), f)| (format!("sloshing ({m}, {n}) {f:.2} Hz"), f))
        .collect();
    let spectra = blows
        .iter()
        .map(|b| {
            (
                format!("{:.2} m, {} m/s", b.height, b.speed),
                b.spectrum.iter().map(|&(f, a)| (f, 1e3 * a)).collect(),
            )
        })
        .collect();
    Figure::spectra(
        "Jet cavity: spectrum of the depth over the averaging window",
        "amplitude (mm)",
        spectra,
        &marks,
    )
}
