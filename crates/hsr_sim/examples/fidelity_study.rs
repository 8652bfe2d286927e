//! Does the optimizer's cheap objective rank candidates as the exact one does? (docs/guide/optimize.md,
//! "Multi-fidelity search with early ends".)
//!
//! N candidates drawn uniformly from the paper's default search space (around the `walk` preset), one
//! episode each (seed 0), scored with eq. (15) four ways: the search objective (`fast` profile with early
//! ends), `fast` with full-length episodes, `accurate` with early ends, and `accurate` with full-length
//! episodes (the exact objective). Prints the rank correlations (Spearman rho, Kendall tau-b) between
//! them, how many of the exact top 10 the search's top 10 / 20 contain, the simulated seconds each
//! needed, and the share early ends saved.
//!
//! Run: `cargo run --release -p hsr_sim --example fidelity_study [-- --candidates N]`
use std::sync::Arc;
use std::time::Instant;

use cpg_core::fitness::FitnessWeights;
use cpg_core::qea::thread_pool;
use hsr_sim::episode::{EarlyStop, EpisodeOptions};
use hsr_sim::model::RobotModel;
use hsr_sim::optimize::{CandidateScore, SearchSpace, WalkingObjective};
use hsr_sim::params::WalkParams;
use hsr_sim::profile::PhysicsProfile;
use hsr_sim::random::Random;

/// Ranks (0-based; ties get the mean rank).
fn ranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
            j += 1;
        }
        for &k in &idx[i..=j] {
            r[k] = (i + j) as f64 / 2.0;
        }
        i = j + 1;
    }
    r
}

fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

fn spearman(a: &[f64], b: &[f64]) -> f64 {
    pearson(&ranks(a), &ranks(b))
}

/// Kendall's tau-b.
fn kendall(a: &[f64], b: &[f64]) -> f64 {
    let (mut c, mut d, mut ta, mut tb) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    for i in 0..a.len() {
        for j in i + 1..a.len() {
            let (x, y) = ((a[i] - a[j]).signum(), (b[i] - b[j]).signum());
            if a[i] == a[j] && b[i] == b[j] {
                continue;
            } else if a[i] == a[j] {
                ta += 1.0;
            } else if b[i] == b[j] {
                tb += 1.0;
            } else if x == y {
                c += 1.0;
            } else {
                d += 1.0;
            }
        }
    }
    (c - d) / ((c + d + ta) * (c + d + tb)).sqrt()
}

fn top(v: &[f64], k: usize) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    idx.truncate(k);
    idx
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args
        .iter()
        .position(|a| a == "--candidates")
        .and_then(|i| args.get(i + 1))
        .map_or(300, |s| s.parse().expect("--candidates N"));
    let model = Arc::new(RobotModel::hsr9());
    let space = SearchSpace::paper(WalkParams::preset("walk").unwrap(), &model).unwrap();
    let mut rng = Random::new(2026, 7);
    let xs: Vec<Vec<f64>> = (0..n)
        .map(|_| {
            space
                .bounds()
                .iter()
                .map(|&(lo, hi)| lo + (hi - lo) * rng.uniform())
                .collect()
        })
        .collect();
    let pool = thread_pool(None).unwrap();
    let objective = |profile: PhysicsProfile, early: bool| {
        let mut e = EpisodeOptions {
            early_stop: early.then(EarlyStop::default),
            ..Default::default()
        };
        e.sim.world = profile.world(e.sim.world);
        WalkingObjective::new(model.clone(), space.clone(), FitnessWeights::default(), e, 1, 0).unwrap()
    };
    let configs = [
        ("fast, early ends (search)", PhysicsProfile::Fast, true),
        ("fast, full length", PhysicsProfile::Fast, false),
        ("accurate, early ends", PhysicsProfile::Accurate, true),
        ("accurate, full length (exact)", PhysicsProfile::Accurate, false),
    ];
    let mut fits: Vec<Vec<f64>> = Vec::new();
    println!(
        "{n} candidates uniform in the default search space, seed 0, {} threads",
        pool.current_num_threads()
    );
    println!("| objective | wall s | simulated s | early ends (stalled / falling) | saved vs full length |");
    println!("|---|---|---|---|---|");
    for (name, profile, early) in configs {
        let obj = objective(profile, early);
        let t0 = Instant::now();
        let scores: Vec<CandidateScore> = obj.score_all(&xs, &pool);
        let wall = t0.elapsed().as_secs_f64();
        let st = obj.stats();
        println!(
            "| {name} | {wall:.1} | {:.0} | {} / {} | {:.1} % |",
            st.simulated_s,
            st.ends[4],
            st.ends[5],
            100.0 * st.saved_share()
        );
        fits.push(scores.iter().map(|s| s.fitness).collect());
    }
    println!();
    println!("| pair | Spearman rho | Kendall tau-b | exact top 10 in the first's top 10 / top 20 |");
    println!("|---|---|---|---|");
    let exact = &fits[3];
    let exact_top = top(exact, 10);
    for (i, j) in [(0, 1), (2, 3), (1, 3), (0, 3)] {
        let (a, b) = (&fits[i], &fits[j]);
        let t10 = top(a, 10);
        let t20 = top(a, 20);
        let in10 = exact_top.iter().filter(|k| t10.contains(k)).count();
        let in20 = exact_top.iter().filter(|k| t20.contains(k)).count();
        let note = if j == 3 {
            format!("{in10} / {in20}")
        } else {
            "-".to_string()
        };
        println!(
            "| {} vs {} | {:.3} | {:.3} | {note} |",
            configs[i].0,
            configs[j].0,
            spearman(a, b),
            kendall(a, b)
        );
    }
    // The candidates that walk (no fall, some progress): does the order among the good ones hold?
    let good: Vec<usize> = (0..n).filter(|&k| exact[k] < 5e4).collect();
    if good.len() > 3 {
        let a: Vec<f64> = good.iter().map(|&k| fits[0][k]).collect();
        let b: Vec<f64> = good.iter().map(|&k| exact[k]).collect();
        println!(
            "\namong the {} candidates whose exact fitness is below 5e4 (they walk): Spearman {:.3}, Kendall {:.3} (search vs exact)",
            good.len(),
            spearman(&a, &b),
            kendall(&a, &b)
        );
    }
}
