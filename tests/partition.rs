//! A run split over ranks (threads standing for MPI processes, through the
//! same exchanges) gives the same bits as one process: every particle of
//! every phase, the clock and the loss counts; and the exchanges lose and
//! duplicate no particle (issue 18).

mod common;

use proptest::prelude::*;
use sphdem::case::Case;
use sphdem::ranks::threads;
use sphdem::simulation::Simulation;

/// What a run of `steps` on `ranks` ranks leaves: the particles gathered on
/// rank 0 in one process's order (encoded), the time, the deletions, the
/// particles that changed rank on the way, and the times the slabs were cut
/// again.
fn run(case: &Case, ranks: usize, steps: usize) -> (Vec<u8>, f64, Vec<u64>, u64, u64) {
    let handles: Vec<_> = threads::ranks(ranks)
        .into_iter()
        .map(|rank| {
            let case = case.clone();
            std::thread::spawn(move || {
                let mut sim = Simulation::new(case);
                sim.distribute(Box::new(rank));
                for _ in 0..steps {
                    sim.step().unwrap();
                }
                let traffic = sim.traffic_over_ranks().unwrap_or_default();
                let migrated = traffic.iter().map(|r| r.migrated).sum();
                let rebalanced = traffic.first().map_or(0, |r| r.rebalanced);
                let fluid = sim.gather_fluid();
                fluid.map(|f| {
                    let bytes = postcard::to_allocvec(&f).unwrap();
                    let deleted = sim.state.deleted.clone();
                    (bytes, sim.state.time, deleted, migrated, rebalanced)
                })
            })
        })
        .collect();
    let mut results: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    results.remove(0).expect("rank 0 gathers")
}

/// Runs `case` on 1 to 4 ranks; returns the times the slabs were cut again.
fn matches_one_process(case: &Case, steps: usize) -> u64 {
    matches_one_process_over(case, steps, true, 4)
}

/// [`matches_one_process`] on 1 to `most` ranks, asserting that particles
/// changed rank on the way when `migrating`. The couplings' cases stop at
/// 3 ranks: on CI's two cores a fourth thread rank only waits (the MPI
/// tests run converter-water, lance, contacts and buoyancy, over 4).
fn matches_one_process_over(case: &Case, steps: usize, migrating: bool, most: usize) -> u64 {
    let one = run(case, 1, steps);
    let mut rebalanced = 0;
    for ranks in 2..=most {
        let many = run(case, ranks, steps);
        rebalanced += many.4;
        assert!(
            many.3 > 0 || !migrating,
            "{ranks} ranks: no particle changed rank"
        );
        assert_eq!(many.1, one.1, "{ranks} ranks: time");
        assert_eq!(many.2, one.2, "{ranks} ranks: deletions");
        assert!(
            many.0 == one.0,
            "{ranks} ranks: the particles differ from one process's"
        );
    }
    rebalanced
}

#[test]
fn a_dam_break_thrown_across_the_cuts_matches_one_process_bit_for_bit() {
    // The column collapses and moves at 1 m/s across the cuts, whose
    // slabs are cut again as it goes.
    let case = common::example("dam-break", &["block.0.velocity=[1.0, 0.0, 0.0]"]);
    assert!(
        matches_one_process(&case, 150) > 0,
        "the slabs were never cut again"
    );
}

#[test]
fn a_layer_wrapping_across_a_periodic_cut_matches_one_process_bit_for_bit() {
    // Periodic along x too: the last rank's particles wrap into the first's.
    let case = common::example(
        "dam-break",
        &[
            r#"domain.periodic=["x", "y"]"#,
            "block.0.max=[0.4, 0.02286, 0.02]",
            "block.0.velocity=[1.0, 0.0, 0.0]",
        ],
    );
    matches_one_process(&case, 150);
}

#[test]
fn the_thesis_scheme_over_ranks_matches_one_process_bit_for_bit() {
    // Its density and forces in two passes over several ranks, against
    // the one sweep of one process.
    let case = common::example(
        "dam-break",
        &[
            r#"simulation.scheme="thesis""#,
            "block.0.velocity=[1.0, 0.0, 0.0]",
        ],
    );
    matches_one_process(&case, 250);
}

#[test]
fn ranks_with_nothing_to_own_still_take_part() {
    // A column two spacings wide: three or four layers of cells across x,
    // so of four ranks some own none at the start.
    let case = common::example(
        "dam-break",
        &[
            "block.0.max=[0.0057, 0.02286, 0.1143]",
            "block.0.velocity=[1.0, 0.0, 0.0]",
        ],
    );
    matches_one_process(&case, 120);
}

#[test]
fn a_drop_under_surface_tension_over_ranks_matches_one_process_bit_for_bit() {
    // The curvature CSF's surface pass: outermost flags and curvatures the
    // copies take from their owners between its two sweeps and after.
    let case = common::example(
        "droplet",
        &[
            "block.0.max=[0.05, 0.05, 0.05]",
            "block.0.velocity=[1.0, 0.0, 0.0]",
        ],
    );
    matches_one_process_over(&case, 100, false, 3);
}

#[test]
fn a_turning_drum_over_ranks_matches_one_process_bit_for_bit() {
    // Every rank turns every wall; the liquid dragged round crosses the cuts
    // (over 2 and 3 ranks: a fourth thread rank on CI's two cores only waits).
    let case = common::case(common::DRUM);
    matches_one_process_over(&case, 300, true, 3);
}

/// Gas fired down and along x at a water layer across every cut: the
/// two meet by DEM contacts. Each gas particle lands in a hollow between
/// two water particles (half a spacing along x), so pairs touch across
/// every cut and the sub-steps need the copies' states from their owners
/// (without that exchange the test fails at 2 ranks); `scheme` the step's.
fn gas_fired_at_water(scheme: &str) -> Case {
    common::case(&gas_fired_at_water_text(scheme))
}

fn gas_fired_at_water_text(scheme: &str) -> String {
    let text = r#"
[simulation]
scheme = "SCHEME"
coupling = "sph-dem"
end_time = 1.0
output_interval = 1.0
dt = DT
[kernel]
h = 0.05
[domain]
min = [0.0, 0.0, 0.0]
max = [0.42, 0.175, 0.4]
periodic = ["y"]
[[phase]]
name = "water"
kind = "liquid"
rest_density = 1000.0
spacing = 0.0175
eos = "tait"
sound_speed = 15.0
viscosity = 1.0e-3
[[phase]]
name = "gas"
kind = "gas"
rest_density = 10.0
spacing = 0.0175
eos = "ideal-gas"
stiffness = 100.0
viscosity = 1.8e-5
[[block]]
phase = "water"
min = [0.0, 0.0, 0.0]
max = [0.42, 0.175, 0.105]
[[block]]
phase = "gas"
min = [0.00875, 0.0, 0.115]
max = [0.41125, 0.175, 0.15]
velocity = [0.3, 0.0, -1.5]
[boundary]
shape = "box"
min = [0.0, 0.0, 0.0]
max = [0.42, 0.175, 0.4]
open_top = true
"#;
    let dt = if scheme == "thesis" {
        "2.0e-4"
    } else {
        "\"auto\""
    };
    text.replace("SCHEME", scheme).replace("DT", dt)
}

#[test]
fn dem_contacts_across_the_cuts_match_one_process_bit_for_bit() {
    for scheme in ["wcsph", "thesis"] {
        matches_one_process_over(&gas_fired_at_water(scheme), 300, true, 3);
    }
}

#[test]
fn gas_buoyed_up_through_water_across_the_cuts_matches_one_process_bit_for_bit() {
    // A pocket of gas across the cuts under a layer of water, thrown up
    // and along x, lifted by buoyancy, meeting the water by DEM: the added
    // mass it sheds leaving the water hands its momentum to the water
    // about it, on whichever rank that water is (without gathering every
    // rank's releases the test fails at 2 ranks).
    let gas = r#"
[[block]]
phase = "gas"
min = [0.00875, 0.0, 0.115]
max = [0.41125, 0.175, 0.15]
velocity = [0.3, 0.0, -1.5]
"#;
    let inside = r#"
[[block]]
phase = "gas"
min = [0.09625, 0.0, 0.045]
max = [0.32375, 0.0875, 0.0625]
velocity = [1.0, 0.0, 1.0]
[[block]]
phase = "water"
min = [0.0, 0.0, 0.0725]
max = [0.42, 0.175, 0.09]
"#;
    let text = gas_fired_at_water_text("wcsph")
        .replace(gas, inside)
        .replace("max = [0.42, 0.175, 0.105]", "max = [0.42, 0.175, 0.035]");
    matches_one_process_over(&common::case(&text), 400, true, 3);
}

/// A displacement in [-1, 1) from a seed and a particle's tag.
fn jitter(seed: u64, tag: u64, axis: u64) -> f64 {
    let mut x =
        seed ^ tag.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ axis.wrapping_mul(0xD1B5_4A32_D192_ED03);
    x ^= x >> 33;
    x = x.wrapping_mul(0xFF51_AFD7_ED55_8CCD);
    x ^= x >> 33;
    (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Particles displaced by up to h (more than a step moves them), then
    /// exchanged: each is owned by exactly one rank, the owner of its
    /// layer, and each rank's halo copies are exactly the particles in the
    /// layers it reads.
    #[test]
    fn an_exchange_loses_and_duplicates_no_particle(
        ranks in 2usize..=5,
        seed in any::<u64>(),
        periodic in any::<bool>(),
    ) {
        let mut sets = vec!["block.0.max=[0.2, 0.02286, 0.05]"];
        if periodic {
            sets.push(r#"domain.periodic=["x", "y"]"#);
        }
        let case = common::example("dam-break", &sets);
        let handles: Vec<_> = threads::ranks(ranks)
            .into_iter()
            .map(|rank| {
                let case = case.clone();
                std::thread::spawn(move || {
                    let mut sim = Simulation::new(case);
                    let (h, total) = (sim.case.kernel.h, sim.state.fluid[0].len());
                    // Each particle tagged by its index, in vy.
                    for (i, vy) in sim.state.fluid[0].vel.y.iter_mut().enumerate() {
                        *vy = i as f64;
                    }
                    sim.distribute(Box::new(rank));
                    let f = &mut sim.state.fluid[0];
                    for i in 0..f.len() {
                        let tag = f.vel.y[i] as u64;
                        f.pos.x[i] = (f.pos.x[i] + h * jitter(seed, tag, 0)).clamp(0.0, 0.2);
                        f.pos.z[i] = (f.pos.z[i] + h * jitter(seed, tag, 2)).clamp(0.0, 0.05);
                    }
                    sim.exchange_particles();
                    let p = sim.partition.as_ref().unwrap();
                    let (me, slabs) = (p.rank(), p.slabs().clone());
                    let f = &sim.state.fluid[0];
                    let layer = |i: usize| sim.setup.grid.coords(f.pos.get(i))[0];
                    let (mut owned, mut halo) = (Vec::new(), Vec::new());
                    for i in 0..f.len() {
                        let entry = (f.vel.y[i] as u64, layer(i));
                        if slabs.owner(entry.1) == me { owned.push(entry) } else { halo.push(entry.0) }
                    }
                    (total, owned, halo, slabs.halo_layers(me))
                })
            })
            .collect();
        let results: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
        let total = results[0].0 as u64;
        let mut owned: Vec<(u64, usize)> = results.iter().flat_map(|r| r.1.clone()).collect();
        owned.sort_unstable();
        let tags: Vec<u64> = owned.iter().map(|o| o.0).collect();
        prop_assert_eq!(tags, (0..total).collect::<Vec<_>>());
        for (r, (_, _, halo, reads)) in results.iter().enumerate() {
            let mut expected: Vec<u64> = (owned.iter())
                .filter(|o| reads.contains(&o.1))
                .map(|o| o.0)
                .collect();
            let mut got = halo.clone();
            expected.sort_unstable();
            got.sort_unstable();
            prop_assert_eq!(got, expected, "rank {}'s halo", r);
        }
    }
}

/// The ladle with its tuyere blowing from the start and faster, every
/// batch making room among the water of several ranks (its exit on the
/// axis, where the cuts of 2 and 4 ranks lie), the gas dispersed in the
/// water (its drag) or meeting it by DEM.
fn ladle(dispersed: bool) -> Case {
    let text = sphdem::examples::find("ladle-water").expect("example exists");
    let mut text = (text.replace("hydrostatic_split = true", "hydrostatic_split = false"))
        .replace("[settling]\nuntil = 0.5\ndamping_time = 0.05\n", "");
    if !dispersed {
        text = text.replace(
            "[[interaction]]\nphases = [\"water\", \"gas\"]\nmodel = \"dispersed\"\n",
            "",
        );
    }
    let sets = [
        "tuyere.0.start_time=0.0",
        "tuyere.0.diameter=0.06",
        "tuyere.0.speed=5.0",
        "tuyere.0.mass_rate=1.0e-2",
    ];
    let overrides: Vec<_> = (sets.iter())
        .map(|s| sphdem::case::Override::parse(s).unwrap())
        .collect();
    sphdem::case::parse("ladle-water", &text, &overrides).unwrap()
}

#[test]
fn a_tuyere_seeding_inside_a_bath_over_ranks_matches_one_process_bit_for_bit() {
    matches_one_process_over(&ladle(false), 250, false, 3);
}

#[test]
fn dispersed_bubbles_over_ranks_match_one_process_bit_for_bit() {
    // Their drag, and its reaction on the water gathered over the
    // bubbles' copies (a bubbly plume rising on the axis, across the cuts
    // of 2 and 4 ranks: the water barely moves from one rank to another).
    matches_one_process_over(&ladle(true), 250, false, 3);
}

#[test]
fn a_tracer_mixing_across_the_cuts_matches_one_process_bit_for_bit() {
    // The dam-break's column traced in its upper half, thrown across the
    // cuts: the eddy diffusivity of the copies from their owners.
    let text = sphdem::examples::find("dam-break")
        .expect("example exists")
        .to_string()
        + "[[tracer]]\nphase = \"water\"\nmin = [0.0, 0.0, 0.06]\nmax = [0.05715, 0.02286, 0.1143]\n";
    let throw = sphdem::case::Override::parse("block.0.velocity=[1.0, 0.0, 0.0]").unwrap();
    let case = sphdem::case::parse("dam-break", &text, &[throw]).unwrap();
    assert!(case.tracers.len() == 1);
    matches_one_process_over(&case, 150, true, 3);
}

#[test]
fn the_hydrostatic_split_over_ranks_matches_one_process_bit_for_bit() {
    // The ladle as shipped (split, dispersed), blowing from the start: the
    // bath's top mapped on every rank from every rank's particles.
    let case = common::example(
        "ladle-water",
        &[
            "settling.until=0.001",
            "tuyere.0.start_time=0.001",
            "tuyere.0.diameter=0.06",
            "tuyere.0.speed=5.0",
            "tuyere.0.mass_rate=1.0e-2",
        ],
    );
    assert!(case.simulation.hydrostatic_split);
    matches_one_process_over(&case, 200, false, 3);
}

/// Runs `case` to 4 ms and resumes it from its checkpoint to 8 ms, in
/// `dir`, over `ranks` thread ranks.
fn run_and_resume(case: &Case, ranks: usize, dir: &std::path::Path) {
    use sphdem::case::Override;
    use sphdem::run::{Progress, RunOptions, resume_over, run_over};
    let handles: Vec<_> = threads::ranks(ranks)
        .into_iter()
        .zip(threads::ranks(ranks))
        .map(|(first, second)| {
            let (case, dir) = (case.clone(), dir.to_path_buf());
            std::thread::spawn(move || {
                let later = [Override::parse("simulation.end_time=0.008").unwrap()];
                let options = RunOptions {
                    out: dir.clone(),
                    force: true,
                    progress: Progress::Quiet,
                    max_steps: None,
                };
                run_over(case, &options, Box::new(first)).unwrap();
                resume_over(&dir, &later, Progress::Quiet, Box::new(second)).unwrap();
            })
        })
        .collect();
    handles.into_iter().for_each(|h| h.join().unwrap());
}

#[test]
fn a_run_over_ranks_resumes_from_its_checkpoints_as_one_process_does() {
    // A settling stage to 2 ms too: its damping and its report on the way.
    let text = format!(
        "{}\n[settling]\nuntil = 0.002\ndamping_time = 0.01\n",
        sphdem::examples::find("dam-break").unwrap()
    );
    let mut case = common::case(&text);
    case.simulation.end_time = 0.004;
    case.blocks[0].velocity = [1.0, 0.0, 0.0];
    let (one, three) = (
        common::tempdir("resume-one"),
        common::tempdir("resume-three"),
    );
    run_and_resume(&case, 1, &one);
    run_and_resume(&case, 3, &three);
    assert!(
        three.join("checkpoint.rank2.bin").exists(),
        "each rank its part"
    );
    let compared = common::same_run_files(&one, &three).unwrap_or_else(|e| panic!("{e}"));
    assert!(compared > 6, "{compared} files");
}
