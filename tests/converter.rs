//! Converter runs end to end, at reduced size: the jet cavity against lance
//! height and jet momentum, mass accounting with seeding and deletion,
//! restart from a saved CSV.

mod common;
use sphdem::diagnostics;
use sphdem::simulation::Simulation;
use sphdem::sources;

/// A water bath 0.12 m deep in a 0.36 m square tank, one vertical nozzle
/// `height` above the still bath blowing gas at `speed`. The nozzle is one
/// particle wide and the gas ten times denser than air, so a 15 m/s jet
/// carries the momentum flow of the Banks-Chandrasekhara experiments; its
/// transverse spread (0.124 of the speed, per axis) gives it the spreading
/// of a free jet with centre-line constant K = 7 (0.87 u / K), which a jet
/// blown into void cannot develop by entrainment.
fn jet_case(height: f64, speed: f64, end: f64) -> String {
    let spread = 0.124 * speed;
    format!(
        r#"
[simulation]
end_time = {end}
output_interval = 0.1
cfl = 0.25
artificial_viscosity = 0.05
[kernel]
h = 0.0375
[domain]
min = [-0.18, -0.18, 0.0]
max = [0.18, 0.18, 0.45]
[[phase]]
name = "water"
kind = "liquid"
rest_density = 998.0
spacing = 0.015
sound_speed = 15.0
viscosity = 1.0e-3
[[phase]]
name = "gas"
kind = "gas"
rest_density = 10.0
spacing = 0.015
eos = "ideal-gas"
stiffness = 400.0
viscosity = 1.8e-5
[dem]
stiffness = 5.0e4
damping = 2.0
friction = 0.5
[[fill]]
phase = "water"
height = 0.12
[boundary]
shape = "box"
min = [-0.18, -0.18, 0.0]
max = [0.18, 0.18, 0.45]
open_top = true
[[lance]]
phase = "gas"
height = {height}
nozzles = 1
nozzle_circle_radius = 0.0
nozzle_diameter = 0.015
speed = {speed}
speed_spread = {spread}
"#
    )
}

/// Time-averaged cavity depth over the second half of a 0.6 s blow, the
/// momentum flow, and the Banks-Chandrasekhara band (K = 7.8 .. 6.4).
fn blow(height: f64, speed: f64) -> (f64, f64, f64, f64) {
    let mut sim = Simulation::new(common::case(&jet_case(height, speed, 0.6)));
    let a = sim.bath_phase.unwrap();
    let level = sim.bath_level.unwrap();
    let (dx, h) = (sim.case.phases[a].spacing, sim.case.kernel.h);
    let m = sim.emitters[0].1.momentum_flow();
    let (mut sum, mut n) = (0.0, 0);
    while sim.time < 0.6 {
        sim.step().unwrap();
        if sim.time > 0.3 && sim.step.is_multiple_of(5) {
            sum += diagnostics::cavity(&sim.fluid[a], [0.0, 0.0], level, dx, h).depth;
            n += 1;
        }
        let present = sim.fluid[1].len() as u64;
        assert_eq!(
            sim.initial[1] + sim.seeded[1] - sim.deleted[1],
            present,
            "air: seeded - deleted = present"
        );
        assert_eq!(sim.initial[0] - sim.deleted[0], sim.fluid[0].len() as u64);
    }
    assert!(sim.deleted[1] > 0, "air leaves through the open top");
    assert_eq!(sim.leaked[0], 0, "no water through the walls");
    let j = sources::momentum_number(m, 998.0, 9.81, height);
    let band = (
        sources::banks_chandrasekhara_depth(j, 7.8, height),
        sources::banks_chandrasekhara_depth(j, 6.4, height),
    );
    (sum / n as f64, m, band.0, band.1)
}

#[test]
fn cavity_depth_falls_with_lance_height_and_grows_with_jet_momentum() {
    let mut depths = Vec::new();
    // The momentum step is 2.8x (15 to 25 m/s): at 1.8x (20 m/s) the
    // difference in depth lay within the scatter that a change of summation
    // order alone produces (about 15 %), and the test failed or passed on it.
    for (height, speed) in [(0.12, 15.0), (0.18, 15.0), (0.24, 15.0), (0.18, 25.0)] {
        let (d, m, lo, hi) = blow(height, speed);
        println!(
            "lance {height:.2} m, jet {speed} m/s: M = {m:.3} N, mean cavity depth {:.1} mm, Banks-Chandrasekhara {:.1}-{:.1} mm",
            1e3 * d,
            1e3 * lo,
            1e3 * hi
        );
        depths.push(d);
    }
    assert!(depths[0] > 0.015, "the jet digs a cavity");
    assert!(
        depths[0] > depths[1] && depths[1] > depths[2],
        "depth falls as the lance rises: {depths:?}"
    );
    assert!(
        depths[3] > depths[1],
        "depth grows with jet momentum: {depths:?}"
    );
}

/// A run started from the CSV snapshots of another reproduces its state
/// exactly, then follows it closely (the saved state lacks only the
/// accelerations of the last evaluation).
#[test]
fn a_run_started_from_a_saved_csv_matches_the_state_it_was_saved_from() {
    let dir = std::env::temp_dir().join(format!("sphdem-restart-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = jet_case(0.12, 15.0, 1.0).replace("[[lance]]", "[[lance_off]]");
    let text = text[..text.find("[[lance_off]]").unwrap()].to_string();
    let mut a = Simulation::new(common::case(&text));
    for _ in 0..50 {
        a.step().unwrap();
    }
    let path = dir.join("water.csv");
    sphdem::io::write_phase_csv(&path, &a.fluid[0], &sphdem::config::Field::ALL).unwrap();
    let restart = text.replace(
        "[[fill]]\nphase = \"water\"\nheight = 0.12",
        "[[initial]]\nphase = \"water\"\nfile = \"water.csv\"",
    );
    let case =
        sphdem::config::parse(dir.join("case.toml").to_str().unwrap(), &restart, &[]).unwrap();
    let mut b = Simulation::new(case);
    let (fa, fb) = (&a.fluid[0], &b.fluid[0]);
    assert_eq!(fa.len(), fb.len());
    // Same cells, same stable sort: the same order, bit for bit.
    assert_eq!(fa.pos, fb.pos);
    assert_eq!(fa.vel, fb.vel);
    assert_eq!(fa.density, fb.density);
    for _ in 0..20 {
        a.step().unwrap();
        b.step().unwrap();
    }
    let worst = (0..a.fluid[0].len())
        .map(|i| {
            let (p, q) = (a.fluid[0].pos.get(i), b.fluid[0].pos.get(i));
            (0..3).map(|k| (p[k] - q[k]).abs()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    println!("restart: largest position difference after 20 steps {worst:.3e} m");
    assert!(worst < 1e-3 * 0.015, "the restart follows the original");
    std::fs::remove_dir_all(&dir).ok();
}
