//! Poiseuille flow between plates against the series solution.

use super::{RunFailure, parse, step};
use crate::case::Case;
use crate::simulation::Simulation;
use std::f64::consts::PI;

/// (t, profile (z, u_sph) per layer, RMS error / u_c) at one sampled time.
pub type Profile = (f64, Vec<(f64, f64)>, f64);

pub struct Poiseuille {
    pub particles: usize,
    pub steady_centre: f64,
    /// Per sampled time.
    pub profiles: Vec<Profile>,
    pub worst_error: f64,
    pub centre_error: f64,
}

/// Morris, Fox & Zhu (1997): plates at z = 0 and L = 1 mm, nu = 1e-6,
/// body force F = 2e-4 m/s^2 along x, periodic in x and y; the series
/// solution u(z, t), 50 terms.
pub fn poiseuille_exact(z: f64, t: f64) -> f64 {
    let (l, nu, f) = (1.0e-3, 1.0e-6, 2.0e-4);
    let mut u = f / (2.0 * nu) * z * (l - z);
    for n in 0..50 {
        let m = (2 * n + 1) as f64;
        u -= 4.0 * f * l * l / (nu * PI.powi(3) * m.powi(3))
            * (PI * z * m / l).sin()
            * (-(m * m) * PI * PI * nu * t / (l * l)).exp();
    }
    u
}

/// Poiseuille flow from rest, wcsph, 20 particles across the gap (10 x 10
/// periodic), c0 = 2.5e-3 m/s (100 x the steady centre-line speed), no
/// artificial viscosity (Morris' laminar term alone). Layer-averaged
/// velocity against the series at t = 0.1, 0.2, 0.5 and 1 s.
pub fn poiseuille_case() -> Case {
    let (l, n) = (1.0e-3f64, 20usize);
    let dx = l / n as f64;
    let w = 10.0 * dx;
    let text = format!(
        r#"
[simulation]
end_time = 1.0
output_interval = 1.0
gravity = [2.0e-4, 0.0, 0.0]
artificial_viscosity = 0.0
[kernel]
h = {h}
[domain]
min = [0.0, 0.0, 0.0]
max = [{w}, {w}, {l}]
periodic = ["x", "y"]
[[phase]]
name = "water"
rest_density = 1000.0
spacing = {dx}
sound_speed = 2.5e-3
viscosity = 1.0e-3
[[block]]
phase = "water"
min = [0.0, 0.0, 0.0]
max = [{w}, {w}, {l}]
[boundary]
shape = "box"
min = [0.0, 0.0, 0.0]
max = [{w}, {w}, {l}]
"#,
        h = 2.5 * dx
    );
    parse("poiseuille.toml", &text, &[])
}

pub fn poiseuille() -> Result<Poiseuille, RunFailure> {
    let (l, n) = (1.0e-3f64, 20usize);
    let dx = l / n as f64;
    let case = poiseuille_case();
    let mut sim = Simulation::new(case);
    let particles = sim.state.fluid[0].len();
    let steady_centre = 2.0e-4 * l * l / (8.0 * 1.0e-6);
    let mut profiles = vec![];
    for t_sample in [0.1, 0.2, 0.5, 1.0] {
        while sim.state.time < t_sample - 1e-12 {
            step(&mut sim)?;
        }
        let f = &sim.state.fluid[0];
        let (mut sum, mut cnt) = (vec![0.0; n], vec![0usize; n]);
        for i in 0..f.len() {
            let k = ((f.pos.z[i] / dx).floor().max(0.0) as usize).min(n - 1);
            sum[k] += f.vel.x[i];
            cnt[k] += 1;
        }
        let mut prof = vec![];
        let mut e2 = 0.0;
        for k in 0..n {
            let z = (k as f64 + 0.5) * dx;
            let u = sum[k] / cnt[k].max(1) as f64;
            e2 += (u - poiseuille_exact(z, sim.state.time)).powi(2);
            prof.push((z, u));
        }
        let err = (e2 / n as f64).sqrt() / steady_centre;
        profiles.push((sim.state.time, prof, err));
    }
    let worst_error = profiles.iter().map(|p| p.2).fold(0.0, f64::max);
    let last = profiles.last().unwrap();
    let centre = 0.5 * (last.1[n / 2 - 1].1 + last.1[n / 2].1);
    let centre_exact = 0.5
        * (poiseuille_exact(last.1[n / 2 - 1].0, last.0)
            + poiseuille_exact(last.1[n / 2].0, last.0));
    Ok(Poiseuille {
        particles,
        steady_centre,
        worst_error,
        centre_error: (centre - centre_exact) / centre_exact,
        profiles,
    })
}
