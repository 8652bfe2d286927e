//! Seeded random search for a walking gait of the built-in robot (how the `walk` preset was found):
//! N candidates x 2 seeds, then the best 12 re-run on 8 seeds. Usage: search [N] [seed].
use hsr_sim::batch::{EpisodeSpec, run_episodes};
use hsr_sim::episode::EpisodeOptions;
use hsr_sim::model::RobotModel;
use hsr_sim::params::WalkParams;
use hsr_sim::random::Random;
use std::sync::Arc;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let n: usize = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(200);
    let seed: u64 = a.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let m = Arc::new(RobotModel::hsr9());
    let o = EpisodeOptions {
        record_links: false,
        max_time: 12.0,
        ..Default::default()
    };
    let mut rng = Random::new(seed, 7);
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng.uniform();
    let mut cands = Vec::new();
    for _ in 0..n {
        let mut p = WalkParams::preset("walk").unwrap();
        p.pattern.ax_cm = u(1.5, 4.5);
        p.pattern.ay_cm = u(2.0, 8.0);
        p.pattern.az_cm = u(0.8, 1.8);
        p.pattern.zc_cm = u(19.0, 21.0);
        p.a_tau = u(1.1, 1.8);
        p.gains.k1 = u(-0.5, 0.1);
        p.gains.k2 = u(-0.3, 0.3);
        p.gains.k3 = u(-0.8, 0.1);
        cands.push(p);
    }
    let score = |rs: &[hsr_sim::rollout::Rollout]| {
        let full = rs.iter().filter(|r| r.metrics.steps == 15).count();
        let v = rs.iter().map(|r| r.metrics.mean_speed).fold(f64::INFINITY, f64::min);
        (full, v)
    };
    let eval = |ps: &[WalkParams], seeds: u64| {
        let specs: Vec<EpisodeSpec> = ps
            .iter()
            .flat_map(|p| {
                (0..seeds).map(|s| EpisodeSpec {
                    params: *p,
                    options: o.clone(),
                    seed: s,
                })
            })
            .collect();
        let rs: Vec<_> = run_episodes(&m, &specs, 0)
            .unwrap()
            .into_iter()
            .map(|r| r.unwrap())
            .collect();
        rs.chunks(seeds as usize).map(&score).collect::<Vec<_>>()
    };
    let t0 = std::time::Instant::now();
    let s2 = eval(&cands, 2);
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&i, &j| (s2[j].0, s2[j].1).partial_cmp(&(s2[i].0, s2[i].1)).unwrap());
    let walking = s2.iter().filter(|s| s.0 == 2).count();
    println!(
        "{n} candidates x 2 seeds in {:.0} s: {walking} walked 15 steps in both",
        t0.elapsed().as_secs_f64()
    );
    let top: Vec<WalkParams> = idx.iter().take(12).map(|&i| cands[i]).collect();
    let s8 = eval(&top, 8);
    for (p, s) in top.iter().zip(&s8) {
        println!(
            "8 seeds: {}/8 full, min speed {:.4} | AX {:.2} AY {:.2} AZ {:.2} Zc {:.2} A_tau {:.3} k1 {:.3} k2 {:.3} k3 {:.3} | cmd {:.4}",
            s.0,
            s.1,
            p.pattern.ax_cm,
            p.pattern.ay_cm,
            p.pattern.az_cm,
            p.pattern.zc_cm,
            p.a_tau,
            p.gains.k1,
            p.gains.k2,
            p.gains.k3,
            p.commanded_gait(0.008).map(|g| g.speed).unwrap_or(0.0)
        );
    }
}
