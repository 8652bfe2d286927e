//! Criterion benchmarks of hsr_sim per physics profile (`accurate`, the default, and `fast`, the
//! optimizer's search): one simulated second of standing, and one 15-step episode of the `walk` preset.
use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use hsr_sim::episode::{EpisodeOptions, run_episode};
use hsr_sim::model::RobotModel;
use hsr_sim::params::WalkParams;
use hsr_sim::profile::PhysicsProfile;
use hsr_sim::sim::{SimParams, Simulation};

const PROFILES: [PhysicsProfile; 2] = [PhysicsProfile::Accurate, PhysicsProfile::Fast];

fn standing_second(c: &mut Criterion) {
    let m = Arc::new(RobotModel::hsr9());
    for p in PROFILES {
        let sp = SimParams {
            world: p.world(SimParams::default().world),
            ..Default::default()
        };
        let mut sim = Simulation::new(m.clone(), sp).unwrap();
        let q = sim.stand_posture();
        let ticks = (1.0 / sim.params().control_period).round() as usize;
        c.bench_function(&format!("standing 1 simulated second, {p}"), |b| {
            b.iter(|| {
                sim.reset(0).unwrap();
                for _ in 0..ticks {
                    sim.step(&q).unwrap();
                }
            })
        });
    }
}

fn walking_episode(c: &mut Criterion) {
    let m = Arc::new(RobotModel::hsr9());
    let walk = WalkParams::preset("walk").unwrap();
    let mut group = c.benchmark_group("walking");
    group.sample_size(10);
    for p in PROFILES {
        let mut o = EpisodeOptions {
            record_links: false,
            ..Default::default()
        };
        o.sim.world = p.world(o.sim.world);
        group.bench_function(format!("15-step episode of `walk`, {p}"), |b| {
            b.iter(|| {
                let r = run_episode(&m, &walk, &o, 0).unwrap();
                assert_eq!(r.metrics.steps, 15);
            })
        });
    }
    group.finish();
}

criterion_group!(benches, standing_second, walking_episode);
criterion_main!(benches);
