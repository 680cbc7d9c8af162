//! Case 11 (full set only): bottom stirring. The `ladle-water` example (a
//! cylinder 0.3 m across holding 0.3 m of water, one tuyere on the axis 30 mm
//! above the floor, air dispersed as bubbles, the hydrostatic split) blown
//! for its first second: the tuyere delivers its mass rate within 5 %, the
//! bubbles rise as a plume at over half a lone bubble's terminal speed, the
//! gas that reaches the surface leaves and no water does (issue 15 item 3).

use super::cases::{self, NamedCases, RunFailure};
use super::report::{CaseReport, check};
use super::{Set, tol};
use crate::case::Case;
use crate::plot::{Figure, Legend, Series, Style};
use crate::simulation::Simulation;

/// The tuyere starts at 0.5 s (the example's settling); one second of blowing.
const START: f64 = 0.5;
const END: f64 = 1.5;

fn ladle_case() -> Case {
    let text = crate::examples::find("ladle-water").expect("the ladle-water example exists");
    cases::parse(
        "ladle-water.toml",
        text,
        &[format!("simulation.end_time={END}")],
    )
}

pub fn cases(set: Set) -> Result<NamedCases, RunFailure> {
    Ok(match set {
        Set::Quick => Vec::new(),
        Set::Full => vec![("bottom-stirring-ladle-water".into(), ladle_case())],
    })
}

/// A bubble of the gas particle's volume (15 mm spacing: d = 18.6 mm) rises
/// at 0.71 sqrt(g d) = 0.30 m/s (Davies & Taylor 1950).
fn terminal_speed(spacing: f64) -> f64 {
    let d = (6.0 * spacing.powi(3) / std::f64::consts::PI).cbrt();
    0.71 * (9.81 * d).sqrt()
}

pub fn report(set: Set) -> CaseReport {
    let mut r = CaseReport::new(
        "bottom-stirring",
        "Bottom stirring: a tuyere inside a bath (ladle-water)",
        &format!(
            "The `ladle-water` example: a cylinder 0.3 m across holding 0.3 m of water (15 mm particles, wcsph, Tait c = 20 m/s, the hydrostatic split), settled for {START} s; one tuyere on the axis 30 mm above the floor blowing 1e-4 kg/s of air (24.7 particles/s) as dispersed bubbles (drag and added mass, degassing at the surface), for {:.1} s. Checked: the particles seeded against the configured mass rate over the blow (within 5 %), the gas present rising on average faster than half a lone bubble's terminal speed (Davies & Taylor 1950: 0.71 sqrt(g d), d the particle's equivalent diameter), gas leaving at the surface, no water leaving. Full set only (about 2.5 minutes on 2 cores).",
            END - START
        ),
    );
    if set == Set::Quick {
        return r.not_run("bottom stirring");
    }
    let mut sim = match Simulation::try_new(ladle_case()) {
        Ok(s) => s,
        Err(e) => return r.unstable("ladle-water", &e.to_string()),
    };
    let (mut seeded, mut rising) = (Vec::new(), Vec::new());
    let mut next = START;
    while sim.state.time < END - 1e-9 {
        if let Err(e) = sim.step() {
            return r.unstable("ladle-water", &e.to_string());
        }
        if sim.state.time >= next {
            next += 0.05;
            seeded.push((sim.state.time, sim.state.seeded[1] as f64));
            let g = &sim.state.fluid[1];
            if !g.is_empty() {
                let mean = (0..g.len()).map(|i| g.vel.z[i]).sum::<f64>() / g.len() as f64;
                rising.push((sim.state.time, mean));
            }
        }
    }
    let rate = sim.state.emitters[0].1.particle_rate();
    let delivered = sim.state.seeded[1] as f64;
    let due = rate * (END - START);
    let (left, water_lost) = (sim.state.deleted[1], sim.state.deleted[0]);
    let g = &sim.state.fluid[1];
    let rise = (0..g.len()).map(|i| g.vel.z[i]).sum::<f64>() / g.len().max(1) as f64;
    let terminal = terminal_speed(sim.case.phases[1].spacing);
    r.checks.push(check(
        "gas particles delivered over the blow",
        &format!("{due:.1} (the configured mass rate)"),
        format!("{delivered:.0} ({:+.1} %)", 100.0 * (delivered / due - 1.0)),
        "within 5 %",
        (delivered / due - 1.0).abs() < tol::TUYERE_DELIVERY,
    ));
    r.checks.push(check(
        "mean rise speed of the gas present at the end",
        &format!("over half of {terminal:.3} m/s (a lone bubble, Davies & Taylor)"),
        format!("{rise:.3} m/s"),
        "> 0.5 terminal",
        rise > 0.5 * terminal,
    ));
    r.checks.push(check(
        "gas leaving at the surface",
        "some (the plume reaches the surface)",
        format!("{left}"),
        "> 0",
        left > 0,
    ));
    r.checks.push(check(
        "water leaving",
        "none",
        format!("{water_lost}"),
        "exact",
        water_lost == 0,
    ));
    let mut fig = Figure::new(
        "ladle-water: the tuyere's delivery and the plume's rise",
        "time (s)",
        "gas particles seeded",
    );
    fig.legend = Legend::UpperLeft;
    fig.series.push(Series::new(
        "configured rate",
        Style::Dashed,
        0,
        vec![(START, 0.0), (END, due)],
    ));
    fig.series
        .push(Series::new("seeded", Style::Line, 1, seeded));
    let mut below = Figure::new("", "time (s)", "mean rise speed of the gas (m/s)");
    below.series.push(Series::new(
        "half a lone bubble's terminal speed",
        Style::Dashed,
        0,
        vec![(START, 0.5 * terminal), (END, 0.5 * terminal)],
    ));
    below
        .series
        .push(Series::new("gas present", Style::Line, 2, rising));
    fig.below = Some(Box::new(below));
    r.figure = Some(fig);
    r
}
