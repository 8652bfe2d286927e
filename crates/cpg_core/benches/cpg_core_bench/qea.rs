//! QEA benchmarks: the cost of one generation (P = 10, D = 8, N = 16) with a trivial objective, and
//! evaluations per second on 1 and 2 threads with objectives costing about 100 us and 1 ms, each against
//! its ceiling: the same evaluations as one parallel loop, without the per-generation barrier.
use std::hint::black_box;
use std::time::Duration;

use cpg_core::qea::{Qea, QeaOptions, Termination, thread_pool};
use criterion::{BenchmarkId, Criterion, SamplingMode, Throughput};
use rayon::prelude::*;

const BOUNDS: [(f64, f64); 8] = [(-5.0, 5.0); 8];
const POPULATION: u64 = 10;

fn sphere(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum()
}

/// `iterations` steps of dependent floating-point work (5,400 = about 100 us, measured by the
/// `objective_100us` bench); the sine arguments stay within [-1.01, 1.01], so the cost hardly depends on
/// x (near-equal work per evaluation).
fn costly(x: &[f64], iterations: usize) -> f64 {
    let mut s = 0.0f64;
    for i in 0..iterations {
        s = (s + 1e-3 * x[i % x.len()]).sin();
    }
    s + sphere(x)
}

pub fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("qea");

    let mut q = Qea::new(&BOUNDS, QeaOptions::default()).unwrap();
    g.bench_function("generation_p10_d8_b16_ask_tell", |b| {
        b.iter(|| {
            if q.generation() >= 100_000 {
                q = Qea::new(&BOUNDS, QeaOptions::default()).unwrap();
            }
            let f: Vec<f64> = q.ask().iter().map(|x| sphere(x)).collect();
            q.tell(black_box(&f)).unwrap();
        })
    });

    let x = [2.5, -2.5, 2.5, -2.5, 2.5, -2.5, 2.5, -2.5]; // a typical point of [-5, 5]^8
    g.bench_function("objective_100us", |b| b.iter(|| costly(black_box(&x), 5_400)));
    g.finish();

    // `generations` generations of P = 10 per iteration (pool start-up included, as in a real run).
    for (name, iterations, generations, measurement_s) in [("100us", 5_400, 10, 6), ("1ms", 54_000, 5, 10)] {
        let objective = move |x: &[f64]| costly(x, iterations);
        let evaluations = generations * POPULATION;
        let mut g = c.benchmark_group("qea");
        g.throughput(Throughput::Elements(evaluations));
        g.sampling_mode(SamplingMode::Flat)
            .sample_size(10)
            .measurement_time(Duration::from_secs(measurement_s));
        for threads in [1, 2] {
            g.bench_with_input(
                BenchmarkId::new(format!("evaluations_{name}"), threads),
                &threads,
                |b, &threads| {
                    b.iter(|| {
                        let mut q = Qea::new(&BOUNDS, QeaOptions::default()).unwrap();
                        let term = Termination {
                            generations: Some(generations),
                            ..Default::default()
                        };
                        q.run(&objective, &term, Some(threads), None, |_| {}).unwrap();
                        black_box(q.best())
                    })
                },
            );
        }
        // The ceiling: the same number of evaluations as one parallel loop.
        let xs = Qea::new(
            &BOUNDS,
            QeaOptions {
                population: evaluations as usize,
                ..Default::default()
            },
        )
        .unwrap()
        .ask();
        for threads in [1, 2] {
            let pool = thread_pool(Some(threads)).unwrap();
            g.bench_with_input(
                BenchmarkId::new(format!("parallel_loop_{name}"), threads),
                &threads,
                |b, _| b.iter(|| pool.install(|| xs.par_iter().map(|x| objective(x)).collect::<Vec<_>>())),
            );
        }
        g.finish();
    }
}
