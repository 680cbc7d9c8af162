//! The reference cases themselves: set-ups and measurements, returning the
//! raw figures. The report (`super`) and the integration tests
//! (tests/validate.rs, tests/coupling.rs) call the same functions.
//! References: shared/reference/validation.md.

mod dam_break;
mod drops;
mod hydrostatic;
mod pair;
mod poiseuille;

use crate::case::{self, Case, Override};
use crate::simulation::Simulation;
pub use dam_break::{
    DAM_A, DamBreak, DamBreakRun, GATE_DELAY, MARTIN_MOYCE, MARTIN_MOYCE_COMPARED, dam_break,
    dam_break_case,
};
pub use drops::{
    DropAtRest, DropOscillation, Droplet, LatticeDrop, drop_at_rest, drop_case, drop_oscillation,
    droplet, droplet_case, radius_p99,
};
pub use hydrostatic::{HYDROSTATIC_CASE, Hydrostatic, hydrostatic, hydrostatic_case};
pub use pair::{
    PAIR_CONTACT, PAIR_MASSES, PAIR_SPEED, PAIR_STIFFNESS, Pair, TSUJI, contact_restitution,
    head_on_pair, head_on_pair_case, momentum, pair_case, tsuji_damping,
};
pub use poiseuille::{Poiseuille, poiseuille, poiseuille_case, poiseuille_exact};

/// Why a validation run failed: the instability's message, or what kept
/// the case from being set up.
pub type RunFailure = String;

/// The case files of a set, each with its name.
pub type NamedCases = Vec<(String, Case)>;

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

fn step(sim: &mut Simulation) -> Result<(), RunFailure> {
    sim.step().map_err(|e| e.to_string())
}
