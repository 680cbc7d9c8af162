//! The `[output]` table: snapshot formats, phases and fields, checkpoints.

// Checks are written `!(x > 0.0)` on purpose: they also reject NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::check::{Invalid, bad};
use crate::io::{Field, Format};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputCfg {
    #[serde(default = "default_formats")]
    pub format: Vec<Format>,
    /// Phase names (and "boundary") to write; None: all.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phases: Option<Vec<String>>,
    #[serde(default = "default_fields")]
    pub fields: Vec<Field>,
    /// Older cases' switches, kept working: `true` adds the format to
    /// `format`, `false` removes it. `parse` folds them in.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub csv: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vtk: Option<bool>,
    /// Simulated time between checkpoints (`checkpoint.bin`), or "off";
    /// None: with every snapshot (`simulation.output_interval`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub checkpoint_interval: Option<CheckpointInterval>,
    /// Height above the still level (m) whose upward liquid mass flux
    /// `diagnostics.csv` reports as `ejection_rate`; None:
    /// `measures::SPLASH_HEIGHT` spacings of the bath's liquid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub splash_height: Option<f64>,
}

/// `output.checkpoint_interval`: seconds of simulated time, or "off".
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "must be seconds of simulated time (a number, e.g. 0.1) or \"off\""
)]
pub enum CheckpointInterval {
    Every(f64),
    Off(OffTag),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OffTag {
    Off,
}

impl Default for OutputCfg {
    fn default() -> Self {
        Self {
            format: default_formats(),
            phases: None,
            fields: default_fields(),
            csv: None,
            vtk: None,
            checkpoint_interval: None,
            splash_height: None,
        }
    }
}

impl OutputCfg {
    pub(super) fn check_checkpoints(&self) -> Result<(), Invalid> {
        if let Some(CheckpointInterval::Every(t)) = self.checkpoint_interval
            && !(t > 0.0 && t.is_finite())
        {
            return bad(
                &["output", "checkpoint_interval"],
                format!("must be \"off\" or a positive number of seconds, got {t}"),
            );
        }
        if let Some(h) = self.splash_height
            && !(h > 0.0 && h.is_finite())
        {
            return bad(
                &["output", "splash_height"],
                format!("must be a positive height above the still level (m), got {h}"),
            );
        }
        Ok(())
    }
    pub fn has(&self, f: Format) -> bool {
        self.format.contains(&f)
    }
    /// Whether the phase (or "boundary") is written.
    pub fn writes(&self, phase: &str) -> bool {
        self.phases
            .as_ref()
            .is_none_or(|names| names.iter().any(|n| n == phase))
    }
    /// Folds the old `csv`/`vtk` switches into `format`, which becomes
    /// duplicate-free in the order vtu, csv, vtk.
    pub(super) fn resolve(&mut self) {
        let (csv, vtk) = (self.csv.take(), self.vtk.take());
        let on = |f: Format| {
            let switch = match f {
                Format::Csv => csv,
                Format::Vtk => vtk,
                Format::Vtu => None,
            };
            switch.unwrap_or(self.format.contains(&f))
        };
        let format = [Format::Vtu, Format::Csv, Format::Vtk]
            .into_iter()
            .filter(|&f| on(f))
            .collect();
        self.format = format;
    }
}

fn default_formats() -> Vec<Format> {
    vec![Format::Vtu, Format::Csv]
}
fn default_fields() -> Vec<Field> {
    Field::ALL.to_vec()
}
