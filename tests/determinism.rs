//! Same case, same seed: bit-identical state with 1 and 2 threads.

mod common;
use sphdem::simulation::Simulation;

fn run(threads: usize, scheme: &str) -> Simulation {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let case = common::example(
            "dam-break",
            &[
                &format!("simulation.scheme=\"{scheme}\""),
                "simulation.dt=2e-5",
            ],
        );
        let mut sim = Simulation::new(case);
        for _ in 0..60 {
            sim.step().unwrap();
        }
        sim
    })
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    for scheme in ["wcsph", "seed"] {
        let (a, b) = (run(1, scheme), run(2, scheme));
        let (fa, fb) = (&a.fluid[0], &b.fluid[0]);
        assert_eq!(fa.pos, fb.pos, "{scheme}: positions");
        assert_eq!(fa.vel, fb.vel, "{scheme}: velocities");
        assert_eq!(fa.density, fb.density, "{scheme}: densities");
        assert_eq!(fa.acc, fb.acc, "{scheme}: accelerations");
        assert_eq!(a.kinetic_energy(), b.kinetic_energy());
        // The run really moved: the test would pass vacuously on a frozen state.
        assert!(
            a.max_speed() > 1e-3,
            "{scheme}: the column has started to fall"
        );
    }
}
