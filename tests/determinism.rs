//! Same case, same seed: bit-identical state with 1 and 2 threads.

mod common;
use sphdem::case::TracerCfg;
use sphdem::simulation::Simulation;

/// A pool of `threads` workers to run a case in.
fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

fn run(threads: usize, scheme: &str, split: bool) -> Simulation {
    let pool = pool(threads);
    pool.install(|| {
        let mut case = common::example(
            "dam-break",
            &[
                &format!("simulation.scheme=\"{scheme}\""),
                "simulation.dt=2e-5",
                &format!("simulation.hydrostatic_split={split}"),
            ],
        );
        // A tracer in the column's top half: its eddy diffusion gathers too.
        case.tracers.push(TracerCfg {
            phase: "water".into(),
            min: [0.0, 0.0, 0.06],
            max: [0.06, 0.03, 0.12],
            value: 1.0,
            time: 0.0,
        });
        let mut sim = Simulation::new(case);
        for _ in 0..60 {
            sim.step().unwrap();
        }
        sim
    })
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    // The hydrostatic split's surface map and background too (wcsph).
    for (scheme, split) in [("wcsph", false), ("thesis", false), ("wcsph", true)] {
        let (a, b) = (run(1, scheme, split), run(2, scheme, split));
        let (fa, fb) = (&a.state.fluid[0], &b.state.fluid[0]);
        assert_eq!(fa.pos, fb.pos, "{scheme}: positions");
        assert_eq!(fa.vel, fb.vel, "{scheme}: velocities");
        assert_eq!(fa.density, fb.density, "{scheme}: densities");
        assert_eq!(fa.acc, fb.acc, "{scheme}: accelerations");
        assert_eq!(fa.tracer, fb.tracer, "{scheme}: tracer");
        let mixed = fa
            .tracer
            .as_ref()
            .unwrap()
            .iter()
            .any(|&c| c > 0.0 && c < 1.0);
        assert!(mixed, "{scheme}: the tracer has begun to mix");
        assert_eq!(a.kinetic_energy(), b.kinetic_energy());
        // The run really moved: the test would pass vacuously on a frozen state.
        assert!(
            a.max_speed() > 1e-3,
            "{scheme}: the column has started to fall"
        );
    }
}

/// A cube of liquid pulled round by the curvature CSF (its surface pass).
#[test]
fn a_drop_under_surface_tension_does_not_depend_on_the_thread_count() {
    let run = |threads: usize| {
        let pool = pool(threads);
        pool.install(|| {
            let case = common::example("droplet", &["block.0.max=[0.05, 0.05, 0.05]"]);
            let mut sim = Simulation::new(case);
            for _ in 0..40 {
                sim.step().unwrap();
            }
            sim
        })
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a.state.fluid[0].pos, b.state.fluid[0].pos);
    assert_eq!(a.state.fluid[0].acc, b.state.fluid[0].acc);
    assert!(a.max_speed() > 1e-4, "the corners have begun to move");
}

/// Water under a gas jet: contact sub-steps, buoyancy and seeding in play.
fn run_jet(threads: usize, scheme: &str) -> (Simulation, usize) {
    let text = common::jet_case(scheme, "end_time = 1.0\noutput_interval = 1.0\ndt = 1.5e-4");
    let pool = pool(threads);
    pool.install(|| {
        let mut sim = Simulation::new(common::case(&text));
        let mut substeps = 0;
        for _ in 0..100 {
            sim.step().unwrap();
            substeps += sim.state.dem_substeps;
        }
        (sim, substeps)
    })
}

#[test]
fn sph_dem_results_do_not_depend_on_the_thread_count() {
    for scheme in ["wcsph", "thesis"] {
        let ((a, sub_a), (b, sub_b)) = (run_jet(1, scheme), run_jet(2, scheme));
        assert_eq!(sub_a, sub_b);
        assert!(sub_a > 100, "{scheme}: the jet reached the water");
        assert!(a.state.seeded[1] > 0);
        for (fa, fb) in a.state.fluid.iter().zip(&b.state.fluid) {
            assert_eq!(fa.pos, fb.pos, "{scheme}: positions");
            assert_eq!(fa.vel, fb.vel, "{scheme}: velocities");
            assert_eq!(fa.density, fb.density, "{scheme}: densities");
        }
    }
}

/// Bubbles dispersed in water (their drag on the water and its reaction,
/// gathered in two passes): the same state with 1 and 2 threads.
#[test]
fn dispersed_bubbles_do_not_depend_on_the_thread_count() {
    let text = r#"
[simulation]
end_time = 1.0
output_interval = 1.0
dt = 2.0e-4
[kernel]
h = 0.025
[domain]
min = [0.0, 0.0, 0.0]
max = [0.1, 0.1, 0.2]
[[phase]]
name = "water"
rest_density = 998.0
spacing = 0.01
sound_speed = 15.0
[[phase]]
name = "air"
kind = "gas"
rest_density = 1.2
spacing = 0.01
eos = "ideal-gas"
stiffness = 400.0
[[interaction]]
phases = ["water", "air"]
model = "dispersed"
[[block]]
phase = "water"
min = [0.0, 0.0, 0.0]
max = [0.1, 0.1, 0.1]
[[tuyere]]
phase = "air"
position = [0.05, 0.05, 0.02]
diameter = 0.035
speed = 1.0
rate = 700.0
[boundary]
shape = "box"
min = [0.0, 0.0, 0.0]
max = [0.1, 0.1, 0.2]
open_top = true
"#;
    let run = |threads: usize| {
        let pool = pool(threads);
        pool.install(|| {
            let mut sim = Simulation::new(common::case(text));
            for _ in 0..100 {
                sim.step().unwrap();
            }
            sim
        })
    };
    let (a, b) = (run(1), run(2));
    assert!(
        a.state.fluid[1].len() >= 7,
        "{} bubbles",
        a.state.fluid[1].len()
    );
    for (fa, fb) in a.state.fluid.iter().zip(&b.state.fluid) {
        assert_eq!(fa.pos, fb.pos, "positions");
        assert_eq!(fa.vel, fb.vel, "velocities");
        assert_eq!(fa.acc, fb.acc, "accelerations");
    }
}
