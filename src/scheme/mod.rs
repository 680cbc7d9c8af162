//! The time-step schemes. Each owns the order of its step in one file,
//! readable top to bottom: [`thesis`] (the thesis as written) and [`wcsph`]
//! (weakly compressible SPH). Adding a scheme: one new file implementing
//! [`TimeScheme`], and one arm in [`for_case`].

pub mod thesis;
pub mod wcsph;

use crate::Real;
use crate::case::{Case, Scheme};
use crate::physics::numerics::Numerics;
use crate::world::{Discretisation, Instability, World};

/// A time-step scheme: how the set-up discretises the case, how the
/// density and forces are evaluated, and the order of one step.
pub trait TimeScheme: Send + Sync {
    /// The kernel of the density sum (of r^2), the default surface
    /// threshold and the particle arrays the scheme needs.
    fn discretisation(&self) -> Discretisation<'_>;
    /// Neighbour search, density and pressure, accelerations, at the
    /// positions after a step of `dt` (0 at the start).
    fn evaluate(&self, world: &mut World, dt: Real);
    /// Advances one step, of the fixed dt or the stable one. On instability
    /// the state is left as found at detection.
    fn step(&self, world: &mut World) -> Result<(), Box<Instability>>;
}

/// The scheme a case asks for.
pub fn for_case(case: &Case, numerics: &Numerics) -> Box<dyn TimeScheme> {
    match case.simulation.scheme {
        Scheme::Thesis => Box::new(thesis::Thesis::new(case, numerics)),
        Scheme::Wcsph => Box::new(wcsph::Wcsph::new(case, numerics)),
    }
}
