//! sphdem: SPH coupled with DEM for multiphase flows with extreme density
//! ratios (the basic oxygen converter), after Young (2016). ARCHITECTURE.md
//! maps the modules and the order in which they may import each other.

pub mod bench;
pub mod case;
pub mod decomposition;
pub mod examples;
pub mod geometry;
pub mod interaction;
pub mod io;
pub mod math;
pub mod measures;
pub mod mixing;
pub mod neighbors;
pub mod output;
pub mod particles;
pub mod passes;
pub mod physics;
pub mod plot;
pub mod ranks;
pub mod render;
pub mod run;
pub mod scheme;
pub mod signal;
pub mod simulation;
pub mod sources;
pub mod validate;
pub mod vessel;
pub mod world;

/// Floating-point type of the particle state.
pub type Real = f64;
