//! The physics-settings study behind the defaults (docs/model/physics.md): for each physics dt and
//! rapier solver-iteration count, standing (the eight sensors' sum against m g, the largest per-sensor
//! change between control ticks) and the `walk` preset over seeds 0-3 (steps, speed), with the real-time
//! factor of one core. Run: `cargo run --release -p hsr_sim --example dt_study`.
use std::sync::Arc;
use std::time::Instant;

use hsr_sim::episode::{EpisodeOptions, run_episode};
use hsr_sim::model::RobotModel;
use hsr_sim::params::WalkParams;
use hsr_sim::sim::{SimParams, Simulation};

fn main() {
    let m = Arc::new(RobotModel::hsr9());
    let mg = m.total_mass() * 9.81;
    let walk = WalkParams::preset("walk").unwrap();
    println!(
        "dt ms | iters | standing: max |sum - mg| % | max sensor change N | walk seeds 0-3: steps/speed m/s | RTF"
    );
    for (dt, iters) in [
        (0.0005, 4),
        (0.001, 1),
        (0.001, 4),
        (0.002, 1),
        (0.002, 4),
        (0.004, 1),
        (0.004, 4),
    ] {
        let mut sp = SimParams::default();
        sp.world.dt = dt;
        sp.world.solver_iterations = iters;
        let mut sim = Simulation::new(m.clone(), sp).unwrap();
        let q = sim.stand_posture();
        let (mut sum_err, mut jump, mut prev) = (0.0_f64, 0.0_f64, None::<[[f64; 4]; 2]>);
        for _ in 0..250 {
            let o = sim.step(&q).unwrap();
            if o.time > 1.0 {
                let s: f64 = o.sole_forces.iter().flatten().sum();
                sum_err = sum_err.max((s - mg).abs() / mg * 100.0);
                if let Some(p) = prev {
                    for (a, b) in p.iter().flatten().zip(o.sole_forces.iter().flatten()) {
                        jump = jump.max((a - b).abs());
                    }
                }
                prev = Some(o.sole_forces);
            }
        }
        let opts = EpisodeOptions {
            sim: sp,
            record_links: false,
            ..Default::default()
        };
        let (mut outcome, mut simulated) = (String::new(), 0.0);
        let t0 = Instant::now();
        for seed in 0..4 {
            let r = run_episode(&m, &walk, &opts, seed).unwrap();
            outcome += &format!("{}/{:.4} ", r.metrics.steps, r.metrics.mean_speed);
            simulated += r.metrics.duration;
        }
        let rtf = simulated / t0.elapsed().as_secs_f64();
        println!(
            "{:.1} | {iters} | {sum_err:.3} | {jump:.3} | {outcome}| {rtf:.1}",
            dt * 1e3
        );
    }
}
