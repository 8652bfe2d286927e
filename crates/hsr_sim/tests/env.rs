//! The environment core: a zero CPG action is the episode of `run_episode`; the vector form does not depend
//! on the thread count and autoresets to each environment's next seed.

use std::sync::Arc;

use hsr_sim::env::{ActionKind, CpgMode, Env, EnvConfig, VecEnv};
use hsr_sim::episode::run_episode;
use hsr_sim::model::RobotModel;

fn config(max_time: f64) -> EnvConfig {
    let mut c = EnvConfig::new(ActionKind::Cpg {
        mode: CpgMode::Residual,
        scale: 0.25,
    });
    c.options.max_time = max_time;
    c.options.sim.sensor_noise = 0.5;
    c
}

#[test]
fn a_zero_cpg_action_runs_the_episode_of_run_episode() {
    let model = Arc::new(RobotModel::hsr9());
    let c = config(1.5);
    let mut env = Env::new(&model, c.clone(), 9).unwrap();
    let mut reward = 0.0;
    loop {
        let r = env.step(&[0.0; 8]).unwrap();
        reward += r.reward;
        if r.terminated || r.truncated {
            assert!(r.truncated);
            break;
        }
    }
    let a = env.rollout();
    let b = run_episode(&model, &c.params, &c.options, 9).unwrap();
    assert_eq!(a.joint_targets, b.joint_targets);
    assert_eq!(a.torso_pose, b.torso_pose);
    assert_eq!(a.metrics, b.metrics);
    let dt = c.options.sim.control_period;
    let lateral: f64 = b.perr.iter().map(|p| p.abs()).sum::<f64>() * dt;
    let expected = 100.0 * b.metrics.distance - 100.0 * lateral;
    assert!((reward - expected).abs() < 1e-9, "{reward} vs {expected}");
}

#[test]
fn the_vector_env_does_not_depend_on_threads_and_autoresets() {
    let model = Arc::new(RobotModel::hsr9());
    let c = config(0.4); // 50 ticks
    let run = |threads: usize| {
        let mut v = VecEnv::new(&model, &c, 3, 5, threads).unwrap();
        let o = c.observation_len();
        let mut obs = vec![0.0; 3 * o];
        let mut rows = Vec::new();
        let mut ends = 0;
        for k in 0..120 {
            let a: Vec<f64> = (0..24).map(|i| (((k * 24 + i) % 7) as f64 - 3.0) / 10.0).collect();
            let r = v.step(&a, &mut obs).unwrap();
            ends += r.iter().filter(|r| r.truncated).count();
            rows.extend_from_slice(&obs);
        }
        let seeds: Vec<u64> = v.envs().iter().map(|e| e.seed()).collect();
        (rows, ends, seeds)
    };
    let (a, ends, seeds) = run(1);
    let (b, _, seeds_b) = run(2);
    assert_eq!(a, b);
    assert_eq!(
        ends, 6,
        "two 50-tick episodes end in each of 3 environments within 120 ticks"
    );
    assert_eq!(seeds, seeds_b);
    assert!(
        seeds.iter().all(|s| ![5, 6, 7].contains(s)),
        "autoreset moved on to the next seeds"
    );
}

#[test]
fn bad_actions_are_refused_and_leave_the_episode_unchanged() {
    let model = Arc::new(RobotModel::hsr9());
    let mut env = Env::new(&model, config(1.0), 0).unwrap();
    assert!(env.step(&[0.0; 7]).unwrap_err().to_string().contains("action"));
    assert!(env.step(&[f64::NAN; 8]).unwrap_err().to_string().contains("action[0]"));
    assert_eq!(env.episode().ticks(), 0);
}

#[test]
fn the_observation_names_match_the_observation_layout() {
    let cpg = config(1.0);
    let joints = EnvConfig::new(ActionKind::Joints {
        joint_scale: hsr_sim::env::DEFAULT_JOINT_SCALE,
    });
    assert_eq!(hsr_sim::env::observation_names(true).len(), cpg.observation_len());
    assert_eq!(hsr_sim::env::observation_names(false).len(), joints.observation_len());
    assert_eq!(hsr_sim::env::CpgMode::parse("absolute").unwrap(), CpgMode::Absolute);
    assert!(
        CpgMode::parse("relative")
            .unwrap_err()
            .to_string()
            .contains("action_mode")
    );
}
