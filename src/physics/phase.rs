//! The constants of one phase that the passes read.

use super::eos::Eos;
use super::wall::WallProps;
use crate::Real;

/// Per-phase constants of the passes, derived from the case at set-up.
#[derive(Clone, Debug)]
pub struct PhaseProps {
    pub name: String,
    pub mass: Real,
    pub rest_density: Real,
    pub eos: Eos,
    pub viscosity: Real,
    pub surface_tension: Real,
    /// Colour-normal magnitude (1/m) that marks a surface particle.
    pub surface_threshold: Real,
    /// Factor making the density sum of a perfect lattice equal mass/spacing^3.
    pub density_norm: Real,
    pub wall: WallProps,
    /// rho0 |g| where the liquid's hydrostatic pressure is split off
    /// (`super::hydrostatic`); None where the pair terms carry all of it.
    pub hydrostatic: Option<Real>,
    /// (partner phase, the mass each of its particles counts for) of the
    /// heavier DEM partners that complete this phase's density sum
    /// (`dem.density_completion`, `super::interface`); empty without.
    pub completion: Vec<(usize, Real)>,
}

impl PhaseProps {
    /// The lattice spacing the particles' mass stands for, (m / rho0)^(1/3).
    pub fn spacing(&self) -> Real {
        (self.mass / self.rest_density).cbrt()
    }
}
