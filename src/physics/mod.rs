//! The physics of the method as formulas, apart from the particle loops
//! that apply them (`crate::passes`): kernels, equations of state, each
//! scheme's SPH pair terms, the wall boundary model, surface tension,
//! buoyancy, the DEM contact law, and the numerical constants.

pub mod buoyancy;
pub mod contact;
pub mod eos;
pub mod kernels;
pub mod numerics;
pub mod pair;
pub mod phase;
pub mod surface;
pub mod wall;
