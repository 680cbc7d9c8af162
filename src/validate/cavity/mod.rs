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

mod report;

use super::cases::{NamedCases, RunFailure};
use super::{Set, free_jet, tol};
use crate::case;
use crate::measures;
use crate::signal::{dominant_frequency, spectrum, window_stats, windowed};
use crate::simulation::Simulation;
use crate::sources;
pub use report::{jet_cavity, series_figure};

/// Still bath depth, tank half-width and water spacing of the tank.
pub const BATH_DEPTH: f64 = 0.12;
pub const TANK_HALF_WIDTH: f64 = 0.18;
pub const SPACING: f64 = 0.015;
/// Water density of the tank, for the momentum number.
pub const RHO_WATER: f64 = 998.0;
pub use crate::sources::K_BAND;

/// The sweep: (lance height above the still bath in m, jet speed in m/s).
/// Three heights at 15 m/s and the middle height at 25 m/s (2.8 times the
/// momentum flow: at 1.8 times the step in depth lay within the scatter
/// that a change of summation order alone produces).
pub const SWEEP: [(f64, f64); 4] = [(0.12, 15.0), (0.18, 15.0), (0.24, 15.0), (0.18, 25.0)];

/// Metric prefixes of the case's checks (the report and its tests find
/// them by these).
pub const BAND_METRIC: &str = "mean cavity depth / Banks-Chandrasekhara band";
pub const HIGHEST_METRIC: &str = "the highest lance (0.24 m) digs the shallowest cavity";
pub const FALL_METRIC: &str = "depth falls strictly with lance height";
pub const FREQUENCY_METRIC: &str = "cavity oscillation frequency";

/// Blow durations (s): the depth is averaged over the second half.
pub const QUICK_BLOW: f64 = 0.5;
pub const FULL_BLOW: f64 = 2.0;

/// Shortest averaging window (s) over which the strict fall of the depth
/// from 0.12 to 0.18 m is asserted: over 0.25-0.3 s the seed of the spread
/// changes its sign.
pub const MONOTONE_WINDOW: f64 = 0.9;

/// Surface tension of water at 20 C (N/m), for the blowing number.
pub const SIGMA_WATER: f64 = 0.0728;
/// Splash is sampled every this many steps (the detached mass's flood fill).
const SPLASH_EVERY: u64 = 10;

/// The blowing number N_B = rho_g u_c^2 / (2 sqrt(sigma g rho_l)) of a jet
/// whose centre-line speed at the bath is `u_c` (Subagyo, Brooks, Coley &
/// Irons 2003): droplets are torn from the bath from about N_B = 1.
pub fn blowing_number(rho_gas: f64, u_c: f64, sigma: f64, g: f64, rho_liquid: f64) -> f64 {
    rho_gas * u_c * u_c / (2.0 * (sigma * g * rho_liquid).sqrt())
}

/// Highest frequency searched for the cavity's oscillation (Hz): above the
/// published 3-16 Hz, below the step-to-step jitter of a depth measured on
/// particles.
pub const F_SEARCH_MAX: f64 = 40.0;

/// A water bath `BATH_DEPTH` deep in a square open tank 2 x
/// `TANK_HALF_WIDTH` wide, one vertical nozzle `height` above the still
/// bath blowing gas at `speed` until `end`. The nozzle is one particle wide
/// and the gas ten times denser than air, so a 15 m/s jet carries the
/// momentum flow of the Banks-Chandrasekhara experiments; it spreads as the
/// lance's default free round jet (spreading rate 0.094, Hussein et al.
/// 1994; checked by the free-jet case), since a jet blown into void cannot
/// develop that spread by entrainment.
pub fn jet_case(height: f64, speed: f64, end: f64) -> String {
    tank_case(
        TANK_HALF_WIDTH,
        &one_particle_lance(&format!("height = {height}"), speed),
        end,
    )
}

/// The water bath of the jet cases in a square open tank 2 x `half_width`
/// wide, under the `[[lance]]` table `lance`, blowing until `end`.
pub fn tank_case(half_width: f64, lance: &str, end: f64) -> String {
    let w = half_width;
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
{GAS_PHASE}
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
{lance}"#
    )
}

/// The gas of the jet cases (the free jet's too): ten times denser than
/// air, so that 15 m/s from a one-particle nozzle carries the momentum flow
/// of the Banks-Chandrasekhara experiments.
pub const GAS_PHASE: &str = r#"[[phase]]
name = "gas"
kind = "gas"
rest_density = 10.0
spacing = 0.015
eos = "ideal-gas"
stiffness = 400.0
viscosity = 1.8e-5"#;

/// The jet cases' lance: one vertical nozzle one gas particle wide at
/// `speed`, placed by `place` (`height = ...` or `tip_z = ...`).
pub fn one_particle_lance(place: &str, speed: f64) -> String {
    format!(
        r#"[[lance]]
phase = "gas"
{place}
nozzles = 1
nozzle_circle_radius = 0.0
nozzle_diameter = {SPACING}
speed = {speed}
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
    /// Amplitude spectrum of the depth over the window (Hz, m), up to
    /// `F_SEARCH_MAX`.
    pub spectrum: Vec<(f64, f64)>,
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
    /// The blowing number at the still bath, u_c from the free round jet
    /// (B d0 / h times the exit speed, at most it; B the middle of the
    /// free-jet case's band, d0 the momentum diameter), sigma of water.
    pub blowing_number: f64,
    /// Over the averaging window: the mean mass of water above the still
    /// level detached from the bath (kg), and the mean upward water flux
    /// `measures::SPLASH_HEIGHT` spacings above the still level (kg/s).
    pub splash_mass: f64,
    pub ejection_rate: f64,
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
pub fn blow(height: f64, speed: f64, end: f64) -> Result<Blow, RunFailure> {
    blow_case(&jet_case(height, speed, end), end)
}

/// Blows any case with a lance over a liquid bath for `end` seconds, the
/// lance starting at 0: the cavity depth under the first lance after every
/// step, averaged over the second half. The first phase is the liquid, the
/// lance's the gas.
pub fn blow_case(text: &str, end: f64) -> Result<Blow, RunFailure> {
    let mut sim = Simulation::new(parse(text));
    let a = sim.state.bath_phase.ok_or("no liquid bath")?;
    let level = sim.state.bath_level.ok_or("no still bath level")?;
    let (gas, emitter) = sim.state.emitters.first().ok_or("no lance")?;
    let gas = *gas;
    let m = emitter.momentum_flow();
    let height = emitter.tip_z() - level;
    let speed = emitter.exit_speed();
    // Where the first nozzle's axis lands: the lance axis for a vertical one.
    let axis = emitter.nozzles()[0]
        .landing(level)
        .map_or(sim.case.lances[0].axis, |l| [l.point[0], l.point[1]]);
    let (dx, h) = (sim.case.phases[a].spacing, sim.case.kernel.h);
    let rho = sim.setup.props[a].rest_density;
    let g = -sim.case.simulation.gravity[2];
    let mass = sim.case.phases[a].mass();
    let mut series = vec![(0.0, 0.0)];
    let (mut splash, mut ejection) = (vec![], vec![]);
    let mut accounting = true;
    while sim.state.time < end - 1e-9 {
        sim.step().map_err(|e| e.to_string())?;
        let f = &sim.state.fluid[a];
        series.push((
            sim.state.time,
            measures::cavity(f, axis, level, dx, h).depth,
        ));
        if sim.state.time >= 0.5 * end && sim.state.step.is_multiple_of(SPLASH_EVERY) {
            splash.push(measures::detached_above(f, level, dx) as f64 * mass);
            ejection.push(measures::upward_flux(
                f,
                level + measures::SPLASH_HEIGHT * dx,
                dx,
                mass,
            ));
        }
        for (k, f) in sim.state.fluid.iter().enumerate() {
            accounting &=
                sim.state.initial[k] + sim.state.seeded[k] - sim.state.deleted[k] == f.len() as u64;
        }
    }
    let window = (0.5 * end, sim.state.time);
    let stats = window_stats(&series, window);
    let j = sources::momentum_number(m, rho, g, height);
    let rho_gas = sim.setup.props[gas].rest_density;
    let d0 = (4.0 * m / (std::f64::consts::PI * rho_gas * speed * speed)).sqrt();
    let (b_lo, b_hi) = free_jet::DECAY_BAND;
    let u_c = speed * (0.5 * (b_lo + b_hi) * d0 / height).min(1.0);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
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
        spectrum: spectrum(&windowed(&series, window), F_SEARCH_MAX),
        series,
        window,
        accounting,
        gas_seeded: sim.state.seeded[gas],
        gas_deleted: sim.state.deleted[gas],
        water_leaked: sim.state.leaked[a],
        water_particles: sim.state.fluid[a].len(),
        steps: sim.state.step,
        blowing_number: blowing_number(rho_gas, u_c, SIGMA_WATER, g, rho),
        splash_mass: mean(&splash),
        ejection_rate: mean(&ejection),
    })
}

/// How long a blow of `set` lasts (s).
fn blow_time(set: Set) -> f64 {
    match set {
        Set::Quick => QUICK_BLOW,
        Set::Full => FULL_BLOW,
    }
}

/// The sweep of `set`: [`SWEEP`], each blown for `QUICK_BLOW` or `FULL_BLOW`.
pub fn sweep(set: Set) -> Vec<Result<Blow, RunFailure>> {
    let end = blow_time(set);
    SWEEP.iter().map(|&(h, u)| blow(h, u, end)).collect()
}

/// The cases of the sweep of `set`, named.
pub fn cases(set: Set) -> NamedCases {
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

#[cfg(test)]
mod tests;
