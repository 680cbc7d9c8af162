//! Physics against references (shared/reference/validation.md).

mod common;
use sphdem::simulation::Simulation;

/// Hydrostatic tank, wcsph: after settling, pressure against rho g (H - z).
/// The L2 error is averaged over snapshots every 0.05 s from 0.7 to 1.0 s,
/// so a residual acoustic wave is not sampled at a lucky instant.
#[test]
fn hydrostatic_tank_matches_rho_g_depth() {
    let case = common::case(
        r#"
[simulation]
end_time = 1.0
output_interval = 1.0
artificial_viscosity = 0.1   # damps the start-up acoustics: this case is about the end state
[kernel]
h = 0.025
[domain]
min = [0.0, 0.0, 0.0]
max = [0.1, 0.08, 0.25]
periodic = ["y"]
[[phase]]
name = "water"
rest_density = 1000.0
spacing = 0.01
sound_speed = 20.0
viscosity = 1.0e-3
[[block]]
phase = "water"
min = [0.0, 0.0, 0.0]
max = [0.1, 0.08, 0.2]
[boundary]
shape = "box"
min = [0.0, 0.0, 0.0]
max = [0.1, 0.08, 0.25]
open_top = true
"#,
    );
    let mut sim = Simulation::new(case);
    let rho0 = 1000.0;
    let (mut l2s, mut dev) = (vec![], 0.0f64);
    let mut next = 0.7;
    while sim.time < 1.0 - 1e-9 {
        sim.step().unwrap();
        if sim.time >= next {
            next += 0.05;
            let f = &sim.fluid[0];
            let top = f.pos.z.iter().cloned().fold(f64::MIN, f64::max) + 0.005;
            let (mut num, mut den) = (0.0, 0.0);
            for i in 0..f.len() {
                let exact = rho0 * 9.81 * (top - f.pos.z[i]);
                num += (f.pressure[i] - exact).powi(2);
                den += exact * exact;
                dev = dev.max((f.density[i] / rho0 - 1.0).abs());
            }
            l2s.push((num / den).sqrt());
        }
    }
    assert_eq!(sim.fluid[0].len(), 1600, "no particle may leave the tank");
    let l2 = l2s.iter().sum::<f64>() / l2s.len() as f64;
    let worst = l2s.iter().cloned().fold(0.0, f64::max);
    println!(
        "hydrostatic: mean L2 = {l2:.4} (worst {worst:.4} over {} snapshots), max |rho/rho0 - 1| = {dev:.4}",
        l2s.len()
    );
    assert!(l2 < 0.03, "pressure L2 error {l2}");
    assert!(dev < 0.01, "density deviation {dev}");
}

/// Martin & Moyce (1952) surge front, Z = x/a against T = t sqrt(2g/a).
#[test]
fn dam_break_front_follows_martin_moyce() {
    const T: [f64; 11] = [
        1.19, 1.43, 1.63, 1.83, 1.98, 2.20, 2.32, 2.51, 2.65, 2.83, 2.98,
    ];
    const Z: [f64; 11] = [
        1.44, 1.67, 1.89, 2.11, 2.33, 2.56, 2.78, 3.00, 3.22, 3.44, 3.67,
    ];
    let case = common::example("dam-break", &["simulation.end_time=0.17"]);
    let a: f64 = 0.05715;
    let dx = case.phases[0].spacing;
    let scale = (2.0 * 9.81 / a).sqrt();
    let mut sim = Simulation::new(case);
    let mut track = vec![];
    while sim.time * scale < 3.05 {
        sim.step().unwrap();
        let f = &sim.fluid[0];
        // The front: the furthest particle near the floor, plus half a spacing.
        let front = (0..f.len())
            .filter(|&i| f.pos.z[i] < 0.2 * a)
            .map(|i| f.pos.x[i])
            .fold(0.0, f64::max)
            + 0.5 * dx;
        track.push((sim.time * scale, front / a));
    }
    let mut err = 0.0;
    for (t, z) in T.iter().zip(Z) {
        let k = track.iter().position(|p| p.0 >= *t).unwrap();
        let (t0, z0) = track[k - 1];
        let (t1, z1) = track[k];
        let sim_z = z0 + (z1 - z0) * (t - t0) / (t1 - t0);
        err += (sim_z - z).abs() / z;
        println!("T = {t:.2}: experiment {z:.2}, sphdem {sim_z:.3}");
    }
    err /= T.len() as f64;
    println!("dam break: mean relative front error {err:.4}");
    assert!(err < 0.10, "mean relative error {err}");
    assert_eq!(sim.deleted[0], 0, "no particle may leak");
}

/// A cube in zero gravity becomes a sphere of the same volume.
#[test]
fn droplet_cube_relaxes_to_a_sphere() {
    let case = common::example("droplet", &[]);
    let mut sim = Simulation::new(case);
    let n0 = sim.fluid[0].len();
    let mass0 = n0 as f64 * sim.props[0].mass;
    let radius_spread = |sim: &Simulation| {
        let f = &sim.fluid[0];
        let n = f.len() as f64;
        let c = [
            f.pos.x.iter().sum::<f64>() / n,
            f.pos.y.iter().sum::<f64>() / n,
            f.pos.z.iter().sum::<f64>() / n,
        ];
        let mut r: Vec<f64> = (0..f.len())
            .map(|i| {
                let p = f.pos.get(i);
                ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) + (p[2] - c[2]).powi(2)).sqrt()
            })
            .collect();
        r.sort_by(f64::total_cmp);
        r[(0.99 * (r.len() - 1) as f64) as usize]
    };
    let side = 0.1;
    let radius = side * (3.0 / (4.0 * std::f64::consts::PI)).cbrt();
    let start = radius_spread(&sim) / radius;
    while sim.time < sim.case.simulation.end_time {
        sim.step().unwrap();
    }
    let end = radius_spread(&sim) / radius;
    println!("droplet: 99th percentile radius / R from {start:.3} to {end:.3}");
    assert!(start > 1.15, "the cube's corners start far out ({start})");
    assert!((end - 1.0).abs() < 0.10, "ends as a sphere: {end}");
    assert_eq!(sim.fluid[0].len(), n0);
    assert_eq!(
        sim.fluid[0].len() as f64 * sim.props[0].mass,
        mass0,
        "mass is conserved exactly"
    );
}
