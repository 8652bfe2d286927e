//! The evaluator seam of the walking optimization (`optimize_on`): an evaluator that simulates the jobs
//! in another order and in sub-batches (as remote workers do) gives the thread pool's result bit for bit;
//! an evaluator that fails ends the run with its error; the `generation` seed schedule draws fresh,
//! shared seeds per generation.

mod optimize_support;

use hsr_sim::Error;
use hsr_sim::optimize::{EpisodeEvaluator, EpisodeScore, SeedSchedule, WalkingObjective};
use optimize_support::{assert_same, objective, options};

/// Scores the jobs back to front, in sub-batches of 3, recording every batch's seeds.
#[derive(Default)]
struct Shuffled {
    batches: Vec<Vec<u64>>,
}

impl EpisodeEvaluator for Shuffled {
    fn score_episodes(&mut self, o: &WalkingObjective, jobs: &[(&[f64], u64)]) -> hsr_sim::Result<Vec<EpisodeScore>> {
        self.batches.push(jobs.iter().map(|j| j.1).collect());
        let mut out: Vec<Option<EpisodeScore>> = vec![None; jobs.len()];
        let order: Vec<usize> = (0..jobs.len()).rev().collect();
        for chunk in order.chunks(3) {
            for &i in chunk {
                out[i] = Some(o.score_episode(jobs[i].0, jobs[i].1));
            }
        }
        Ok(out.into_iter().map(Option::unwrap).collect())
    }
}

#[test]
fn another_evaluator_gives_the_pool_result() {
    let obj = objective("walk", 3, 3.0, 2, 7);
    let opts = options(4, 3, 2, Some(2));
    let pool = opts.optimize(&obj, None, None, |_| {}).unwrap();
    let mut shuffled = Shuffled::default();
    let other = opts.optimize_on(&obj, None, None, &mut shuffled, |_| {}).unwrap();
    assert_same(&pool, &other);
    // Statistics are counted on the driver, whatever simulated the episodes.
    assert_eq!(pool.search_stats, other.search_stats);
    assert_eq!(other.search_stats.episodes, 4 * 3 * 2);
    // Three generations of 4 candidates x 2 seeds, then the result's own episodes.
    assert_eq!(shuffled.batches.len(), 4);
    assert!(shuffled.batches[..3].iter().all(|b| b.len() == 8));
}

struct Failing;

impl EpisodeEvaluator for Failing {
    fn score_episodes(&mut self, _: &WalkingObjective, _: &[(&[f64], u64)]) -> hsr_sim::Result<Vec<EpisodeScore>> {
        Err(Error::Evaluation("worker 3 cannot open the model".into()))
    }
}

#[test]
fn a_failing_evaluator_ends_the_run_with_its_error() {
    let obj = objective("walk", 3, 3.0, 1, 0);
    let e = options(4, 3, 0, None)
        .optimize_on(&obj, None, None, &mut Failing, |_| {})
        .unwrap_err();
    assert!(e.to_string().contains("worker 3 cannot open the model"), "{e}");
}

#[test]
fn the_generation_schedule_shares_fresh_seeds_per_generation() {
    let run = objective("walk", 3, 3.0, 2, 100);
    let fresh = run.clone().with_schedule(SeedSchedule::Generation);
    assert_eq!(run.generation_seeds(0), vec![100, 101]);
    assert_eq!(run.generation_seeds(5), vec![100, 101]);
    assert_eq!(fresh.generation_seeds(0), vec![100, 101]);
    assert_eq!(fresh.generation_seeds(1), vec![102, 103]);
    assert_eq!(fresh.generation_seeds(5), vec![110, 111]);
    let mut seen = Shuffled::default();
    let r = options(3, 3, 1, None)
        .optimize_on(&fresh, None, None, &mut seen, |_| {})
        .unwrap();
    // Every candidate of generation g is simulated on generation g's seeds.
    for (g, batch) in seen.batches[..3].iter().enumerate() {
        let seeds = fresh.generation_seeds(g as u64);
        assert_eq!(batch, &seeds.repeat(3), "generation {g}");
    }
    // The result's own episodes are generation 0's seeds.
    assert_eq!(seen.batches[3], vec![100, 101]);
    assert_eq!(
        r.best.episodes.iter().map(|e| e.seed).collect::<Vec<_>>(),
        vec![100, 101]
    );
    // Generation 0 is the same under both schedules.
    let same = options(3, 1, 1, None).optimize(&run, None, None, |_| {}).unwrap();
    assert_eq!(same.history[0].best.to_bits(), r.history[0].best.to_bits());
}

#[test]
fn seed_schedules_parse_by_name() {
    assert_eq!("generation".parse::<SeedSchedule>().unwrap(), SeedSchedule::Generation);
    assert_eq!("run".parse::<SeedSchedule>().unwrap(), SeedSchedule::Run);
    let e = "epoch".parse::<SeedSchedule>().unwrap_err().to_string();
    assert!(e.contains("seed_schedule") && e.contains("epoch"), "{e}");
}
