//! The head-on steel-oxygen DEM pair and the finely integrated contact law
//! it is held to.

use super::{RunFailure, parse, step};
use crate::case::Case;
use crate::simulation::Simulation;

/// Two fluids in a box without walls, zero gravity, the thesis' masses.
pub fn pair_case(scheme: &str, extra: &str) -> String {
    format!(
        r#"
[simulation]
scheme = "{scheme}"
end_time = 1.0
output_interval = 1.0
dt = 5.0e-4
gravity = [0.0, 0.0, 0.0]
[kernel]
h = 0.05
[domain]
min = [-1.0, -1.0, -1.0]
max = [1.0, 1.0, 1.0]
[[phase]]
name = "steel"
kind = "liquid"
rest_density = 7050.0
spacing = 0.0175
mass = 0.038
eos = "ideal-gas"
stiffness = 12.0
[[phase]]
name = "oxygen"
kind = "gas"
rest_density = 10.0
spacing = 0.0336
mass = 0.00038
eos = "ideal-gas"
stiffness = 12.0
{extra}
"#
    )
}

/// One-particle blocks: a resting steel particle, an oxygen particle
/// 0.04 m above it at the lance speed.
const PAIR_BLOCKS: &str = r#"
[[block]]
phase = "steel"
min = [-0.00875, -0.00875, -0.00875]
max = [0.00875, 0.00875, 0.00875]
[[block]]
phase = "oxygen"
min = [-0.0168, -0.0168, 0.0232]
max = [0.0168, 0.0168, 0.0568]
velocity = [0.0, 0.0, -7.0]
"#;
pub const PAIR_SPEED: f64 = 7.0;
pub const PAIR_MASSES: [f64; 2] = [0.038, 0.00038];
/// Contact distance 2 r = 2 x 0.25 h.
pub const PAIR_CONTACT: f64 = 0.025;
pub const PAIR_STIFFNESS: f64 = 5.0e5;

pub fn momentum(sim: &Simulation) -> [f64; 3] {
    let mut p = [0.0; 3];
    for (f, props) in sim.state.fluid.iter().zip(&sim.setup.props) {
        for i in 0..f.len() {
            let v = f.vel.get(i);
            for k in 0..3 {
                p[k] += props.mass * v[k];
            }
        }
    }
    p
}

pub struct Pair {
    pub scheme: String,
    pub damping: f64,
    /// Largest |p - p0| component over the steps, relative to m_gas v0.
    pub momentum_drift: f64,
    pub closest: f64,
    pub final_gap: f64,
    /// Relative speed after the contact (positive: separating).
    pub rebound_speed: f64,
    pub restitution: f64,
    pub substeps: usize,
    pub counts: (usize, usize),
}

/// The head-on steel (0.038 kg, at rest) - oxygen (0.00038 kg, 7 m/s) pair
/// with the thesis' K = 5e5 and `dem.damping` = `damping`, 60 steps of 0.5 ms.
/// The head-on pair of [`head_on_pair`].
pub fn head_on_pair_case(scheme: &str, damping: f64) -> Case {
    let extra = format!("{PAIR_BLOCKS}\n[dem]\ndamping = {damping}\n");
    parse("pair.toml", &pair_case(scheme, &extra), &[])
}

pub fn head_on_pair(scheme: &str, damping: f64) -> Result<Pair, RunFailure> {
    let case = head_on_pair_case(scheme, damping);
    let mut sim = Simulation::new(case);
    let counts = (sim.state.fluid[0].len(), sim.state.fluid[1].len());
    let p0 = momentum(&sim);
    let scale = PAIR_MASSES[1] * PAIR_SPEED;
    let mut closest = f64::INFINITY;
    let mut drift: f64 = 0.0;
    let mut substeps = 0;
    for _ in 0..60 {
        step(&mut sim)?;
        substeps = substeps.max(sim.state.dem_substeps);
        closest = closest.min(sim.state.fluid[1].pos.z[0] - sim.state.fluid[0].pos.z[0]);
        let p = momentum(&sim);
        for k in 0..3 {
            drift = drift.max((p[k] - p0[k]).abs() / scale);
        }
    }
    let rebound = sim.state.fluid[1].vel.z[0] - sim.state.fluid[0].vel.z[0];
    Ok(Pair {
        scheme: scheme.to_string(),
        damping,
        momentum_drift: drift,
        closest,
        final_gap: sim.state.fluid[1].pos.z[0] - sim.state.fluid[0].pos.z[0],
        rebound_speed: rebound,
        restitution: rebound / PAIR_SPEED,
        substeps,
        counts,
    })
}

/// The restitution of sphdem's contact law for the pair, integrated finely
/// (RK4, 20,000 steps per contact): m* d'' = -F, F = K d^1.5 + eta d' d^0.25
/// with d the overlap, held at F >= 0 when `no_pull` (sphdem's law, "never
/// attractive"); without it, the Tsuji et al. (1992) model as published.
pub fn contact_restitution(damping: f64, no_pull: bool) -> f64 {
    let m = PAIR_MASSES[0] * PAIR_MASSES[1] / (PAIR_MASSES[0] + PAIR_MASSES[1]);
    let k = PAIR_STIFFNESS;
    let v0 = PAIR_SPEED;
    let accel = |d: f64, v: f64| {
        let d = d.max(0.0);
        let f = k * d.powf(1.5) + damping * v * d.powf(0.25);
        -(if no_pull { f.max(0.0) } else { f }) / m
    };
    // Hertz duration of the undamped contact, for the step.
    let tc = 3.21 * (m / k).powf(0.4) * v0.powf(-0.2);
    let dt = tc / 20_000.0;
    let (mut d, mut v) = (0.0f64, v0);
    for _ in 0..2_000_000 {
        let k1 = (v, accel(d, v));
        let k2 = (
            v + 0.5 * dt * k1.1,
            accel(d + 0.5 * dt * k1.0, v + 0.5 * dt * k1.1),
        );
        let k3 = (
            v + 0.5 * dt * k2.1,
            accel(d + 0.5 * dt * k2.0, v + 0.5 * dt * k2.1),
        );
        let k4 = (v + dt * k3.1, accel(d + dt * k3.0, v + dt * k3.1));
        d += dt / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        v += dt / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        // Separated; or, with the clamp, already moving apart force-free.
        if d <= 0.0 || (no_pull && v < 0.0 && accel(d, v) == 0.0) {
            return -v / v0;
        }
    }
    // Still in contact (the pair sticks): no rebound.
    0.0
}

/// Tsuji et al. (1992): alpha against the restitution e, as tabulated in
/// the reference sheet; eta = alpha sqrt(m* K).
pub const TSUJI: [(f64, f64); 3] = [(0.94, 0.1), (0.34, 0.5), (0.05, 0.9)];

pub fn tsuji_damping(alpha: f64) -> f64 {
    let m = PAIR_MASSES[0] * PAIR_MASSES[1] / (PAIR_MASSES[0] + PAIR_MASSES[1]);
    alpha * (m * PAIR_STIFFNESS).sqrt()
}
