//! The reference cases themselves: set-ups and measurements, returning the
//! raw figures. The report (`super`) and the integration tests
//! (tests/validate.rs, tests/coupling.rs) call the same functions.
//! References: shared/reference/validation.md.

use crate::case::{self, Case, Override};
use crate::simulation::Simulation;
use std::f64::consts::PI;

/// A case that blew up: the instability's message.
pub type CaseError = String;

pub(crate) fn parse(name: &str, text: &str, sets: &[String]) -> Case {
    let overrides: Vec<Override> = sets
        .iter()
        .map(|s| Override::parse(s).expect("validation override"))
        .collect();
    case::parse(name, text, &overrides).unwrap_or_else(|e| panic!("validation case {name}: {e}"))
}

fn example(name: &str, sets: &[String]) -> Case {
    let text = crate::examples::find(name).expect("built-in example");
    parse(name, text, sets)
}

fn step(sim: &mut Simulation) -> Result<(), CaseError> {
    sim.step().map_err(|e| e.to_string())
}

// ---------------------------------------------------------------- hydrostatic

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
pub fn hydrostatic() -> Result<Hydrostatic, CaseError> {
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

// ----------------------------------------------------------------- dam break

/// Martin & Moyce (1952), n^2 = 2: T = t sqrt(2 g / a) and Z = x_front / a.
pub const MARTIN_MOYCE: [(f64, f64); 16] = [
    (0.0, 1.00),
    (0.41, 1.11),
    (0.84, 1.22),
    (1.19, 1.44),
    (1.43, 1.67),
    (1.63, 1.89),
    (1.83, 2.11),
    (1.98, 2.33),
    (2.20, 2.56),
    (2.32, 2.78),
    (2.51, 3.00),
    (2.65, 3.22),
    (2.83, 3.44),
    (2.98, 3.67),
    (3.11, 3.89),
    (3.33, 4.11),
];
/// The points compared: 1 <= T <= 3 (the gate's opening delays the
/// experiment's start, so the early points are left out).
pub const MARTIN_MOYCE_COMPARED: std::ops::Range<usize> = 3..14;
pub const DAM_A: f64 = 0.05715;

pub struct DamBreak {
    pub particles_across: usize,
    pub scheme: String,
    pub particles: usize,
    /// (T, Z) every step.
    pub track: Vec<(f64, f64)>,
    /// (T, experiment Z, sphdem Z) at the compared points.
    pub compared: Vec<(f64, f64, f64)>,
    /// Mean relative front error over the compared points.
    pub error: f64,
    pub deleted: u64,
}

/// The `dam-break` example (a = 57.15 mm, 20 particles across, periodic
/// slab) at `across` particles across the base (spacing and h scaled
/// together), with `scheme` ("wcsph" or "thesis").
pub fn dam_break_case(across: usize, scheme: &str) -> Case {
    let base = example("dam-break", &[]);
    let f = 20.0 / across as f64;
    let dx = base.phases[0].spacing * f;
    let mut sets = vec![];
    // A coarser slab keeps 8 particles across its periodic width, which
    // must span 3 h; at 20 across and finer the example's geometry stands.
    let width = base.domain.max[1] - base.domain.min[1];
    if 3.0 * base.kernel.h * f > width {
        let w = 8.0 * dx;
        sets.push(format!("domain.max=[0.4, {w}, 0.2]"));
        sets.push(format!("boundary.max=[0.4, {w}, 0.2]"));
        sets.push(format!("block.0.max=[{DAM_A}, {w}, {}]", 2.0 * DAM_A));
    }
    sets.extend([
        "simulation.end_time=0.17".to_string(),
        format!("simulation.scheme=\"{scheme}\""),
        format!("phase.0.spacing={dx}"),
        format!("kernel.h={}", base.kernel.h * f),
    ]);
    example("dam-break", &sets)
}

/// Runs [`dam_break_case`]. The front: the furthest particle with
/// z < 0.2 a, plus half a spacing.
pub fn dam_break(across: usize, scheme: &str) -> Result<DamBreak, CaseError> {
    let case = dam_break_case(across, scheme);
    let dx = case.phases[0].spacing;
    let a = DAM_A;
    let scale = (2.0 * 9.81 / a).sqrt();
    let mut sim = Simulation::new(case);
    let particles = sim.state.fluid[0].len();
    let mut track = vec![];
    while sim.state.time * scale < 3.05 {
        step(&mut sim)?;
        let f = &sim.state.fluid[0];
        let front = (0..f.len())
            .filter(|&i| f.pos.z[i] < 0.2 * a)
            .map(|i| f.pos.x[i])
            .fold(0.0, f64::max)
            + 0.5 * dx;
        track.push((sim.state.time * scale, front / a));
    }
    let mut compared = vec![];
    let mut err = 0.0;
    for &(t, z) in &MARTIN_MOYCE[MARTIN_MOYCE_COMPARED] {
        let k = track
            .iter()
            .position(|p| p.0 >= t)
            .expect("tracked to T = 3.05");
        let (t0, z0) = if k == 0 { (0.0, 1.0) } else { track[k - 1] };
        let (t1, z1) = track[k];
        let sim_z = z0 + (z1 - z0) * (t - t0) / (t1 - t0);
        err += (sim_z - z).abs() / z;
        compared.push((t, z, sim_z));
    }
    Ok(DamBreak {
        particles_across: across,
        scheme: scheme.to_string(),
        particles,
        track,
        error: err / compared.len() as f64,
        compared,
        deleted: sim.state.deleted[0],
    })
}

// ------------------------------------------------------------------- droplet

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

fn radius_p99(sim: &Simulation) -> f64 {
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

/// The `droplet` example: a 0.1 m water cube (20^3 particles, sigma = 1 N/m,
/// strongly viscous) in zero gravity relaxes to a sphere of the same volume.
pub fn droplet_case() -> Case {
    example("droplet", &[])
}

pub fn droplet() -> Result<Droplet, CaseError> {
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

// ---------------------------------------------------------- drop oscillation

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

/// A drop (rho 1000, sigma 1 N/m, R = 0.05 m, 10 spacings per radius,
/// mu = 0.1 Pa s: the viscous decay 5 nu / R^2 = 0.2 /s shifts the
/// frequency by 0.03 %; at mu = 1e-3 the deformation grows without bound
/// after the first half period, see docs/validation.md) released at rest as a prolate ellipsoid of equal
/// volume (semi-axes R (1 + eps) and R / sqrt(1 + eps), eps = 0.1), zero
/// gravity. The deformation s = <x^2> - (<y^2> + <z^2>) / 2 oscillates at the
/// l = 2 frequency; half-periods from its successive zero crossings.
/// The drop of [`drop_oscillation`] and its equal-volume radius and
/// Rayleigh period.
pub fn drop_case(periods: f64) -> Result<(Case, f64, f64), CaseError> {
    let (rho, sigma, r, eps) = (1000.0f64, 1.0f64, 0.05f64, 0.1f64);
    let dx = r / 10.0;
    let ax = [
        r * (1.0 + eps),
        r / (1.0 + eps).sqrt(),
        r / (1.0 + eps).sqrt(),
    ];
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
    // The lattice's volume, count dx^3, sets the radius the drop relaxes to.
    let radius = (count as f64 * dx.powi(3) * 3.0 / (4.0 * PI)).cbrt();
    let rayleigh_period = 2.0 * PI / (8.0 * sigma / (rho * radius.powi(3))).sqrt();
    let end = periods * rayleigh_period;
    let dir = std::env::temp_dir().join(format!(
        "sphdem-validate-drop-{}-{:?}",
        std::process::id(),
        std::thread::current().id()
    ));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    std::fs::write(dir.join("drop.csv"), csv).map_err(|e| e.to_string())?;
    let text = format!(
        r#"
[simulation]
end_time = {end}
output_interval = {end}
gravity = [0.0, 0.0, 0.0]
[kernel]
h = {h}
[domain]
min = [-0.2, -0.2, -0.2]
max = [0.2, 0.2, 0.2]
[[phase]]
name = "liquid"
rest_density = {rho}
spacing = {dx}
sound_speed = 3.0
viscosity = 0.1
surface_tension = {sigma}
[[initial]]
phase = "liquid"
file = "drop.csv"
"#,
        h = 2.5 * dx
    );
    let case = parse(dir.join("drop.toml").to_str().unwrap(), &text, &[]);
    std::fs::remove_dir_all(&dir).ok();
    Ok((case, radius, rayleigh_period))
}

pub fn drop_oscillation(periods: f64) -> Result<DropOscillation, CaseError> {
    let (case, radius, rayleigh_period) = drop_case(periods)?;
    let end = periods * rayleigh_period;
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

// -------------------------------------------------------------- DEM contact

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

pub fn head_on_pair(scheme: &str, damping: f64) -> Result<Pair, CaseError> {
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

// ----------------------------------------------------------------- Poiseuille

pub struct Poiseuille {
    pub particles: usize,
    pub steady_centre: f64,
    /// Per sampled time: (t, profile (z, u_sph) per layer, RMS error / u_c).
    pub profiles: Vec<(f64, Vec<(f64, f64)>, f64)>,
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

pub fn poiseuille() -> Result<Poiseuille, CaseError> {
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
