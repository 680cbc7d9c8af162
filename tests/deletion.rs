//! Particles leaving the domain box are deleted and counted per phase.

mod common;
use sphdem::simulation::Simulation;

/// Phase a, a liquid block moving out of the box through its side.
fn leaving(extra: &str) -> sphdem::case::Case {
    common::case(&format!(
        r#"
[simulation]
end_time = 0.1
dt = 1e-3{extra}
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
"#
    ))
}

#[test]
fn particles_leaving_the_domain_are_deleted_and_counted() {
    // The loss is meant: allowed by the key.
    let mut sim = Simulation::new(leaving("\nmax_liquid_loss = 1.0"));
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

/// A liquid lost gradually, other than over an open top, stops the run
/// once past simulation.max_liquid_loss (5 %): issue 17, a drop that lost
/// 76 % of itself exited 0 with nothing said.
#[test]
fn a_liquid_that_drains_out_of_the_domain_stops_the_run() {
    let mut sim = Simulation::new(leaving(""));
    let e = loop {
        match sim.step() {
            Ok(()) => assert!(sim.state.time < 0.1, "ran to the end"),
            Err(e) => break e,
        }
    };
    println!("{e}");
    assert_eq!(e.phase, "a");
    assert!(e.reason.contains("max_liquid_loss"), "{}", e.reason);
    // 5 % of 250 is 12.5: the first column of 25 past the side stops it.
    assert!(
        sim.state.deleted[0] >= 13 && sim.state.deleted[0] <= 50,
        "{:?}",
        sim.state.deleted
    );
}

/// The loss counts from t = 0 across a resume: a checkpoint taken after
/// the first loss and resumed stops at the step the uninterrupted run stops
/// at (it counted from the resume before checkpoint format 2).
#[test]
fn the_liquid_loss_limit_counts_from_the_start_across_a_resume() {
    let stop_step = |sim: &mut Simulation| loop {
        if let Err(e) = sim.step() {
            assert!(e.reason.contains("max_liquid_loss"), "{}", e.reason);
            break sim.state.step;
        }
        assert!(sim.state.time < 0.1, "ran to the end");
    };
    // The block leaves two columns (20 %) in its first loss, more later.
    let limit = "\nmax_liquid_loss = 0.3";
    let direct = stop_step(&mut Simulation::new(leaving(limit)));
    let mut first = Simulation::new(leaving(limit));
    while first.state.deleted[0] == 0 {
        first.step().unwrap();
    }
    assert!(
        first.state.step < direct,
        "the first loss comes before the stop"
    );
    let mut resumed = Simulation::new(leaving(limit));
    resumed.restore(first.save()).unwrap();
    assert_eq!(stop_step(&mut resumed), direct);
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
