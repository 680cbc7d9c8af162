//! `sphdem check`: a case's particles, interactions, sources and time-step
//! limits, without running it.

use super::{Failure, check_size, load};
use clap::Args;
use sphdem::case::{Case, Scheme, TimeStep};
use sphdem::decomposition::{Slabs, halo_depth, layer_counts};
use sphdem::physics::phase::PhaseProps;
use sphdem::run;
use sphdem::simulation::Simulation;
use std::path::{Path, PathBuf};

#[derive(Args)]
pub struct CheckArgs {
    /// The case file (TOML) to check.
    case: PathBuf,
    /// Override a key, as for `run`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Set the case up even if its estimated memory exceeds what is free.
    #[arg(long)]
    no_memory_check: bool,
    /// Also plan the case's domain decomposition over these rank counts
    /// (slabs of whole layers of cells across x, y and z, balanced by
    /// particle count): each rank's load and halo, for the cost model of a
    /// run over several processes.
    #[arg(long, value_delimiter = ',', value_name = "N,...")]
    ranks: Vec<usize>,
}

pub fn check(a: CheckArgs) -> Result<(), Failure> {
    if let Some(&bad) = a.ranks.iter().find(|&&r| r == 0) {
        return Err(Failure::BadInput(format!(
            "--ranks: {bad} ranks: each count must be at least 1"
        )));
    }
    report(&a.case, &a.set, a.no_memory_check, &a.ranks)
}

fn report(path: &Path, set: &[String], unchecked: bool, ranks: &[usize]) -> Result<(), Failure> {
    let c = load(path, set)?;
    check_size(path, &c, unchecked)?;
    let fixed = match c.simulation.dt {
        TimeStep::Fixed(dt) => Some(dt),
        TimeStep::Auto(_) => None,
    };
    let gmag = c.simulation.gravity_norm();
    let sim = Simulation::try_new(c)
        .map_err(|m| Failure::BadInput(format!("{}: {m}", path.display())))?;
    println!(
        "{}: valid ({:?} scheme)",
        path.display(),
        sim.case.simulation.scheme
    );
    for (p, f) in sim.setup.props.iter().zip(&sim.state.fluid) {
        println!(
            "  phase {:12} {:>9} particles  mass {:.4e} kg",
            p.name,
            f.len(),
            p.mass
        );
    }
    println!(
        "  boundary           {:>9} particles",
        sim.state.boundary.len()
    );
    for (p, f) in sim.setup.props.iter().zip(&sim.state.fluid) {
        if let (Some(t), Some((mean, _))) = (&f.tracer, sphdem::mixing::spread(f)) {
            let marked = t.iter().filter(|&&c| c != 0.0).count();
            println!(
                "  tracer of {:12} {marked:>7} particles marked, mean {mean:.4e}",
                p.name
            );
        }
    }
    if let Some(m) = &sim.case.mixing {
        let a = sim.case.phase_index(&m.phase).expect("checked phase name");
        let readings: Vec<String> = m
            .probes
            .iter()
            .map(|&q| {
                let c = sphdem::mixing::probe(&sim.state.fluid[a], q, sim.case.kernel.h);
                format!("{:.4}", c.unwrap_or(f64::NAN))
            })
            .collect();
        println!(
            "  mixing probes ({}, band +-{} %): read {} at the start",
            m.phase,
            100.0 * m.band,
            readings.join(", ")
        );
    }
    let n = sim.setup.props.len();
    for a in 0..n {
        for b in a + 1..n {
            println!(
                "  {} - {}: {:?}",
                sim.setup.props[a].name,
                sim.setup.props[b].name,
                sim.setup.interactions.table[a][b]
            );
        }
    }
    for line in run::source_report(&sim) {
        println!("  {line}");
    }
    let jets = run::nozzle_jets(&sim);
    if !jets.is_empty() {
        println!("  nozzles (J and the Banks-Chandrasekhara depth per jet, along its axis):");
        for row in run::nozzle_table(&jets) {
            println!("    {row}");
        }
    }
    println!(
        "  neighbours per fluid particle: {:.1}",
        sim.mean_neighbours()
    );
    let stable = print_limits(&sim, fixed);
    print_warnings(&sim, &jets, fixed, stable, gmag);
    let threads = rayon::current_num_threads();
    let length = run::run_length(&sim, threads)
        .map_err(|m| Failure::BadInput(format!("{}: {m}", path.display())))?;
    println!(
        "  estimated at t = 0: {:.0} steps, {:.2e} fluid-particle-steps, about {} on {threads} threads (at {:.1} M fluid-particle-steps/s per thread)",
        length.steps,
        length.fluid_particle_steps,
        duration(length.wall_seconds),
        run::RATE_PER_THREAD * 1e-6
    );
    if length.wall_seconds > DAY {
        println!(
            "  warning: the run would take about {} here: a coarser spacing or a shorter end_time first?",
            duration(length.wall_seconds)
        );
    }
    print_decompositions(&sim, ranks);
    Ok(())
}

/// The slabs across each axis over each rank count: loads, balance and
/// halo (the layers within h of a slab's faces).
fn print_decompositions(sim: &Simulation, ranks: &[usize]) {
    if ranks.is_empty() {
        return;
    }
    let grid = &sim.setup.grid;
    let h = sim.case.kernel.h;
    println!(
        "  decomposition (slabs of whole layers of cells across an axis, balanced by particle count; a run cuts across x):"
    );
    for (axis, name) in ["x", "y", "z"].iter().enumerate() {
        let counts = layer_counts(grid, &sim.state.fluid, axis);
        let total: u64 = counts.iter().sum();
        let halo = halo_depth(grid, h, axis);
        println!(
            "    across {name}: {} layers of {:.4} m, {halo} of halo each side",
            grid.cells_along(axis),
            grid.cell_size(axis)
        );
        for &n in ranks {
            let slabs = Slabs::balance(&counts, n, halo, grid.periodic(axis));
            let loads = slabs.loads(&counts);
            let received = slabs.halo_particles(&counts);
            println!(
                "    {n:>6} ranks: {}-{} particles a rank (imbalance {:.3}), halo {}-{} a rank, {:.1} % of all",
                loads.iter().min().expect("a rank"),
                loads.iter().max().expect("a rank"),
                slabs.imbalance(&counts),
                received.iter().min().expect("a rank"),
                received.iter().max().expect("a rank"),
                100.0 * received.iter().sum::<u64>() as f64 / total.max(1) as f64
            );
        }
    }
}

const DAY: f64 = 86_400.0;

/// Seconds in the largest unit that keeps them readable.
fn duration(secs: f64) -> String {
    match secs {
        s if s < 120.0 => format!("{s:.0} s"),
        s if s < 7_200.0 => format!("{:.0} min", s / 60.0),
        s if s < 2.0 * DAY => format!("{:.1} h", s / 3_600.0),
        s if s < 730.0 * DAY => format!("{:.0} days", s / DAY),
        s => format!("{:.1e} years", s / (365.25 * DAY)),
    }
}

/// The time-step limits at t = 0 and the one that binds; returns it. With a
/// fixed dt, the DEM sub-steps it takes.
fn print_limits(sim: &Simulation, fixed: Option<f64>) -> f64 {
    let l = sim.limits();
    let (stable, binding) = l.stable_dt();
    println!("  time-step limits at t = 0 (s):");
    println!(
        "    CFL      {:.3e}  (cfl {} x h_s / (c + |v|max), h_s = {:.4e} m, c = {:.4} m/s, |v|max = {:.4} m/s with the jets)",
        l.cfl_factor * l.cfl,
        l.cfl_factor,
        l.hs,
        l.sound_speed,
        l.flow_speed
    );
    let part = |v: f64| {
        if v > 0.0 {
            format!("{:.3e}", l.cfl_factor * l.hs / v)
        } else {
            "none".to_string()
        }
    };
    println!(
        "      of which sound speed {}  (cfl x h_s / c), jet and flow speed {}  (cfl x h_s / |v|max)",
        part(l.sound_speed),
        part(l.flow_speed)
    );
    println!("    force    {:.3e}", l.cfl_factor * l.force);
    println!("    viscous  {:.3e}", l.viscous);
    println!("    surface  {:.3e}", l.surface_tension);
    if let Some(c) = &sim.setup.contact {
        println!(
            "    DEM reach {:.3e}  ((h - 2 r) / (2 |v|max): the contact list covers the step)",
            l.dem_reach
        );
        let step = fixed.unwrap_or(stable);
        let sub = l.dem_contact / sim.case.dem.steps_per_contact;
        println!(
            "    DEM contact {:.3e}  (Hertz duration at twice the top speed, contact distance {:.4} m; sub-stepped, it does not limit dt): {} sub-steps of {:.3e} s per step",
            l.dem_contact,
            c.reach,
            (step / sub).ceil().max(1.0),
            sub
        );
        for p in c.pairs() {
            let name = |k: usize| &sim.case.phases[p.phases[k]].name;
            println!(
                "      {}-{}: K = {:.3e} N/m^1.5, damping {:.3e} N s/m^1.25, friction {}",
                name(0),
                name(1),
                p.law.stiffness,
                p.law.damping,
                p.law.friction
            );
        }
    }
    println!("    binding: {binding}, {stable:.3e}");
    stable
}

/// A sound speed too low for the flow, a nozzle that misses the bath, and
/// a fixed dt above a limit.
fn print_warnings(
    sim: &Simulation,
    jets: &[run::NozzleJet],
    fixed: Option<f64>,
    stable: f64,
    gmag: f64,
) {
    // Flow speeds the weakly compressible model must stay well below.
    let height: f64 = sim
        .case
        .blocks
        .iter()
        .map(|b| b.max[2] - sim.case.domain.min[2])
        .fold(0.0, f64::max);
    let u_est = (2.0 * gmag * height).sqrt();
    for p in &sim.setup.props {
        let c0 = p.eos.sound_speed();
        if u_est > 0.0 && c0 < 10.0 * u_est {
            println!(
                "  warning: phase {} sound speed {c0:.3} m/s is below 10 x the free-fall speed {u_est:.3} m/s: density errors above 1 %",
                p.name
            );
        }
    }
    for w in run::nozzle_warnings(sim, jets) {
        println!("  warning: {w}");
    }
    for w in run::surface_tension_warnings(sim) {
        println!("  warning: {w}");
    }
    for w in hydrostatic_warnings(&sim.case, &sim.setup.props) {
        println!("  warning: {w}");
    }
    let completes = sim.setup.props.iter().any(|p| !p.completion.is_empty());
    if sim.case.dem.density_completion && !completes {
        println!(
            "  warning: dem.density_completion does nothing here: it acts in the thesis scheme's density sum, on a phase with a heavier DEM partner (wcsph evolves density by continuity)"
        );
    }
    if sim.case.simulation.clamp_density && sim.case.simulation.scheme != Scheme::Thesis {
        println!(
            "  warning: simulation.clamp_density does nothing here: it acts in the thesis scheme's density sum (wcsph evolves density by continuity)"
        );
    }
    let warnings = run::dt_warnings(sim);
    for w in &warnings {
        println!("  warning: {w}");
    }
    match fixed {
        Some(dt) if warnings.is_empty() => {
            println!(
                "  fixed dt = {dt:.3e} s respects every limit ({:.2}x the binding one)",
                dt / stable
            )
        }
        Some(_) => {}
        None => println!("  dt = \"auto\": each step takes the binding limit"),
    }
}

/// `simulation.hydrostatic_split` where it does nothing, where its surface
/// map cannot follow the bath (a jet cavity), and its absence where a bath
/// is stirred from below alone (docs/validation.md, "Mixing time").
fn hydrostatic_warnings(case: &Case, props: &[PhaseProps]) -> Vec<String> {
    let s = &case.simulation;
    let split = props.iter().any(|p| p.hydrostatic.is_some());
    let mut out = Vec::new();
    if s.hydrostatic_split && !split {
        out.push(
            "simulation.hydrostatic_split does nothing here: it acts in wcsph, on liquids, with gravity along -z"
                .into(),
        );
    }
    if split && !case.lances.is_empty() {
        out.push(
            "simulation.hydrostatic_split with a lance: the surface map does not follow a jet cavity, which comes out about twice as deep as without it"
                .into(),
        );
    }
    let stirred = !case.tuyeres.is_empty() && case.lances.is_empty();
    if stirred && s.scheme == Scheme::Wcsph && s.gravity[2] < 0.0 && !s.hydrostatic_split {
        out.push(
            "a bath stirred from below without simulation.hydrostatic_split: settled under its own weight, it barely yields to the plumes (their water rose at a seventh of the speed with it)"
                .into(),
        );
    }
    out
}
