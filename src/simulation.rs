//! A simulation: the world (`crate::world`) and the time-step scheme that
//! advances it (`crate::scheme`), chosen by the case.

use crate::case::Case;
use crate::physics::numerics::Numerics;
use crate::scheme::{self, TimeScheme};
use crate::world::{Instability, World};
use std::ops::{Deref, DerefMut};

pub struct Simulation {
    world: World,
    scheme: Box<dyn TimeScheme>,
}

impl Simulation {
    /// Builds the initial state; panics on what `try_new` reports (tests).
    pub fn new(case: Case) -> Self {
        Self::try_new(case).unwrap_or_else(|e| panic!("{e}"))
    }

    /// Builds the initial state and its forces, or says which source the
    /// case cannot realise.
    pub fn try_new(case: Case) -> Result<Self, String> {
        let numerics = Numerics::default();
        let scheme = scheme::for_case(&case, &numerics);
        let mut world = World::build(case, &scheme.discretisation(), numerics)?;
        scheme.evaluate(&mut world, 0.0);
        Ok(Self { world, scheme })
    }

    /// Advances one step, of the fixed dt or the stable one. On instability
    /// the state is left as found at detection.
    pub fn step(&mut self) -> Result<(), Box<Instability>> {
        self.scheme.step(&mut self.world)
    }
}

/// A simulation is its world with a scheme: everything else is the world's.
impl Deref for Simulation {
    type Target = World;
    fn deref(&self) -> &World {
        &self.world
    }
}

impl DerefMut for Simulation {
    fn deref_mut(&mut self) -> &mut World {
        &mut self.world
    }
}
