//! The rotating drum in flow: a full drum of glycerol started impulsively
//! spins up to solid-body rotation, as the viscous spin-up of a long
//! cylinder says (issue 15, item 7).
//!
//! The cylinder is long (periodic along its axis, no end caps), so the
//! flow is the classical one: u(r, t) = Omega r + 2 Omega R sum_n
//! J1(a_n r / R) / (a_n J0(a_n)) exp(-a_n^2 nu t / R^2), a_n the zeros of
//! J1, whose angular momentum is L / L_solid = 1 - sum_n (8 / a_n^2)
//! exp(-a_n^2 nu t / R^2). Glycerol at 20 C: 1260 kg/m^3, 1.41 Pa s (Segur
//! & Oberstar 1951), so the slowest mode decays in R^2 / (a_1^2 nu) =
//! 0.152 s and the drum is at solid body within 1 % after 1 s. The vessel
//! is closed and full, so the liquid may hold a pressure below its rest
//! value (clamp_negative_pressure = false), as it would under its
//! atmosphere.

mod common;
use common::DRUM;
use sphdem::simulation::Simulation;
use std::f64::consts::TAU;

const RADIUS: f64 = 0.05;
const OMEGA: f64 = TAU;
const NU: f64 = 1.41 / 1260.0;
/// The first zeros of J1.
const ZEROS: [f64; 8] = [
    3.831705970,
    7.015586670,
    10.17346814,
    13.32369194,
    16.47063005,
    19.61585851,
    22.76008438,
    25.90367209,
];

/// The spin-up's angular momentum over that of solid-body rotation.
fn spun_up(t: f64) -> f64 {
    1.0 - ZEROS
        .iter()
        .map(|a| 8.0 / (a * a) * (-a * a * NU * t / (RADIUS * RADIUS)).exp())
        .sum::<f64>()
}

/// (radius, azimuthal velocity) of every particle about the drum's y axis.
fn swirl(sim: &Simulation) -> Vec<(f64, f64)> {
    let f = &sim.state.fluid[0];
    (0..f.len())
        .map(|i| {
            let ([x, _, z], [vx, _, vz]) = (f.pos.get(i), f.vel.get(i));
            let r = x.hypot(z);
            // About +y, right-handed: omega x r = omega (z, 0, -x).
            (r, (vx * z - vz * x) / r)
        })
        .collect()
}

fn angular_momentum_fraction(sim: &Simulation) -> f64 {
    let s = swirl(sim);
    let l: f64 = s.iter().map(|(r, u)| r * u).sum();
    let solid: f64 = s.iter().map(|(r, _)| r * r * OMEGA).sum();
    l / solid
}

fn run_to(sim: &mut Simulation, t: f64) {
    while sim.state.time < t - 1e-9 {
        sim.step().unwrap();
    }
}

#[test]
#[ignore = "known miss (1 min): the spin-up is right in the mean (angular momentum 0.854 of solid body at 0.3 s against 0.924, 1.048 at 1 s) but the core empties and spins fast: 133 particles within 10 mm of the axis at the start, 28 at 1 s, u / (omega r) 1.83, 1.34, 1.12 in the 10 mm rings out to 30 mm (docs/validation.md, the drum)"]
fn a_full_drum_spins_up_to_solid_body_rotation() {
    let mut sim = Simulation::new(common::case(DRUM));
    let n = sim.state.fluid[0].len();
    let core = |sim: &Simulation| swirl(sim).iter().filter(|(r, _)| *r < 0.01).count();
    let core0 = core(&sim);
    run_to(&mut sim, 0.3);
    let (early, expected) = (angular_momentum_fraction(&sim), spun_up(0.3));
    println!("at 0.3 s: L / L_solid {early:.4}, viscous spin-up {expected:.4}");
    run_to(&mut sim, 1.0);
    let late = angular_momentum_fraction(&sim);
    println!(
        "at 1.0 s: L / L_solid {late:.4}, viscous spin-up {:.4}",
        spun_up(1.0)
    );
    // v = omega r in 10 mm rings.
    let s = swirl(&sim);
    let rings: Vec<f64> = (0..5)
        .map(|ring| {
            let (lo, hi) = (ring as f64 * 0.01, (ring + 1) as f64 * 0.01);
            let inside: Vec<_> = s.iter().filter(|(r, _)| *r >= lo && *r < hi).collect();
            let ratio =
                inside.iter().map(|(r, u)| u / (OMEGA * r)).sum::<f64>() / inside.len() as f64;
            println!(
                "ring {lo:.2}-{hi:.2} m: {} particles, u / (omega r) {ratio:.3}",
                inside.len()
            );
            ratio
        })
        .collect();
    let core1 = core(&sim);
    println!("within 10 mm of the axis: {core0} particles at the start, {core1} at 1 s");
    assert_eq!(sim.state.fluid[0].len(), n, "no particle lost");
    assert!(
        (early / expected - 1.0).abs() < 0.1,
        "{early} vs {expected}"
    );
    assert!((late - 1.0).abs() < 0.1, "{late}");
    for (ring, ratio) in rings.iter().enumerate() {
        assert!(
            (ratio - 1.0).abs() < 0.1,
            "ring {ring}: u / (omega r) {ratio}"
        );
    }
    assert!(
        core1 as f64 > 0.8 * core0 as f64,
        "the core empties: {core0} -> {core1}"
    );
}
