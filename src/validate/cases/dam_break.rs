//! The dam break against Martin & Moyce's surge front.

use super::{RunFailure, example, step};
use crate::case::Case;
use crate::simulation::Simulation;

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
/// The delay of the experiment's gate release in T: published comparisons
/// shift the simulated T by about +0.175 (`shared/reference/validation.md`,
/// case 1), i.e. compare the experiment at T with the simulation at T -
/// 0.175.
pub const GATE_DELAY: f64 = 0.175;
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
    /// The same with the experiment's gate delay: the front at T -
    /// [`GATE_DELAY`] against the experiment at T.
    pub error_delayed: f64,
    pub deleted: u64,
}

/// One dam break: particles across the base, the scheme ("wcsph" or
/// "thesis") and Monaghan's alpha (the example's 0.05; 0 is the thesis
/// scheme as written).
#[derive(Clone, Copy, Debug)]
pub struct DamBreakRun {
    pub across: usize,
    pub scheme: &'static str,
    pub alpha: f64,
}

impl DamBreakRun {
    /// The scheme and, where it is not the scheme's own, alpha.
    pub fn label(&self) -> String {
        match (self.scheme, self.alpha) {
            ("thesis", a) if a > 0.0 => format!("thesis with alpha {a}"),
            (s, _) => s.to_string(),
        }
    }
    /// The name of its case file.
    pub fn name(&self) -> String {
        match (self.scheme, self.alpha) {
            ("thesis", a) if a > 0.0 => format!("dam-break-thesis-alpha{a}-{}", self.across),
            (s, _) => format!("dam-break-{s}-{}", self.across),
        }
    }
}

/// The `dam-break` example (a = 57.15 mm, 20 particles across, periodic
/// slab) at `run.across` particles across the base (spacing and h scaled
/// together), in its scheme with its alpha.
pub fn dam_break_case(run: DamBreakRun) -> Case {
    let DamBreakRun {
        across,
        scheme,
        alpha,
    } = run;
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
        format!("simulation.artificial_viscosity={alpha}"),
        format!("phase.0.spacing={dx}"),
        format!("kernel.h={}", base.kernel.h * f),
    ]);
    example("dam-break", &sets)
}

/// Runs [`dam_break_case`]. The front: the furthest particle with
/// z < 0.2 a, plus half a spacing.
pub fn dam_break(run: DamBreakRun) -> Result<DamBreak, RunFailure> {
    let case = dam_break_case(run);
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
    // The tracked front at T, linear between steps.
    let at = |t: f64| {
        let k = track
            .iter()
            .position(|p| p.0 >= t)
            .expect("tracked to T = 3.05");
        let (t0, z0) = if k == 0 { (0.0, 1.0) } else { track[k - 1] };
        let (t1, z1) = track[k];
        z0 + (z1 - z0) * (t - t0) / (t1 - t0)
    };
    let mut compared = vec![];
    let (mut err, mut delayed) = (0.0, 0.0);
    for &(t, z) in &MARTIN_MOYCE[MARTIN_MOYCE_COMPARED] {
        let sim_z = at(t);
        err += (sim_z - z).abs() / z;
        delayed += (at(t - GATE_DELAY) - z).abs() / z;
        compared.push((t, z, sim_z));
    }
    Ok(DamBreak {
        particles_across: run.across,
        scheme: run.label(),
        particles,
        track,
        error: err / compared.len() as f64,
        error_delayed: delayed / compared.len() as f64,
        compared,
        deleted: sim.state.deleted[0],
    })
}
