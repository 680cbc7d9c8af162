//! The thesis' own surface tension (its eq. 2.20, F = -sigma lap(c) n / |n|,
//! the thesis scheme) on its zero-gravity test: a cube of liquid becomes a
//! sphere (thesis section 2.5), issue 16 item 2.
//!
//! The `droplet` example (a 0.1 m cube of 20^3 particles, sigma = 1 N/m,
//! Tait c0 = 3 m/s) run with `scheme = "thesis"` at its parameters until
//! stop 38, h = 2.5 dx and mu = 4 Pa s. Measured
//! over 1.5 s: the cube rounds within 0.25 s (99th-percentile radius 1.20
//! -> 0.985 of the equal-volume R) but never settles: the radius swings
//! between 1.03 and 1.15 R to the end, the RMS speed grows from 0.01 to
//! 0.05 m/s after 1 s, and the symmetry breaks at 1.5 s. The pressure
//! inside is 320-510 Pa against Laplace's 2 sigma / R = 32 Pa: lap(c) / |n|
//! is a property of the kernel at the surface (of order 1 / h), not of the
//! surface's curvature, so a flat face is pulled about as hard as a curved
//! one (a cube of half the side: 600-700 Pa against 64.5, and squeezed to
//! 0.85 R).

mod common;
use sphdem::simulation::Simulation;
use sphdem::validate::cases::radius_p99;
use std::f64::consts::PI;

const SIDE: f64 = 0.1;

fn thesis_droplet() -> Simulation {
    Simulation::new(common::example(
        "droplet",
        &[
            "simulation.scheme=\"thesis\"",
            "kernel.h=0.0125",
            "phase.0.viscosity=4.0",
        ],
    ))
}

fn equal_volume_radius() -> f64 {
    SIDE * (3.0 / (4.0 * PI)).cbrt()
}

/// The mean pressure of the particles within R / 2 of the centroid,
/// averaged over the snapshots every 0.025 s from 0.25 s to 0.5 s.
fn inner_pressure(sim: &mut Simulation) -> f64 {
    let (mut sum, mut n) = (0.0, 0);
    let mut next = 0.25;
    while sim.state.time < 0.5 {
        sim.step().unwrap();
        if sim.state.time >= next {
            next += 0.025;
            let f = &sim.state.fluid[0];
            let np = f.len() as f64;
            let c = [&f.pos.x, &f.pos.y, &f.pos.z].map(|v| v.iter().sum::<f64>() / np);
            for i in 0..f.len() {
                let p = f.pos.get(i);
                let r2 = (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) + (p[2] - c[2]).powi(2);
                if r2 < (0.5 * equal_volume_radius()).powi(2) {
                    sum += f.pressure[i];
                    n += 1;
                }
            }
        }
    }
    sum / n as f64
}

#[test]
fn the_thesis_surface_tension_rounds_its_zero_gravity_cube() {
    let mut sim = thesis_droplet();
    let n = sim.state.fluid[0].len();
    let r0 = equal_volume_radius();
    let start = radius_p99(&sim) / r0;
    while sim.state.time < 0.25 {
        sim.step().unwrap();
    }
    let end = radius_p99(&sim) / r0;
    println!("99th-percentile radius / R: {start:.3} at 0, {end:.3} at 0.25 s");
    // A cube's corners stand at 1.2 R; a sphere's surface particles at 1.
    assert!(start > 1.15, "start {start}");
    assert!((end - 1.0).abs() < 0.1, "not rounded: {end}");
    assert_eq!(sim.state.fluid[0].len(), n, "particles lost");
}

#[test]
#[ignore = "missed: the thesis' eq. 2.20 holds 509 Pa inside the rounded cube (mean over 0.25-0.5 s) against Laplace's 2 sigma / R = 32 Pa, 16 times; its lap(c) / |n| is of order 1 / h, not the curvature (docs/validation.md)"]
fn the_thesis_surface_tension_holds_the_laplace_pressure() {
    let mut sim = thesis_droplet();
    let p = inner_pressure(&mut sim);
    let laplace = 2.0 * 1.0 / equal_volume_radius();
    println!("inner pressure {p:.1} Pa against 2 sigma / R = {laplace:.1} Pa");
    assert!((p / laplace - 1.0).abs() < 0.05, "{p} Pa");
}
