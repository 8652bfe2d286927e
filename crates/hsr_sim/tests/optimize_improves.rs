//! A short walking optimization improves the best fitness over its first generation.
//!
//! From the paper's Sec. 3.2 gait (AX 3, AY 3 cm, A_tau 1.5: walks, slowly), AX, AY and A_tau within
//! AX 2-5 cm, AY 2-7 cm, A_tau 1.2-2.0; population 6, 5 generations, 6-step episodes. Recorded
//! (`cargo test --release -p hsr_sim --test optimize_improves -- --nocapture`, seed 0): generation 0
//! best 12960, final best 6777 (AX 4.85, AY 4.86 cm, A_tau 1.38: 6 steps at 0.078 m/s); sec3.2 itself
//! scores 23967.

mod optimize_support;

use std::sync::Arc;

use hsr_sim::model::RobotModel;
use optimize_support::{objective_in, options, sec32_space};

#[test]
fn the_best_fitness_improves_over_the_first_generation() {
    let model = Arc::new(RobotModel::hsr9());
    let obj = objective_in(model.clone(), sec32_space(&model), 6, 6.0, 1, 0);
    let start = obj.evaluate(&obj.space().base_vector());
    let r = options(6, 5, 0, None).optimize(&obj, None, None, |_| {}).unwrap();
    let first = r.history[0].best;
    let x = &r.x;
    eprintln!(
        "sec3.2 itself: {start:.0}; best per generation: {:?}; final AX {:.2} AY {:.2} cm A_tau {:.3}, {} ({} steps, {:.3} m/s)",
        r.history.iter().map(|h| h.best.round()).collect::<Vec<_>>(),
        x[0],
        x[1],
        x[2],
        r.best.episodes[0].end_reason.as_str(),
        r.best.episodes[0].metrics.steps,
        r.best.episodes[0].metrics.mean_speed,
    );
    assert!(
        r.fitness < first,
        "no improvement: first generation {first}, final {}",
        r.fitness
    );
}
