//! Physics steps per wall second of the closed-loop `walk` episode (seed 0, 15 steps), one thread: the binary
//! to time two builds against each other (patched against unpatched rapier, one lever against the last) and
//! the one `perf record` profiles (docs/model/speed.md).
//!
//! Run: `cargo run --release -p hsr_sim --example step_speed -- [accurate|fast|reference] [episodes]`
//! Prints one line per episode (`steps_per_s`, wall s) and the median, so alternating two binaries in turn
//! gives paired ratios.
use std::sync::Arc;
use std::time::Instant;

use hsr_sim::episode::{EpisodeOptions, run_episode};
use hsr_sim::model::RobotModel;
use hsr_sim::params::WalkParams;
use hsr_sim::profile::PhysicsProfile;

fn main() {
    let mut args = std::env::args().skip(1);
    let profile: PhysicsProfile = args
        .next()
        .unwrap_or_else(|| "accurate".into())
        .parse()
        .expect("profile: accurate, fast or reference");
    let episodes: usize = args.next().map_or(3, |s| s.parse().expect("episodes: a count"));
    let model = Arc::new(RobotModel::hsr9());
    let walk = WalkParams::preset("walk").expect("the walk preset");
    let mut o = EpisodeOptions {
        record_links: false,
        ..Default::default()
    };
    o.sim.world = profile.world(o.sim.world);
    let mut rates = Vec::with_capacity(episodes);
    for _ in 0..episodes {
        let t0 = Instant::now();
        let r = run_episode(&model, &walk, &o, 0).expect("the episode runs");
        let wall = t0.elapsed().as_secs_f64();
        let physics_steps = (r.metrics.duration / o.sim.world.dt).round();
        let rate = physics_steps / wall;
        println!(
            "{profile}: {physics_steps} physics steps, {} walking steps, {wall:.3} s, steps_per_s {rate:.0}",
            r.metrics.steps
        );
        rates.push(rate);
    }
    rates.sort_by(f64::total_cmp);
    println!("median steps_per_s {:.0}", rates[rates.len() / 2]);
}
