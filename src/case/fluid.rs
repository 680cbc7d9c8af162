//! Where the fluid starts: `[[block]]` lattices, `[[fill]]` up to a height
//! in the vessel, `[[initial]]` particles from a CSV file.

// Checks are written `!(x > 0.0)` on purpose: they also reject NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::DomainCfg;
use super::check::{Invalid, key};
use crate::io::ParticleRow;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlockCfg {
    pub phase: String,
    pub min: [f64; 3],
    pub max: [f64; 3],
    #[serde(default)]
    pub velocity: [f64; 3],
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FillCfg {
    pub phase: String,
    /// Fill the vessel (boundary.shape) with a lattice up to this height (m).
    pub height: f64,
    /// Only above this height (m): a layer over another fill (slag on
    /// steel); None: from the bottom.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<f64>,
}

impl FillCfg {
    /// Whether the fill keeps a lattice point at height `z`.
    pub fn keeps(&self, z: f64) -> bool {
        self.from.is_none_or(|from| z > from)
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialCfg {
    pub phase: String,
    /// A particle CSV (x, y, z and optionally vx, vy, vz columns), relative
    /// to the case file's folder.
    pub file: PathBuf,
    /// The rows read from `file` when the case was loaded.
    #[serde(skip)]
    pub rows: Vec<ParticleRow>,
}

impl BlockCfg {
    /// Block `index` lies inside `domain` (to round-off) and is not empty.
    pub(super) fn check(&self, index: usize, domain: &DomainCfg) -> Result<(), Invalid> {
        let idx = index.to_string();
        let k = |f: &str| key(&["block", &idx, f]);
        let d = domain;
        let tol = 1e-9 * (d.max[0] - d.min[0]).max(d.max[2] - d.min[2]);
        for a in 0..3 {
            if !(self.max[a] > self.min[a]) {
                return Err((
                    k("max"),
                    format!("must exceed block.min on every axis (axis {a})"),
                ));
            }
            if self.min[a] < d.min[a] - tol {
                return Err((
                    k("min"),
                    format!(
                        "lies outside the domain (axis {a}: {} < {})",
                        self.min[a], d.min[a]
                    ),
                ));
            }
            if self.max[a] > d.max[a] + tol {
                return Err((
                    k("max"),
                    format!(
                        "lies outside the domain (axis {a}: {} > {})",
                        self.max[a], d.max[a]
                    ),
                ));
            }
        }
        Ok(())
    }
}
