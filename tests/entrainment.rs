//! A lance jet's entrainment (`physics/entrainment.rs`): its particles fly
//! at the exit speed until the last kernel radius before the bath, then
//! meet it at the free jet's centre-line speed with the momentum they left
//! with.

use sphdem::physics::entrainment::CENTRE_LINE_DECAY;
use sphdem::simulation::Simulation;
use sphdem::validate::cavity::{GAS_PHASE, one_particle_lance};

/// The jet-cavity gas and nozzle (15 m/s) 0.36 m (21 d0) over a still
/// water layer at zero gravity, so that nothing but the entrainment slows
/// the jet in flight.
fn case() -> sphdem::case::Case {
    let text = format!(
        r#"
[simulation]
coupling = "sph-dem"
end_time = 0.05
output_interval = 0.05
gravity = [0.0, 0.0, 0.0]
[kernel]
h = 0.0375
[domain]
min = [-0.12, -0.12, 0.0]
max = [0.12, 0.12, 0.45]
[[phase]]
name = "water"
kind = "liquid"
rest_density = 998.0
spacing = 0.015
sound_speed = 10.0
{GAS_PHASE}
[boundary]
shape = "none"
[[block]]
phase = "water"
min = [-0.12, -0.12, 0.0]
max = [0.12, 0.12, 0.045]
{}"#,
        one_particle_lance("height = 0.36", 15.0)
    );
    sphdem::case::parse("entrainment.toml", &text, &[]).unwrap()
}

#[test]
fn a_lance_particle_meets_the_bath_at_the_free_jets_centre_line_speed() {
    let mut sim = Simulation::new(case());
    let h = sim.case.kernel.h;
    let (mut before, mut landing) = (0, Vec::new());
    // Until the jet's front comes within a quarter of h of the still bath:
    // the spent gas (at zero gravity it stays) would then slow the stretch.
    let mut front: f64 = 0.0;
    while front < 0.36 - 0.25 * h {
        sim.step().unwrap();
        let (gas, emitter) = &sim.state.emitters[0];
        let u0 = emitter.exit_speed();
        let jet = emitter.free_jets(10.0, sim.state.bath_level, h)[0];
        assert!((jet.reach - 0.36).abs() < 1e-9, "{}", jet.reach);
        // The stretch lies at 20-21 d0: u_c / u0 = B d0 / x = 0.28-0.30.
        assert!(jet.landing / (CENTRE_LINE_DECAY * jet.diameter) > 3.0);
        let f = &sim.state.fluid[*gas];
        for i in 0..f.len() {
            let (p, v) = (f.pos.get(i), f.vel.get(i));
            let (x, _) = jet.coordinates(p);
            let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            front = front.max(x);
            if x < jet.landing - 0.01 {
                before += 1;
                assert_eq!(f.inertia[i], 1.0, "in flight at x = {x}");
                assert!(
                    (speed / u0 - 1.0).abs() < 0.02,
                    "in flight at x = {x}: {speed} m/s"
                );
            } else if x >= jet.landing && x < jet.reach - 0.5 * h {
                // Short of the water's contact reach (2 r = h / 2). The
                // slowed particles push each other a little: each is held
                // to 10 %, their mean to 2 %.
                let uc = u0 * CENTRE_LINE_DECAY * jet.diameter / x;
                let (p, s) = (f.inertia[i] * speed / u0, speed / uc);
                assert!(
                    (p - 1.0).abs() < 0.1 && (s - 1.0).abs() < 0.1,
                    "at x = {x}: inertia {} x {speed} m/s, u_c = {uc} m/s",
                    f.inertia[i]
                );
                landing.push((p, s));
            }
        }
    }
    let n = landing.len() as f64;
    let momentum = landing.iter().map(|l| l.0).sum::<f64>() / n;
    let speed = landing.iter().map(|l| l.1).sum::<f64>() / n;
    println!(
        "{before} in flight, {n} landing: momentum {momentum:.4} of the exit's, speed {speed:.4} of u_c"
    );
    assert!(
        (momentum - 1.0).abs() < 0.02,
        "momentum {momentum} of the exit's"
    );
    assert!((speed - 1.0).abs() < 0.02, "speed {speed} of u_c");
    assert!(
        before > 1000 && n > 20.0,
        "{before} in flight, {n} landing (particle-steps)"
    );
}
