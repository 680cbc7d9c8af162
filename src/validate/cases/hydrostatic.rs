//! The hydrostatic tank: pressure against rho g (H - z) after settling.

use super::{RunFailure, parse, step};
use crate::case::Case;
use crate::simulation::Simulation;

pub const HYDROSTATIC_CASE: &str = r#"
[simulation]
end_time = 1.0
output_interval = 1.0
artificial_viscosity = 0.1   # damps the start-up acoustics: this case is about the end state
[kernel]
h = 0.025
[domain]
min = [0.0, 0.0, 0.0]
max = [0.1, 0.08, 0.25]
periodic = ["y"]
[[phase]]
name = "water"
rest_density = 1000.0
spacing = 0.01
sound_speed = 20.0
viscosity = 1.0e-3
[[block]]
phase = "water"
min = [0.0, 0.0, 0.0]
max = [0.1, 0.08, 0.2]
[boundary]
shape = "box"
min = [0.0, 0.0, 0.0]
max = [0.1, 0.08, 0.25]
open_top = true
"#;

pub fn hydrostatic_case() -> Case {
    parse("hydrostatic.toml", HYDROSTATIC_CASE, &[])
}

pub struct Hydrostatic {
    /// Mean of the per-snapshot L2 relative pressure errors.
    pub l2_mean: f64,
    pub l2_worst: f64,
    pub snapshots: usize,
    /// max |rho / rho0 - 1| over the sampled snapshots.
    pub density_deviation: f64,
    pub initial: usize,
    pub particles: usize,
    /// (depth below the free surface, pressure) of every particle at the end.
    pub profile: Vec<(f64, f64)>,
    /// rho0 g, for the reference line.
    pub rho_g: f64,
}

/// A 10 x 8 (periodic) x 20 water tank, wcsph, c0 = 20 m/s. After settling,
/// pressure against rho g (H - z), H the top particle plus half a spacing;
/// the L2 error is averaged over snapshots every 0.05 s from 0.7 to 1.0 s,
/// so a residual acoustic wave is not sampled at a lucky instant.
pub fn hydrostatic() -> Result<Hydrostatic, RunFailure> {
    let case = hydrostatic_case();
    let rho0 = case.phases[0].rest_density;
    let half = 0.5 * case.phases[0].spacing;
    let g = -case.simulation.gravity[2];
    let mut sim = Simulation::new(case);
    let initial = sim.state.fluid[0].len();
    let (mut l2s, mut dev) = (vec![], 0.0f64);
    let mut next = 0.7;
    let mut profile = vec![];
    while sim.state.time < 1.0 - 1e-9 {
        step(&mut sim)?;
        if sim.state.time >= next {
            next += 0.05;
            let f = &sim.state.fluid[0];
            let top = f.pos.z.iter().cloned().fold(f64::MIN, f64::max) + half;
            let (mut num, mut den) = (0.0, 0.0);
            profile.clear();
            for i in 0..f.len() {
                let exact = rho0 * g * (top - f.pos.z[i]);
                num += (f.pressure[i] - exact).powi(2);
                den += exact * exact;
                dev = dev.max((f.density[i] / rho0 - 1.0).abs());
                profile.push((top - f.pos.z[i], f.pressure[i]));
            }
            l2s.push((num / den).sqrt());
        }
    }
    Ok(Hydrostatic {
        l2_mean: l2s.iter().sum::<f64>() / l2s.len() as f64,
        l2_worst: l2s.iter().cloned().fold(0.0, f64::max),
        snapshots: l2s.len(),
        density_deviation: dev,
        initial,
        particles: sim.state.fluid[0].len(),
        profile,
        rho_g: rho0 * g,
    })
}
