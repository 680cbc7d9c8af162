//! The physics of the method as formulas, apart from the particle loops
//! that apply them (`crate::passes`): kernels, equations of state, each
//! scheme's SPH pair terms, the wall boundary model, surface tension,
//! buoyancy, a dispersed bubble's drag, a free jet's entrainment, the tracer's eddy diffusion, the hydrostatic split, the DEM contact law, the numerical constants, and the
//! sloshing modes that the measures are read against.

pub mod buoyancy;
pub mod contact;
pub mod drag;
pub mod entrainment;
pub mod eos;
pub mod hydrostatic;
pub mod interface;
pub mod kernels;
pub mod numerics;
pub mod pair;
pub mod phase;
pub mod sloshing;
pub mod surface;
pub mod tracer;
pub mod wall;
