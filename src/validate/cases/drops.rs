//! Drops under surface tension: the cube that relaxes to a sphere, and the
//! ellipsoid that oscillates at Rayleigh's mode-2 period.

use super::{RunFailure, example, parse, step};
use crate::case::Case;
use crate::simulation::Simulation;
use std::f64::consts::PI;

pub struct Droplet {
    /// 99th-percentile radius / equal-volume R at the start and the end.
    pub start: f64,
    pub end: f64,
    /// (t, radius / R) every 0.025 s.
    pub history: Vec<(f64, f64)>,
    pub initial: usize,
    pub particles: usize,
    pub mass_initial: f64,
    pub mass_end: f64,
}

fn centroid(sim: &Simulation) -> [f64; 3] {
    let f = &sim.state.fluid[0];
    let n = f.len() as f64;
    [
        f.pos.x.iter().sum::<f64>() / n,
        f.pos.y.iter().sum::<f64>() / n,
        f.pos.z.iter().sum::<f64>() / n,
    ]
}

/// The 99th percentile of the distances of phase 0's particles from their
/// centroid.
pub fn radius_p99(sim: &Simulation) -> f64 {
    let f = &sim.state.fluid[0];
    let c = centroid(sim);
    let mut r: Vec<f64> = (0..f.len())
        .map(|i| {
            let p = f.pos.get(i);
            ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) + (p[2] - c[2]).powi(2)).sqrt()
        })
        .collect();
    r.sort_by(f64::total_cmp);
    r[(0.99 * (r.len() - 1) as f64) as usize]
}

/// The `droplet` example: a 0.1 m cube (20^3 particles, sigma = 1 N/m, mu
/// = 0.1 Pa s) in zero gravity relaxes to a sphere of the same volume.
pub fn droplet_case() -> Case {
    example("droplet", &[])
}

pub fn droplet() -> Result<Droplet, RunFailure> {
    let case = droplet_case();
    let end_time = case.simulation.end_time;
    let mut sim = Simulation::new(case);
    let initial = sim.state.fluid[0].len();
    let mass_initial = initial as f64 * sim.setup.props[0].mass;
    let side = 0.1;
    let radius = side * (3.0 / (4.0 * PI)).cbrt();
    let start = radius_p99(&sim) / radius;
    let mut history = vec![(0.0, start)];
    let mut next = 0.025;
    while sim.state.time < end_time {
        step(&mut sim)?;
        if sim.state.time >= next {
            next += 0.025;
            history.push((sim.state.time, radius_p99(&sim) / radius));
        }
    }
    Ok(Droplet {
        start,
        end: radius_p99(&sim) / radius,
        history,
        initial,
        particles: sim.state.fluid[0].len(),
        mass_initial,
        mass_end: sim.state.fluid[0].len() as f64 * sim.setup.props[0].mass,
    })
}
pub struct DropOscillation {
    pub radius: f64,
    pub particles: usize,
    /// Rayleigh's mode-2 period 2 pi / sqrt(8 sigma / (rho R^3)).
    pub rayleigh_period: f64,
    /// Measured from the zero crossings of the deformation signal; `None`
    /// when fewer than two were seen.
    pub period: Option<f64>,
    /// (t, a_x / R) with a_x = sqrt(5 <x^2>) the x semi-axis of the
    /// equivalent uniform ellipsoid.
    pub history: Vec<(f64, f64)>,
    /// Times where the deformation signal crossed zero.
    pub crossings: Vec<f64>,
}

impl DropOscillation {
    /// The swing (largest less smallest) of a_x / R over Rayleigh periods
    /// `from` to `to`.
    pub fn swing(&self, from: f64, to: f64) -> f64 {
        let a = (self.history.iter())
            .filter(|s| s.0 >= from * self.rayleigh_period && s.0 < to * self.rayleigh_period)
            .map(|s| s.1);
        a.clone().fold(f64::MIN, f64::max) - a.fold(f64::MAX, f64::min)
    }

    /// Lamb's viscous decay of the mode-2 amplitude over one Rayleigh
    /// period, exp(-5 nu T / R^2).
    pub fn viscous_decay(&self) -> f64 {
        let d = LatticeDrop::VALIDATION;
        let nu = d.viscosity / d.rest_density;
        (-5.0 * nu * self.rayleigh_period / (self.radius * self.radius)).exp()
    }
}

/// A drop on a cubic lattice in zero gravity with no walls: the validation
/// drops and the surface-tension property test's.
#[derive(Clone, Copy, Debug)]
pub struct LatticeDrop {
    /// The radius of the lattice sphere (the ellipsoid's equal-volume
    /// sphere), in spacings.
    pub spacings: f64,
    /// The lattice spacing (m).
    pub spacing: f64,
    pub rest_density: f64,
    pub surface_tension: f64,
    pub viscosity: f64,
    /// Tait sound speed (m/s).
    pub sound_speed: f64,
    /// The kernel's support radius over the spacing.
    pub support: f64,
    /// Released as a prolate ellipsoid of semi-axes R (1 + e) and
    /// R / sqrt(1 + e) (0: a sphere).
    pub elongation: f64,
}

impl LatticeDrop {
    /// The validation drop: rho 1000, sigma 1 N/m, R = 0.05 m at 10 spacings
    /// per radius, mu = 0.1 Pa s (Ohnesorge 0.014), Tait c0 = 3 m/s, h =
    /// 3 dx, released as a sphere: inside the range where the curvature
    /// CSF holds (`physics::surface::HOLDS_*`; until stop 38 h = 2.5 dx,
    /// outside it, where the period came out 5.8 % long).
    pub const VALIDATION: LatticeDrop = LatticeDrop {
        spacings: 10.0,
        spacing: 0.005,
        rest_density: 1000.0,
        surface_tension: 1.0,
        viscosity: 0.1,
        sound_speed: 3.0,
        support: 3.0,
        elongation: 0.0,
    };

    /// t_c = sqrt(rho R^3 / sigma) of a drop of radius `radius`.
    pub fn capillary_time(&self, radius: f64) -> f64 {
        (self.rest_density * radius.powi(3) / self.surface_tension).sqrt()
    }

    /// Rayleigh's mode-2 period 2 pi / sqrt(8 sigma / (rho R^3)).
    pub fn rayleigh_period(&self, radius: f64) -> f64 {
        2.0 * PI / (8.0 * self.surface_tension / (self.rest_density * radius.powi(3))).sqrt()
    }

    /// The case, run for `end(R)` seconds, and R: the radius of the sphere
    /// of the lattice's volume (count dx^3), which the drop relaxes to.
    pub fn case(&self, end: impl Fn(f64) -> f64) -> Result<(Case, f64), RunFailure> {
        let (dx, e) = (self.spacing, self.elongation);
        let r = self.spacings * dx;
        let ax = [r * (1.0 + e), r / (1.0 + e).sqrt(), r / (1.0 + e).sqrt()];
        let n = (ax[0] / dx).ceil() as i64 + 1;
        let mut csv = String::from("x,y,z\n");
        let mut count = 0;
        for i in -n..=n {
            for j in -n..=n {
                for k in -n..=n {
                    let p = [i as f64 * dx, j as f64 * dx, k as f64 * dx];
                    let q: f64 = (0..3).map(|a| (p[a] / ax[a]).powi(2)).sum();
                    if q <= 1.0 {
                        csv.push_str(&format!("{},{},{}\n", p[0], p[1], p[2]));
                        count += 1;
                    }
                }
            }
        }
        let radius = (count as f64 * dx.powi(3) * 3.0 / (4.0 * PI)).cbrt();
        let dir = std::env::temp_dir().join(format!(
            "sphdem-validate-drop-{}-{:?}",
            std::process::id(),
            std::thread::current().id()
        ));
        std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
        std::fs::write(dir.join("drop.csv"), csv).map_err(|e| e.to_string())?;
        let half = 4.0 * r;
        let text = format!(
            r#"
[simulation]
end_time = {end}
output_interval = {end}
gravity = [0.0, 0.0, 0.0]
[kernel]
h = {h}
[domain]
min = [-{half}, -{half}, -{half}]
max = [{half}, {half}, {half}]
[[phase]]
name = "liquid"
rest_density = {rho}
spacing = {dx}
sound_speed = {c0}
viscosity = {mu}
surface_tension = {sigma}
[[initial]]
phase = "liquid"
file = "drop.csv"
"#,
            end = end(radius),
            h = self.support * dx,
            rho = self.rest_density,
            c0 = self.sound_speed,
            mu = self.viscosity,
            sigma = self.surface_tension,
        );
        let case = parse(dir.join("drop.toml").to_str().unwrap(), &text, &[]);
        std::fs::remove_dir_all(&dir).ok();
        Ok((case, radius))
    }
}

/// The validation drop (mu = 0.1 Pa s: the viscous decay 5 nu / R^2 = 0.2
/// /s shifts the frequency by 0.03 %; at mu = 1e-3 the deformation grows
/// without bound after the first half period, see docs/validation.md)
/// released at rest as a prolate ellipsoid of equal volume, eps = 0.1,
/// for `periods` Rayleigh periods. The deformation s = <x^2> - (<y^2> +
/// <z^2>) / 2 oscillates at the l = 2 frequency; half-periods from its
/// successive zero crossings. The case and its equal-volume radius.
pub fn drop_case(periods: f64) -> Result<(Case, f64), RunFailure> {
    let drop = LatticeDrop {
        elongation: 0.1,
        ..LatticeDrop::VALIDATION
    };
    drop.case(|r| periods * drop.rayleigh_period(r))
}

pub fn drop_oscillation(periods: f64) -> Result<DropOscillation, RunFailure> {
    let (case, radius) = drop_case(periods)?;
    let rayleigh_period = LatticeDrop::VALIDATION.rayleigh_period(radius);
    let end = case.simulation.end_time;
    let mut sim = Simulation::new(case);
    let particles = sim.state.fluid[0].len();
    let moments = |sim: &Simulation| {
        let f = &sim.state.fluid[0];
        let c = centroid(sim);
        let n = f.len() as f64;
        let m = |v: &[f64], c: f64| v.iter().map(|x| (x - c).powi(2)).sum::<f64>() / n;
        [m(&f.pos.x, c[0]), m(&f.pos.y, c[1]), m(&f.pos.z, c[2])]
    };
    let signal = |m: [f64; 3]| m[0] - 0.5 * (m[1] + m[2]);
    let mut history = vec![];
    let mut crossings = vec![];
    let mut last = (0.0, signal(moments(&sim)));
    history.push((0.0, (5.0 * moments(&sim)[0]).sqrt() / radius));
    while sim.state.time < end {
        step(&mut sim)?;
        let m = moments(&sim);
        let s = signal(m);
        if (s > 0.0) != (last.1 > 0.0) {
            crossings.push(last.0 + (sim.state.time - last.0) * last.1 / (last.1 - s));
        }
        last = (sim.state.time, s);
        history.push((sim.state.time, (5.0 * m[0]).sqrt() / radius));
    }
    // Successive crossings are half a period apart; the first is a quarter
    // period after the release, which would bias a single interval.
    let period = (crossings.len() >= 2).then(|| {
        2.0 * (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
    });
    Ok(DropOscillation {
        radius,
        particles,
        rayleigh_period,
        period,
        history,
        crossings,
    })
}

/// A [`LatticeDrop`] released at rest, run for a number of capillary times
/// t_c = sqrt(rho R^3 / sigma).
pub struct DropAtRest {
    pub radius: f64,
    pub capillary_time: f64,
    /// 2 sigma / R.
    pub laplace: f64,
    /// (t / t_c, kinetic energy, mean pressure within R / 2 of the
    /// centroid, particles beyond 1.5 R) every t_c / 4.
    pub samples: Vec<(f64, f64, f64, usize)>,
    pub particles: usize,
    pub remaining: usize,
}

pub fn drop_at_rest(drop: &LatticeDrop, capillary_times: f64) -> Result<DropAtRest, RunFailure> {
    let (case, radius) = drop.case(|r| capillary_times * drop.capillary_time(r))?;
    let capillary_time = drop.capillary_time(radius);
    let end = case.simulation.end_time;
    let mut sim = Simulation::new(case);
    let particles = sim.state.fluid[0].len();
    let sample = |sim: &Simulation| {
        let f = &sim.state.fluid[0];
        let c = centroid(sim);
        let (mut inside, mut sum, mut out) = (0usize, 0.0, 0usize);
        for i in 0..f.len() {
            let p = f.pos.get(i);
            let r = ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) + (p[2] - c[2]).powi(2)).sqrt();
            if r < 0.5 * radius {
                inside += 1;
                sum += f.pressure[i];
            }
            if r > 1.5 * radius {
                out += 1;
            }
        }
        let energy = sim.kinetic_energy().iter().sum::<f64>();
        (
            sim.state.time / capillary_time,
            energy,
            sum / inside.max(1) as f64,
            out,
        )
    };
    let mut samples = vec![];
    let mut next = 0.25 * capillary_time;
    while sim.state.time < end {
        step(&mut sim)?;
        if sim.state.time >= next {
            next += 0.25 * capillary_time;
            samples.push(sample(&sim));
        }
    }
    Ok(DropAtRest {
        radius,
        capillary_time,
        laplace: 2.0 * drop.surface_tension / radius,
        samples,
        particles,
        remaining: sim.state.fluid[0].len(),
    })
}
