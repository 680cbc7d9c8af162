//! A run split over ranks (threads standing for MPI processes, the same
//! exchanges) gives the same bits as one process: every particle of every
//! phase, the clock and the loss counts (issue 18).

mod common;

use sphdem::ranks::threads;
use sphdem::simulation::Simulation;

/// The case run for `steps` on `ranks` ranks: the particles gathered on rank
/// 0 in one process's order, encoded, and the time, step and deletions.
fn run(case: &sphdem::case::Case, ranks: usize, steps: usize) -> (Vec<u8>, f64, Vec<u64>) {
    let handles: Vec<_> = threads::ranks(ranks)
        .into_iter()
        .map(|rank| {
            let case = case.clone();
            std::thread::spawn(move || {
                let mut sim = Simulation::new(case);
                sim.distribute(Box::new(rank)).unwrap();
                for _ in 0..steps {
                    sim.step().unwrap();
                }
                let fluid = sim.gather_fluid();
                fluid.map(|f| {
                    (
                        postcard::to_allocvec(&f).unwrap(),
                        sim.state.time,
                        sim.state.deleted.clone(),
                    )
                })
            })
        })
        .collect();
    let mut results: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    results.remove(0).expect("rank 0 gathers")
}

#[test]
fn a_dam_break_over_two_to_four_ranks_matches_one_process_bit_for_bit() {
    // The column collapses across the cuts: particles migrate every step.
    let case = common::example("dam-break", &[]);
    let steps = 400;
    let one = run(&case, 1, steps);
    for ranks in 2..=4 {
        let many = run(&case, ranks, steps);
        assert_eq!(many.1, one.1, "{ranks} ranks: time");
        assert_eq!(many.2, one.2, "{ranks} ranks: deletions");
        assert!(
            many.0 == one.0,
            "{ranks} ranks: the particles differ from one process's"
        );
    }
}
