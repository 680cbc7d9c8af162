//! `sphdem bench`: steps a case without output and reports throughput.

use crate::config::Case;
use crate::simulation::Simulation;
use std::time::Instant;

pub struct BenchResult {
    pub case: String,
    pub threads: usize,
    pub particles: usize,
    pub boundary: usize,
    pub neighbours: f64,
    pub steps: u64,
    pub seconds: f64,
    pub steps_per_s: f64,
    pub fluid_particle_steps_per_s: f64,
    pub pair_interactions_per_s: f64,
    /// Neighbour search, density, forces, DEM, integration.
    pub stage_seconds: [f64; 5],
}

/// Rescales the spacing (and h with it) of every phase so the case holds
/// about `target` fluid particles; the geometry stays.
pub fn scale_to(case: &mut Case, target: usize) {
    let now = Simulation::count_block_particles(case) as f64;
    if now == 0.0 {
        return;
    }
    let f = (now / target as f64).cbrt();
    for p in &mut case.phases {
        p.spacing *= f;
        p.mass = p.mass.map(|m| m * f.powi(3));
    }
    case.kernel.h *= f;
    if let Some(s) = case.boundary.spacing.as_mut() {
        *s *= f;
    }
}

pub fn run(name: &str, case: Case, steps: u64) -> Result<BenchResult, String> {
    let mut sim = Simulation::try_new(case)?;
    sim.set_need_colour(false);
    let neighbours = sim.mean_neighbours();
    // One warm-up step: page faults and buffer growth are not the steady state.
    sim.step().ok();
    sim.timers = Default::default();
    let pairs0 = sim.pair_count;
    let mut fluid_steps = 0.0;
    let start = Instant::now();
    for _ in 0..steps {
        fluid_steps += sim.n_fluid() as f64;
        if let Err(e) = sim.step() {
            eprintln!("warning: {e}");
            break;
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    let t = &sim.timers;
    Ok(BenchResult {
        case: name.to_string(),
        threads: rayon::current_num_threads(),
        particles: sim.n_fluid(),
        boundary: sim.boundary.len(),
        neighbours,
        steps,
        seconds,
        steps_per_s: steps as f64 / seconds,
        fluid_particle_steps_per_s: fluid_steps / seconds,
        pair_interactions_per_s: (sim.pair_count - pairs0) as f64 / seconds,
        stage_seconds: [t.neighbours, t.density, t.forces, t.dem, t.integration]
            .map(|d| d.as_secs_f64()),
    })
}

pub const CSV_HEADER: &str = "case,threads,fluid_particles,boundary_particles,neighbours,steps,seconds,steps_per_s,fluid_particle_steps_per_s,pair_interactions_per_s,neighbour_s,density_s,forces_s,dem_s,integration_s";

impl BenchResult {
    pub fn csv_row(&self) -> String {
        let s = self.stage_seconds;
        format!(
            "{},{},{},{},{:.1},{},{:.4},{:.3},{:.0},{:.0},{:.4},{:.4},{:.4},{:.4},{:.4}",
            self.case,
            self.threads,
            self.particles,
            self.boundary,
            self.neighbours,
            self.steps,
            self.seconds,
            self.steps_per_s,
            self.fluid_particle_steps_per_s,
            self.pair_interactions_per_s,
            s[0],
            s[1],
            s[2],
            s[3],
            s[4]
        )
    }
}
