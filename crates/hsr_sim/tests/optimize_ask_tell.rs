//! The optimizer seam (`AskTell`): the driver runs an optimizer that is not the QEA with the same features
//! (history, result, checkpoint and exact resume, the stop, re-scoring), and refuses what it asks for
//! outside the search space.

mod optimize_support;

use std::sync::atomic::{AtomicBool, Ordering};

use cpg_core::qea::{StopReason, Termination};
use hsr_sim::optimize::{AskTell, Checkpoint, OptimizeOptions, PoolEvaluator, optimize_on};
use hsr_sim::{Error, Result};
use optimize_support::{objective, record_bits};
use serde_json::{Value, json};

/// Uniform random search with a counter-based generator (SplitMix64 of seed and draw index): its whole
/// state is the bounds, the seed and the number of draws, so a restored optimizer continues exactly.
#[derive(Clone)]
struct Uniform {
    bounds: Vec<(f64, f64)>,
    seed: u64,
    batch: usize,
    draws: u64,
    /// Rows of the next ask: `Some(i)` puts row i outside the bounds; `interrupt` makes ask fail as Ctrl-C.
    outside: Option<usize>,
    interrupt_at: Option<u64>,
    told: Vec<usize>,
}

fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Uniform {
    fn new(bounds: &[(f64, f64)], seed: u64, batch: usize) -> Self {
        Uniform {
            bounds: bounds.to_vec(),
            seed,
            batch,
            draws: 0,
            outside: None,
            interrupt_at: None,
            told: Vec::new(),
        }
    }
}

impl AskTell for Uniform {
    fn name(&self) -> String {
        "uniform".into()
    }
    fn settings(&self) -> Result<Value> {
        Ok(json!({"batch": self.batch}))
    }
    fn ask(&mut self) -> Result<Vec<Vec<f64>>> {
        if self.interrupt_at == Some(self.told.len() as u64) {
            return Err(Error::Interrupted);
        }
        let mut xs = Vec::new();
        for _ in 0..self.batch {
            let x: Vec<f64> = self
                .bounds
                .iter()
                .map(|&(lo, hi)| {
                    self.draws += 1;
                    let u = (splitmix(self.seed ^ splitmix(self.draws)) >> 11) as f64 / (1u64 << 53) as f64;
                    lo + u * (hi - lo)
                })
                .collect();
            xs.push(x);
        }
        if let Some(i) = self.outside {
            xs[i][0] = self.bounds[0].1 + 1.0;
        }
        Ok(xs)
    }
    fn tell(&mut self, xs: &[Vec<f64>], fitness: &[f64]) -> Result<()> {
        assert_eq!(xs.len(), fitness.len());
        self.told.push(xs.len());
        Ok(())
    }
    fn state(&self) -> Result<Value> {
        Ok(json!({"draws": self.draws, "told": self.told}))
    }
    fn restore(&mut self, state: Value) -> Result<()> {
        self.draws = state["draws"].as_u64().unwrap();
        self.told = serde_json::from_value(state["told"].clone()).unwrap();
        Ok(())
    }
}

fn run_options(generations: u64) -> OptimizeOptions {
    OptimizeOptions {
        seed: 5,
        termination: Termination {
            generations: Some(generations),
            ..Default::default()
        },
        ..Default::default()
    }
}

#[test]
fn another_optimizer_gets_the_history_result_and_exact_resume() {
    let obj = objective("walk", 3, 3.0, 1, 5);
    let pool = cpg_core::qea::thread_pool(Some(2)).unwrap();
    let bounds = obj.space().bounds().to_vec();
    let mut full_opt = Uniform::new(&bounds, 5, 3);
    let full = optimize_on(
        &obj,
        &mut full_opt,
        &run_options(4),
        None,
        None,
        &mut PoolEvaluator(&pool),
        |_| {},
    )
    .unwrap();
    assert_eq!(full.optimizer, "uniform");
    assert_eq!((full.generations, full.evaluations), (4, 12));
    assert_eq!(full_opt.told, vec![3; 4], "told every population it asked for");
    assert_eq!(
        full.resolution,
        vec![0.0; bounds.len()],
        "continuous: no encoding floor"
    );
    // The history's best is the running minimum; the result is the best candidate evaluated, whose
    // re-simulated episodes give its fitness bit for bit.
    for w in full.history.windows(2) {
        assert!(w[1].best <= w[0].best);
    }
    assert_eq!(full.fitness, full.history[3].best);
    assert_eq!(full.best.fitness.to_bits(), full.fitness.to_bits());

    // Stopped after two generations, then resumed from the checkpoint: the uninterrupted result.
    let path = std::env::temp_dir().join(format!("hsr_sim_ask_tell_{}.json", std::process::id()));
    let mut opts = run_options(4);
    opts.checkpoint = Some(path.clone());
    let stop = AtomicBool::new(false);
    let part = optimize_on(
        &obj,
        &mut Uniform::new(&bounds, 5, 3),
        &opts,
        None,
        Some(&stop),
        &mut PoolEvaluator(&pool),
        |r| stop.store(r.generation == 1, Ordering::Relaxed),
    )
    .unwrap();
    assert_eq!((part.reason, part.generations), (StopReason::Stopped, 2));
    let checkpoint = Checkpoint::read(&path).unwrap();
    assert_eq!(checkpoint.optimizer_state()["draws"], 2 * 3 * bounds.len());
    let mut fresh = Uniform::new(&bounds, 5, 3);
    let resumed = optimize_on(
        &obj,
        &mut fresh,
        &run_options(4),
        Some(checkpoint),
        None,
        &mut PoolEvaluator(&pool),
        |_| {},
    )
    .unwrap();
    assert_eq!(record_bits(&resumed.history), record_bits(&full.history));
    assert_eq!(resumed.x, full.x);
    assert_eq!(resumed.fitness.to_bits(), full.fitness.to_bits());
    assert_eq!(fresh.told, vec![3; 4]);

    // Another batch size is another optimizer setting: refused before any episode.
    let checkpoint = Checkpoint::read(&path).unwrap();
    let e = optimize_on(
        &obj,
        &mut Uniform::new(&bounds, 5, 4),
        &run_options(4),
        Some(checkpoint),
        None,
        &mut PoolEvaluator(&pool),
        |_| panic!("no generation should run"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("optimizer settings"), "{e}");
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn rescoring_takes_the_best_distinct_candidates_evaluated() {
    let obj = objective("walk", 3, 3.0, 1, 5);
    let pool = cpg_core::qea::thread_pool(Some(2)).unwrap();
    let bounds = obj.space().bounds().to_vec();
    let mut opts = run_options(3);
    opts.rescore = Some(hsr_sim::optimize::Rescore {
        top_k: 4,
        episode: obj.episode_options().clone(),
        validator: None,
        episodes: None,
    });
    let r = optimize_on(
        &obj,
        &mut Uniform::new(&bounds, 5, 3),
        &opts,
        None,
        None,
        &mut PoolEvaluator(&pool),
        |_| {},
    )
    .unwrap();
    assert_eq!(r.rescored.len(), 4);
    let f: Vec<f64> = r.rescored.iter().map(|c| c.search_fitness).collect();
    assert!(f.windows(2).all(|w| w[0] <= w[1]), "best first: {f:?}");
    assert_eq!(f[0], r.history[2].best);
    // Re-scored on the same options and seeds, each candidate gets its search fitness back.
    for c in &r.rescored {
        assert_eq!(c.score.fitness.to_bits(), c.search_fitness.to_bits());
    }
}

#[test]
fn candidates_outside_the_space_and_ctrl_c_in_the_optimizer() {
    let obj = objective("walk", 3, 3.0, 1, 5);
    let pool = cpg_core::qea::thread_pool(Some(1)).unwrap();
    let bounds = obj.space().bounds().to_vec();
    let mut bad = Uniform::new(&bounds, 5, 3);
    bad.outside = Some(2);
    let e = optimize_on(
        &obj,
        &mut bad,
        &run_options(2),
        None,
        None,
        &mut PoolEvaluator(&pool),
        |_| panic!("no generation should run"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("`optimizer` = uniform") && e.contains("x[2, ax]") && e.contains("outside"),
        "{e}"
    );
    // Ctrl-C inside the optimizer after the first generation: a clean stop with the best so far.
    let mut interrupted = Uniform::new(&bounds, 5, 3);
    interrupted.interrupt_at = Some(1);
    let r = optimize_on(
        &obj,
        &mut interrupted,
        &run_options(5),
        None,
        None,
        &mut PoolEvaluator(&pool),
        |_| {},
    )
    .unwrap();
    assert_eq!((r.reason, r.generations), (StopReason::Stopped, 1));
    // ... and in generation 0 there is nothing to return: the interrupt is the error.
    let mut first = Uniform::new(&bounds, 5, 3);
    first.interrupt_at = Some(0);
    let e = optimize_on(
        &obj,
        &mut first,
        &run_options(5),
        None,
        None,
        &mut PoolEvaluator(&pool),
        |_| {},
    )
    .unwrap_err();
    assert_eq!(e, Error::Interrupted);
    // A budget smaller than the first population is refused by name.
    let mut o = run_options(5);
    o.termination.max_evaluations = Some(2);
    let e = optimize_on(
        &obj,
        &mut Uniform::new(&bounds, 5, 3),
        &o,
        None,
        None,
        &mut PoolEvaluator(&pool),
        |_| {},
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("`max_evaluations` = 2"), "{e}");
}
