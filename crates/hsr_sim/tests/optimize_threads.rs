//! Thread independence of the walking optimization: 1 and 2 worker threads give bit-identical histories
//! and best solutions (episodes are pure functions of their inputs; the QEA update is sequential).

mod optimize_support;

use optimize_support::{assert_same, objective, options};

#[test]
fn one_and_two_threads_give_identical_results() {
    // Two episodes per candidate, so the parallel job list interleaves candidates and seeds.
    let obj = objective("walk", 3, 3.0, 2, 11);
    let one = options(4, 3, 5, Some(1)).optimize(&obj, None, None, |_| {}).unwrap();
    let two = options(4, 3, 5, Some(2)).optimize(&obj, None, None, |_| {}).unwrap();
    assert_same(&one, &two);
    assert_eq!(one.evaluations, 12);
    assert_eq!(obj.seeds(), &[11, 12]);
    // The best's episodes, simulated again after the run, reproduce its fitness exactly.
    assert_eq!(one.best.fitness.to_bits(), one.fitness.to_bits());
    assert_eq!(one.best.episodes.len(), 2);
    // The history is the QEA's: best non-increasing, mean between best and worst.
    for w in one.history.windows(2) {
        assert!(w[1].best <= w[0].best);
    }
    for r in &one.history {
        assert!(r.best.is_finite() && r.mean <= r.worst, "{r:?}");
    }
}
