//! Cell list after the thesis' (cells of edge h, 27 around a query), with
//! the x-rows split finer: cells are h (at least) across in y and z and
//! h / X_SPLIT along x. Particles of each set are sorted by cell index (x
//! fastest), so a row of x-adjacent cells is one contiguous range, and a
//! query visits 9 rows, each cut to the chord the support sphere leaves in
//! it: about half the candidates of whole 3-cell rows, with no search.

mod cells;
mod grid;
mod hits;
mod lanes;

pub use cells::CellList;
pub use grid::{Grid, Rows, Run, Runs, scan};
pub use hits::{HitChunks, HitLanes, HitStore, Hits, KeptList};
pub use lanes::HIT_LANES;

#[cfg(test)]
mod tests;
