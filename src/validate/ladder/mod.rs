//! Case 6, the density-ratio ladder: a still two-layer tank, gas over
//! liquid, at density ratios 1, 10, 100, 1000 and 7000, SPH-DEM against pure
//! SPH (thesis chapter 4): interface position, spurious speeds, stability.
//! The set-up and measurement ([`rung`]) and the report ([`report`]).

mod report;

use super::cases::{self, NamedCases, RunFailure};
use super::{Set, tol};
use crate::case::Case;
use crate::simulation::Simulation;
pub use report::report;
use std::time::Instant;

/// The rungs: (gas density ratio, liquid density). Water-like liquid up to
/// 1000:1, steel over a gas of density 1 at the top.
pub const RUNGS: [(f64, f64); 5] = [
    (1.0, 1000.0),
    (10.0, 1000.0),
    (100.0, 1000.0),
    (1000.0, 1000.0),
    (7000.0, 7000.0),
];

const G: f64 = 9.81;

/// The thesis' steel-oxygen pair (0.038 and 0.00038 kg, K = 5e5 N/m^1.5,
/// eta = 5): its reduced mass. Every rung's contact has the thesis' K / m*
/// and eta / sqrt(m* K), so the same contact time and restitution.
const THESIS_M_EFF: f64 = 0.038 * 0.00038 / (0.038 + 0.00038);
const THESIS_K: f64 = 5.0e5;
const THESIS_ETA: f64 = 5.0;

/// The interface model of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// SPH within each phase and the walls, DEM contact across the interface.
    SphDem,
    /// Every phase in one SPH sum (thesis chapter 4's failing baseline).
    PureSph,
}

impl Mode {
    pub fn name(self) -> &'static str {
        match self {
            Mode::SphDem => "SPH-DEM",
            Mode::PureSph => "pure SPH",
        }
    }
    fn coupling(self) -> &'static str {
        match self {
            Mode::SphDem => "sph-dem",
            Mode::PureSph => "pure-sph",
        }
    }
}

/// The tank of one rung: a column of 8 x 8 particles, periodic in x and y,
/// between a floor and a lid, liquid under gas.
#[derive(Clone, Debug)]
pub struct Tank {
    pub ratio: f64,
    pub mode: Mode,
    pub liquid_density: f64,
    /// Particle spacing of both phases (m); h = 2.5 dx.
    pub dx: f64,
    pub liquid_layers: usize,
    pub gas_layers: usize,
    /// Sound speed of both phases (m/s): p = c^2 (rho - rho0).
    pub sound_speed: f64,
    /// Kinematic viscosity of both phases (m^2/s).
    pub nu: f64,
    pub dt: f64,
    pub end_time: f64,
    /// Gas among liquid feels the liquid's pressure gradient (`dem.buoyancy`).
    pub buoyancy: bool,
    /// Contact radius / h (`dem.radius_factor`); the gas's bottom layer
    /// starts 2 r above the liquid's top layer.
    pub radius_factor: f64,
    /// The gas's density sum counts the liquid as the walls are counted
    /// (`dem.density_completion`); without it, the thesis as written.
    pub density_completion: bool,
    /// A summed density short of the rest density counts as the rest
    /// density (`simulation.clamp_density`); without it, as written.
    pub clamp_density: bool,
}

/// Particles across x and y: the least a periodic axis allows (3 h).
const ACROSS: usize = 8;

impl Tank {
    /// The case's tank at `ratio` (liquid density `liquid`), `mode`, run
    /// for `end_time` seconds.
    pub fn new(ratio: f64, liquid: f64, mode: Mode, end_time: f64) -> Self {
        Self {
            ratio,
            mode,
            liquid_density: liquid,
            dx: 0.01,
            liquid_layers: 8,
            gas_layers: 8,
            sound_speed: 10.0,
            nu: 5.0e-3,
            dt: 2.5e-4,
            end_time,
            buoyancy: true,
            radius_factor: 0.25,
            density_completion: false,
            clamp_density: false,
        }
    }

    pub fn gas_density(&self) -> f64 {
        self.liquid_density / self.ratio
    }
    pub fn h(&self) -> f64 {
        2.5 * self.dx
    }

    /// The summed density of a uniform lattice over its rest density: the
    /// thesis scheme sums the raw poly6 kernel (0.9954 at h = 2.5 dx).
    fn lattice_factor(&self) -> f64 {
        let poly6 = crate::physics::kernels::Poly6::new(self.h());
        crate::geometry::lattice_sums(self.dx, self.h(), |r2| poly6.w(r2)).0 * self.dx.powi(3)
    }

    /// The layers' heights, bottom up, of each phase in hydrostatic
    /// balance: the gas under its own weight below the lid, the liquid
    /// under its own and the gas's; each layer is as thick as makes its
    /// summed density that of its pressure. Also the liquid's surface, the
    /// gas's bottom face and the lid.
    fn layers(&self) -> (Vec<f64>, Vec<f64>, [f64; 3]) {
        let c2 = self.sound_speed * self.sound_speed;
        let s = self.lattice_factor();
        // From the top down: (depth of each layer's centre, thickness),
        // the total depth and the pressure at the bottom.
        let column = |rho0: f64, n: usize, load: f64| {
            let mut out = Vec::with_capacity(n);
            let (mut depth, mut p) = (0.0, load);
            for _ in 0..n {
                let mut dz = self.dx;
                for _ in 0..4 {
                    let pc = p + rho0 * G * 0.5 * dz;
                    dz = self.dx * s * rho0 / (rho0 + pc / c2);
                }
                out.push((depth + 0.5 * dz, dz));
                depth += dz;
                p += rho0 * G * dz;
            }
            (out, depth, p)
        };
        let (gas, gas_depth, gas_load) = column(self.gas_density(), self.gas_layers, 0.0);
        let (liquid, surface, _) = column(self.liquid_density, self.liquid_layers, gas_load);
        // The gas's bottom layer touches the liquid's top one: centres 2 r
        // apart (or a spacing, if more), in both modes.
        let reach = (2.0 * self.radius_factor * self.h()).max(self.dx);
        let gas_bottom = surface - liquid[0].0 + reach - 0.5 * gas[gas.len() - 1].1;
        let lid = gas_bottom + gas_depth;
        let liquid = liquid.iter().rev().map(|&(d, _)| surface - d).collect();
        let gas = gas.iter().rev().map(|&(d, _)| lid - d).collect();
        (liquid, gas, [surface, gas_bottom, lid])
    }

    /// The lid's height (m).
    pub fn height(&self) -> f64 {
        self.layers().2[2]
    }

    /// The case file, its particle files written into `dir`.
    pub fn write(&self, dir: &std::path::Path) -> Result<String, RunFailure> {
        let w = ACROSS as f64 * self.dx;
        let (liquid, gas, [_, _, top]) = self.layers();
        for (name, layers) in [("liquid", &liquid), ("gas", &gas)] {
            let mut csv = String::from("x,y,z\n");
            for &z in layers {
                for j in 0..ACROSS {
                    for i in 0..ACROSS {
                        let (x, y) = ((i as f64 + 0.5) * self.dx, (j as f64 + 0.5) * self.dx);
                        csv.push_str(&format!("{x},{y},{z}\n"));
                    }
                }
            }
            std::fs::write(dir.join(format!("{name}.csv")), csv).map_err(|e| e.to_string())?;
        }
        let (rho_l, rho_g) = (self.liquid_density, self.gas_density());
        let (m_l, m_g) = (rho_l * self.dx.powi(3), rho_g * self.dx.powi(3));
        let m_eff = m_l * m_g / (m_l + m_g);
        let stiffness = THESIS_K / THESIS_M_EFF * m_eff;
        let damping = THESIS_ETA / (THESIS_M_EFF * THESIS_K).sqrt() * (m_eff * stiffness).sqrt();
        Ok(format!(
            r#"
[simulation]
scheme = "thesis"
coupling = "{coupling}"
end_time = {end}
clamp_density = {clamp_density}
output_interval = {end}
dt = {dt}
[kernel]
h = {h}
[domain]
min = [0.0, 0.0, 0.0]
max = [{w}, {w}, {top}]
periodic = ["x", "y"]
[[phase]]
name = "liquid"
kind = "liquid"
rest_density = {rho_l}
spacing = {dx}
eos = "ideal-gas"
stiffness = {k}
viscosity = {mu_l}
[[phase]]
name = "gas"
kind = "gas"
rest_density = {rho_g}
spacing = {dx}
eos = "ideal-gas"
stiffness = {k}
viscosity = {mu_g}
[dem]
radius_factor = {rf}
stiffness = {stiffness}
damping = {damping}
friction = 0.5
buoyancy = {buoyancy}
density_completion = {completion}
[[initial]]
phase = "liquid"
file = "liquid.csv"
[[initial]]
phase = "gas"
file = "gas.csv"
[boundary]
shape = "box"
min = [0.0, 0.0, 0.0]
max = [{w}, {w}, {top}]
"#,
            coupling = self.mode.coupling(),
            end = self.end_time,
            dt = self.dt,
            h = self.h(),
            dx = self.dx,
            k = self.sound_speed * self.sound_speed,
            mu_l = rho_l * self.nu,
            mu_g = rho_g * self.nu,
            rf = self.radius_factor,
            buoyancy = self.buoyancy,
            completion = self.density_completion,
            clamp_density = self.clamp_density,
        ))
    }

    /// The speed whose kinetic energy lifts a particle one spacing,
    /// sqrt(2 g dx), times `tol::LADDER_HOP`.
    pub fn speed_tolerance(&self) -> f64 {
        (2.0 * G * self.dx * tol::LADDER_HOP).sqrt()
    }
}

/// What one rung measured.
#[derive(Clone, Debug)]
pub struct Rung {
    pub tank: Tank,
    pub particles: (usize, usize),
    /// Simulated time reached: the end time unless it became unstable.
    pub reached: f64,
    /// The instability's message, if the run stopped on one.
    pub unstable: Option<String>,
    /// Particles deleted (out of the domain or through a wall), per phase,
    /// and when the first went.
    pub deleted: (u64, u64),
    pub first_loss: Option<f64>,
    /// When a particle first exceeded `Tank::speed_tolerance`.
    pub first_fast: Option<f64>,
    /// The interface: midway between the mean heights of the liquid's top
    /// layer and the gas's bottom layer (64 particles each). Its largest
    /// |drift| from the start and its drift at the end, in spacings.
    pub drift_max: f64,
    pub drift_end: f64,
    /// The mean gap between those two layers, in spacings, at the start
    /// (2 r / dx) and at the end.
    pub gap_start: f64,
    pub gap_end: f64,
    /// Largest particle speed and largest RMS speed of each phase (liquid,
    /// gas) over the run (m/s).
    pub max_speed: (f64, f64),
    pub rms_speed: (f64, f64),
    /// Most gas particles seen more than a spacing below the initial
    /// interface, and liquid more than a spacing above it.
    pub gas_below: usize,
    pub liquid_above: usize,
    /// Wall time of the run (s).
    pub seconds: f64,
}

impl Rung {
    /// Ran to the end without an instability or a lost particle.
    pub fn stable(&self) -> bool {
        self.unstable.is_none() && self.deleted == (0, 0)
    }
    pub fn mixed(&self) -> bool {
        self.gas_below > 0 || self.liquid_above > 0
    }
    /// Every criterion of a still tank.
    pub fn still(&self) -> bool {
        let v = self.tank.speed_tolerance();
        self.stable()
            && !self.mixed()
            && self.drift_max < tol::LADDER_DRIFT
            && self.max_speed.0 < v
            && self.max_speed.1 < v
            && self.rms_speed.0 < v
            && self.rms_speed.1 < v
    }
}

fn speeds(f: &crate::particles::PhaseParticles) -> (f64, f64) {
    let (mut max2, mut sum2) = (0.0f64, 0.0);
    for i in 0..f.len() {
        let v = f.vel.get(i);
        let v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        max2 = max2.max(v2);
        sum2 += v2;
    }
    (max2.sqrt(), (sum2 / f.len().max(1) as f64).sqrt())
}

/// Mean of the `n` largest (`top`) or smallest heights.
fn layer_mean(z: &[f64], n: usize, top: bool) -> f64 {
    let mut z = z.to_vec();
    z.sort_by(f64::total_cmp);
    let n = n.min(z.len()).max(1);
    let part = if top { &z[z.len() - n..] } else { &z[..n] };
    part.iter().sum::<f64>() / n as f64
}

/// The case of `tank`, its particles read in.
pub fn tank_case(tank: &Tank) -> Result<Case, RunFailure> {
    let dir = std::env::temp_dir().join(format!(
        "sphdem-validate-ladder-{}-{:?}",
        std::process::id(),
        std::thread::current().id()
    ));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let case = tank.write(&dir).map(|text| {
        let path = dir.join("ladder.toml");
        cases::parse(&path.to_string_lossy(), &text, &[])
    });
    std::fs::remove_dir_all(&dir).ok();
    case
}

/// Runs one rung to its end time (or its instability) and measures it.
pub fn rung(tank: &Tank) -> Result<Rung, RunFailure> {
    let start = Instant::now();
    let mut sim = Simulation::try_new(tank_case(tank)?)?;
    let particles = (sim.state.fluid[0].len(), sim.state.fluid[1].len());
    let (layer, dx) = (ACROSS * ACROSS, tank.dx);
    let measure = |sim: &Simulation| {
        let top = layer_mean(&sim.state.fluid[0].pos.z, layer, true);
        let bottom = layer_mean(&sim.state.fluid[1].pos.z, layer, false);
        (0.5 * (top + bottom), (bottom - top) / dx)
    };
    let (z0, gap_start) = measure(&sim);
    let v_tol = tank.speed_tolerance();
    let (mut drift_max, mut max_speed, mut rms_speed) =
        (0.0f64, (0.0f64, 0.0f64), (0.0f64, 0.0f64));
    let (mut gas_below, mut liquid_above) = (0, 0);
    let (mut first_loss, mut first_fast) = (None, None);
    let mut unstable = None;
    let mut last = (z0, gap_start);
    while sim.state.time < tank.end_time - 1e-9 {
        if let Err(e) = sim.step() {
            unstable = Some(e.to_string());
            break;
        }
        let (l, g) = (speeds(&sim.state.fluid[0]), speeds(&sim.state.fluid[1]));
        max_speed = (max_speed.0.max(l.0), max_speed.1.max(g.0));
        rms_speed = (rms_speed.0.max(l.1), rms_speed.1.max(g.1));
        if first_fast.is_none() && l.0.max(g.0) >= v_tol {
            first_fast = Some(sim.state.time);
        }
        if first_loss.is_none() && sim.state.deleted.iter().any(|&d| d > 0) {
            first_loss = Some(sim.state.time);
        }
        if sim.state.fluid.iter().any(|f| f.len() < layer) {
            continue;
        }
        last = measure(&sim);
        drift_max = drift_max.max((last.0 - z0).abs() / dx);
        let count = |z: &[f64], f: &dyn Fn(f64) -> bool| z.iter().filter(|&&z| f(z)).count();
        gas_below = gas_below.max(count(&sim.state.fluid[1].pos.z, &|z| z < z0 - dx));
        liquid_above = liquid_above.max(count(&sim.state.fluid[0].pos.z, &|z| z > z0 + dx));
    }
    Ok(Rung {
        tank: tank.clone(),
        particles,
        reached: sim.state.time,
        unstable,
        deleted: (sim.state.deleted[0], sim.state.deleted[1]),
        first_loss,
        first_fast,
        drift_max,
        drift_end: (last.0 - z0) / dx,
        gap_start,
        gap_end: last.1,
        max_speed,
        rms_speed,
        gas_below,
        liquid_above,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// The runs of a set: (ratio, liquid density, mode, simulated seconds).
pub fn runs(set: Set) -> Vec<(f64, f64, Mode, f64)> {
    match set {
        Set::Quick => vec![
            (1000.0, 1000.0, Mode::SphDem, 0.5),
            (7000.0, 7000.0, Mode::SphDem, 1.0),
            (7000.0, 7000.0, Mode::PureSph, 0.25),
        ],
        Set::Full => RUNGS
            .iter()
            .flat_map(|&(r, l)| [(r, l, Mode::SphDem, 1.0), (r, l, Mode::PureSph, 1.0)])
            .collect(),
    }
}

/// The full set's longer run of the top rung (s).
pub const LONG_RUN: f64 = 3.0;

/// The cases of `set`, named: every rung of [`runs`] and, in the full set,
/// the long run.
pub fn cases(set: Set) -> Result<NamedCases, RunFailure> {
    let mut tanks: Vec<Tank> = runs(set)
        .into_iter()
        .map(|(ratio, liquid, mode, end)| Tank::new(ratio, liquid, mode, end))
        .collect();
    if set == Set::Full {
        let (ratio, liquid) = RUNGS[RUNGS.len() - 1];
        tanks.push(Tank::new(ratio, liquid, Mode::SphDem, LONG_RUN));
    }
    tanks
        .iter()
        .map(|t| {
            let name = format!(
                "density-ratio-{}-{}-{}s",
                t.mode.coupling(),
                t.ratio,
                t.end_time
            );
            Ok((name, tank_case(t)?))
        })
        .collect()
}
