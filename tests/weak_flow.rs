//! A liquid has no yield stress: a weak force sets it flowing under gravity
//! as it does without, however small the force (issue 15, item 4: the
//! bottom-stirred bath whose plumes barely stir it). With the hydrostatic
//! pressure in the pair terms a settled column is a jammed packing whose
//! yield stress scales with the pressure (docs/validation.md, "Mixing
//! time"); `simulation.hydrostatic_split` takes it out of them.

mod common;
use sphdem::simulation::Simulation;
use std::f64::consts::TAU;

const SIDE: f64 = 0.16;

/// Water at a 20 mm spacing, as both tanks hold it.
const WATER: &str = r#"[[phase]]
name = "water"
rest_density = 998.0
spacing = 0.02
sound_speed = 10.0
viscosity = 1.0e-3"#;

/// A water column 0.3 m deep over a floor, periodic in x and y (20 mm
/// particles, c = 10 m/s, alpha = 0.01, as the `mixing` case), settled for
/// 0.5 s, then driven for 3.5 s by the body force f0 sin(k y) along x (a
/// Kolmogorov flow), the hydrostatic pressure split off. Returns the
/// amplitude of u_x's sin(k y) mode over the bulk (0.08-0.22 m above the
/// floor) in the last second, per unit f0 (s), and the largest particle
/// speed after the settling.
fn response(f0: f64, gravity: f64) -> (f64, f64) {
    let text = format!(
        r#"
[simulation]
scheme = "wcsph"
end_time = 4.0
output_interval = 4.0
gravity = [0.0, 0.0, {gravity}]
artificial_viscosity = 0.01
hydrostatic_split = true
[kernel]
h = 0.05
[domain]
min = [0.0, 0.0, 0.0]
max = [{SIDE}, {SIDE}, 0.4]
periodic = ["x", "y"]
{WATER}
[[block]]
phase = "water"
min = [0.0, 0.0, 0.0]
max = [{SIDE}, {SIDE}, 0.3]
[settling]
until = 0.5
damping_time = 0.05
[boundary]
shape = "box"
min = [0.0, 0.0, 0.0]
max = [{SIDE}, {SIDE}, 0.4]
open_top = true
"#
    );
    let mut sim = Simulation::try_new(common::case(&text)).unwrap();
    let k = TAU / SIDE;
    let (mut sum, mut samples, mut fastest) = (0.0, 0, 0.0_f64);
    while sim.state.time < 4.0 - 1e-9 {
        let t0 = sim.state.time;
        sim.step().unwrap();
        let t = sim.state.time;
        if t <= 0.5 {
            continue;
        }
        let f = &mut sim.state.fluid[0];
        for i in 0..f.len() {
            let mut v = f.vel.get(i);
            fastest = fastest.max((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt());
            v[0] += (t - t0) * f0 * (k * f.pos.y[i]).sin();
            f.vel.set(i, v);
        }
        if t > 3.0 {
            let bulk: Vec<usize> = (0..f.len())
                .filter(|&i| f.pos.z[i] > 0.08 && f.pos.z[i] < 0.22)
                .collect();
            let mode: f64 = bulk
                .iter()
                .map(|&i| 2.0 * f.vel.x[i] * (k * f.pos.y[i]).sin())
                .sum();
            sum += mode / bulk.len() as f64;
            samples += 1;
        }
    }
    (sum / samples as f64 / f0, fastest)
}

/// Under a force of 0.01 m/s^2 (a shear stress of rho f0 / k = 0.25 Pa)
/// the column under gravity flows as the same column without gravity,
/// within 25 %; unforced, it stays at rest (largest speed below sqrt(2 g
/// dx), as the quiet boxes of `tests/corners.rs`).
#[test]
fn a_weak_force_sets_a_resting_column_flowing_as_without_gravity() {
    let f0 = 0.01;
    let (free, _) = response(f0, 0.0);
    let (under, _) = response(f0, -9.81);
    println!("response to f0 = {f0} m/s^2: {under:.4} s under gravity, {free:.4} s without");
    assert!((under / free - 1.0).abs() < 0.25, "{under} against {free}");
    let (_, fastest) = response(0.0, -9.81);
    let bound = (2.0 * 9.81 * 0.02_f64).sqrt();
    println!("unforced under gravity: largest speed {fastest:.4} m/s (bound {bound:.3})");
    assert!(fastest < bound, "{fastest} m/s");
}

/// The largest kinetic energy from 1 to 4 s of a tank 0.4 m long
/// (periodic across, walls at both ends) whose water, 0.3 m deep, starts
/// hydrostatic and moving at 0.3 m/s along it, over its energy at the
/// start: the walls stop it and it sloshes; with no forcing its energy can
/// only fall.
fn sloshing_energy_ratio(split: bool) -> f64 {
    let text = format!(
        r#"
[simulation]
scheme = "wcsph"
end_time = 4.0
output_interval = 4.0
gravity = [0.0, 0.0, -9.81]
artificial_viscosity = 0.01
hydrostatic_split = {split}
[kernel]
h = 0.05
[domain]
min = [0.0, 0.0, 0.0]
max = [0.4, {SIDE}, 0.5]
periodic = ["y"]
{WATER}
[[block]]
phase = "water"
min = [0.0, 0.0, 0.0]
max = [0.4, {SIDE}, 0.3]
velocity = [0.3, 0.0, 0.0]
[boundary]
shape = "box"
min = [0.0, 0.0, 0.0]
max = [0.4, {SIDE}, 0.5]
open_top = true
"#
    );
    let mut sim = Simulation::try_new(common::case(&text)).unwrap();
    let start = sim.kinetic_energy()[0];
    let mut largest = 0.0_f64;
    while sim.state.time < 4.0 - 1e-9 {
        sim.step().unwrap();
        if sim.state.time > 1.0 {
            largest = largest.max(sim.kinetic_energy()[0]);
        }
    }
    largest / start
}

/// Without the split the sloshing tank's energy falls (control).
#[test]
fn a_sloshing_tank_loses_energy() {
    let ratio = sloshing_energy_ratio(false);
    println!("largest kinetic energy over 1-4 s / at the start: {ratio:.3}");
    assert!(ratio < 1.0, "{ratio}");
}

/// The same tank under the hydrostatic split: 0.45 of its start (stop 36).
/// With the surface map read from the top layer's heights it gained
/// energy, 13.2 times its start by 4 s: that map did not move as the flow
/// in and out of a column makes the surface move, and the horizontal part
/// of -grad b did the work (docs/validation.md, "Mixing time").
#[test]
fn a_sloshing_tank_under_the_split_loses_energy() {
    let ratio = sloshing_energy_ratio(true);
    println!("largest kinetic energy over 1-4 s / at the start, split: {ratio:.3}");
    assert!(ratio < 1.0, "{ratio}");
}
