//! What a run reports about its case: the resolved settings, each
//! source's momentum flow and Banks-Chandrasekhara band, warnings on a
//! fixed dt, the run's estimated length.

use crate::case::{Scheme, TimeStep};
use crate::simulation::Simulation;
use crate::sources;
use std::fmt::Write as _;

/// The resolved case, every default filled in: the thesis' settings file.
/// Derived figures (the lances' momentum flow and number) head it as comments.
pub fn resolved_settings(sim: &Simulation) -> String {
    let mut head = String::new();
    for line in source_report(sim) {
        writeln!(head, "# {line}").unwrap();
    }
    head + &sim.case.resolved_toml()
}

/// One line per source: rate, momentum flow M and, for a lance over a bath,
/// the momentum number J = M / (rho_l g h^3) and the Banks-Chandrasekhara
/// cavity depth band (K = 6.4 to 7.8).
pub fn source_report(sim: &Simulation) -> Vec<String> {
    let gmag = sim.case.simulation.gravity_norm();
    let n_lances = sim.case.lances.len();
    sim.state.emitters
        .iter()
        .enumerate()
        .map(|(k, (a, e))| {
            let name = if k < n_lances {
                format!("lance.{k}")
            } else {
                format!("tuyere.{}", k - n_lances)
            };
            let mut line = format!(
                "{name}: {} {:.1} particles/s at {:.3} m/s, momentum flow M = {:.4e} N",
                sim.case.phases[*a].name,
                e.particle_rate(),
                e.exit_speed(),
                e.momentum_flow()
            );
            if k < n_lances
                && let (Some(b), Some(level)) = (sim.state.bath_phase, sim.state.bath_level)
            {
                let h = e.tip_z() - level;
                let rho = sim.setup.props[b].rest_density;
                if h > 0.0 && gmag > 0.0 {
                    let b = sources::JetBand::new(e.momentum_flow(), rho, gmag, h, 1.0);
                    write!(
                        line,
                        ", height {h:.4} m over the still bath at {level:.4} m; as one vertical jet J = {:.4e}, Banks-Chandrasekhara depth {:.4}-{:.4} m (K = {}-{}; per nozzle: `sphdem check`)",
                        b.momentum_number, b.shallow, b.deep, sources::K_BAND.0, sources::K_BAND.1
                    )
                    .unwrap();
                }
            }
            line
        })
        .collect()
}

/// Warnings on a fixed dt above the stability limits at the current state,
/// one line each (empty with "auto" or a dt within every limit).
pub fn dt_warnings(sim: &Simulation) -> Vec<String> {
    let TimeStep::Fixed(dt) = sim.case.simulation.dt else {
        return Vec::new();
    };
    let limits = sim.limits();
    let exceeded = limits.exceeded(dt);
    let mut out: Vec<String> = exceeded
        .iter()
        .map(|(name, t, f)| {
            format!("the fixed dt = {dt:.3e} s exceeds the {name} limit {t:.3e} s ({f:.1}x)")
        })
        .collect();
    let worst = exceeded.iter().map(|e| e.2).fold(0.0, f64::max);
    let (stable, _) = limits.stable_dt();
    if worst >= 10.0 {
        out.push(format!(
            "dt is {worst:.0}x a stability limit: a dt an order of magnitude too large explodes the run (Young 2016); set simulation.dt to {:.2e} or \"auto\"",
            0.5 * stable
        ));
    } else if worst > 1.0 {
        out.push(format!(
            "expect the run to blow up: set simulation.dt to {:.2e} or \"auto\"",
            0.5 * stable
        ));
    }
    out
}

/// A wcsph phase with surface tension outside the range where the
/// curvature CSF was measured to hold a drop (`physics::surface`'s
/// `HOLDS_*`), one line per phase and reason.
pub fn surface_tension_warnings(sim: &Simulation) -> Vec<String> {
    use crate::physics::surface::{
        HOLDS_PARTICLE_OHNESORGE, HOLDS_STIFFNESS, HOLDS_SUPPORT, capillary_stiffness,
        particle_ohnesorge,
    };
    if sim.case.simulation.scheme != Scheme::Wcsph {
        return Vec::new();
    }
    let h = sim.case.kernel.h;
    let mut out = Vec::new();
    for p in sim.setup.props.iter().filter(|p| p.surface_tension > 0.0) {
        let (name, sigma, dx) = (&p.name, p.surface_tension, p.spacing());
        let see = "docs/validation.md, \"Where the curvature CSF holds\"";
        // A bound is met at equality (a case set right at it).
        if h < HOLDS_SUPPORT * dx * (1.0 - 1e-9) {
            out.push(format!(
                "phase {name}: kernel.h = {:.2} spacings is below the {HOLDS_SUPPORT} where surface tension was measured to hold a drop over the range (at 2.5 a drop at rest holds but a large swing sheds particles; {see})",
                h / dx
            ));
        }
        let oh = particle_ohnesorge(p.viscosity, p.rest_density, sigma, dx);
        if oh < HOLDS_PARTICLE_OHNESORGE * (1.0 - 1e-9) {
            out.push(format!(
                "phase {name}: viscosity {:.3e} Pa s gives mu / sqrt(rho sigma dx) = {oh:.3}, below the {HOLDS_PARTICLE_OHNESORGE} down to which surface tension was measured to hold a drop: its surface may shed particles; a spacing of {:.3e} m or less, or a viscosity of {:.3e} Pa s or more, brings it inside ({see})",
                p.viscosity,
                (p.viscosity / HOLDS_PARTICLE_OHNESORGE).powi(2) / (p.rest_density * sigma),
                HOLDS_PARTICLE_OHNESORGE * (p.rest_density * sigma * dx).sqrt()
            ));
        }
        let c0 = p.eos.sound_speed();
        let stiffness = capillary_stiffness(p.rest_density, c0, sigma, dx);
        if stiffness < HOLDS_STIFFNESS * (1.0 - 1e-9) {
            out.push(format!(
                "phase {name}: sound speed {c0:.3} m/s gives rho c0^2 dx / sigma = {stiffness:.0}, below the {HOLDS_STIFFNESS} down to which surface tension was measured to hold a drop; {:.3} m/s or more brings it inside ({see})",
                (HOLDS_STIFFNESS * sigma / (p.rest_density * dx)).sqrt()
            ));
        }
    }
    out
}

/// The most steps a run may take: far beyond any real case (the thesis'
/// converter takes 6,000 for its 3 s, `converter-steel` 23,000), short of
/// a clock that will not reach its end (`dt = 1e-300`).
pub const MAX_STEPS: f64 = 1e9;

/// Fluid-particle-steps per second per thread assumed for the wall-time
/// estimate: `converter-water` benches at 0.38-0.45 M on 2 threads here
/// (docs/performance.md).
pub const RATE_PER_THREAD: f64 = 0.2e6;

/// A run's length as seen at t = 0.
#[derive(Clone, Copy, Debug)]
pub struct Length {
    /// Steps to the end time at the fixed dt, or at the binding limit
    /// at t = 0 (`dt = "auto"`; a flow that speeds up takes more).
    pub steps: f64,
    /// Steps times the fluid particles at t = 0 (sources add more).
    pub fluid_particle_steps: f64,
    /// At [`RATE_PER_THREAD`] on `threads`.
    pub wall_seconds: f64,
}

/// The estimated length of `sim`'s run on `threads` threads, or why it is
/// refused: more than [`MAX_STEPS`] steps, naming the key to change.
pub fn run_length(sim: &Simulation, threads: usize) -> Result<Length, String> {
    let c = &sim.case.simulation;
    let remaining = (c.end_time - sim.state.time).max(0.0);
    let (dt, what) = match c.dt {
        TimeStep::Fixed(dt) => (
            dt,
            format!("key `simulation.dt`: the fixed dt = {dt:.3e} s"),
        ),
        TimeStep::Auto(_) => {
            let (stable, binding) = sim.limits().stable_dt();
            (
                stable,
                format!(
                    "key `simulation.end_time`: the binding time-step limit at t = 0, {binding} {stable:.3e} s,"
                ),
            )
        }
    };
    let steps = (remaining / dt).ceil();
    // NaN (end_time / dt undefined) is refused as well.
    if steps.is_nan() || steps > MAX_STEPS {
        return Err(format!(
            "{what} needs {steps:.1e} steps to end_time = {:.4} s, beyond the {MAX_STEPS:.0e} a run may take: the run would never end",
            c.end_time
        ));
    }
    let fluid_particle_steps = steps * sim.n_fluid() as f64;
    Ok(Length {
        steps,
        fluid_particle_steps,
        wall_seconds: fluid_particle_steps / (RATE_PER_THREAD * threads.max(1) as f64),
    })
}
