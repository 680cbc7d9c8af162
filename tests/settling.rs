//! The `[settling]` stage: a fill poured into a tank comes to rest and
//! stays there once the stage ends.
//!
//! The tank is the thesis' steel at small scale: its scheme and p = k (rho -
//! rho0) with k = 12, so the 0.24 m fill is squeezed to about 0.19 m and,
//! left alone, sloshes and breathes for seconds (RMS speed 0.25 m/s at
//! 0.5 s, measured).

mod common;
use sphdem::simulation::Simulation;

const SPACING: f64 = 0.02;

fn tank(settling: &str, end: f64) -> String {
    format!(
        r#"
[simulation]
scheme = "thesis"
end_time = {end}
output_interval = 0.25
dt = 5.0e-4
gravity = [0.0, 0.0, -9.81]
[kernel]
h = 0.05
[domain]
min = [-0.12, -0.12, 0.0]
max = [0.12, 0.12, 0.4]
[[phase]]
name = "liquid"
kind = "liquid"
rest_density = 1000.0
spacing = {SPACING}
eos = "ideal-gas"
stiffness = 12.0
viscosity = 1.0
[[fill]]
phase = "liquid"
height = 0.24
[boundary]
shape = "box"
min = [-0.1, -0.1, 0.0]
max = [0.1, 0.1, 0.4]
open_top = true
spacing = 0.01
layers = 2
{settling}
"#
    )
}

fn run_to(sim: &mut Simulation, time: f64) {
    while sim.state.time < time - 1e-9 {
        sim.step().unwrap();
    }
}

/// The speed of a standing wave one spacing high on a bath `depth` deep,
/// a sqrt(g / depth): slower motion leaves the surface flat within a spacing.
fn wave_speed(depth: f64) -> f64 {
    SPACING * (9.81 / depth).sqrt()
}

#[test]
fn a_settled_fill_is_at_rest_flat_and_stays_there() {
    let stage = "[settling]\nuntil = 0.5\ndamping_time = 0.05";
    let mut sim = Simulation::new(common::case(&tank(stage, 0.75)));
    let n = sim.state.fluid[0].len();
    run_to(&mut sim, 0.5);
    let settled = sim.rest(0).unwrap();
    let depth = settled.level;
    println!(
        "settled at 0.5 s: {settled:?}, wave speed {:.3} m/s",
        wave_speed(depth)
    );
    assert!(
        settled.rms_speed < wave_speed(depth),
        "at rest: {settled:?}"
    );
    assert!(
        settled.surface_range < SPACING,
        "flat within a spacing: {settled:?}"
    );

    // Undamped for 0.25 s more: the surface stays where it settled.
    run_to(&mut sim, 0.75);
    let after = sim.rest(0).unwrap();
    println!("undamped to 0.75 s: {after:?}");
    assert_eq!(sim.state.fluid[0].len(), n, "no particle leaves");
    assert!(after.surface_range < SPACING, "still flat: {after:?}");
    assert!(
        (after.level - settled.level).abs() < SPACING,
        "level kept: {after:?}"
    );
    assert!(
        after.rms_speed < wave_speed(depth),
        "still at rest: {after:?}"
    );

    // The stage does the work: without it the same fill is far from rest.
    let mut free = Simulation::new(common::case(&tank("", 0.5)));
    run_to(&mut free, 0.5);
    // Collapsing onto the floor, the soft fill stays inside its walls: 4 of
    // 1,200 through the floor in 0.5 s (52 with the wall-normal depth read
    // from the walls' centroid, 108 from the nearest wall particle with half
    // a spacing of slack).
    let lost = free.state.deleted[0];
    assert!(
        lost * 100 < n as u64,
        "{lost} of {n} left through the floor"
    );
    let free = free.rest(0).unwrap();
    println!("without settling at 0.5 s: {free:?}, {lost} lost");
    assert!(
        free.rms_speed > wave_speed(depth),
        "undamped fill moves: {free:?}"
    );
}

/// The thesis' pressure average (p_i + p_j) / 2 (its eq. 2.13) is half
/// the pressure gradient inside a liquid: sum V_j p_i grad W_ij vanishes
/// over a full support, leaving grad p / 2. A bath at rest under it holds
/// twice the hydrostatic pressure, and the thesis' k = 12 steel is squeezed
/// twice as much as its equation of state says.
#[test]
fn the_thesis_pressure_average_holds_a_bath_at_twice_the_hydrostatic_pressure() {
    let stage = "[settling]\nuntil = 0.5\ndamping_time = 0.05";
    let mut sim = Simulation::new(common::case(&tank(stage, 0.5)));
    run_to(&mut sim, 0.5);
    let r = sim.rest(0).unwrap();
    println!("settled thesis bath: {r:?}");
    assert!(
        (r.pressure_ratio - 2.0).abs() < 0.2,
        "p / p_hydrostatic: {r:?}"
    );
}

/// The stage's drag would brake a jet: a lance must start after it.
#[test]
fn a_lance_blowing_inside_the_stage_is_refused() {
    let base = sphdem::examples::find("converter-water").unwrap();
    let text = format!("{base}\n[settling]\nuntil = 0.2\ndamping_time = 0.05\n");
    let e = sphdem::case::parse("case.toml", &text, &[]).unwrap_err();
    assert_eq!(e.key, "lance.0.start_time", "{e}");
    let later = sphdem::case::Override::parse("lance.0.start_time=0.2").unwrap();
    assert!(sphdem::case::parse("case.toml", &text, &[later]).is_ok());
}

/// A bath settled without a lance restarts at rest under one: the jet
/// stiffens the walls only for the gas it seeds. (When it stiffened them
/// for every phase, the thesis' k = 12 liquid, whose bottom layer rests in
/// the walls' contact range, was thrown up at an RMS 0.39 m/s here, and the
/// thesis converter's settled bath at 4.6 m/s.)
#[test]
fn a_settled_fill_restarts_at_rest_under_a_lance() {
    let dir = common::tempdir("settling-restart");
    let stage = "[settling]\nuntil = 0.5\ndamping_time = 0.05";
    let lance = r#"
[[phase]]
name = "gas"
kind = "gas"
rest_density = 10.0
spacing = 0.04
eos = "ideal-gas"
stiffness = 12.0
viscosity = 1.0e-3
[[lance]]
phase = "gas"
axis = [0.0, 0.0]
tip_z = 0.35
nozzles = 1
nozzle_circle_radius = 0.0
nozzle_diameter = 0.04
speed = 4.0
speed_spread = 0.0
start_time = 1.0
"#;
    let mut sim = Simulation::new(common::case(&tank(stage, 0.5)));
    run_to(&mut sim, 0.5);
    let path = dir.join("liquid.csv");
    sphdem::io::write_phase_csv(&path, &sim.state.fluid[0], &sphdem::io::Field::ALL).unwrap();
    let blown = tank("", 0.1).replace(
        "[[fill]]\nphase = \"liquid\"\nheight = 0.24",
        "[[initial]]\nphase = \"liquid\"\nfile = \"liquid.csv\"",
    ) + lance;
    let case = sphdem::case::parse(dir.join("case.toml").to_str().unwrap(), &blown, &[]);
    let mut sim = Simulation::new(case.unwrap());
    run_to(&mut sim, 0.1);
    let r = sim.rest(0).unwrap();
    println!("restarted under the lance, 0.1 s on: {r:?}");
    assert!(r.rms_speed < wave_speed(r.level), "{r:?}");
    std::fs::remove_dir_all(&dir).ok();
}
