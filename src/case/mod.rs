//! The case file: what to simulate, as read from TOML. One file per group
//! of tables, each struct with its defaults; [`check`] holds the checks the
//! types cannot express, [`parse`] reads a file with `--set` overrides and
//! names the file, line and key of every error. Nothing here depends on the
//! solver.

mod boundary;
mod check;
mod coupling;
mod fluid;
mod lance;
mod output;
mod parse;
mod phase;
mod settling;
mod simulation;
mod tracer;

pub use boundary::{Bottom, BoundaryCfg, ConverterCfg, DrumAxis, DrumCfg, Shape, Slip};
pub use check::{Invalid, check};
pub use coupling::{Coupling, DemCfg, InteractionCfg, PairModel};
pub use fluid::{BlockCfg, FillCfg, InitialCfg};
pub use lance::{FREE_JET_SPREADING_RATE, LanceCfg, Spread, TuyereCfg};
pub use output::{CheckpointInterval, OffTag, OutputCfg};
pub use parse::{ConfigError, Override, load, parse, parse_settings, split_key};
pub use phase::{EosKind, PhaseCfg, PhaseKind};
pub use settling::SettlingCfg;
pub use simulation::{AutoTag, Axis, DomainCfg, KernelCfg, Scheme, SimulationCfg, TimeStep};
pub use tracer::{MixingCfg, TracerCfg};

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub simulation: SimulationCfg,
    pub kernel: KernelCfg,
    pub domain: DomainCfg,
    #[serde(rename = "phase")]
    pub phases: Vec<PhaseCfg>,
    #[serde(rename = "block", default, skip_serializing_if = "Vec::is_empty")]
    pub blocks: Vec<BlockCfg>,
    #[serde(default)]
    pub boundary: BoundaryCfg,
    #[serde(default)]
    pub output: OutputCfg,
    #[serde(default)]
    pub dem: DemCfg,
    /// Overrides of the interaction table, phase pair by phase pair.
    #[serde(rename = "interaction", default, skip_serializing_if = "Vec::is_empty")]
    pub interactions: Vec<InteractionCfg>,
    /// Particles read from CSV files written by sphdem (a settled bath).
    #[serde(rename = "initial", default, skip_serializing_if = "Vec::is_empty")]
    pub initial: Vec<InitialCfg>,
    /// Lattices filling the vessel up to a height.
    #[serde(rename = "fill", default, skip_serializing_if = "Vec::is_empty")]
    pub fills: Vec<FillCfg>,
    #[serde(rename = "lance", default, skip_serializing_if = "Vec::is_empty")]
    pub lances: Vec<LanceCfg>,
    #[serde(rename = "tuyere", default, skip_serializing_if = "Vec::is_empty")]
    pub tuyeres: Vec<TuyereCfg>,
    /// A damped stage that brings the fill to rest before the run goes on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settling: Option<SettlingCfg>,
    /// Passive tracer values the particles start with (a tracer pulse).
    #[serde(rename = "tracer", default, skip_serializing_if = "Vec::is_empty")]
    pub tracers: Vec<TracerCfg>,
    /// The probes that read the tracer, and the mixing time's band.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mixing: Option<MixingCfg>,
}

impl Case {
    pub fn phase_index(&self, name: &str) -> Option<usize> {
        self.phases.iter().position(|p| p.name == name)
    }
    /// Whether the particles of `phase` carry a tracer (a `[[tracer]]`
    /// names it).
    pub fn carries_tracer(&self, phase: &str) -> bool {
        self.tracers.iter().any(|t| t.phase == phase)
    }
}

impl Case {
    /// The case as TOML, every default filled in (the masses and the
    /// checkpoint interval too): it reads back to the same case, bit for bit.
    pub fn resolved_toml(&self) -> String {
        let mut c = self.clone();
        for p in &mut c.phases {
            p.mass = Some(p.mass());
        }
        c.output.checkpoint_interval = Some(match c.checkpoint_interval() {
            Some(t) => CheckpointInterval::Every(t),
            None => CheckpointInterval::Off(OffTag::Off),
        });
        toml::to_string(&c).expect("a validated case serialises")
    }

    /// The simulated time between periodic checkpoints; None: off. By
    /// default a checkpoint follows every snapshot.
    pub fn checkpoint_interval(&self) -> Option<f64> {
        match self.output.checkpoint_interval {
            None => Some(self.simulation.output_interval),
            Some(CheckpointInterval::Every(t)) => Some(t),
            Some(CheckpointInterval::Off(_)) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_thesis_scheme_is_also_read_by_its_first_name() {
        let case = |scheme: &str| {
            let text = crate::examples::find("dam-break")
                .unwrap()
                .replace("scheme = \"wcsph\"", &format!("scheme = \"{scheme}\""));
            parse("dam-break.toml", &text, &[]).unwrap()
        };
        assert_eq!(case("thesis").simulation.scheme, Scheme::Thesis);
        assert_eq!(case("seed").simulation.scheme, Scheme::Thesis);
        assert!(case("seed").resolved_toml().contains("scheme = \"thesis\""));
    }
}
