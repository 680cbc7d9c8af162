//! Case 7: the jet cavity against Banks & Chandrasekhara (1963).
//!
//! A water bath in a small open tank under one vertical gas jet, blown from
//! three lance heights at one speed and from the middle height at a second,
//! higher speed. Per blow: the time-averaged cavity depth over the second
//! half of the blow against the Banks-Chandrasekhara band (K = 6.4 to 7.8)
//! for the jet's momentum number, the cavity's dominant oscillation
//! frequency, and the mass accounting of the seeded and deleted gas. The
//! trends (deeper with momentum, shallower with height) are checks of the
//! case too. References: shared/reference/validation.md, section 6.

use super::cases::CaseError;
use super::report::{CaseReport, Check, Status, check};
use super::{Set, tol};
use crate::case;
use crate::measures;
use crate::plot::{Figure, Legend, Series, Style};
use crate::simulation::Simulation;
use crate::sources;
use std::f64::consts::PI;

/// Still bath depth, tank half-width and water spacing of the tank.
pub const BATH_DEPTH: f64 = 0.12;
pub const TANK_HALF_WIDTH: f64 = 0.18;
pub const SPACING: f64 = 0.015;
/// Water density of the tank, for the momentum number.
pub const RHO_WATER: f64 = 998.0;
/// Banks & Chandrasekhara's jet constant: K = 6.4 gives the shallowest
/// cavity of the band, K = 7.8 the deepest.
pub const K_BAND: (f64, f64) = (6.4, 7.8);

/// The sweep: (lance height above the still bath in m, jet speed in m/s).
/// Three heights at 15 m/s and the middle height at 25 m/s (2.8 times the
/// momentum flow: at 1.8 times the step in depth lay within the scatter
/// that a change of summation order alone produces).
pub const SWEEP: [(f64, f64); 4] = [(0.12, 15.0), (0.18, 15.0), (0.24, 15.0), (0.18, 25.0)];

/// Metric prefixes of the checks that miss their target today (the
/// integration test asserts every other check): the depths are a third to
/// a half of the Banks-Chandrasekhara band (docs/validation.md).
pub const KNOWN_MISSES: &[&str] = &[BAND_METRIC];
pub const BAND_METRIC: &str = "mean cavity depth / Banks-Chandrasekhara band";
pub const FREQUENCY_METRIC: &str = "cavity oscillation frequency";

/// Blow durations (s): the depth is averaged over the second half.
pub const QUICK_BLOW: f64 = 0.5;
pub const FULL_BLOW: f64 = 2.0;

/// Shortest averaging window (s) over which the strict fall of the depth
/// from 0.12 to 0.18 m is asserted: over 0.25-0.3 s the seed of the spread
/// changes its sign.
pub const MONOTONE_WINDOW: f64 = 0.9;

/// Highest frequency searched for the cavity's oscillation (Hz): above the
/// published 3-16 Hz, below the step-to-step jitter of a depth measured on
/// particles.
pub const F_SEARCH_MAX: f64 = 40.0;

/// A water bath `BATH_DEPTH` deep in a square open tank 2 x
/// `TANK_HALF_WIDTH` wide, one vertical nozzle `height` above the still
/// bath blowing gas at `speed` until `end`. The nozzle is one particle wide
/// and the gas ten times denser than air, so a 15 m/s jet carries the
/// momentum flow of the Banks-Chandrasekhara experiments; its transverse
/// spread (0.124 of the speed, per axis) gives it the spreading of a free
/// jet with centre-line constant K = 7 (0.87 u / K), which a jet blown into
/// void cannot develop by entrainment.
pub fn jet_case(height: f64, speed: f64, end: f64) -> String {
    let spread = 0.124 * speed;
    let w = TANK_HALF_WIDTH;
    format!(
        r#"
[simulation]
end_time = {end}
output_interval = 0.1
cfl = 0.25
artificial_viscosity = 0.05
[kernel]
h = 0.0375
[domain]
min = [-{w}, -{w}, 0.0]
max = [{w}, {w}, 0.45]
[[phase]]
name = "water"
kind = "liquid"
rest_density = {RHO_WATER}
spacing = {SPACING}
sound_speed = 15.0
viscosity = 1.0e-3
[[phase]]
name = "gas"
kind = "gas"
rest_density = 10.0
spacing = {SPACING}
eos = "ideal-gas"
stiffness = 400.0
viscosity = 1.8e-5
[dem]
stiffness = 5.0e4
damping = 2.0
friction = 0.5
[[fill]]
phase = "water"
height = {BATH_DEPTH}
[boundary]
shape = "box"
min = [-{w}, -{w}, 0.0]
max = [{w}, {w}, 0.45]
open_top = true
[[lance]]
phase = "gas"
height = {height}
nozzles = 1
nozzle_circle_radius = 0.0
nozzle_diameter = {SPACING}
speed = {speed}
speed_spread = {spread}
"#
    )
}

/// One blow of the sweep.
#[derive(Clone, Debug)]
pub struct Blow {
    /// Lance height above the still bath (m) and jet exit speed (m/s).
    pub height: f64,
    pub speed: f64,
    /// Momentum flow R m u of the lance (N) and J = M / (rho_l g h^3).
    pub momentum_flow: f64,
    pub momentum_number: f64,
    /// Banks-Chandrasekhara depth at K = 6.4 and at K = 7.8 (m).
    pub band: (f64, f64),
    /// Time-averaged cavity depth over the second half of the blow (m).
    pub mean_depth: f64,
    /// Standard error of that mean: the spread of the means of its four
    /// quarters, over sqrt(4 - 1) (m).
    pub depth_error: f64,
    /// Standard deviation of the depth about its mean over the window (m).
    pub depth_rms: f64,
    /// Dominant frequency of the depth over the window, mean removed (Hz);
    /// `None` when the depth does not vary.
    pub frequency: Option<f64>,
    /// (t, cavity depth) after every step, from the start of the blow.
    pub series: Vec<(f64, f64)>,
    /// Start of the averaging window and end of the blow (s).
    pub window: (f64, f64),
    /// initial + seeded - deleted = present for every phase after every step.
    pub accounting: bool,
    pub gas_seeded: u64,
    pub gas_deleted: u64,
    pub water_leaked: u64,
    pub water_particles: usize,
    pub steps: u64,
}

impl Blow {
    /// Depth over the band: 1 inside it, below 1 short of K = 6.4's depth,
    /// above 1 past K = 7.8's.
    pub fn band_ratio(&self) -> f64 {
        let (lo, hi) = self.band;
        if self.mean_depth < lo {
            self.mean_depth / lo
        } else if self.mean_depth > hi {
            self.mean_depth / hi
        } else {
            1.0
        }
    }

    /// Inside the band, allowing `tol::CAVITY_BAND` on either edge.
    pub fn in_band(&self) -> bool {
        let (lo, hi) = self.band;
        self.mean_depth >= (1.0 - tol::CAVITY_BAND) * lo
            && self.mean_depth <= (1.0 + tol::CAVITY_BAND) * hi
    }
}

fn parse(text: &str) -> case::Case {
    case::parse("jet-cavity.toml", text, &[])
        .unwrap_or_else(|e| panic!("validation case jet-cavity: {e}"))
}

/// Blows the tank of [`jet_case`] for `end` seconds.
pub fn blow(height: f64, speed: f64, end: f64) -> Result<Blow, CaseError> {
    blow_case(&jet_case(height, speed, end), end)
}

/// Blows any case with a lance over a liquid bath for `end` seconds, the
/// lance starting at 0: the cavity depth under the first lance after every
/// step, averaged over the second half. The first phase is the liquid, the
/// lance's the gas.
pub fn blow_case(text: &str, end: f64) -> Result<Blow, CaseError> {
    let mut sim = Simulation::new(parse(text));
    let a = sim.state.bath_phase.ok_or("no liquid bath")?;
    let level = sim.state.bath_level.ok_or("no still bath level")?;
    let (gas, emitter) = sim.state.emitters.first().ok_or("no lance")?;
    let gas = *gas;
    let m = emitter.momentum_flow();
    let height = emitter.tip_z() - level;
    let speed = emitter.exit_speed();
    let axis = sim.case.lances[0].axis;
    let (dx, h) = (sim.case.phases[a].spacing, sim.case.kernel.h);
    let rho = sim.setup.props[a].rest_density;
    let g = -sim.case.simulation.gravity[2];
    let mut series = vec![(0.0, 0.0)];
    let mut accounting = true;
    while sim.state.time < end - 1e-9 {
        sim.step().map_err(|e| e.to_string())?;
        series.push((
            sim.state.time,
            measures::cavity(&sim.state.fluid[a], axis, level, dx, h).depth,
        ));
        for (k, f) in sim.state.fluid.iter().enumerate() {
            accounting &=
                sim.state.initial[k] + sim.state.seeded[k] - sim.state.deleted[k] == f.len() as u64;
        }
    }
    let window = (0.5 * end, sim.state.time);
    let stats = window_stats(&series, window);
    let j = sources::momentum_number(m, rho, g, height);
    Ok(Blow {
        height,
        speed,
        momentum_flow: m,
        momentum_number: j,
        band: (
            sources::banks_chandrasekhara_depth(j, K_BAND.0, height),
            sources::banks_chandrasekhara_depth(j, K_BAND.1, height),
        ),
        mean_depth: stats.mean,
        depth_error: stats.error,
        depth_rms: stats.rms,
        frequency: dominant_frequency(&windowed(&series, window), F_SEARCH_MAX),
        series,
        window,
        accounting,
        gas_seeded: sim.state.seeded[gas],
        gas_deleted: sim.state.deleted[gas],
        water_leaked: sim.state.leaked[a],
        water_particles: sim.state.fluid[a].len(),
        steps: sim.state.step,
    })
}

/// The samples with window.0 < t <= window.1.
fn windowed(series: &[(f64, f64)], window: (f64, f64)) -> Vec<(f64, f64)> {
    series
        .iter()
        .filter(|p| p.0 > window.0 && p.0 <= window.1 + 1e-12)
        .copied()
        .collect()
}

/// Time average of a sampled series: each sample holds for the step that
/// ended at it (sphdem's steps vary with the CFL limit).
fn time_mean(samples: &[(f64, f64)], t_before: f64) -> f64 {
    let (mut sum, mut span, mut t0) = (0.0, 0.0, t_before);
    for &(t, v) in samples {
        sum += v * (t - t0);
        span += t - t0;
        t0 = t;
    }
    if span > 0.0 { sum / span } else { 0.0 }
}

struct WindowStats {
    mean: f64,
    error: f64,
    rms: f64,
}

/// Time-averaged mean over `window`, its standard error from the means of
/// the window's four quarters (correlated samples within a quarter count
/// once), and the RMS about the mean.
fn window_stats(series: &[(f64, f64)], window: (f64, f64)) -> WindowStats {
    let all = windowed(series, window);
    let mean = time_mean(&all, window.0);
    let quarter = (window.1 - window.0) / 4.0;
    let q: Vec<f64> = (0..4)
        .map(|k| {
            let w = (
                window.0 + k as f64 * quarter,
                window.0 + (k + 1) as f64 * quarter,
            );
            time_mean(&windowed(series, w), w.0)
        })
        .collect();
    let qm = q.iter().sum::<f64>() / 4.0;
    let var = q.iter().map(|x| (x - qm).powi(2)).sum::<f64>() / 3.0;
    let rms =
        (all.iter().map(|p| (p.1 - mean).powi(2)).sum::<f64>() / all.len().max(1) as f64).sqrt();
    WindowStats {
        mean,
        error: (var / 4.0).sqrt(),
        rms,
    }
}

/// Power of the mean-removed series at frequency `f` (Hz): the squared
/// magnitude of sum (v_i - mean) e^(-2 pi i f t_i) dt_i, which the uneven
/// steps of the run allow (a uniform DFT would need resampling).
fn power(samples: &[(f64, f64)], mean: f64, f: f64) -> f64 {
    let (mut re, mut im) = (0.0, 0.0);
    let mut t0 = samples.first().map_or(0.0, |p| p.0);
    for (k, &(t, v)) in samples.iter().enumerate() {
        let dt = if k == 0 {
            samples.get(1).map_or(0.0, |p| p.0 - t)
        } else {
            t - t0
        };
        t0 = t;
        let (s, c) = (2.0 * PI * f * t).sin_cos();
        re += (v - mean) * c * dt;
        im -= (v - mean) * s * dt;
    }
    re * re + im * im
}

/// The dominant frequency of a sampled series with its mean removed: the
/// peak of its periodogram on a grid from 1/(8 T) to `f_max` in steps of
/// 1/(8 T) (zero-padded eight times, T the series' duration), refined by a
/// parabola through the peak and its neighbours. A slow drift shows up as a
/// peak below 1/T, so a series too short for its oscillation reports a low
/// frequency rather than the lowest whole period. `None` for a constant or
/// too short series.
pub fn dominant_frequency(samples: &[(f64, f64)], f_max: f64) -> Option<f64> {
    if samples.len() < 4 {
        return None;
    }
    let span = samples[samples.len() - 1].0 - samples[0].0;
    if span <= 0.0 {
        return None;
    }
    let (lo, hi) = samples
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    let range = hi - lo;
    if range.is_nan() || range <= 1e-12 * hi.abs().max(lo.abs()) {
        return None;
    }
    let mean = time_mean(&samples[1..], samples[0].0);
    let df = 1.0 / (8.0 * span);
    let n = (f_max / df).floor() as usize;
    let p: Vec<f64> = (1..=n)
        .map(|k| power(samples, mean, k as f64 * df))
        .collect();
    let (k, &best) = p.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1))?;
    if best <= 0.0 {
        return None;
    }
    let mut f = (k + 1) as f64 * df;
    if k > 0 && k + 1 < p.len() {
        let (a, b, c) = (p[k - 1], p[k], p[k + 1]);
        let d = a - 2.0 * b + c;
        if d < 0.0 {
            f += 0.5 * df * (a - c) / d;
        }
    }
    Some(f)
}

/// How long a blow of `set` lasts (s).
fn blow_time(set: Set) -> f64 {
    match set {
        Set::Quick => QUICK_BLOW,
        Set::Full => FULL_BLOW,
    }
}

/// The sweep of `set`: [`SWEEP`], each blown for `QUICK_BLOW` or `FULL_BLOW`.
pub fn sweep(set: Set) -> Vec<Result<Blow, CaseError>> {
    let end = blow_time(set);
    SWEEP.iter().map(|&(h, u)| blow(h, u, end)).collect()
}

/// The cases of the sweep of `set`, named.
pub fn cases(set: Set) -> Vec<(String, case::Case)> {
    let end = blow_time(set);
    SWEEP
        .iter()
        .map(|&(h, u)| {
            (
                format!("jet-cavity-{h}m-{u}ms"),
                parse(&jet_case(h, u, end)),
            )
        })
        .collect()
}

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
            "Water {depth:.2} m deep in a {width:.2} m square open tank ({dx:.0} mm particles, h = 2.5 spacings, c0 = 15 m/s), one vertical nozzle one particle wide, a gas of density 10 kg/m^3 (k = 400, so that 15 m/s carries the momentum flow of the water-model experiments) with a transverse spread of 0.124 u per axis (the spreading of a free jet of K = 7), DEM contact water-gas (K = 5e4, eta = 2). Lance heights 0.12, 0.18 and 0.24 m at 15 m/s, and 0.18 m at 25 m/s (2.8 times the momentum flow). Each blow lasts {end} s; the cavity depth (still level minus the top of the liquid column within 1.5 spacings of the axis) is taken after every step and time-averaged over {half} to {end} s. Banks-Chandrasekhara: J = M / (rho_l g h^3) = pi / (2 K^2) (n/h) (1 + n/h)^2, K = 6.4 to 7.8; target: the mean depth inside the band, allowing 25 % on either edge, at every lance height. Oscillation: the peak of the periodogram of the depth over the averaging window, mean removed, searched up to {fmax} Hz, against the 3-16 Hz of published water models. Run time on the 2-core development machine (shared): quick set (0.5 s blows) 207 s of CPU time, full set (2 s blows) not yet measured.",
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

fn report(mut r: CaseReport, blows: &[Blow], set: Set) -> CaseReport {
    for b in blows {
        let what = format!("lance {:.2} m, {} m/s", b.height, b.speed);
        r.checks.push(check(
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
            r.checks.push(check(
                &format!("{FREQUENCY_METRIC}, {what}"),
                "3-16 Hz (published water models)",
                result,
                "3-16 Hz",
                b.frequency.is_some_and(|f| (lo..=hi).contains(&f)),
            ));
        } else {
            r.checks.push(Check {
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
    r.checks.push(check(
        "the highest lance (0.24 m) digs the shallowest cavity (0.12, 0.18, 0.24 m at 15 m/s)",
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
    let metric = "depth falls strictly with lance height (0.12 > 0.18 > 0.24 m at 15 m/s)";
    let span = blows.first().map_or(0.0, |b| b.window.1 - b.window.0);
    if span >= MONOTONE_WINDOW {
        r.checks.push(check(
            metric,
            "monotone (Banks-Chandrasekhara)",
            listed,
            "strictly falling",
            falls,
        ));
    } else {
        r.checks.push(Check {
            metric: metric.into(),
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
    r.checks.push(check(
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
    r.checks.push(check(
        "the jet digs a cavity: deepest mean depth",
        "> one water spacing (15 mm)",
        mm(deepest),
        "> 15 mm",
        deepest > SPACING,
    ));
    let accounting = blows.iter().all(|b| b.accounting);
    r.checks.push(check(
        "initial + seeded - deleted = present, every phase, every step",
        "exact",
        if accounting { "exact" } else { "violated" }.into(),
        "exact",
        accounting,
    ));
    let through_top = blows.iter().all(|b| b.gas_deleted > 0);
    let leaked: u64 = blows.iter().map(|b| b.water_leaked).sum();
    r.checks.push(check(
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
    for b in blows {
        r.notes.push(format!(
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
        r.notes.push(format!(
            "The quick set blows {QUICK_BLOW} s and averages over {} s, where the experiments average over a second or more; `sphdem validate` (full) blows {FULL_BLOW} s.",
            0.5 * QUICK_BLOW
        ));
    }
    let mut fig = figure(blows);
    fig.below = Some(Box::new(series_figure(blows)));
    r.figure = Some(fig);
    r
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

#[cfg(test)]
mod tests {
    use super::*;

    fn sampled(f: impl Fn(f64) -> f64, dt: f64, t_end: f64) -> Vec<(f64, f64)> {
        let n = (t_end / dt).round() as usize;
        (0..=n)
            .map(|k| {
                // Uneven steps, as a CFL-limited run takes.
                let t = k as f64 * dt * (1.0 + 0.2 * (k as f64 * 0.37).sin() / n as f64);
                (t, f(t))
            })
            .collect()
    }

    #[test]
    fn dominant_frequency_finds_a_sine_under_noise_and_a_mean() {
        for f0 in [3.0, 7.3, 12.0, 16.0] {
            let s = sampled(
                |t| 0.02 + 0.005 * (2.0 * PI * f0 * t).sin() + 0.002 * (2.0 * PI * 97.0 * t).sin(),
                6e-4,
                1.0,
            );
            let f = dominant_frequency(&s, F_SEARCH_MAX).unwrap();
            assert!((f - f0).abs() < 0.1, "{f0} Hz found as {f}");
        }
    }

    #[test]
    fn a_drift_reports_a_low_frequency_not_the_first_whole_period() {
        let s = sampled(|t| 0.01 + 0.02 * t, 6e-4, 0.3);
        let f = dominant_frequency(&s, F_SEARCH_MAX).unwrap();
        assert!(f < 1.0 / 0.3, "a drift over 0.3 s found as {f} Hz");
    }

    #[test]
    fn a_constant_series_has_no_frequency() {
        let s = sampled(|_| 0.015, 6e-4, 0.3);
        assert_eq!(dominant_frequency(&s, F_SEARCH_MAX), None);
    }

    #[test]
    fn window_mean_weights_uneven_steps_by_their_length() {
        // 0.1 s at 1 in steps of 0.05, then 0.1 s at 3 in one step.
        let s = vec![(0.0, 0.0), (0.05, 1.0), (0.1, 1.0), (0.2, 3.0)];
        let w = window_stats(&s, (0.0, 0.2));
        assert!((w.mean - 2.0).abs() < 1e-12, "{}", w.mean);
    }

    fn synthetic(height: f64, speed: f64, depth: f64, window: (f64, f64)) -> Blow {
        Blow {
            height,
            speed,
            momentum_flow: 0.5,
            momentum_number: 0.009,
            band: (0.030, 0.040),
            mean_depth: depth,
            depth_error: 0.0,
            depth_rms: 0.001,
            frequency: Some(5.0),
            series: vec![(0.0, 0.0), (window.1, depth)],
            window,
            accounting: true,
            gas_seeded: 10,
            gas_deleted: 5,
            water_leaked: 0,
            water_particles: 100,
            steps: 10,
        }
    }

    #[test]
    fn band_ratio_is_one_inside_and_the_edge_ratio_outside() {
        let mut b = synthetic(0.18, 15.0, 0.035, (0.3, 0.6));
        assert_eq!(b.band_ratio(), 1.0);
        assert!(b.in_band());
        b.mean_depth = 0.015;
        assert!((b.band_ratio() - 0.5).abs() < 1e-12);
        assert!(!b.in_band());
        b.mean_depth = 0.0226;
        assert!(b.in_band(), "25 % below K = 6.4's depth is allowed");
        b.mean_depth = 0.0224;
        assert!(!b.in_band());
        b.mean_depth = 0.0499;
        assert!(b.in_band());
        b.mean_depth = 0.0501;
        assert!(!b.in_band());
        assert!((b.band_ratio() - 0.0501 / 0.040).abs() < 1e-12);
    }

    fn statuses(depths: [f64; 4], window: (f64, f64)) -> Vec<(String, Status)> {
        let blows: Vec<Blow> = SWEEP
            .iter()
            .zip(depths)
            .map(|(&(h, u), d)| synthetic(h, u, d, window))
            .collect();
        let r = report(CaseReport::new("jet-cavity", "t", "s"), &blows, Set::Quick);
        r.checks.into_iter().map(|c| (c.metric, c.status)).collect()
    }

    fn status(rows: &[(String, Status)], prefix: &str) -> Status {
        rows.iter()
            .find(|r| r.0.starts_with(prefix))
            .unwrap_or_else(|| panic!("no row {prefix}"))
            .1
    }

    #[test]
    fn the_trend_checks_fail_on_depths_that_break_the_trends() {
        let (short, long) = ((0.25, 0.5), (1.0, 2.0));
        let good = statuses([0.020, 0.017, 0.010, 0.035], short);
        assert_eq!(status(&good, "the highest lance"), Status::Pass);
        assert_eq!(status(&good, "depth grows with jet momentum"), Status::Pass);
        assert_eq!(status(&good, "the jet digs a cavity"), Status::Pass);
        assert_eq!(status(&good, "depth falls strictly"), Status::Info);
        assert_eq!(status(&good, FREQUENCY_METRIC), Status::Info);
        assert_eq!(status(&good, BAND_METRIC), Status::Fail);
        let flat = statuses([0.012, 0.017, 0.013, 0.016], short);
        assert_eq!(status(&flat, "the highest lance"), Status::Fail);
        assert_eq!(status(&flat, "depth grows with jet momentum"), Status::Fail);
        let shallow = statuses([0.005, 0.004, 0.003, 0.012], short);
        assert_eq!(status(&shallow, "the jet digs a cavity"), Status::Fail);
        // Over a long window the strict fall and the frequency are checks.
        let swapped = statuses([0.016, 0.017, 0.010, 0.035], long);
        assert_eq!(status(&swapped, "depth falls strictly"), Status::Fail);
        assert_eq!(status(&swapped, "the highest lance"), Status::Pass);
        assert_eq!(status(&swapped, FREQUENCY_METRIC), Status::Pass);
        let inside = statuses([0.035, 0.035, 0.035, 0.035], long);
        assert_eq!(status(&inside, BAND_METRIC), Status::Pass);
    }

    #[test]
    fn the_case_blows_at_the_height_and_speed_asked() {
        let case = parse(&jet_case(0.18, 25.0, 0.6));
        let l = &case.lances[0];
        assert_eq!((l.height, l.speed), (Some(0.18), Some(25.0)));
        assert_eq!(case.simulation.end_time, 0.6);
    }
}
