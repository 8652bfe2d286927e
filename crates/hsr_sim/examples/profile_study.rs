//! The physics profiles against the `reference` profile (docs/model/physics.md): for each profile,
//! the `walk` gait (feedback on and off) and the paper's presets over seeds, the mean speed, distance,
//! steps, falls, per-foot force RMS and how often a servo's torque limit could bind; and each profile's
//! speed (real-time factor on one core, median of the episodes' own timings with their spread).
//!
//! Run: `cargo run --release -p hsr_sim --example profile_study [-- --seeds N] [--explore] [--gaits walk,sec3.2]`
//! (`--explore` adds variants of the fast settings, one knob at a time, to choose the `fast` profile).
use std::sync::Arc;
use std::time::Instant;

use hsr_sim::episode::{EpisodeOptions, run_episode};
use hsr_sim::model::RobotModel;
use hsr_sim::params::WalkParams;
use hsr_sim::profile::PhysicsProfile;
use hsr_sim::rollout::{EndReason, Rollout};
use hsr_sim::world::{Collisions, ServoSolver, WorldParams};

/// Per-foot RMS of the summed sole force over the episode's ticks, N.
fn foot_rms(r: &Rollout) -> [f64; 2] {
    let n = r.sole_forces.len().max(1) as f64;
    std::array::from_fn(|f| {
        (r.sole_forces
            .iter()
            .map(|s| s[f].iter().sum::<f64>().powi(2))
            .sum::<f64>()
            / n)
            .sqrt()
    })
}

struct Summary {
    speed: f64,
    distance: f64,
    steps: f64,
    falls: usize,
    rms: f64,
    limited: f64,
    rtf: Vec<f64>,
}

fn run(model: &Arc<RobotModel>, gait: &WalkParams, world: WorldParams, seeds: u64) -> Summary {
    let mut o = EpisodeOptions {
        record_links: false,
        ..Default::default()
    };
    o.sim.world = world;
    let (mut speed, mut distance, mut steps, mut falls, mut rms, mut limited) = (0.0, 0.0, 0.0, 0, 0.0, 0.0);
    let mut rtf = Vec::new();
    for seed in 0..seeds {
        let t0 = Instant::now();
        let r = run_episode(model, gait, &o, seed).expect("episode runs");
        rtf.push(r.metrics.duration / t0.elapsed().as_secs_f64());
        speed += r.metrics.mean_speed;
        distance += r.metrics.distance;
        steps += f64::from(r.metrics.steps);
        falls += usize::from(r.end_reason == Some(EndReason::Fall));
        let [l, rr] = foot_rms(&r);
        rms += 0.5 * (l + rr);
        let joint_steps = 12.0 * (r.metrics.duration / world.dt).round();
        limited += r.metrics.torque_limited_steps as f64 / joint_steps;
    }
    let n = seeds as f64;
    Summary {
        speed: speed / n,
        distance: distance / n,
        steps: steps / n,
        falls,
        rms: rms / n,
        limited: limited / n,
        rtf,
    }
}

fn median_spread(v: &[f64]) -> (f64, f64, f64) {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    (s[s.len() / 2], s[0], s[s.len() - 1])
}

fn diff(a: f64, b: f64, scale: f64, unit: &str) -> String {
    format!("{:+.2}{unit}", (a - b) * scale)
}

fn pct(a: f64, b: f64) -> String {
    if b.abs() < 1e-9 {
        "-".to_string()
    } else {
        format!("{:+.1} %", 100.0 * (a - b) / b.abs())
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let seeds: u64 = args
        .iter()
        .position(|a| a == "--seeds")
        .and_then(|i| args.get(i + 1))
        .map_or(4, |s| s.parse().expect("--seeds N"));
    let explore = args.iter().any(|a| a == "--explore");
    // `--gaits a,b`: only these gaits (names as printed).
    let only: Option<Vec<String>> = args
        .iter()
        .position(|a| a == "--gaits")
        .and_then(|i| args.get(i + 1))
        .map(|s| s.split(',').map(str::to_string).collect());
    let model = Arc::new(RobotModel::hsr9());
    let walk = WalkParams::preset("walk").unwrap();
    let gaits: Vec<(&str, WalkParams)> = vec![
        ("walk", walk),
        (
            "walk-nofb",
            WalkParams {
                feedback: false,
                ..walk
            },
        ),
        ("sec3.1", WalkParams::preset("sec3.1").unwrap()),
        ("sec3.2", WalkParams::preset("sec3.2").unwrap()),
        ("sec3.4", WalkParams::preset("sec3.4").unwrap()),
    ];
    let gaits: Vec<(&str, WalkParams)> = gaits
        .into_iter()
        .filter(|(n, _)| only.as_ref().is_none_or(|o| o.iter().any(|x| x == n)))
        .collect();
    let base = WorldParams::default();
    let mut settings: Vec<(String, WorldParams)> = PhysicsProfile::ALL
        .iter()
        .map(|p| (p.name().to_string(), p.world(base)))
        .collect();
    if explore {
        let fast = PhysicsProfile::Fast.world(base);
        // The control period (8 ms) must be a whole multiple of dt.
        for dt in [0.002, 0.004] {
            settings.push((format!("fast, dt {} ms", dt * 1e3), WorldParams { dt, ..fast }));
        }
        settings.push((
            "fast, stabilization 1".into(),
            WorldParams {
                stabilization_iterations: 1,
                ..fast
            },
        ));
        settings.push((
            "fast, motors".into(),
            WorldParams {
                servo_solver: ServoSolver::Motor,
                ..fast
            },
        ));
        settings.push((
            "fast, 2 iterations".into(),
            WorldParams {
                solver_iterations: 2,
                ..fast
            },
        ));
        let acc = PhysicsProfile::Accurate.world(base);
        settings.push((
            "accurate + implicit servos".into(),
            WorldParams {
                servo_solver: ServoSolver::Implicit,
                ..acc
            },
        ));
        settings.push((
            "accurate + feet collide".into(),
            WorldParams {
                collisions: Collisions::Feet,
                ..acc
            },
        ));
        settings.push((
            "accurate + stabilization 0".into(),
            WorldParams {
                stabilization_iterations: 0,
                ..acc
            },
        ));
        settings.push(("dt 4 ms, motors, all".into(), WorldParams { dt: 0.004, ..acc }));
    }
    println!("seeds 0..{seeds}; deviations from `reference`; RTF = simulated s / wall s on one core");
    println!(
        "| setting | gait | speed cm/s | distance m | steps | falls | foot force RMS N | torque-limited joint-steps | RTF median (min-max) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut reference: Vec<Summary> = Vec::new();
    for (name, world) in &settings {
        for (gi, (gname, gait)) in gaits.iter().enumerate() {
            let s = run(&model, gait, *world, seeds);
            let (m, lo, hi) = median_spread(&s.rtf);
            let dev = |a: f64, f: fn(&Summary) -> f64| {
                reference.get(gi).map_or(String::new(), |r| {
                    format!(" ({}, {})", diff(a, f(r), 1.0, ""), pct(a, f(r)))
                })
            };
            println!(
                "| {name} | {gname} | {:.2}{} | {:.3}{} | {:.1} | {}/{seeds} | {:.2}{} | {:.2} % | {m:.1} ({lo:.1}-{hi:.1}) |",
                s.speed * 100.0,
                dev(s.speed * 100.0, |r| r.speed * 100.0),
                s.distance,
                dev(s.distance, |r| r.distance),
                s.steps,
                s.falls,
                s.rms,
                dev(s.rms, |r| r.rms),
                s.limited * 100.0,
            );
            if name == "reference" {
                reference.push(s);
            }
        }
    }
}
