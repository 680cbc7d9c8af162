//! What a run reports about its case: the resolved settings, each
//! source's momentum flow and Banks-Chandrasekhara band, warnings on a
//! fixed dt.

use crate::case::TimeStep;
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
