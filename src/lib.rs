//! sphdem: SPH coupled with DEM for multiphase flows with extreme density
//! ratios (the basic oxygen converter), after Young (2016).

pub mod bench;
pub mod case;
pub mod checkpoint;
pub mod dem;
pub mod diagnostics;
pub mod examples;
pub mod geometry;
pub mod io;
pub mod kernels;
pub mod math;
pub mod neighbors;
pub mod particles;
pub mod render;
pub mod run;
pub mod simulation;
pub mod sources;
pub mod sph;
pub mod validate;
pub mod vessel;

/// Floating-point type of the particle state.
pub type Real = f64;
