//! Foot clearance of the presets (docs/model/robot.md, "Foot clearance"): per preset and seed, the episode's end, steps
//! and speed, its `foot_clearance_min` and how many walking ticks have the feet touching or overlapping;
//! and where the gap goes: the smallest lateral ankle distance in the pelvis frame (commanded: twice the
//! hip offset at every tick, since PCOHY moves both ankles together) and the roll sag of the stance hip
//! (measured minus commanded hip roll of the loaded leg, positive toward the swing side, over the
//! single-support ticks).
//!
//! Run: `cargo run --release -p hsr_sim --example clearance_study [-- --seeds N]`
use std::sync::Arc;

use hsr_sim::clearance::foot_clearance;
use hsr_sim::episode::{EpisodeOptions, run_episode};
use hsr_sim::model::RobotModel;
use hsr_sim::params::{PRESET_NAMES, WalkParams};
use hsr_sim::rollout::Rollout;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

/// Every body's pose at tick `k`, from the recorded link poses (a body's pose is that of any of its
/// links times the inverse of the link's offset).
fn body_poses(model: &RobotModel, r: &Rollout, k: usize) -> Vec<Isometry3<f64>> {
    let mut poses = vec![Isometry3::identity(); model.bodies.len()];
    for (l, p) in model.links.iter().zip(&r.link_poses[k]) {
        let q = UnitQuaternion::from_quaternion(Quaternion::new(p[6], p[3], p[4], p[5]));
        poses[l.body] = Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), q) * l.offset.inverse();
    }
    poses
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let seeds: u64 = args
        .iter()
        .position(|a| a == "--seeds")
        .and_then(|i| args.get(i + 1))
        .map(|s| s.parse().expect("--seeds N"))
        .unwrap_or(5);
    let model = Arc::new(RobotModel::hsr9());
    let weight = model.total_mass() * 9.81;
    let options = EpisodeOptions::default();
    println!(
        "commanded lateral ankle distance {:.1} mm; clearance standing at Zc 20 cm {:.2} mm",
        2e3 * model.legs.hip_offset_y,
        1e3 * foot_clearance(&model, &model.body_poses(&model.legs.crouch(0.2, "zc").unwrap()))
    );
    println!(
        "preset  seed  end         steps  speed m/s  clearance_min mm  ticks<=0/walking  min ankle dy mm  stance hip sag mean/max rad"
    );
    for name in PRESET_NAMES {
        let params = WalkParams::preset(name).unwrap();
        for seed in 0..seeds {
            let r = run_episode(&model, &params, &options, seed).unwrap();
            let walking: Vec<usize> = (0..r.len())
                .filter(|&k| r.time[k] > options.startup.stand_time + 1e-12)
                .collect();
            let touching = walking
                .iter()
                .filter(|&&k| foot_clearance(&model, &body_poses(&model, &r, k)) <= 0.0)
                .count();
            let dy = walking
                .iter()
                .map(|&k| r.ankle_positions[k][0][1] - r.ankle_positions[k][1][1])
                .fold(f64::INFINITY, f64::min);
            // Single support: one foot carries more than 90 % of the body weight, the other under 5 %.
            let sag: Vec<f64> = walking
                .iter()
                .filter_map(|&k| {
                    let load = r.sole_forces[k].map(|f| f.iter().sum::<f64>() / weight);
                    let err = |s: usize| r.joint_angles[k][s * 6 + 1] - r.joint_targets[k][s * 6 + 1];
                    match (load[0] > 0.9 && load[1] < 0.05, load[1] > 0.9 && load[0] < 0.05) {
                        (true, _) => Some(-err(0)),
                        (_, true) => Some(err(1)),
                        _ => None,
                    }
                })
                .collect();
            let sag_mean = sag.iter().sum::<f64>() / sag.len().max(1) as f64;
            let sag_max = sag.iter().copied().fold(0.0, f64::max);
            let m = &r.metrics;
            println!(
                "{name:7} {seed:4}  {:11} {:5}  {:+.4}    {:+8.2}          {touching:4}/{:<4}         {:6.1}           {sag_mean:.3}/{sag_max:.3}",
                r.end_reason.unwrap().as_str(),
                m.steps,
                m.mean_speed,
                1e3 * m.foot_clearance_min,
                walking.len(),
                1e3 * dy,
            );
        }
    }
}
