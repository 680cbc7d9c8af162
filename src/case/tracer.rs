//! `[[tracer]]` and `[mixing]`: a passive scalar the particles carry, and
//! the probes that read it, as a water model's tracer pulse and its
//! conductivity probes (issue 15, item 4).
//!
//! The tracer is Lagrangian: each particle keeps its value, so it spreads
//! only as the particles move (no molecular diffusion, no numerical
//! diffusion either). A bath's macro-mixing, which the mixing-time
//! correlations of water models describe, is that of the flow.

// Checks are written `!(x > 0.0)` on purpose: they also reject NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::DomainCfg;
use super::check::{Invalid, bad};
use serde::{Deserialize, Serialize};

/// The particles of `phase` inside the box `min`..`max` when the clock
/// reaches `time` (default 0, the start) take `value`, as a water model's
/// tracer pulse is added once its flow is steady; every other particle of
/// the phase, and every particle seeded later, carries 0 until then. Later
/// tables overwrite earlier ones where they overlap.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TracerCfg {
    pub phase: String,
    pub min: [f64; 3],
    pub max: [f64; 3],
    #[serde(default = "default_value")]
    pub value: f64,
    /// When the pulse enters (s).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub time: f64,
}

fn is_zero(t: &f64) -> bool {
    *t == 0.0
}

fn default_value() -> f64 {
    1.0
}

/// Probes of the tracer of `phase`: at each snapshot `diagnostics.csv`
/// gets each probe's reading (the kernel average of the tracer over the
/// phase's particles within h of the point), and the run reports the
/// mixing time: the time after the last pulse (`TracerCfg::time`) from
/// which every probe stays within `band` of the phase's mean tracer (the
/// value a fully mixed bath reads).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MixingCfg {
    pub phase: String,
    pub probes: Vec<[f64; 3]>,
    /// The relative band of the mixing time: 0.05 for the 95 % mixing time
    /// the water-model literature reports.
    #[serde(default = "default_band")]
    pub band: f64,
}

fn default_band() -> f64 {
    0.05
}

impl TracerCfg {
    /// The box lies inside the domain, is not empty, the value is finite,
    /// and the pulse enters within the run.
    pub(super) fn check(
        &self,
        index: usize,
        domain: &DomainCfg,
        end_time: f64,
    ) -> Result<(), Invalid> {
        let idx = index.to_string();
        let path = |f: &'static str| ["tracer", idx.as_str(), f];
        for a in 0..3 {
            if !(self.max[a] > self.min[a]) {
                return bad(
                    &path("max"),
                    format!("must exceed tracer.min on every axis (axis {a})"),
                );
            }
        }
        if !(0..3).all(|a| self.max[a] > domain.min[a] && self.min[a] < domain.max[a]) {
            return bad(&path("min"), "the box lies outside the domain".into());
        }
        if !(self.time >= 0.0 && self.time < end_time) {
            return bad(
                &path("time"),
                format!(
                    "the pulse must enter between 0 and simulation.end_time ({end_time} s), got {}",
                    self.time
                ),
            );
        }
        if !self.value.is_finite() {
            return bad(
                &path("value"),
                format!("must be a finite number, got {}", self.value),
            );
        }
        Ok(())
    }

    pub fn contains(&self, p: [f64; 3]) -> bool {
        (0..3).all(|a| p[a] >= self.min[a] && p[a] <= self.max[a])
    }
}

impl MixingCfg {
    /// At least one probe, every probe inside the domain, a band in (0, 1).
    pub(super) fn check(&self, domain: &DomainCfg) -> Result<(), Invalid> {
        if self.probes.is_empty() {
            return bad(
                &["mixing", "probes"],
                "needs at least one probe point [x, y, z]".into(),
            );
        }
        for (k, p) in self.probes.iter().enumerate() {
            if !(0..3).all(|a| p[a] >= domain.min[a] && p[a] <= domain.max[a]) {
                return bad(
                    &["mixing", "probes"],
                    format!(
                        "probe {k} at ({}, {}, {}) lies outside the domain",
                        p[0], p[1], p[2]
                    ),
                );
            }
        }
        if !(self.band > 0.0 && self.band < 1.0) {
            return bad(
                &["mixing", "band"],
                format!(
                    "must be a fraction between 0 and 1 (0.05 for the 95 % mixing time), got {}",
                    self.band
                ),
            );
        }
        Ok(())
    }
}
