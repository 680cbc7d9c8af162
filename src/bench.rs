//! `sphdem bench`: steps a case without output and reports throughput,
//! the time of each stage, the time to write one snapshot and peak memory.

use crate::case::Case;
use crate::io::Format;
use crate::ranks::Ranks;
use crate::simulation::Simulation;
use std::path::Path;
use std::time::Instant;

/// Named benchmark cases: (name, example, fluid particles to rescale to,
/// overrides). The converter blows from the first step, so the measured
/// steps include the DEM interface, lance seeding and deletion.
pub const CASES: &[(&str, &str, Option<usize>, &[&str])] = &[
    (
        "converter-thesis",
        "converter-thesis",
        None,
        &["lance.0.start_time=0"],
    ),
    (
        "converter-1m",
        "converter-thesis",
        Some(1_000_000),
        &["lance.0.start_time=0"],
    ),
    ("dam-break", "dam-break", Some(200_000), &[]),
];

pub struct BenchResult {
    pub case: String,
    /// Processes (MPI ranks), each with `threads` threads.
    pub ranks: usize,
    pub threads: usize,
    /// Fluid particles per phase (name, count) at the end.
    pub phases: Vec<(String, usize)>,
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
    /// Writing one snapshot (every configured format), outside the step rate.
    pub output_seconds: f64,
    /// The same per format, each written on its own.
    pub output_by_format: Vec<(Format, f64)>,
    /// Peak resident memory of the process (Linux), bytes.
    pub peak_bytes: Option<u64>,
}

/// Rescales the spacing (and h with it) of every phase so the case holds
/// about `target` fluid particles; the geometry stays. A case started from
/// CSV rows cannot be rescaled.
pub fn scale_to(case: &mut Case, target: usize) -> Result<(), String> {
    if !case.initial.is_empty() {
        return Err(
            "--particles: a case started from [[initial]] CSV rows cannot be rescaled".into(),
        );
    }
    let now = crate::world::World::count_initial_particles(case) as f64;
    if now == 0.0 {
        return Ok(());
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
    Ok(())
}

/// Steps `case` `steps` times after one warm-up step, then writes one
/// snapshot into `scratch` (removed afterwards); over `ranks` (one process:
/// `Solo`), every rank steps and the figures are the run's (rank 0's clock
/// and stage times, the particles and pairs of every rank).
pub fn run(
    name: &str,
    case: Case,
    steps: u64,
    scratch: &Path,
    ranks: Box<dyn Ranks>,
) -> Result<BenchResult, String> {
    let mut sim = Simulation::try_new(case)?;
    sim.set_need_colour(false);
    let neighbours = sim.mean_neighbours();
    let ranks_n = ranks.size();
    sim.distribute(ranks);
    // One warm-up step: page faults and buffer growth are not the steady state.
    sim.step().ok();
    sim.timers = Default::default();
    let pairs0 = sim.state.pair_count;
    let mut fluid_steps = 0.0;
    let mut done = 0;
    let start = Instant::now();
    for _ in 0..steps {
        fluid_steps += sim.fluid_over_ranks() as f64;
        if let Err(e) = sim.step() {
            eprintln!("warning: stopped early: {e}");
            break;
        }
        done += 1;
    }
    let seconds = start.elapsed().as_secs_f64();
    let pairs = sim.sum_over_ranks(vec![sim.state.pair_count - pairs0])[0];
    let lens = sim.sum_over_ranks(sim.state.fluid.iter().map(|f| f.len() as u64).collect());
    // Over several ranks the snapshot is written from the particles
    // gathered to rank 0, as a run writes it.
    let root = sim.partition.as_ref().is_none_or(|p| p.rank() == 0);
    let whole = if ranks_n > 1 {
        sim.gather_fluid()
    } else {
        None
    };
    let local = whole.map(|w| sim.hold_whole(w));
    let mut output_by_format = Vec::new();
    for &f in sim.case.output.format.iter().filter(|_| root) {
        let seconds = time_snapshot(&sim, scratch, &[f]).map_err(|e| e.to_string())?;
        output_by_format.push((f, seconds));
    }
    if let Some(l) = local {
        sim.release_whole(l);
    }
    let output_seconds = output_by_format.iter().map(|&(_, s)| s).sum();
    let t = &sim.timers;
    Ok(BenchResult {
        case: name.to_string(),
        ranks: ranks_n,
        threads: rayon::current_num_threads(),
        phases: (sim.case.phases.iter())
            .zip(&lens)
            .map(|(p, &n)| (p.name.clone(), n as usize))
            .collect(),
        particles: lens.iter().sum::<u64>() as usize,
        boundary: sim.state.boundary.len(),
        neighbours,
        steps: done,
        seconds,
        steps_per_s: done as f64 / seconds,
        fluid_particle_steps_per_s: fluid_steps / seconds,
        pair_interactions_per_s: pairs as f64 / seconds,
        stage_seconds: [t.neighbours, t.density, t.forces, t.dem, t.integration]
            .map(|d| d.as_secs_f64()),
        output_seconds,
        output_by_format,
        peak_bytes: peak_resident_bytes(),
    })
}

fn time_snapshot(sim: &Simulation, scratch: &Path, formats: &[Format]) -> std::io::Result<f64> {
    let start = Instant::now();
    let result = crate::output::write_particles_as(sim, scratch, formats);
    let seconds = start.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(scratch);
    result.map(|_| seconds)
}

/// VmHWM of /proc/self/status; None where there is no procfs.
fn peak_resident_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

pub const CSV_HEADER: &str = "case,threads,fluid_particles,boundary_particles,phases,neighbours,steps,seconds,steps_per_s,fluid_particle_steps_per_s,pair_interactions_per_s,neighbour_s,density_s,forces_s,dem_s,integration_s,output_s,peak_bytes,bytes_per_particle";

impl BenchResult {
    pub fn phase_list(&self) -> String {
        let parts: Vec<String> = self
            .phases
            .iter()
            .map(|(n, c)| format!("{n} {c}"))
            .collect();
        parts.join(", ")
    }

    pub fn bytes_per_particle(&self) -> Option<f64> {
        self.peak_bytes
            .map(|b| b as f64 / (self.particles + self.boundary) as f64)
    }

    pub fn csv_row(&self) -> String {
        let s = self.stage_seconds;
        let phases: Vec<String> = self
            .phases
            .iter()
            .map(|(n, c)| format!("{n}:{c}"))
            .collect();
        format!(
            "{},{},{},{},{},{:.1},{},{:.4},{:.3},{:.0},{:.0},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4},{},{}",
            self.case,
            self.threads,
            self.particles,
            self.boundary,
            phases.join(" "),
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
            s[4],
            self.output_seconds,
            self.peak_bytes.map_or(String::new(), |b| b.to_string()),
            self.bytes_per_particle()
                .map_or(String::new(), |b| format!("{b:.0}")),
        )
    }
}
