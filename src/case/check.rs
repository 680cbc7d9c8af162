//! The checks the types cannot express. Each table checks itself (its
//! `check` method, in its own file); this file runs them in order and adds
//! the checks across tables: phase names that must exist, a fill that needs
//! a vessel, a lance height that needs a bath.

use super::{Case, PhaseKind, Shape};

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
    let known = |name: &str| c.phases.iter().any(|p| p.name == name);
    let unknown = |path: &[&str], name: &str| {
        let names: Vec<_> = c.phases.iter().map(|p| p.name.as_str()).collect();
        bad(
            path,
            format!("unknown phase `{name}` (phases: {})", names.join(", ")),
        )
    };
    for (i, b) in c.blocks.iter().enumerate() {
        let idx = i.to_string();
        if !known(&b.phase) {
            return unknown(&["block", &idx, "phase"], &b.phase);
        }
        b.check(i, &c.domain)?;
    }
    c.dem.check()?;
    for (i, it) in c.interactions.iter().enumerate() {
        let idx = i.to_string();
        if let Some(name) = it.phases.iter().find(|n| !known(n)) {
            return unknown(&["interaction", &idx, "phases"], name);
        }
        if it.phases[0] == it.phases[1] {
            return bad(
                &["interaction", &idx, "phases"],
                "a phase always sums itself by SPH: name two different phases".into(),
            );
        }
    }
    for (i, init) in c.initial.iter().enumerate() {
        if !known(&init.phase) {
            return unknown(&["initial", &i.to_string(), "phase"], &init.phase);
        }
    }
    for (i, f) in c.fills.iter().enumerate() {
        let idx = i.to_string();
        if !known(&f.phase) {
            return unknown(&["fill", &idx, "phase"], &f.phase);
        }
        if !f.height.is_finite() {
            return bad(&["fill", &idx, "height"], "must be finite".into());
        }
        if c.boundary.shape == Shape::None {
            return bad(
                &["fill", &idx],
                "fills the vessel: needs boundary.shape = \"box\", \"converter\" or \"drum\""
                    .into(),
            );
        }
    }
    for (i, l) in c.lances.iter().enumerate() {
        let idx = i.to_string();
        within(&["lance", &idx], l.check())?;
        if !known(&l.phase) {
            return unknown(&["lance", &idx, "phase"], &l.phase);
        }
    }
    for (i, t) in c.tuyeres.iter().enumerate() {
        let idx = i.to_string();
        within(&["tuyere", &idx], t.check())?;
        if !known(&t.phase) {
            return unknown(&["tuyere", &idx, "phase"], &t.phase);
        }
    }
    if c.lances.iter().any(|l| l.height.is_some())
        && !c.phases.iter().any(|p| p.kind == PhaseKind::Liquid)
    {
        return bad(
            &["lance", "0", "height"],
            "a height above the still bath needs a liquid phase: give tip_z instead".into(),
        );
    }
    c.boundary.check(h)?;
    for name in c.output.phases.iter().flatten() {
        if !known(name) && name != "boundary" {
            let names: Vec<_> = c.phases.iter().map(|p| p.name.as_str()).collect();
            return bad(
                &["output", "phases"],
                format!(
                    "unknown phase `{name}` (phases: {}, boundary)",
                    names.join(", ")
                ),
            );
        }
    }
    Ok(())
}
