//! Case 9 (full set only): a real lance. Four nozzles on a 20 mm circle,
//! inclined 12 and 17.5 degrees (industrial lances and their water models:
//! 3-6 nozzles at 10-17.5 degrees), over the jet-cavity case's water, and
//! one vertical nozzle of the same total momentum flow. Per jet: the
//! time-averaged depth where its axis lands against Banks & Chandrasekhara
//! applied along that axis (M / N over the path h / cos theta, within
//! 35 %), and the deepest point near it against the nozzle circle radius
//! plus h tan(theta) (within one spacing); the four jets dig shallower than
//! the single one. shared/reference/validation.md, section 6b.

use super::cases::{NamedCases, RunFailure};
use super::cavity::{BATH_DEPTH, RHO_WATER, SPACING, tank_case};
use super::report::{CaseReport, check};
use super::{Set, tol};
use crate::case;
use crate::measures;
use crate::plot::{Figure, Legend, Series, Style};
use crate::simulation::Simulation;
use crate::sources::JetBand;

/// Half-width of the square tank (m): the jets land 52-67 mm from the axis.
const HALF_WIDTH: f64 = 0.24;
/// Lance height over the still bath (m) and the nozzle circle's radius.
const HEIGHT: f64 = 0.15;
const CIRCLE: f64 = 0.02;
/// Each inclined jet's speed (m/s); the single vertical one carries the
/// four's momentum flow (M grows as u^2 from a one-particle nozzle).
const SPEED: f64 = 15.0;
const SINGLE_SPEED: f64 = 30.0;
/// The lances: (nozzles, inclination in degrees, speed).
const LANCES: [(u32, f64, f64); 3] = [(4, 12.0, SPEED), (4, 17.5, SPEED), (1, 0.0, SINGLE_SPEED)];
/// The deepest point is sought within this many spacings of a landing point,
/// every step (113 depth measures a jet: most of the case's run time).
const SEARCH: f64 = 3.0;
const BLOW: f64 = 1.0;

fn lance_case(nozzles: u32, inclination: f64, speed: f64, end: f64) -> String {
    let circle = if nozzles > 1 { CIRCLE } else { 0.0 };
    let lance = format!(
        r#"[[lance]]
phase = "gas"
height = {HEIGHT}
nozzles = {nozzles}
inclination_deg = {inclination}
nozzle_circle_radius = {circle}
nozzle_diameter = {SPACING}
speed = {speed}
"#
    );
    tank_case(HALF_WIDTH, &lance, end)
}

fn parse(text: &str) -> case::Case {
    case::parse("lance-cavities.toml", text, &[])
        .unwrap_or_else(|e| panic!("validation case lance-cavities: {e}"))
}

/// One jet of a blow, time-averaged over the second half.
#[derive(Clone, Debug)]
pub struct Jet {
    pub band: JetBand,
    /// Distance of its landing point from the lance axis (m).
    pub landing_radius: f64,
    pub mean_depth: f64,
    /// Distance from the lance axis of the deepest point of the
    /// time-averaged cavity near the landing point (m): averaging the depth
    /// first keeps one particle's dip at the search's rim from moving it.
    pub centre_radius: f64,
    /// Distance from the lance axis of the time-averaged cavity's
    /// depth-weighted centroid within the search (m), reported only.
    pub centroid_radius: f64,
}

pub struct LanceBlow {
    pub nozzles: u32,
    pub inclination: f64,
    pub momentum_flow: f64,
    pub jets: Vec<Jet>,
    /// Mean depth on the lance axis, between the jets (m).
    pub axis_depth: f64,
}

impl LanceBlow {
    pub fn mean_jet_depth(&self) -> f64 {
        self.jets.iter().map(|j| j.mean_depth).sum::<f64>() / self.jets.len() as f64
    }
}

/// Blows one lance of [`LANCES`] for `end` seconds.
pub fn blow(nozzles: u32, inclination: f64, speed: f64, end: f64) -> Result<LanceBlow, RunFailure> {
    let mut sim = Simulation::new(parse(&lance_case(nozzles, inclination, speed, end)));
    let a = sim.state.bath_phase.ok_or("no liquid bath")?;
    let level = sim.state.bath_level.ok_or("no still bath level")?;
    let emitter = &sim.state.emitters.first().ok_or("no lance")?.1;
    let m_flow = emitter.momentum_flow();
    let share = m_flow / f64::from(nozzles);
    let g = sim.case.simulation.gravity_norm();
    let landings: Vec<_> = emitter
        .nozzles()
        .iter()
        .map(|nz| nz.landing(level).ok_or("a nozzle misses the bath"))
        .collect::<Result<_, _>>()?;
    let search: Vec<[f64; 2]> = {
        let n = (SEARCH * 2.0) as i32;
        (-n..=n)
            .flat_map(|i| (-n..=n).map(move |j| [i as f64, j as f64]))
            .filter(|p| p[0].hypot(p[1]) <= SEARCH * 2.0)
            .map(|p| [0.5 * SPACING * p[0], 0.5 * SPACING * p[1]])
            .collect()
    };
    let mut sums = vec![(0.0, vec![0.0; search.len()]); landings.len()];
    let (mut axis_sum, mut span) = (0.0, 0.0);
    while sim.state.time < end - 1e-9 {
        let t0 = sim.state.time;
        sim.step().map_err(|e| e.to_string())?;
        if sim.state.time <= 0.5 * end {
            continue;
        }
        let dt = sim.state.time - t0;
        let f = &sim.state.fluid[a];
        for (s, l) in sums.iter_mut().zip(&landings) {
            let at = [l.point[0], l.point[1]];
            s.0 += dt * measures::depth_at(f, at, level, SPACING);
            for (d, o) in s.1.iter_mut().zip(&search) {
                *d += dt * measures::depth_at(f, [at[0] + o[0], at[1] + o[1]], level, SPACING);
            }
        }
        axis_sum += dt * measures::depth_at(f, [0.0, 0.0], level, SPACING);
        span += dt;
    }
    let jets = landings
        .iter()
        .zip(&sums)
        .map(|(l, s)| {
            let points: Vec<[f64; 2]> = search
                .iter()
                .map(|o| [l.point[0] + o[0], l.point[1] + o[1]])
                .collect();
            let (deepest, _) = points
                .iter()
                .zip(&s.1)
                .max_by(|x, y| x.1.total_cmp(y.1))
                .expect("search points");
            let (mut weight, mut centroid) = (0.0, [0.0; 2]);
            for (p, &d) in points.iter().zip(&s.1).filter(|(_, d)| **d > 0.0) {
                weight += d;
                centroid = [centroid[0] + d * p[0], centroid[1] + d * p[1]];
            }
            let centroid_radius = if weight > 0.0 {
                centroid[0].hypot(centroid[1]) / weight
            } else {
                f64::NAN
            };
            Jet {
                band: JetBand::new(share, RHO_WATER, g, l.path, l.cos),
                landing_radius: l.point[0].hypot(l.point[1]),
                mean_depth: s.0 / span,
                centre_radius: deepest[0].hypot(deepest[1]),
                centroid_radius,
            }
        })
        .collect();
    Ok(LanceBlow {
        nozzles,
        inclination,
        momentum_flow: m_flow,
        jets,
        axis_depth: axis_sum / span,
    })
}

pub fn cases(set: Set) -> Result<NamedCases, RunFailure> {
    Ok(match set {
        Set::Quick => Vec::new(),
        Set::Full => LANCES
            .iter()
            .map(|&(n, inc, u)| {
                (
                    format!("lance-cavities-{n}x{inc}deg"),
                    parse(&lance_case(n, inc, u, BLOW)),
                )
            })
            .collect(),
    })
}

/// The report of case 9; the quick set only says it is not in it.
pub fn report(set: Set) -> CaseReport {
    let mut r = CaseReport::new(
        "lance-cavities",
        "A real lance: inclined nozzles against Banks-Chandrasekhara per jet",
        &format!(
            "The jet-cavity case's water ({BATH_DEPTH} m deep, 15 mm particles) in a {:.2} m square tank; lances {HEIGHT} m over the still bath: four one-particle nozzles on a {:.0} mm circle at 12 and 17.5 degrees ({SPEED} m/s, 0.506 N each), and one vertical nozzle at {SINGLE_SPEED} m/s (the four's 2.02 N). Each blow lasts {BLOW} s, averaged over its second half. Per jet: the depth where its axis lands against Banks-Chandrasekhara along the axis (J = (M/N) / (rho g L^3), L = h / cos theta, the depth projected on the vertical), within 35 % of the band; the deepest point of the time-averaged cavity within {SEARCH} spacings of the landing point against r_circle + h tan theta, within one spacing (its depth-weighted centroid reported beside it). Full set only (about 14 minutes on 2 cores).",
            2.0 * HALF_WIDTH,
            1e3 * CIRCLE,
        ),
    );
    if set == Set::Quick {
        return r.not_run("lance cavities");
    }
    let mut blows = Vec::new();
    for &(n, inc, u) in &LANCES {
        match blow(n, inc, u, BLOW) {
            Ok(b) => blows.push(b),
            Err(e) => return r.unstable(&format!("{n} nozzles at {inc} deg"), &e),
        }
    }
    for b in &blows {
        let what = format!("{} nozzles at {} deg", b.nozzles, b.inclination);
        for (k, j) in b.jets.iter().enumerate() {
            let (lo, hi) = (j.band.shallow, j.band.deep);
            let inside = j.mean_depth >= (1.0 - tol::LANCE_BAND) * lo
                && j.mean_depth <= (1.0 + tol::LANCE_BAND) * hi;
            r.checks.push(check(
                &format!("depth where jet {k} lands / its band, {what}"),
                &format!(
                    "{:.1}-{:.1} mm (J = {:.4})",
                    1e3 * lo,
                    1e3 * hi,
                    j.band.momentum_number
                ),
                format!("{:.1} mm", 1e3 * j.mean_depth),
                "within 35 % of the band",
                inside,
            ));
            if b.nozzles > 1 {
                r.checks.push(check(
                    &format!("cavity centre of jet {k}, distance from the lance axis, {what}"),
                    &format!("{:.1} mm (r + h tan theta)", 1e3 * j.landing_radius),
                    format!(
                        "{:.1} mm (centroid {:.1} mm)",
                        1e3 * j.centre_radius,
                        1e3 * j.centroid_radius
                    ),
                    "within one spacing (15 mm)",
                    (j.centre_radius - j.landing_radius).abs() <= SPACING,
                ));
            }
        }
        if b.nozzles > 1 {
            let merged = b.axis_depth > 0.5 * b.mean_jet_depth();
            r.notes.push(format!(
                "{what}: depth on the lance axis {:.1} mm against {:.1} mm under the jets: {}",
                1e3 * b.axis_depth,
                1e3 * b.mean_jet_depth(),
                if merged {
                    "the jets' cavities merge"
                } else {
                    "separate cavities"
                }
            ));
        }
    }
    let single = blows
        .iter()
        .find(|b| b.nozzles == 1)
        .map(LanceBlow::mean_jet_depth);
    for b in blows.iter().filter(|b| b.nozzles > 1) {
        let Some(single) = single else { break };
        r.checks.push(check(
            &format!(
                "{} nozzles at {} deg dig shallower than one of the same M",
                b.nozzles, b.inclination
            ),
            "shallower (Banks-Chandrasekhara per jet)",
            format!(
                "{:.1} mm against {:.1} mm",
                1e3 * b.mean_jet_depth(),
                1e3 * single
            ),
            "shallower",
            b.mean_jet_depth() < single,
        ));
    }
    r.figure = Some(figure(&blows));
    r
}

/// Each jet's depth against its band's edges, blow by blow.
fn figure(blows: &[LanceBlow]) -> Figure {
    let mut fig = Figure::new(
        "Lance cavities: depth where each jet lands, against its band",
        "jet (blow by blow)",
        "depth (mm)",
    );
    fig.legend = Legend::UpperRight;
    let mut x = 0.0;
    let (mut sim, mut lo, mut hi) = (Vec::new(), Vec::new(), Vec::new());
    for b in blows {
        for j in &b.jets {
            x += 1.0;
            sim.push((x, 1e3 * j.mean_depth));
            lo.push((x, 1e3 * j.band.shallow));
            hi.push((x, 1e3 * j.band.deep));
        }
        x += 1.0;
    }
    fig.series
        .push(Series::new("B-C K = 6.4", Style::Points, 0, lo));
    fig.series
        .push(Series::new("B-C K = 7.8", Style::Points, 0, hi));
    fig.series
        .push(Series::new("sphdem", Style::Squares, 1, sim));
    fig
}
