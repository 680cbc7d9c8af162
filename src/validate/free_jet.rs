//! Case 8: the free round jet, before it meets a bath.
//!
//! The jet-cavity case's nozzle and gas blow straight down into an empty
//! open domain, the gas deleted where it leaves it. Time-averaged over the
//! blow, at stations along the axis: the momentum flow through the plane
//! against the emitted one, the half-width of the mean-velocity profile
//! against 0.094 x, and the centre-line velocity against the self-similar
//! round jet u_c / u0 = B d0 / x, B = 5.8-6.1 (Hussein, Capp & George
//! 1994; Panchapakesan & Lumley 1993). shared/reference/validation.md,
//! section 6a.

use super::cases::{NamedCases, RunFailure};
use super::cavity::{GAS_PHASE, SPACING, one_particle_lance};
use super::report::{CaseReport, check};
use super::{Set, tol};
use crate::case;
use crate::math::{dot, scale, sub};
use crate::plot::{Figure, Legend, Series, Style};
use crate::simulation::Simulation;
use std::f64::consts::{LN_2, PI};

/// Distances from the nozzle exit (m): the jet-cavity case's lance
/// heights, and one farther, where the jet is wider than two spacings.
pub const STATIONS: [f64; 4] = [0.12, 0.18, 0.24, 0.36];
/// Centre-line decay constant B of the free round jet's references.
pub const DECAY_BAND: (f64, f64) = (5.8, 6.1);
/// Velocity half-width growth d r_half / dx of the references.
pub const SPREADING_RATE: f64 = 0.094;
/// Jet speed (m/s) and gas density (kg/m^3): the jet-cavity case's
/// (`GAS_PHASE`).
pub const SPEED: f64 = 15.0;
pub const GAS_DENSITY: f64 = 10.0;
/// Height of the nozzle exit above the domain's floor (m).
const TIP: f64 = 0.5;
/// Time for the jet's front to pass the last station, excluded from the
/// averages (s): 0.36 m at 15 m/s is 0.024 s.
const SETTLE: f64 = 0.1;
/// The centre-line flux is averaged within this fraction of the
/// reference half-width.
const CORE: f64 = 0.3;

fn blow_time(set: Set) -> f64 {
    match set {
        Set::Quick => 4.0,
        Set::Full => 16.0,
    }
}

/// The jet-cavity case's gas and nozzle (one particle wide, 15 m/s, the
/// lance's default free-jet spread) `TIP` above the floor of an empty
/// domain, blowing for `end` seconds.
pub fn free_jet_case(end: f64) -> String {
    let w = 0.18;
    format!(
        r#"
[simulation]
end_time = {end}
output_interval = 1.0
cfl = 0.25
artificial_viscosity = 0.05
[kernel]
h = 0.0375
[domain]
min = [-{w}, -{w}, 0.0]
max = [{w}, {w}, {top}]
{GAS_PHASE}
[boundary]
shape = "none"
{lance}"#,
        top = TIP + 0.05,
        lance = one_particle_lance(&format!("tip_z = {TIP}"), SPEED),
    )
}

fn parse(text: &str) -> case::Case {
    case::parse("free-jet.toml", text, &[])
        .unwrap_or_else(|e| panic!("validation case free-jet: {e}"))
}

/// The time-averaged jet across one plane.
#[derive(Clone, Debug)]
pub struct Station {
    /// Distance from the nozzle exit along its axis (m).
    pub distance: f64,
    /// Momentum flow through the plane over the emitted one.
    pub momentum_ratio: f64,
    /// Velocity half-width over the distance, from the second moment of the
    /// momentum flux (a Gaussian's r_half = 2 sqrt(ln 2) sigma).
    pub spreading: f64,
    /// Centre-line velocity over the exit speed, sqrt(rho u^2 / rho0) / u0
    /// from the flux within `CORE` reference half-widths of the axis,
    /// corrected to r = 0 for the profile's Gaussian curvature.
    pub centre: f64,
    /// B = (u_c / u0) x / d0.
    pub decay: f64,
}

pub struct FreeJet {
    pub stations: Vec<Station>,
    /// Momentum diameter d0 = sqrt(4 M / (pi rho0 u0^2)) of the nozzle (m).
    pub diameter: f64,
    pub momentum_flow: f64,
    pub seeded: u64,
    pub steps: u64,
    /// initial + seeded - deleted = present after every step.
    pub accounting: bool,
    pub window: (f64, f64),
}

/// Sums, over the blow, of dt m* u^2 / slab (m* the particle's inertia) in a slab one spacing thick
/// about each station: the flux, its second moment in r, its core.
#[derive(Clone, Copy, Default)]
struct Sums {
    flux: f64,
    r2: f64,
    core: f64,
}

/// Blows the jet of [`free_jet_case`] for `end` seconds.
pub fn free_jet(end: f64) -> Result<FreeJet, RunFailure> {
    free_jet_run(&free_jet_case(end), end)
}

/// Blows any case with a lance whose nozzle exit is `TIP` above the
/// domain's floor, the gas its first phase, for `end` seconds.
pub fn free_jet_run(text: &str, end: f64) -> Result<FreeJet, RunFailure> {
    let mut sim = Simulation::new(parse(text));
    let (gas, emitter) = sim.state.emitters.first().ok_or("no lance")?;
    let gas = *gas;
    let m_flow = emitter.momentum_flow();
    let u0 = emitter.exit_speed();
    let mass = m_flow / (emitter.particle_rate() * u0);
    let nozzle = emitter.nozzles()[0].clone();
    let diameter = (4.0 * m_flow / (PI * GAS_DENSITY * u0 * u0)).sqrt();
    let slab = SPACING;
    let mut sums = [Sums::default(); STATIONS.len()];
    let mut accounting = true;
    while sim.state.time < end - 1e-9 {
        let t0 = sim.state.time;
        sim.step().map_err(|e| e.to_string())?;
        let dt = sim.state.time - t0;
        for (k, f) in sim.state.fluid.iter().enumerate() {
            accounting &=
                sim.state.initial[k] + sim.state.seeded[k] - sim.state.deleted[k] == f.len() as u64;
        }
        if sim.state.time <= SETTLE {
            continue;
        }
        let f = &sim.state.fluid[gas];
        for i in 0..f.len() {
            let d = sub(f.pos.get(i), nozzle.exit);
            let along = dot(d, nozzle.axis);
            let across = sub(d, scale(nozzle.axis, along));
            let r2 = dot(across, across);
            let u = dot(f.vel.get(i), nozzle.axis);
            for (s, &x) in sums.iter_mut().zip(&STATIONS) {
                if (along - x).abs() < 0.5 * slab {
                    let w = dt * mass * f.inertia[i] * u * u / slab;
                    s.flux += w;
                    s.r2 += w * r2;
                    if r2 < (CORE * SPREADING_RATE * x).powi(2) {
                        s.core += w;
                    }
                }
            }
        }
    }
    let window = (SETTLE, sim.state.time);
    let span = window.1 - window.0;
    let stations = STATIONS
        .iter()
        .zip(&sums)
        .map(|(&x, s)| {
            let sigma2 = s.r2 / (2.0 * s.flux);
            let rc2 = (CORE * SPREADING_RATE * x).powi(2);
            // A Gaussian's mean over r < rc is (1 - e^-a) / a of its peak.
            let a = rc2 / (2.0 * sigma2);
            let core = s.core / (span * PI * rc2) * a / (1.0 - (-a).exp());
            let centre = (core / GAS_DENSITY).sqrt() / u0;
            Station {
                distance: x,
                momentum_ratio: s.flux / span / m_flow,
                spreading: 2.0 * LN_2.sqrt() * sigma2.sqrt() / x,
                centre,
                decay: centre * x / diameter,
            }
        })
        .collect();
    Ok(FreeJet {
        stations,
        diameter,
        momentum_flow: m_flow,
        seeded: sim.state.seeded[gas],
        steps: sim.state.step,
        accounting,
        window,
    })
}

pub fn cases(set: Set) -> Result<NamedCases, RunFailure> {
    Ok(vec![(
        "free-jet".into(),
        parse(&free_jet_case(blow_time(set))),
    )])
}

/// The report of case 8.
pub fn report(set: Set) -> CaseReport {
    let end = blow_time(set);
    let mut r = CaseReport::new(
        "free-jet",
        "Free round jet (Hussein, Capp & George 1994)",
        &format!(
            "The jet-cavity case's nozzle (one particle of {dx:.0} mm wide) and gas ({GAS_DENSITY} kg/m^3, k = 400) at {SPEED} m/s, blown straight down from {TIP} m into an empty open domain for {end} s, with the lance's default spread: each particle leaves at a Gaussian angle of standard deviation 0.094 / (2 sqrt(ln 2)) = 0.0565 rad per axis, the momentum-flux width of a free round jet of spreading rate 0.094 (Hussein et al. 1994). Time-averaged from {SETTLE} s, in slabs one spacing thick at {stations} m from the exit: the momentum flow sum(m u^2) / slab against the emitted R m u0; the velocity half-width 2 sqrt(ln 2) sigma, sigma^2 half the flux-weighted mean r^2, against 0.094 x; the centre-line velocity sqrt(rho u^2 / rho0), rho u^2 within 0.3 reference half-widths of the axis corrected to r = 0 for a Gaussian profile, against u_c / u0 = B d0 / x with B = 5.8-6.1 and d0 the momentum diameter sqrt(4 M / (pi rho0 u0^2)); the virtual origin is taken at the exit, as Banks & Chandrasekhara's h is.",
            dx = 1e3 * SPACING,
            stations = STATIONS.map(|x| x.to_string()).join(", "),
        ),
    );
    let jet = match free_jet(end) {
        Ok(j) => j,
        Err(e) => return r.unstable("free jet", &e),
    };
    let (b_lo, b_hi) = DECAY_BAND;
    for s in &jet.stations {
        let at = format!(
            "x = {:.2} m ({:.0} d0)",
            s.distance,
            s.distance / jet.diameter
        );
        r.checks.push(check(
            &format!("momentum flow / emitted, {at}"),
            "1 (conserved)",
            format!("{:.3}", s.momentum_ratio),
            "within 5 %",
            (s.momentum_ratio - 1.0).abs() < tol::FREE_JET_MOMENTUM,
        ));
        r.checks.push(check(
            &format!("velocity half-width / x, {at}"),
            &format!("{SPREADING_RATE} (Hussein et al.; 0.096 Panchapakesan & Lumley)"),
            format!("{:.4}", s.spreading),
            "within 15 %",
            (s.spreading / SPREADING_RATE - 1.0).abs() < tol::FREE_JET_PROFILE,
        ));
        r.checks.push(check(
            &format!("centre-line u_c / u0, {at}"),
            &format!(
                "{:.3}-{:.3} (B = {b_lo}-{b_hi})",
                b_lo * jet.diameter / s.distance,
                b_hi * jet.diameter / s.distance
            ),
            format!("{:.3} (B = {:.2})", s.centre, s.decay),
            "within 15 % of the band",
            s.decay > (1.0 - tol::FREE_JET_PROFILE) * b_lo
                && s.decay < (1.0 + tol::FREE_JET_PROFILE) * b_hi,
        ));
    }
    r.checks.push(check(
        "gas accounting: initial + seeded - deleted = present",
        "exact",
        format!(
            "{} ({} seeded, {} steps)",
            if jet.accounting { "holds" } else { "broken" },
            jet.seeded,
            jet.steps
        ),
        "exact",
        jet.accounting,
    ));
    r.notes.push(format!(
        "Momentum diameter d0 = {:.1} mm, momentum flow {:.3} N; averaged over {:.2}-{:.2} s. A jet blown into void cannot entrain ambient gas: it carries the free jet's momentum flux (what presses on a bath) with the nozzle's mass flow, not the entrained one.",
        1e3 * jet.diameter,
        jet.momentum_flow,
        jet.window.0,
        jet.window.1
    ));
    r.figure = Some(figure(&jet));
    r
}

/// u0 / u_c against x / d0 (a straight line of slope 1 / B through the
/// virtual origin), over the half-width against x.
fn figure(jet: &FreeJet) -> Figure {
    let mut fig = Figure::new(
        "Free round jet: centre-line decay",
        "distance from the exit x / d0",
        "u0 / u_c",
    );
    fig.legend = Legend::UpperLeft;
    let far = STATIONS[STATIONS.len() - 1] / jet.diameter * 1.1;
    for (b, color) in [(DECAY_BAND.0, 0), (DECAY_BAND.1, 0)] {
        fig.series.push(Series::new(
            format!("B = {b}"),
            Style::Dashed,
            color,
            vec![(0.0, 0.0), (far, far / b)],
        ));
    }
    fig.series.push(Series::new(
        "sphdem",
        Style::Squares,
        1,
        jet.stations
            .iter()
            .map(|s| (s.distance / jet.diameter, 1.0 / s.centre))
            .collect(),
    ));
    let mut width = Figure::new(
        "Velocity half-width",
        "distance from the exit x (m)",
        "r_half (mm)",
    );
    width.legend = Legend::UpperLeft;
    let x_far = STATIONS[STATIONS.len() - 1] * 1.1;
    width.series.push(Series::new(
        format!("{SPREADING_RATE} x"),
        Style::Dashed,
        0,
        vec![(0.0, 0.0), (x_far, 1e3 * SPREADING_RATE * x_far)],
    ));
    width.series.push(Series::new(
        "sphdem",
        Style::Squares,
        1,
        jet.stations
            .iter()
            .map(|s| (s.distance, 1e3 * s.spreading * s.distance))
            .collect(),
    ));
    fig.below = Some(Box::new(width));
    fig
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_case_parses_with_the_default_free_jet_lance() {
        let case = parse(&free_jet_case(1.0));
        assert_eq!(
            case.lances[0].spread(),
            case::Spread::FreeJet(case::FREE_JET_SPREADING_RATE)
        );
        assert_eq!(case.phases[0].spacing, SPACING);
        assert_eq!(case.phases[0].rest_density, GAS_DENSITY);
    }
}
