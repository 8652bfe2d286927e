//! The feet never touch: the built-in model stands with 30 mm between its soles, and the `walk` gait and
//! the paper's presets keep them apart while walking (`foot_clearance_min`), by more than the distance at
//! which the physics starts to generate contacts between them.

use std::sync::Arc;

use approx::assert_abs_diff_eq;
use hsr_sim::batch::{EpisodeSpec, run_episodes};
use hsr_sim::clearance::foot_clearance;
use hsr_sim::episode::EpisodeOptions;
use hsr_sim::model::{RobotModel, Shape};
use hsr_sim::params::{PRESET_NAMES, WalkParams};

/// The `accurate` profile's contact prediction distance (`world.rs`: 2 mm + 0.5 m/s x dt at dt = 1 ms):
/// nearer than this, rapier puts a contact constraint between the feet and may push them apart.
const CONTACT_DISTANCE: f64 = 0.0025;

#[test]
fn standing_feet_are_the_nominal_gap_apart() {
    let m = RobotModel::hsr9();
    let (foot, half_extents) = m.bodies[m.feet[0]]
        .colliders
        .iter()
        .find_map(|c| match c.shape {
            Shape::Cuboid { half_extents } => Some((c, half_extents)),
            _ => None,
        })
        .expect("the left foot has a box");
    // Level feet straight below the hips: the inner edges are the hip offset plus the sole's outward
    // offset minus its half width from the mid-plane.
    let gap = 2.0 * (m.legs.hip_offset_y + foot.pose.translation.y - half_extents.y);
    assert_abs_diff_eq!(gap, 0.030, epsilon = 1e-12);
    let poses = m.body_poses(&m.legs.crouch(0.2, "zc").unwrap());
    assert_abs_diff_eq!(foot_clearance(&m, &poses), gap, epsilon = 1e-12);
}

#[test]
fn the_walk_gait_and_the_presets_keep_the_feet_apart() {
    let m = Arc::new(RobotModel::hsr9());
    let options = EpisodeOptions {
        record_links: false,
        max_time: 12.0,
        ..Default::default()
    };
    let seeds = 2;
    let specs: Vec<EpisodeSpec> = PRESET_NAMES
        .iter()
        .flat_map(|name| {
            let params = WalkParams::preset(name).unwrap();
            let options = options.clone();
            (0..seeds).map(move |seed| EpisodeSpec {
                params,
                options: options.clone(),
                seed,
            })
        })
        .collect();
    let rollouts = run_episodes(&m, &specs, 0).unwrap();
    for (i, r) in rollouts.into_iter().enumerate() {
        let r = r.unwrap();
        let (name, seed) = (PRESET_NAMES[i / seeds as usize], i as u64 % seeds);
        let c = r.metrics.foot_clearance_min;
        println!(
            "{name} seed {seed}: {:?}, {} steps, foot clearance min {:.2} mm",
            r.end_reason,
            r.metrics.steps,
            1e3 * c
        );
        assert!(
            c > CONTACT_DISTANCE,
            "{name} seed {seed}: the feet come {:.2} mm close",
            1e3 * c
        );
    }
}
