//! The 8-D sphere on [-5, 5]^8 with 16 bits and population 10: the default QEA reaches f <= 1e-3 within
//! 10,000 evaluations in at least 9 of 10 seeds. Run with `--nocapture` to see the evaluations per seed;
//! `cargo run --release -p cpg_core --example qea_variants` compares the Gray-code and H-epsilon variants.

use cpg_core::qea::{MinimizeOptions, QeaOptions, StopReason, Termination, minimize};

const TARGET: f64 = 1e-3;
const BUDGET: u64 = 10_000;

fn sphere(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum()
}

/// Evaluations needed to reach the target per seed 0..10 (`None`: not within the budget).
fn evaluations_to_target(qea: &QeaOptions) -> Vec<Option<u64>> {
    (0..10u64)
        .map(|seed| {
            let opts = MinimizeOptions {
                qea: QeaOptions { seed, ..qea.clone() },
                termination: Termination {
                    max_evaluations: Some(BUDGET),
                    target: Some(TARGET),
                    ..Default::default()
                },
                threads: None,
            };
            let r = minimize(&sphere, &[(-5.0, 5.0); 8], &opts).unwrap();
            assert_eq!(r.best.fitness <= TARGET, r.reason == StopReason::Target);
            (r.reason == StopReason::Target).then_some(r.evaluations)
        })
        .collect()
}

/// Prints the evaluations per seed and returns how many seeds reached the target.
fn summary(evals: &[Option<u64>]) -> usize {
    let reached: Vec<u64> = evals.iter().flatten().copied().collect();
    let mut sorted = reached.clone();
    sorted.sort_unstable();
    let median = sorted.get(sorted.len() / 2).copied().unwrap_or(0);
    let shown: Vec<String> = evals.iter().map(|e| e.map_or("-".into(), |v| v.to_string())).collect();
    println!(
        "reached {}/10, median {median:>6}, per seed: {}",
        reached.len(),
        shown.join(" ")
    );
    reached.len()
}

#[test]
fn default_qea_reaches_1e_3_on_the_8d_sphere_in_9_of_10_seeds() {
    let evals = evaluations_to_target(&QeaOptions::default());
    let reached = summary(&evals);
    assert!(
        reached >= 9,
        "reached {TARGET} within {BUDGET} evaluations in only {reached}/10 seeds: {evals:?}"
    );
}
