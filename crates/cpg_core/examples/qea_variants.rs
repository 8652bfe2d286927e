//! QEA variants on the 8-D sphere ([-5, 5]^8, 16 bits, population 10): evaluations to reach f <= 1e-3
//! per seed 0..10 within 20,000 evaluations, for the defaults, Gray coding, the H-epsilon gate and other
//! rotation angles. A comparison table, no assertion (the tested claim is in `tests/qea_sphere.rs`).
//! Run with `cargo run --release -p cpg_core --example qea_variants`.

use cpg_core::qea::{MinimizeOptions, QeaOptions, StopReason, Termination, minimize};

const TARGET: f64 = 1e-3;
const BUDGET: u64 = 20_000;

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
            let r = minimize(&sphere, &[(-5.0, 5.0); 8], &opts).expect("valid options");
            (r.reason == StopReason::Target).then_some(r.evaluations)
        })
        .collect()
}

fn main() {
    let variants = [
        ("defaults", QeaOptions::default()),
        (
            "gray",
            QeaOptions {
                gray: true,
                ..Default::default()
            },
        ),
        (
            "h_epsilon=1e-3",
            QeaOptions {
                h_epsilon: Some(1e-3),
                ..Default::default()
            },
        ),
        (
            "h_epsilon=1e-2",
            QeaOptions {
                h_epsilon: Some(1e-2),
                ..Default::default()
            },
        ),
        (
            "gray+h_epsilon=1e-2",
            QeaOptions {
                gray: true,
                h_epsilon: Some(1e-2),
                ..Default::default()
            },
        ),
        (
            "delta=0.02pi",
            QeaOptions {
                delta: 0.02 * std::f64::consts::PI,
                ..Default::default()
            },
        ),
        (
            "delta=0.005pi",
            QeaOptions {
                delta: 0.005 * std::f64::consts::PI,
                ..Default::default()
            },
        ),
    ];
    for (name, o) in variants {
        let evals = evaluations_to_target(&o);
        let mut reached: Vec<u64> = evals.iter().flatten().copied().collect();
        reached.sort_unstable();
        let median = reached.get(reached.len() / 2).copied().unwrap_or(0);
        let shown: Vec<String> = evals.iter().map(|e| e.map_or("-".into(), |v| v.to_string())).collect();
        println!(
            "{name:<22} reached {}/10, median {median:>6}, per seed: {}",
            reached.len(),
            shown.join(" ")
        );
    }
}
