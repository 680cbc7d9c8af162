//! Where the run loop stands, as a checkpoint keeps it: `diagnostics.csv`
//! as written so far, the snapshot series and what is due next.

use super::nozzles::{NozzleJet, nozzle_jets};
use crate::case::Case;
use crate::measures;
use crate::mixing;
use crate::simulation::Simulation;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// `diagnostics.csv` as written so far.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DiagnosticsCsv {
    pub text: String,
    /// The cavity columns: where the first lance's first nozzle lands, in
    /// the bath phase.
    cavity: Option<(usize, [f64; 2])>,
}

impl DiagnosticsCsv {
    pub fn new(sim: &Simulation) -> Self {
        let case = &sim.case;
        let mut text = String::from("step,time,dt");
        let per_phase = |text: &mut String, what: &str| {
            for p in &case.phases {
                write!(text, ",{what}_{}", p.name).unwrap();
            }
        };
        per_phase(&mut text, "n");
        text.push_str(",n_deleted");
        per_phase(&mut text, "n_deleted");
        per_phase(&mut text, "n_seeded");
        per_phase(&mut text, "n_leaked");
        per_phase(&mut text, "kinetic_energy");
        text.push_str(",kinetic_energy,max_speed,dem_substeps");
        let (jets, landings) = landings(sim);
        let cavity = match (
            case.lances.first(),
            sim.state.bath_phase,
            sim.state.bath_level,
        ) {
            (Some(l), Some(a), Some(_)) => {
                let first = jets.iter().position(|j| j.lance == 0);
                Some((a, first.map_or(l.axis, |k| landings[k])))
            }
            _ => None,
        };
        if cavity.is_some() {
            text.push_str(
                ",still_level,cavity_depth,cavity_radius,splash,splash_mass,ejection_rate",
            );
            for j in &jets {
                write!(text, ",{}", j.column()).unwrap();
            }
        }
        for p in case.phases.iter().filter(|p| case.carries_tracer(&p.name)) {
            write!(text, ",tracer_mean_{0},tracer_spread_{0}", p.name).unwrap();
        }
        for k in 0..case.mixing.as_ref().map_or(0, |m| m.probes.len()) {
            write!(text, ",probe_{k}").unwrap();
        }
        text.push('\n');
        Self { text, cavity }
    }

    pub fn record(&mut self, sim: &Simulation) {
        let t = &mut self.text;
        write!(t, "{},{},{}", sim.state.step, sim.state.time, sim.state.dt).unwrap();
        for f in &sim.state.fluid {
            write!(t, ",{}", f.len()).unwrap();
        }
        write!(t, ",{}", sim.state.deleted.iter().sum::<u64>()).unwrap();
        for counts in [&sim.state.deleted, &sim.state.seeded, &sim.state.leaked] {
            for d in counts {
                write!(t, ",{d}").unwrap();
            }
        }
        let ke = sim.kinetic_energy();
        for e in &ke {
            write!(t, ",{e}").unwrap();
        }
        write!(
            t,
            ",{},{},{}",
            ke.iter().sum::<f64>(),
            sim.max_speed(),
            sim.state.dem_substeps
        )
        .unwrap();
        if let (Some((a, axis)), Some(level)) = (self.cavity, sim.state.bath_level) {
            let c = measures::cavity(
                &sim.state.fluid[a],
                axis,
                level,
                sim.case.phases[a].spacing,
                sim.case.kernel.h,
            );
            write!(t, ",{level},{},{},{}", c.depth, c.radius, c.splash).unwrap();
            let spacing = sim.case.phases[a].spacing;
            // Not in a header written before the columns.
            if t.lines()
                .next()
                .is_some_and(|head| head.contains(",splash_mass"))
            {
                let (f, mass) = (&sim.state.fluid[a], sim.case.phases[a].mass());
                let detached = measures::detached_above(f, level, spacing);
                let height = level
                    + (sim.case.output.splash_height).unwrap_or(measures::SPLASH_HEIGHT * spacing);
                let rate = measures::upward_flux(f, height, spacing, mass);
                write!(t, ",{},{rate}", detached as f64 * mass).unwrap();
            }
            // As many as the header has: none for a checkpoint written before
            // these columns, NaN for a nozzle that no longer lands (a late
            // lance's bath level).
            let columns = t
                .lines()
                .next()
                .map_or(0, |head| head.matches(",cavity_depth_lance").count());
            let points = landings(sim).1;
            for k in 0..columns {
                let d = points.get(k).map_or(f64::NAN, |&p| {
                    measures::depth_at(&sim.state.fluid[a], p, level, spacing)
                });
                write!(t, ",{d}").unwrap();
            }
        }
        for f in &sim.state.fluid {
            if f.tracer.is_some() {
                let (mean, spread) = mixing::spread(f).unwrap_or((f64::NAN, f64::NAN));
                write!(t, ",{mean},{spread}").unwrap();
            }
        }
        if let Some(m) = &sim.case.mixing {
            let a = sim.case.phase_index(&m.phase).expect("checked phase name");
            for &p in &m.probes {
                let c = mixing::probe(&sim.state.fluid[a], p, sim.case.kernel.h);
                write!(t, ",{}", c.unwrap_or(f64::NAN)).unwrap();
            }
        }
        t.push('\n');
    }

    /// The mixing time of the probes recorded so far (`case::MixingCfg`),
    /// against the probed phase's mean tracer at each snapshot from its
    /// last tracer pulse on.
    pub fn mixing(&self, case: &Case) -> Option<MixingReport> {
        let m = case.mixing.as_ref()?;
        let mut lines = self.text.lines();
        let head: Vec<&str> = lines.next()?.split(',').collect();
        let column = |name: &str| head.iter().position(|h| *h == name);
        let (time, mean) = (
            column("time")?,
            column(&format!("tracer_mean_{}", m.phase))?,
        );
        let spread = column(&format!("tracer_spread_{}", m.phase))?;
        let deleted = column(&format!("n_deleted_{}", m.phase));
        let probes: Vec<usize> = (0..m.probes.len())
            .map(|k| column(&format!("probe_{k}")))
            .collect::<Option<_>>()?;
        let rows: Vec<Vec<f64>> = lines
            .map(|l| {
                l.split(',')
                    .map(|v| v.parse().unwrap_or(f64::NAN))
                    .collect()
            })
            .collect();
        let pulse = case
            .tracers
            .iter()
            .filter(|t| t.phase == m.phase)
            .map(|t| t.time)
            .fold(0.0, f64::max);
        let samples: Vec<(f64, f64, Vec<Option<f64>>)> = rows
            .iter()
            .filter(|r| r[time] >= pulse)
            .map(|r| {
                let readings = probes.iter().map(|&c| Some(r[c]).filter(|v| v.is_finite()));
                (r[time], r[mean], readings.collect())
            })
            .collect();
        let last = rows.last()?;
        let deleted_by = |r: &Vec<f64>| deleted.map_or(0.0, |c| r[c]);
        let at_pulse = rows.iter().find(|r| r[time] >= pulse).unwrap_or(last);
        Some(MixingReport {
            lost: (deleted_by(last) - deleted_by(at_pulse)).max(0.0) as u64,
            phase: m.phase.clone(),
            band: m.band,
            pulse,
            time: mixing::mixing_time(&samples, m.band).map(|t| t - pulse),
            end: last[time],
            spread: last[spread],
            readings: probes.iter().map(|&c| last[c] / last[mean]).collect(),
        })
    }
}

/// What the probes of `[mixing]` recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct MixingReport {
    pub phase: String,
    pub band: f64,
    /// When the last pulse entered (s).
    pub pulse: f64,
    /// The mixing time (s from the pulse); None: not mixed by `end`.
    pub time: Option<f64>,
    pub end: f64,
    /// The bath-wide spread (coefficient of variation) at the end.
    pub spread: f64,
    /// Each probe's last reading over the mean.
    pub readings: Vec<f64>,
    /// The phase's particles that left the domain after the pulse: the
    /// probes then measure a bath that was not closed.
    pub lost: u64,
}

impl std::fmt::Display for MixingReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let pct = 100.0 * self.band;
        match self.time {
            Some(t) => write!(
                f,
                "mixing time of `{}` ({:.0} %): {t:.3} s after the pulse at t = {:.3} s, every probe within +-{pct} % of the mean from then on",
                self.phase,
                100.0 - pct,
                self.pulse
            )?,
            None => write!(
                f,
                "`{}` not mixed within +-{pct} % by t = {:.3} s",
                self.phase, self.end
            )?,
        }
        let (lo, hi) = self
            .readings
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &r| {
                (lo.min(r), hi.max(r))
            });
        write!(
            f,
            "; at the end the probes read {lo:.3}-{hi:.3} of the mean, the bath-wide spread (standard deviation over mean) is {:.3}",
            self.spread
        )?;
        if self.lost > 0 {
            write!(
                f,
                "; but {} `{}` particles left the domain after the pulse: not the mixing of a closed bath",
                self.lost, self.phase
            )?;
        }
        Ok(())
    }
}

/// The nozzles whose axis lands on the still bath, and where (x, y).
fn landings(sim: &Simulation) -> (Vec<NozzleJet>, Vec<[f64; 2]>) {
    let jets: Vec<NozzleJet> = nozzle_jets(sim)
        .into_iter()
        .filter(|j| j.landing.is_some())
        .collect();
    let points = jets
        .iter()
        .filter_map(|j| j.landing.map(|l| [l.point[0], l.point[1]]))
        .collect();
    (jets, points)
}

/// Where the run loop stands: what has been written and what is due next.
/// A checkpoint keeps it with the state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunProgress {
    pub diagnostics: DiagnosticsCsv,
    /// (time, step) of every snapshot, for the `.pvd` series.
    pub series: Vec<(f64, u64)>,
    pub next_output: f64,
    pub next_checkpoint: Option<f64>,
    pub last_written: Option<u64>,
    pub snapshots: u64,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Particles of the probed phase lost after the pulse are counted and
    /// said: the mixing time of a bath that erupted is not a measurement.
    #[test]
    fn the_mixing_report_says_when_the_bath_lost_liquid_after_the_pulse() {
        let case = crate::case::parse(
            "mixing.toml",
            r#"
[simulation]
end_time = 2.0
output_interval = 0.5
[kernel]
h = 0.05
[domain]
min = [0.0, 0.0, 0.0]
max = [0.2, 0.2, 0.3]
[[phase]]
name = "water"
rest_density = 1000.0
spacing = 0.02
sound_speed = 10.0
viscosity = 1.0e-3
[[block]]
phase = "water"
min = [0.0, 0.0, 0.0]
max = [0.2, 0.2, 0.1]
[[tracer]]
phase = "water"
min = [0.0, 0.0, 0.0]
max = [0.1, 0.2, 0.1]
value = 1.0
time = 0.5
[mixing]
phase = "water"
probes = [[0.05, 0.1, 0.05]]
band = 0.05
"#,
            &[],
        )
        .unwrap();
        let text = |deleted: [u32; 3]| DiagnosticsCsv {
            text: format!(
                "time,tracer_mean_water,tracer_spread_water,probe_0,n_deleted_water\n0.0,0,0,0,0\n0.5,1,0.5,0.5,{}\n1.0,1,0.1,1.0,{}\n1.5,1,0.01,1.0,{}\n",
                deleted[0], deleted[1], deleted[2]
            ),
            cavity: None,
        };
        let closed = text([2, 2, 2]).mixing(&case).unwrap();
        assert_eq!((closed.time, closed.lost), (Some(0.5), 0));
        assert!(!closed.to_string().contains("left the domain"), "{closed}");
        let erupted = text([2, 5, 9]).mixing(&case).unwrap();
        assert_eq!(erupted.lost, 7);
        assert!(
            erupted
                .to_string()
                .contains("but 7 `water` particles left the domain after the pulse"),
            "{erupted}"
        );
    }
}
