//! Quiet corners (issue 16, item 4): fluid at rest in a closed box stays at
//! rest at the box's faces, edges and corners.
//!
//! The wall-normal force once read a particle's depth from the walls'
//! kernel-weighted centroid, which lies nearer a particle in an edge (0.62
//! of its distance at a face) or a corner (0.43) than at a face: a gas at
//! rest in a closed box at zero gravity was pushed out of its corners
//! (largest speed 3.92 m/s in 1 s on this box, a liquid under gravity
//! 0.67 m/s: both tests failed); the depth now comes from the nearest wall
//! particle (0 and 0.10 m/s).

mod common;
use sphdem::simulation::Simulation;

const SPACING: f64 = 0.01;

/// A closed 0.08 m box filled with 8^3 particles of one phase, at rest.
fn closed_box(kind: &str, rest_density: f64, viscosity: f64, gravity: f64) -> String {
    format!(
        r#"
[simulation]
scheme = "wcsph"
end_time = 1.0
dt = "auto"
cfl = 0.25
output_interval = 1.0
gravity = [0.0, 0.0, {gravity}]
artificial_viscosity = 0.05
[kernel]
h = 0.025
[domain]
min = [-0.02, -0.02, -0.02]
max = [0.1, 0.1, 0.1]
[[phase]]
name = "fluid"
kind = "{kind}"
rest_density = {rest_density}
spacing = {SPACING}
eos = "tait"
sound_speed = 10.0
viscosity = {viscosity}
[[block]]
phase = "fluid"
min = [0.0, 0.0, 0.0]
max = [0.08, 0.08, 0.08]
[boundary]
shape = "box"
min = [0.0, 0.0, 0.0]
max = [0.08, 0.08, 0.08]
"#
    )
}

/// The largest particle speed over every step of 1 s, and the particles
/// left at the end.
fn largest_speed(text: &str) -> (f64, usize) {
    let mut sim = Simulation::new(common::case(text));
    let mut largest: f64 = 0.0;
    while sim.state.time < 1.0 - 1e-9 {
        sim.step().unwrap();
        let v = &sim.state.fluid[0].vel;
        for i in 0..v.len() {
            let [x, y, z] = v.get(i);
            largest = largest.max((x * x + y * y + z * z).sqrt());
        }
    }
    (largest, sim.state.fluid[0].len())
}

#[test]
fn a_closed_box_of_gas_at_zero_gravity_stays_at_rest_in_its_corners() {
    let (speed, n) = largest_speed(&closed_box("gas", 1.2, 1.8e-5, 0.0));
    println!("gas, zero gravity: largest speed {speed:.3e} m/s, {n} particles");
    assert_eq!(n, 512);
    // Under 1 % of the sound speed (issue 16).
    assert!(speed < 0.01 * 10.0, "largest speed {speed} m/s");
}

#[test]
fn a_closed_box_of_liquid_under_gravity_stays_at_rest_in_its_corners() {
    let (speed, n) = largest_speed(&closed_box("liquid", 1000.0, 1.0e-3, -9.81));
    let limit = (2.0 * 9.81 * SPACING).sqrt();
    println!("liquid, gravity: largest speed {speed:.3e} m/s against {limit:.3} m/s");
    assert_eq!(n, 512);
    assert!(speed < limit, "largest speed {speed} m/s");
}
