//! Particles leaving the domain box are deleted and counted per phase.

mod common;
use sphdem::simulation::Simulation;

#[test]
fn particles_leaving_the_domain_are_deleted_and_counted() {
    let case = common::case(
        r#"
[simulation]
end_time = 0.1
dt = 1e-3
output_interval = 0.1
gravity = [0.0, 0.0, 0.0]
[kernel]
h = 0.025
[domain]
min = [0.0, 0.0, 0.0]
max = [0.1, 0.1, 0.1]
periodic = ["y"]
[[phase]]
name = "a"
rest_density = 1000.0
spacing = 0.01
sound_speed = 10.0
[[phase]]
name = "b"
rest_density = 1000.0
spacing = 0.01
sound_speed = 10.0
[[block]]
phase = "a"
min = [0.05, 0.0, 0.0]
max = [0.1, 0.1, 0.05]
velocity = [1.0, 0.0, 0.0]
[[block]]
phase = "b"
min = [0.0, 0.0, 0.06]
max = [0.05, 0.1, 0.1]
"#,
    );
    let mut sim = Simulation::new(case);
    let start = [
        sim.state.fluid[0].len() as u64,
        sim.state.fluid[1].len() as u64,
    ];
    assert_eq!(start, [250, 200]);
    let mut seen_partial = false;
    while sim.state.time < 0.1 - 1e-9 {
        sim.step().unwrap();
        for (a, &n0) in start.iter().enumerate() {
            assert_eq!(
                sim.state.fluid[a].len() as u64 + sim.state.deleted[a],
                n0,
                "present + deleted = initial"
            );
        }
        seen_partial |= sim.state.deleted[0] > 0 && !sim.state.fluid[0].is_empty();
    }
    assert!(seen_partial, "the block leaves column by column");
    // Phase a has moved 0.1 m in x, clean out of the box; b stayed, and the
    // periodic y axis deleted nothing.
    assert_eq!(sim.state.deleted, vec![250, 0]);
    assert_eq!(sim.state.fluid[1].len(), 200);
}

#[test]
fn a_phase_flung_out_of_the_domain_in_one_step_is_an_instability() {
    // 40 m/s over dt = 1 ms: four of the block's five columns leave the
    // box in the first step, below the speed limit (100 m/s).
    let case = common::case(
        r#"
[simulation]
end_time = 0.1
dt = 1e-3
output_interval = 0.1
gravity = [0.0, 0.0, 0.0]
[kernel]
h = 0.025
[domain]
min = [0.0, 0.0, 0.0]
max = [0.1, 0.1, 0.1]
[[phase]]
name = "a"
rest_density = 1000.0
spacing = 0.01
sound_speed = 10.0
[[block]]
phase = "a"
min = [0.05, 0.0, 0.0]
max = [0.1, 0.1, 0.05]
velocity = [40.0, 0.0, 0.0]
"#,
    );
    let mut sim = Simulation::new(case);
    let e = sim.step().unwrap_err();
    let text = e.to_string();
    assert!(
        e.phase == "a" && text.contains("200 of its 250 particles (80 %) left the domain"),
        "{text}"
    );
    assert!(
        e.position[0] > 0.09,
        "where the first went: {:?}",
        e.position
    );
}
