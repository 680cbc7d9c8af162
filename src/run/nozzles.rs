//! Each lance nozzle's jet over the still bath: where its axis lands, its
//! share of the momentum flow, its Banks-Chandrasekhara band along its own
//! axis, and whether a wall stands in the way. `sphdem check` prints them,
//! a run writes them to `nozzles.csv` (which `sphdem plot` reads for the
//! bands), and diagnostics.csv has a cavity depth column per landing.

use crate::case::PhaseKind;
use crate::measures;
use crate::simulation::Simulation;
use crate::sources::{JetBand, Landing};
use std::fmt::Write as _;

/// One nozzle of one lance.
#[derive(Debug, Clone)]
pub struct NozzleJet {
    pub lance: usize,
    pub nozzle: usize,
    pub exit: [f64; 3],
    /// Angle of the axis from the downward vertical (degrees).
    pub inclination_deg: f64,
    /// The lance's momentum flow over its nozzle count (N).
    pub momentum_flow: f64,
    /// `None` without a still bath, or when the axis never reaches it.
    pub landing: Option<Landing>,
    pub band: Option<JetBand>,
    /// The axis passes through a wall before it reaches the bath.
    pub blocked: bool,
}

impl NozzleJet {
    /// The column name of its cavity depth in diagnostics.csv.
    pub fn column(&self) -> String {
        format!("cavity_depth_lance{}_nozzle{}", self.lance, self.nozzle)
    }
}

/// Points sampled along a nozzle's axis, exit to landing, for the wall test.
const PATH_SAMPLES: usize = 64;

/// Every nozzle of every lance, lance by lance.
pub fn nozzle_jets(sim: &Simulation) -> Vec<NozzleJet> {
    let level = sim.state.bath_level;
    let liquid = sim
        .state
        .bath_phase
        .map(|b| sim.setup.props[b].rest_density);
    let g = sim.case.simulation.gravity_norm();
    let walls = sim.setup.vessel.leak_test(0.0);
    let mut out = Vec::new();
    // The lances' emitters come first, in case order.
    for (lance, (_, e)) in sim
        .state
        .emitters
        .iter()
        .enumerate()
        .take(sim.case.lances.len())
    {
        let share = e.momentum_flow() / e.nozzles().len() as f64;
        for (nozzle, nz) in e.nozzles().iter().enumerate() {
            let landing = level.and_then(|z| nz.landing(z));
            let blocked = landing.is_some_and(|l| {
                (1..=PATH_SAMPLES).any(|k| {
                    let s = l.path * k as f64 / PATH_SAMPLES as f64;
                    walls(std::array::from_fn(|a| nz.exit[a] + s * nz.axis[a]))
                })
            });
            let band = match (landing, liquid) {
                (Some(l), Some(rho)) if g > 0.0 => Some(JetBand::new(share, rho, g, l.path, l.cos)),
                _ => None,
            };
            out.push(NozzleJet {
                lance,
                nozzle,
                exit: nz.exit,
                inclination_deg: (-nz.axis[2]).clamp(-1.0, 1.0).acos().to_degrees(),
                momentum_flow: share,
                landing,
                band,
                blocked,
            });
        }
    }
    out
}

/// `sphdem check`'s table: a row per nozzle.
pub fn nozzle_table(jets: &[NozzleJet]) -> Vec<String> {
    let mut rows = vec![
        "lance nozzle  inclination  lands at (x, y) m        path m   M N         J          B-C depth m (K = 6.4-7.8)"
            .to_string(),
    ];
    for j in jets {
        let (at, path) = match j.landing {
            Some(l) => (
                format!("({:+.4}, {:+.4})", l.point[0], l.point[1]),
                format!("{:.4}", l.path),
            ),
            None => ("never".into(), "-".into()),
        };
        let (jn, band) = match j.band {
            Some(b) => (
                format!("{:.4e}", b.momentum_number),
                format!("{:.4}-{:.4}", b.shallow, b.deep),
            ),
            None => ("-".into(), "-".into()),
        };
        rows.push(format!(
            "{:5} {:6}  {:9.2} deg  {at:24} {path:8} {:.4e}  {jn:10} {band}",
            j.lance, j.nozzle, j.inclination_deg, j.momentum_flow
        ));
    }
    rows
}

/// A warning for each nozzle whose jet misses the bath, for each tuyere
/// above it (bottom stirring that stirs nothing), and for each tuyere
/// under it whose gas meets a liquid by the DEM contact (its bubbles of one
/// particle stall by the exit), and for each lance whose nozzles seed at
/// one point.
pub fn nozzle_warnings(sim: &Simulation, jets: &[NozzleJet]) -> Vec<String> {
    let overlapping = overlapping_exits(sim);
    let Some(level) = sim.state.bath_level else {
        return overlapping;
    };
    let above = (sim.case.tuyeres.iter().enumerate())
        .filter(|(_, t)| t.position[2] > level)
        .map(|(k, t)| {
            format!(
                "tuyere.{k}: its exit at z = {:.4} m lies above the still bath at z = {level:.4} m: \
                 it blows into the head space, not the bath",
                t.position[2]
            )
        });
    let interactions = &sim.setup.interactions;
    let phase = |name: &str| sim.case.phase_index(name).expect("checked phase name");
    let caged = (sim.case.tuyeres.iter().enumerate())
        .filter(|(_, t)| t.position[2] <= level)
        .filter_map(move |(k, t)| {
            let a = phase(&t.phase);
            let liquid = (interactions.dem[a].iter())
                .find(|&&b| sim.case.phases[b].kind == PhaseKind::Liquid)?;
            Some(format!(
                "tuyere.{k}: its gas meets `{}` by the DEM contact: a bubble one particle wide must push the liquid aside particle by particle and stalls by the exit; [[interaction]] model = \"dispersed\" for `{}` and `{}` makes it a dispersed phase that rises (README, `[[tuyere]]`)",
                sim.case.phases[*liquid].name, t.phase, sim.case.phases[*liquid].name
            ))
        });
    jets.iter()
        .filter_map(|j| {
            let name = format!("lance.{} nozzle {}", j.lance, j.nozzle);
            if j.landing.is_none() {
                Some(format!(
                    "{name}: its axis never reaches the still bath at z = {level:.4} m (exit at z = {:.4} m, {:.1} deg from the vertical)",
                    j.exit[2], j.inclination_deg
                ))
            } else if j.blocked {
                Some(format!(
                    "{name}: its axis meets a wall before the still bath: move the lance in, lower its inclination or its nozzle circle"
                ))
            } else {
                None
            }
        })
        .chain(above)
        .chain(caged)
        .chain(overlapping)
        .collect()
}

/// A warning for each lance two of whose nozzles put seed points within a
/// hundredth of a spacing of each other: their exit discs overlap so that
/// two seeds start practically at one point, where their mutual pressure
/// cannot part them (its gradient vanishes with the distance). Nozzles whose
/// seeds lie closer than a spacing but apart (the thesis' star of touching
/// 0.1 m discs: about 4 mm, stop 35) part under the gas pressure.
fn overlapping_exits(sim: &Simulation) -> Vec<String> {
    let mut out = Vec::new();
    for (k, lance) in sim.case.lances.iter().enumerate() {
        let Some((a, emitter)) = sim.state.emitters.get(k) else {
            continue;
        };
        let spacing = sim.case.phases[*a].spacing;
        if emitter.nozzles_seed_together(0.01 * spacing) {
            out.push(format!(
                "lance.{k}: two nozzles put seeds at one point (the exit discs of nozzle_diameter {} m overlap on a nozzle_circle_radius of {} m): \
                 seeds that start at one point never part; widen the circle or narrow the nozzles",
                lance.nozzle_diameter, lance.nozzle_circle_radius
            ));
        }
    }
    out
}

/// Each lance nozzle's landing and band, written when a run starts.
pub const NOZZLES_FILE: &str = "nozzles.csv";

/// The header of `nozzles.csv`.
pub const NOZZLES_CSV_HEADER: &str = "lance,nozzle,exit_x,exit_y,exit_z,inclination_deg,landing_x,landing_y,path,momentum_flow,momentum_number,depth_k6.4,depth_k7.8,blocked";

/// `nozzles.csv`: a row per nozzle, fields empty where a jet does not land.
pub fn nozzles_csv(jets: &[NozzleJet]) -> String {
    let mut text = format!("{NOZZLES_CSV_HEADER}\n");
    for j in jets {
        let [x, y, z] = j.exit;
        let landing = j.landing.map_or(",,".into(), |l| {
            format!("{},{},{}", l.point[0], l.point[1], l.path)
        });
        let band = j.band.map_or(",,".into(), |b| {
            format!("{},{},{}", b.momentum_number, b.shallow, b.deep)
        });
        text.push_str(&format!(
            "{},{},{x},{y},{z},{},{landing},{},{band},{}\n",
            j.lance, j.nozzle, j.inclination_deg, j.momentum_flow, j.blocked
        ));
    }
    text
}

/// The folder of the cavity profiles, a CSV per snapshot.
pub const PROFILE_DIR: &str = "cavity";

/// Profiles reach this many water spacings from each landing point.
const PROFILE_REACH: f64 = 12.0;

/// The cavity's profile where each nozzle lands, for the snapshot's CSV:
/// a row per ring one liquid spacing wide (depth empty where a ring holds
/// no liquid), with the cavity's radius and volume. `None` without a still
/// bath or a landing jet.
pub fn cavity_profile_csv(sim: &Simulation) -> Option<String> {
    let (a, level) = (sim.state.bath_phase?, sim.state.bath_level?);
    let jets: Vec<NozzleJet> = nozzle_jets(sim)
        .into_iter()
        .filter(|j| j.landing.is_some())
        .collect();
    if jets.is_empty() {
        return None;
    }
    let f = &sim.state.fluid[a];
    let dx = sim.case.phases[a].spacing;
    let h = sim.case.kernel.h;
    let mut text = String::from(
        "step,time,lance,nozzle,landing_x,landing_y,cavity_radius,cavity_volume,distance,depth\n",
    );
    for j in &jets {
        let p = j.landing.expect("filtered").point;
        let xy = [p[0], p[1]];
        let radius = measures::cavity(f, xy, level, dx, h).radius;
        let rings = measures::profile(f, xy, level, dx, dx, PROFILE_REACH * dx);
        let volume = measures::cavity_volume(&rings, dx, radius);
        for (r, d) in rings {
            let depth = d.map_or(String::new(), |d| d.to_string());
            writeln!(
                text,
                "{},{},{},{},{},{},{radius},{volume},{r},{depth}",
                sim.state.step, sim.state.time, j.lance, j.nozzle, xy[0], xy[1]
            )
            .unwrap();
        }
    }
    Some(text)
}
