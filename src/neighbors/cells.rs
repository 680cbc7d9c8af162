//! The particles of one set sorted by cell.

use super::grid::Grid;
use crate::particles::Vec3s;

/// The cell structure of one particle set, after sorting.
#[derive(Debug, Clone, Default)]
pub struct CellList {
    /// Particles of cell k are `cell_start[k]..cell_start[k+1]`.
    pub cell_start: Vec<u32>,
    /// Cell index of each (sorted) particle.
    pub cell_of: Vec<u32>,
    cursor: Vec<u32>,
}

impl CellList {
    /// Counting sort by cell index, stable in the previous order (so the result
    /// is deterministic). Fills `order`: new slot k holds old particle order[k].
    pub fn build(&mut self, grid: &Grid, pos: &Vec3s, order: &mut Vec<u32>) {
        let n = pos.len();
        let nc = grid.n_cells();
        // Cells in the old order first; rewritten in the new one below.
        self.cell_of.clear();
        self.cell_of
            .extend((0..n).map(|i| grid.index(grid.coords(pos.get(i))) as u32));
        self.cell_start.clear();
        self.cell_start.resize(nc + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for k in 0..nc {
            self.cell_start[k + 1] += self.cell_start[k];
        }
        self.cursor.clear();
        self.cursor.extend_from_slice(&self.cell_start[..nc]);
        order.clear();
        order.resize(n, 0);
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut self.cursor[c as usize];
            order[*slot as usize] = i as u32;
            *slot += 1;
        }
        for (c, w) in self.cell_start.windows(2).enumerate() {
            self.cell_of[w[0] as usize..w[1] as usize].fill(c as u32);
        }
    }

    /// Keeps the particles whose flag is set, in order: the list of a
    /// sorted set some of whose particles were dropped.
    pub fn retain(&mut self, keep: &[bool]) {
        crate::particles::retain(&mut self.cell_of, keep);
        self.count();
    }

    /// The list of a set already in cell order, particle k in cell
    /// `cell_of[k]` (which need not be that of its position now).
    pub fn of_sorted(grid: &Grid, cell_of: Vec<u32>) -> Self {
        let mut list = CellList {
            cell_start: vec![0; grid.n_cells() + 1],
            cell_of,
            cursor: Vec::new(),
        };
        list.count();
        list
    }

    /// `cell_start` from `cell_of`.
    fn count(&mut self) {
        self.cell_start.fill(0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for k in 1..self.cell_start.len() {
            self.cell_start[k] += self.cell_start[k - 1];
        }
    }

    pub fn coords(&self, grid: &Grid, i: usize) -> [usize; 3] {
        grid.unindex(self.cell_of[i] as usize)
    }
}
