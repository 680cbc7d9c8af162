//! Case 10 (full set only): the 95 % mixing time of a bottom-stirred
//! cylindrical water model (shared/reference/validation.md, section 6d).
//! A cylinder D = 0.3 m holding 0.3 m of water, stirred by air through two
//! plugs at R / 2 diametrically opposite (Mandal, Patil, Madan & Mazumdar
//! 2005, Metall. Mater. Trans. B 36: 479: tau95 = 15 Q^-0.38 L^-0.56 R^2.0,
//! s, Q the total flow in m^3/s, L and R in m; water models of D =
//! 0.3-0.6 m, 0.7 <= L / D <= 1.2, 0.002-0.01 W/kg) and through one
//! central plug (Mazumdar & Guthrie 1995, ISIJ Int. 35: 1, a review: the
//! mixing time falls about as Q^-1/3), at three flow rates each. The bath
//! first settles and is blown until its flow has developed; then a tracer
//! pulse enters at the surface over a plume, and four probes over the
//! bath read it. Judged: the dual plugs' mixing time within a factor of 2
//! of Mandal et al.'s, and for both layouts the mixing time falling with
//! the flow with an exponent between -0.25 and -0.6.

use super::cases::{NamedCases, RunFailure};
use super::report::{CaseReport, Check, Status, check};
use super::{Set, tol};
use crate::case;
use crate::mixing;
use crate::plot::{Figure, Legend, Series, Style};
use crate::simulation::Simulation;

/// Water spacing (m): 15 particles across the vessel.
const SPACING: f64 = 0.02;
const RADIUS: f64 = 0.15;
/// Floor face and the still surface's nominal height (0.3 m of water).
const FLOOR: f64 = 0.03;
const FILL: f64 = 0.33;
/// Total air flow of each run (m^3/s): 2.1e-3 to 8.3e-3 W/kg of stirring
/// power rho g Q L / (rho V), inside Mandal et al.'s range.
const FLOWS: [f64; 3] = [1.5e-5, 3.0e-5, 6.0e-5];
const AIR_DENSITY: f64 = 1.2;
/// Blowing starts when the settling ends; the pulse enters after 5 s of
/// blowing, once the plumes' circulation has formed.
const BLOW_START: f64 = 0.5;
const PULSE: f64 = 5.5;
/// Probe sampling interval (s): the mixing time's resolution.
const SAMPLE: f64 = 0.25;
/// A run ends at twice the correlation's mixing time after the pulse (the
/// factor the check allows), or once every probe has stayed inside the
/// band for half the mixing time it shows.
const HOLD: f64 = 0.5;

/// The bottom plugs: two at R / 2 (Mandal et al.) or one central.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Plugs {
    Dual,
    Central,
}

impl Plugs {
    fn name(self) -> &'static str {
        match self {
            Plugs::Dual => "dual plugs at R/2",
            Plugs::Central => "central plug",
        }
    }

    fn exits(self) -> Vec<f64> {
        match self {
            Plugs::Dual => vec![0.5 * RADIUS, -0.5 * RADIUS],
            Plugs::Central => vec![0.0],
        }
    }
}

/// Mandal et al.'s 95 % mixing time (s) of two plugs at R / 2.
pub fn mandal(q: f64, depth: f64, radius: f64) -> f64 {
    15.0 * q.powf(-0.38) * depth.powf(-0.56) * radius.powi(2)
}

/// The still level's water depth the reference is taken at: the case's
/// nominal 0.3 m (the settled bath is within two spacings of it).
fn nominal_depth() -> f64 {
    FILL - FLOOR
}

/// Where the run ends: twice the correlation's mixing time after the pulse.
fn end_time(q: f64) -> f64 {
    PULSE + 2.0 * mandal(q, nominal_depth(), RADIUS)
}

/// The probes: four points spread over the bath, at a quarter, half and
/// three quarters of the depth, off the plumes.
fn probes() -> [[f64; 3]; 4] {
    let z = |f: f64| FLOOR + f * nominal_depth();
    [
        [0.0, 0.09, z(0.2)],
        [0.0, -0.09, z(0.5)],
        [-0.09, 0.0, z(0.8)],
        [0.09, 0.0, z(0.2)],
    ]
}

fn mixing_case(plugs: Plugs, q: f64) -> String {
    let exits = plugs.exits();
    let mass_rate = AIR_DENSITY * q / exits.len() as f64;
    let tuyeres: String = exits
        .iter()
        .map(|x| {
            format!(
                "[[tuyere]]\nphase = \"gas\"\nposition = [{x}, 0.0, {z}]\ndiameter = 0.01\nspeed = 1.0\nmass_rate = {mass_rate:e}\nstart_time = {BLOW_START}\n",
                z = FLOOR + 2.0 * SPACING,
            )
        })
        .collect();
    let eye = exits[0];
    let probes = probes()
        .iter()
        .map(|p| format!("[{}, {}, {}]", p[0], p[1], p[2]))
        .collect::<Vec<_>>()
        .join(", ");
    format!(
        r#"# The 95 % mixing time of a bottom-stirred water model ({name}).
[simulation]
scheme = "wcsph"
coupling = "sph-dem"
end_time = {end}
dt = "auto"
cfl = 0.25
output_interval = {SAMPLE}
gravity = [0.0, 0.0, -9.81]
artificial_viscosity = 0.01
# The pair terms see the dynamic pressure only: a bath under its own weight
# otherwise barely yields to a plume's stresses (physics::hydrostatic).
hydrostatic_split = true
seed = 1
[kernel]
h = {h}
[domain]
min = [-0.2, -0.2, 0.0]
max = [0.2, 0.2, 0.5]
[[phase]]
name = "water"
kind = "liquid"
rest_density = 998.0
spacing = {SPACING}
eos = "tait"
sound_speed = 10.0
viscosity = 1.0e-3
[[phase]]
name = "gas"
kind = "gas"
rest_density = {AIR_DENSITY}
spacing = {SPACING}
eos = "ideal-gas"
stiffness = 100.0
viscosity = 1.8e-5
degas = true
[[interaction]]
phases = ["water", "gas"]
model = "dispersed"
[[fill]]
phase = "water"
height = {FILL}
[settling]
until = {BLOW_START}
damping_time = 0.05
[boundary]
shape = "converter"
layers = 2
spacing = {wall}
[boundary.converter]
floor_z = {FLOOR}
bottom_radius = {RADIUS}
cone_top_z = 0.04
barrel_radius = {RADIUS}
barrel_top_z = 0.5
{tuyeres}
[[tracer]]
phase = "water"
min = [{x0}, -0.03, {z0}]
max = [{x1}, 0.03, 0.5]
time = {PULSE}
[mixing]
phase = "water"
probes = [{probes}]
[output]
format = ["csv"]
"#,
        name = plugs.name(),
        end = end_time(q),
        h = 2.5 * SPACING,
        wall = 0.5 * SPACING,
        x0 = eye - 0.03,
        x1 = eye + 0.03,
        z0 = FILL - 2.0 * SPACING,
    )
}

fn parse(text: &str) -> case::Case {
    case::parse("mixing.toml", text, &[]).unwrap_or_else(|e| panic!("validation case mixing: {e}"))
}

/// One run's measure.
#[derive(Clone, Debug)]
pub struct MixingRun {
    pub plugs: Plugs,
    pub flow: f64,
    /// The settled bath's depth (m).
    pub depth: f64,
    /// The 95 % mixing time after the pulse (s); None: not mixed by the end.
    pub time: Option<f64>,
    /// Simulated time after the pulse (s).
    pub watched: f64,
    /// The bath-wide spread (standard deviation over mean) at the end.
    pub spread: f64,
    /// The flow's gas particles delivered against those due.
    pub delivered: (u64, f64),
}

/// Blows `plugs` at the total flow `q` (m^3/s) and records the probes
/// from the pulse on, every [`SAMPLE`] seconds.
pub fn run(plugs: Plugs, q: f64) -> Result<MixingRun, RunFailure> {
    let mut sim = Simulation::new(parse(&mixing_case(plugs, q)));
    let a = sim.case.phase_index("water").ok_or("no water")?;
    let end = sim.case.simulation.end_time;
    let h = sim.case.kernel.h;
    let points = probes();
    let mut samples: Vec<(f64, f64, Vec<Option<f64>>)> = Vec::new();
    let (mut next, mut report) = (PULSE, 0.0);
    let mut time = None;
    let mut water_at_pulse = None;
    while sim.state.time < end - 1e-9 {
        sim.step().map_err(|e| e.to_string())?;
        let t = sim.state.time;
        if t >= report {
            eprintln!(
                "  mixing, {}, Q = {q:.1e} m^3/s: t = {t:.1} of {end:.1} s",
                plugs.name()
            );
            report += 10.0;
        }
        if t < next {
            continue;
        }
        next += SAMPLE;
        let f = &sim.state.fluid[a];
        let at_pulse = *water_at_pulse.get_or_insert(f.len());
        if f.len() < at_pulse {
            return Err(format!(
                "{} water particles left the vessel after the pulse (by t = {t:.2} s): the bath erupted",
                at_pulse - f.len()
            ));
        }
        let (mean, _) = mixing::spread(f).ok_or("the water carries no tracer")?;
        let readings = points.iter().map(|&p| mixing::probe(f, p, h)).collect();
        samples.push((t, mean, readings));
        time = mixing::mixing_time(&samples, tol::MIXING_BAND).map(|m| m - PULSE);
        if time.is_some_and(|m| t - PULSE >= (1.0 + HOLD) * m.max(SAMPLE)) {
            break;
        }
    }
    let f = &sim.state.fluid[a];
    let level = sim.state.bath_level.ok_or("no still bath level")?;
    let g = sim.case.phase_index("gas");
    let seeded = g.map_or(0, |g| sim.state.seeded[g]);
    // Each gas particle is one spacing cube of air.
    let due = q * (sim.state.time - BLOW_START) / SPACING.powi(3);
    Ok(MixingRun {
        plugs,
        flow: q,
        depth: level - FLOOR,
        time,
        watched: sim.state.time - PULSE,
        spread: mixing::spread(f).map_or(f64::NAN, |s| s.1),
        delivered: (seeded, due),
    })
}

/// The exponent n of tau ~ Q^n, least squares in logs.
pub fn exponent(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (xs, ys): (Vec<f64>, Vec<f64>) = points.iter().map(|&(q, t)| (q.ln(), t.ln())).unzip();
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}

const LAYOUTS: [Plugs; 2] = [Plugs::Dual, Plugs::Central];

pub fn cases(set: Set) -> Result<NamedCases, RunFailure> {
    Ok(match set {
        Set::Quick => Vec::new(),
        Set::Full => LAYOUTS
            .iter()
            .flat_map(|&p| {
                FLOWS.iter().map(move |&q| {
                    let tag = if p == Plugs::Dual { "dual" } else { "central" };
                    (format!("mixing-{tag}-{q:e}"), parse(&mixing_case(p, q)))
                })
            })
            .collect(),
    })
}

/// The report of case 10; the quick set only says it is not in it.
pub fn report(set: Set) -> CaseReport {
    let mut r = CaseReport::new(
        "mixing",
        "Mixing time of a bottom-stirred water model",
        &format!(
            "A cylinder {:.1} m across holding {:.1} m of water ({SPACING} m particles, wcsph, c = 10 m/s), air dispersed as bubbles through two plugs at R/2 or one central plug, total flows {} m^3/s. The bath settles for {BLOW_START} s and is blown for {} s; then a tracer pulse enters at the surface over a plume and four probes (at 0.2, 0.5, 0.8 and 0.2 of the depth, 90 mm off the axis) are sampled every {SAMPLE} s. The 95 % mixing time: from the pulse until every probe stays within +-5 % of the mean. Against Mandal, Patil, Madan & Mazumdar (2005): tau95 = 15 Q^-0.38 L^-0.56 R^2 (two plugs at R/2), within a factor of 2; the exponent of Q within -0.25..-0.6 for both layouts (Mazumdar & Guthrie 1995: about -1/3 for one central plug). A run ends at twice the correlation's time after the pulse, or once the probes have stayed mixed for half their mixing time. Full set only (up to about two and a half hours on 2 cores).",
            2.0 * RADIUS,
            nominal_depth(),
            FLOWS.map(|q| format!("{q:.1e}")).join(", "),
            PULSE - BLOW_START,
        ),
    );
    if set == Set::Quick {
        return r.not_run("mixing time");
    }
    let mut runs = Vec::new();
    for &p in &LAYOUTS {
        for &q in &FLOWS {
            match run(p, q) {
                Ok(m) => runs.push(m),
                Err(e) => return r.unstable(&format!("{}, Q = {q:.1e}", p.name()), &e),
            }
        }
    }
    for m in &runs {
        let tau = mandal(m.flow, m.depth, RADIUS);
        let ratio = m.time.map(|t| t / tau);
        let what = format!("{}, Q = {:.1e} m^3/s", m.plugs.name(), m.flow);
        let result = match (m.time, ratio) {
            (Some(t), Some(x)) => format!("{t:.1} s ({x:.2} of it)"),
            _ => format!("not mixed in {:.1} s", m.watched),
        };
        let reference = format!("{tau:.1} s (Mandal et al., L = {:.3} m)", m.depth);
        if m.plugs == Plugs::Dual {
            let f = tol::MIXING_FACTOR;
            let inside = ratio.is_some_and(|x| x >= 1.0 / f && x <= f);
            r.checks.push(check(
                &format!("95 % mixing time, {what}"),
                &reference,
                result,
                "within a factor of 2",
                inside,
            ));
        } else {
            r.checks.push(Check {
                metric: format!("95 % mixing time, {what}"),
                reference: format!("{reference}, for two plugs"),
                result,
                tolerance: "reported".into(),
                status: Status::Info,
            });
        }
        r.notes.push(format!(
            "{what}: {} of {:.1} gas particles due delivered; bath-wide spread {:.3} at the end, {:.1} s after the pulse",
            m.delivered.0, m.delivered.1, m.spread, m.watched
        ));
    }
    for &p in &LAYOUTS {
        let points: Vec<(f64, f64)> = runs
            .iter()
            .filter(|m| m.plugs == p)
            .filter_map(|m| m.time.map(|t| (m.flow, t)))
            .collect();
        let (lo, hi) = tol::MIXING_EXPONENT;
        let n = (points.len() == FLOWS.len()).then(|| exponent(&points));
        r.checks.push(check(
            &format!("exponent of Q, {}", p.name()),
            "-0.38 (Mandal et al.), about -1/3 (Mazumdar & Guthrie)",
            n.map_or("not mixed at every flow".into(), |n| format!("{n:.2}")),
            &format!("between {hi} and {lo}"),
            n.is_some_and(|n| n >= lo && n <= hi),
        ));
    }
    r.figure = Some(figure(&runs));
    r
}

/// The mixing times against the flow, with Mandal et al.'s line.
fn figure(runs: &[MixingRun]) -> Figure {
    let mut fig = Figure::new(
        "Mixing: 95 % mixing time against the gas flow",
        "gas flow Q (l/min)",
        "mixing time (s)",
    );
    fig.legend = Legend::UpperRight;
    let lpm = |q: f64| q * 6e4;
    let depth = runs.first().map_or(nominal_depth(), |m| m.depth);
    let line: Vec<(f64, f64)> = (0..=20)
        .map(|k| {
            let q = FLOWS[0] * (FLOWS[2] / FLOWS[0]).powf(k as f64 / 20.0);
            (lpm(q), mandal(q, depth, RADIUS))
        })
        .collect();
    fig.series.push(Series::new(
        "Mandal et al. 2005 (dual)",
        Style::Line,
        0,
        line,
    ));
    for (k, p) in LAYOUTS.iter().enumerate() {
        let points = runs
            .iter()
            .filter(|m| m.plugs == *p)
            .filter_map(|m| m.time.map(|t| (lpm(m.flow), t)))
            .collect();
        fig.series.push(Series::new(
            format!("sphdem, {}", p.name()),
            Style::Squares,
            k + 1,
            points,
        ));
    }
    fig
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mandals_correlation_and_the_exponent_fit() {
        // D = L = 0.3 m at 5 l/min: about 23 s.
        let t = mandal(8.33e-5, 0.3, 0.15);
        assert!((t - 23.5).abs() < 0.2, "{t}");
        let pts: Vec<(f64, f64)> = FLOWS.iter().map(|&q| (q, 7.0 * q.powf(-0.38))).collect();
        assert!((exponent(&pts) + 0.38).abs() < 1e-12);
    }

    #[test]
    fn every_run_of_the_case_is_valid() {
        for p in LAYOUTS {
            for q in FLOWS {
                let c = parse(&mixing_case(p, q));
                assert_eq!(c.tracers[0].time, PULSE);
                assert!(c.simulation.end_time > PULSE + 40.0);
            }
        }
    }
}
