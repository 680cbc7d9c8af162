//! The checks the types cannot express. Each table checks itself (its
//! `check` method, in its own file); this file runs them in order and adds
//! the checks across tables: phase names that must exist, a fill that needs
//! a vessel, a lance height that needs a bath.

use super::{Case, PairModel, PhaseKind, Shape};

/// The key path (e.g. ["phase", "0", "viscosity"]) and message of a problem.
pub type Invalid = (Vec<String>, String);

pub(super) fn key(parts: &[&str]) -> Vec<String> {
    parts.iter().map(|s| s.to_string()).collect()
}

/// `Err` of the key `parts` and `message`.
pub(super) fn bad(parts: &[&str], message: String) -> Result<(), Invalid> {
    Err((key(parts), message))
}

/// `r` with its key (relative to a table) prefixed by the table's path.
pub(super) fn within(table: &[&str], r: Result<(), Invalid>) -> Result<(), Invalid> {
    r.map_err(|(rest, msg)| {
        let mut path = key(table);
        path.extend(rest);
        (path, msg)
    })
}

/// The first problem of the case: every table's own checks, then those
/// across tables.
pub fn check(c: &Case) -> Result<(), Invalid> {
    c.simulation.check()?;
    c.output.check_checkpoints()?;
    let h = c.kernel.h;
    c.kernel.check()?;
    c.domain.check(h)?;
    check_phases(c, h)?;
    for (i, b) in c.blocks.iter().enumerate() {
        known(c, &["block", &i.to_string(), "phase"], &b.phase)?;
        b.check(i, &c.domain)?;
    }
    c.dem.check()?;
    for (i, it) in c.interactions.iter().enumerate() {
        let path = ["interaction", &i.to_string(), "phases"];
        for name in &it.phases {
            known(c, &path, name)?;
        }
        if it.phases[0] == it.phases[1] {
            return bad(
                &path,
                "a phase always sums itself by SPH: name two different phases".into(),
            );
        }
        it.check(i, &c.dem)?;
        if it.model == PairModel::Dispersed {
            let kinds: Vec<PhaseKind> = (it.phases.iter())
                .filter_map(|n| c.phases.iter().find(|p| &p.name == n).map(|p| p.kind))
                .collect();
            if !(kinds.contains(&PhaseKind::Gas) && kinds.contains(&PhaseKind::Liquid)) {
                return bad(
                    &["interaction", &i.to_string(), "model"],
                    "\"dispersed\" puts a gas as bubbles into a liquid: name one gas and one liquid".into(),
                );
            }
        }
    }
    check_starts(c)?;
    check_sources(c)?;
    check_settling(c)?;
    check_tracers(c)?;
    c.boundary.check(h)?;
    for name in c.output.phases.iter().flatten() {
        if name != "boundary" && c.phase_index(name).is_none() {
            return bad(
                &["output", "phases"],
                format!(
                    "unknown phase `{name}` (phases: {}, boundary)",
                    phase_names(c)
                ),
            );
        }
    }
    Ok(())
}

/// At least one phase, each with a usable name of its own, each checked.
fn check_phases(c: &Case, h: f64) -> Result<(), Invalid> {
    if c.phases.is_empty() {
        return bad(&["phase"], "at least one [[phase]] is needed".into());
    }
    for (i, p) in c.phases.iter().enumerate() {
        p.check_name(i)?;
        if c.phases[..i].iter().any(|q| q.name == p.name) {
            return bad(
                &["phase", &i.to_string(), "name"],
                format!("phase `{}` is defined twice", p.name),
            );
        }
        p.check(i, h)?;
    }
    Ok(())
}

/// A source blows gas: seeding a liquid at jet speed is no model sphdem has
/// (its walls, contacts and measures take the seeded phase for a gas).
fn gas(c: &Case, path: &[&str], name: &str) -> Result<(), Invalid> {
    match c.phases.iter().find(|p| p.name == name) {
        Some(p) if p.kind == PhaseKind::Liquid => bad(
            path,
            format!("`{name}` is a liquid: a lance or tuyere blows a gas phase (kind = \"gas\")"),
        ),
        _ => Ok(()),
    }
}

/// The most particles one exit disc may hold: its seeding order is built
/// point by point (quadratic), and a nozzle of 1000 m at 0.05 m (3e8
/// points) never finished (issue 17). Real nozzles hold 1-200.
pub const MAX_EXIT_POINTS: f64 = 10_000.0;

/// A nozzle whose exit disc holds more than [`MAX_EXIT_POINTS`] particles
/// of the phase it seeds.
fn exit_points(c: &Case, path: &[&str], name: &str, diameter: f64) -> Result<(), Invalid> {
    let Some(p) = c.phases.iter().find(|p| p.name == name) else {
        return Ok(());
    };
    let points = 0.25 * std::f64::consts::PI * (diameter / p.spacing).powi(2);
    if points > MAX_EXIT_POINTS {
        return bad(
            path,
            format!(
                "{diameter} m at `{name}`'s spacing {} m puts about {points:.3e} particles on the exit, more than {MAX_EXIT_POINTS:.0}: a nozzle that wide is a boundary inflow, not a nozzle",
                p.spacing
            ),
        );
    }
    Ok(())
}

/// No two blocks share a volume: their particles would double the mass
/// there, and co-located particles move together forever (issue 17).
fn check_block_overlaps(c: &Case) -> Result<(), Invalid> {
    for (j, b) in c.blocks.iter().enumerate() {
        for (i, a) in c.blocks[..j].iter().enumerate() {
            if (0..3).all(|k| a.min[k].max(b.min[k]) < a.max[k].min(b.max[k])) {
                return bad(
                    &["block", &j.to_string()],
                    format!(
                        "overlaps block {i} (`{}` from {:?} to {:?}): the particles there would double its mass; make the blocks meet, not overlap",
                        a.phase, a.min, a.max
                    ),
                );
            }
        }
    }
    Ok(())
}

/// `[[initial]]` and `[[fill]]` name known phases; a fill needs a vessel.
fn check_starts(c: &Case) -> Result<(), Invalid> {
    check_block_overlaps(c)?;
    for (i, init) in c.initial.iter().enumerate() {
        known(c, &["initial", &i.to_string(), "phase"], &init.phase)?;
    }
    for (i, f) in c.fills.iter().enumerate() {
        let idx = i.to_string();
        known(c, &["fill", &idx, "phase"], &f.phase)?;
        if !f.height.is_finite() {
            return bad(&["fill", &idx, "height"], "must be finite".into());
        }
        if let Some(from) = f.from
            && !(from.is_finite() && from < f.height)
        {
            return bad(
                &["fill", &idx, "from"],
                format!("must lie below the fill's height {}, got {from}", f.height),
            );
        }
        // A block inside the filled height (and, in a box, inside the box)
        // would double the mass there.
        let from = f.from.unwrap_or(f64::MIN);
        let in_box = |b: &super::BlockCfg| {
            c.boundary.shape != Shape::Box
                || (0..2).all(|k| b.min[k].max(c.boundary.min[k]) < b.max[k].min(c.boundary.max[k]))
        };
        if let Some(j) = c
            .blocks
            .iter()
            .position(|b| b.min[2].max(from) < b.max[2].min(f.height) && in_box(b))
        {
            return bad(
                &["fill", &idx],
                format!(
                    "fills the vessel up to {} m where block {j} already holds particles: the mass there would be doubled; set the fill's `from` above the block, or drop one",
                    f.height
                ),
            );
        }
        if c.boundary.shape == Shape::None {
            return bad(
                &["fill", &idx],
                "fills the vessel: needs boundary.shape = \"box\", \"converter\" or \"drum\""
                    .into(),
            );
        }
    }
    Ok(())
}

/// Each lance and tuyere checked and seeding a known phase; a lance height
/// above the bath needs a liquid.
fn check_sources(c: &Case) -> Result<(), Invalid> {
    for (i, l) in c.lances.iter().enumerate() {
        let idx = i.to_string();
        within(&["lance", &idx], l.check())?;
        known(c, &["lance", &idx, "phase"], &l.phase)?;
        gas(c, &["lance", &idx, "phase"], &l.phase)?;
        exit_points(
            c,
            &["lance", &idx, "nozzle_diameter"],
            &l.phase,
            l.nozzle_diameter,
        )?;
    }
    for (i, t) in c.tuyeres.iter().enumerate() {
        let idx = i.to_string();
        within(&["tuyere", &idx], t.check())?;
        known(c, &["tuyere", &idx, "phase"], &t.phase)?;
        gas(c, &["tuyere", &idx, "phase"], &t.phase)?;
        exit_points(c, &["tuyere", &idx, "diameter"], &t.phase, t.diameter)?;
    }
    if c.lances.iter().any(|l| l.height.is_some())
        && !c.phases.iter().any(|p| p.kind == PhaseKind::Liquid)
    {
        return bad(
            &["lance", "0", "height"],
            "a height above the still bath needs a liquid phase: give tip_z instead".into(),
        );
    }
    Ok(())
}

/// The settling stage ends before the run, and before any source starts:
/// its drag would brake the jet.
fn check_settling(c: &Case) -> Result<(), Invalid> {
    let Some(s) = &c.settling else { return Ok(()) };
    s.check(c.simulation.end_time)?;
    let lances = (c.lances.iter().enumerate()).map(|(k, l)| ("lance", k, l.start_time));
    let tuyeres = (c.tuyeres.iter().enumerate()).map(|(k, t)| ("tuyere", k, t.start_time));
    for (table, index, start) in lances.chain(tuyeres) {
        if start < s.until {
            return bad(
                &[table, &index.to_string(), "start_time"],
                format!(
                    "starts at {start} s, inside the settling stage (settling.until = {} s), whose drag would brake its jet: start it at settling.until or later",
                    s.until
                ),
            );
        }
    }
    Ok(())
}

/// Each tracer box names a phase, lies in the domain and enters within the
/// run; the probes read a phase that carries a tracer.
fn check_tracers(c: &Case) -> Result<(), Invalid> {
    for (i, t) in c.tracers.iter().enumerate() {
        known(c, &["tracer", &i.to_string(), "phase"], &t.phase)?;
        t.check(i, &c.domain, c.simulation.end_time)?;
    }
    if let Some(m) = &c.mixing {
        known(c, &["mixing", "phase"], &m.phase)?;
        if !c.carries_tracer(&m.phase) {
            return bad(
                &["mixing", "phase"],
                format!(
                    "`{}` carries no tracer: add a [[tracer]] table for it (the region the pulse starts in)",
                    m.phase
                ),
            );
        }
        m.check(&c.domain)?;
    }
    Ok(())
}

/// The phase `name`, at key `path`, is one of the case's.
fn known(c: &Case, path: &[&str], name: &str) -> Result<(), Invalid> {
    if c.phase_index(name).is_none() {
        return bad(
            path,
            format!("unknown phase `{name}` (phases: {})", phase_names(c)),
        );
    }
    Ok(())
}

fn phase_names(c: &Case) -> String {
    let names: Vec<_> = c.phases.iter().map(|p| p.name.as_str()).collect();
    names.join(", ")
}

#[cfg(test)]
mod tests {
    use crate::case::{Override, parse_settings};

    /// Every table in use: two phases, a block, a fill of a box, a lance, a
    /// tuyere, an interaction override, the output's phases.
    const CASE: &str = r#"
[simulation]
end_time = 0.1
output_interval = 0.05
[kernel]
h = 0.025
[domain]
min = [0.0, 0.0, 0.0]
max = [0.2, 0.2, 0.4]
periodic = ["x"]
[[phase]]
name = "water"
rest_density = 1000.0
spacing = 0.01
sound_speed = 20.0
[[phase]]
name = "air"
kind = "gas"
rest_density = 1.2
spacing = 0.01
eos = "ideal-gas"
stiffness = 400.0
[[block]]
phase = "water"
min = [0.0, 0.0, 0.0]
max = [0.2, 0.2, 0.05]
[[fill]]
phase = "water"
height = 0.1
from = 0.05
[[interaction]]
phases = ["water", "air"]
model = "dem"
[[lance]]
phase = "air"
height = 0.1
nozzles = 1
nozzle_circle_radius = 0.0
nozzle_diameter = 0.01
speed = 10.0
[[tuyere]]
phase = "air"
position = [0.1, 0.1, 0.0]
diameter = 0.01
speed = 1.0
[boundary]
shape = "box"
min = [0.0, 0.0, 0.0]
max = [0.2, 0.2, 0.4]
[output]
phases = ["water", "boundary"]
"#;

    /// The key the check names for the case with `set` applied, if any.
    fn fault(set: &str) -> Option<String> {
        let overrides = [Override::parse(set).unwrap()];
        parse_settings("case.toml", CASE, &overrides)
            .err()
            .map(|e| e.key)
    }

    /// A pair's contact constants belong to a DEM pair only.
    #[test]
    fn contact_constants_on_a_pair_that_is_not_dem_are_refused() {
        let text = CASE.replace("model = \"dem\"", "model = \"sph\"\nfriction = 0.0");
        let e = parse_settings("case.toml", &text, &[]).unwrap_err();
        assert_eq!(e.key, "interaction.0.friction", "{}", e.message);
        assert!(
            e.message.contains("only to model = \"dem\""),
            "{}",
            e.message
        );
    }

    #[test]
    fn a_complete_case_passes() {
        parse_settings("case.toml", CASE, &[]).unwrap();
    }

    /// Each check names the key at fault, table by table.
    #[test]
    fn each_check_names_its_key() {
        for (set, key) in [
            ("simulation.end_time=0.0", "simulation.end_time"),
            (
                "simulation.output_interval=-1.0",
                "simulation.output_interval",
            ),
            ("simulation.cfl=1.5", "simulation.cfl"),
            ("simulation.dt=0.0", "simulation.dt"),
            ("simulation.gravity=[0.0, 0.0, nan]", "simulation.gravity"),
            (
                "simulation.density_diffusion=2.0",
                "simulation.density_diffusion",
            ),
            (
                "simulation.artificial_viscosity=-0.1",
                "simulation.artificial_viscosity",
            ),
            ("simulation.max_speed=0.0", "simulation.max_speed"),
            (
                "output.checkpoint_interval=-1.0",
                "output.checkpoint_interval",
            ),
            ("output.splash_height=0.0", "output.splash_height"),
            ("fill.0.from=1.0e3", "fill.0.from"),
            // The fill below the block's top doubles the water there.
            ("fill.0.from=0.0", "fill.0"),
            ("kernel.h=0.0", "kernel.h"),
            ("domain.max=[0.2, 0.2, -1.0]", "domain.max"),
            ("domain.max=[0.06, 0.2, 0.4]", "domain.periodic"),
            ("phase.1.name=\"water\"", "phase.1.name"),
            ("phase.0.name=\"boundary\"", "phase.0.name"),
            ("phase.0.rest_density=0.0", "phase.0.rest_density"),
            ("phase.0.spacing=-0.01", "phase.0.spacing"),
            ("phase.0.spacing=0.03", "kernel.h"),
            ("phase.0.mass=0.0", "phase.0.mass"),
            ("phase.0.sound_speed=0.0", "phase.0.sound_speed"),
            ("phase.0.gamma=0.5", "phase.0.gamma"),
            ("phase.1.stiffness=0.0", "phase.1.stiffness"),
            ("phase.0.viscosity=-1.0", "phase.0.viscosity"),
            ("phase.0.surface_tension=-1.0", "phase.0.surface_tension"),
            (
                "phase.0.surface_threshold=-1.0",
                "phase.0.surface_threshold",
            ),
            ("block.0.phase=\"oil\"", "block.0.phase"),
            ("block.0.max=[0.2, 0.2, 0.0]", "block.0.max"),
            ("block.0.min=[-0.1, 0.0, 0.0]", "block.0.min"),
            ("dem.radius_factor=0.6", "dem.radius_factor"),
            ("dem.stiffness=0.0", "dem.stiffness"),
            ("dem.damping=-1.0", "dem.damping"),
            ("dem.friction=-1.0", "dem.friction"),
            ("dem.steps_per_contact=0.5", "dem.steps_per_contact"),
            (
                "interaction.0.phases=[\"water\", \"oil\"]",
                "interaction.0.phases",
            ),
            (
                "interaction.0.phases=[\"air\", \"air\"]",
                "interaction.0.phases",
            ),
            ("interaction.0.friction=-0.5", "interaction.0.friction"),
            ("interaction.0.stiffness=0.0", "interaction.0.stiffness"),
            ("fill.0.phase=\"oil\"", "fill.0.phase"),
            ("fill.0.height=inf", "fill.0.height"),
            ("boundary.shape=\"none\"", "fill.0"),
            ("lance.0.speed=-1.0", "lance.0.speed"),
            ("lance.0.phase=\"oil\"", "lance.0.phase"),
            ("tuyere.0.diameter=0.0", "tuyere.0.diameter"),
            ("tuyere.0.phase=\"oil\"", "tuyere.0.phase"),
            ("phase.0.kind=\"gas\"", "lance.0.height"),
            ("boundary.spacing=0.03", "boundary.spacing"),
            ("boundary.layers=0", "boundary.layers"),
            ("boundary.max=[0.2, 0.0, 0.4]", "boundary.max"),
            ("boundary.shape=\"drum\"", "boundary.drum"),
            ("output.phases=[\"oil\"]", "output.phases"),
        ] {
            assert_eq!(fault(set).as_deref(), Some(key), "--set {set}");
        }
    }
}
