//! Every loop whose length comes from a user's number is bounded before it starts: a physics step, a
//! control period, an episode length or a thread count far out of range is an error naming it, not an
//! hour (or a hundred thousand threads) of work.

use cpg_core::qea::{MAX_THREADS, thread_pool};
use hsr_sim::episode::{EpisodeOptions, MAX_TICKS};
use hsr_sim::params::WalkParams;

fn refused(options: EpisodeOptions, name: &str) {
    let e = options.validate().unwrap_err().to_string();
    assert!(e.contains(&format!("`{name}`")), "{e}");
}

#[test]
fn extreme_time_steps_and_periods_are_refused() {
    let mut o = EpisodeOptions::default();
    o.sim.world.dt = 1e-300;
    refused(o, "dt");
    let mut o = EpisodeOptions::default();
    o.sim.control_period = 1e300;
    refused(o, "control_period");
    let o = EpisodeOptions {
        max_time: 1e12,
        ..Default::default()
    };
    refused(o, "max_time");
    // The longest episode allowed is still accepted.
    let ok = EpisodeOptions {
        max_time: MAX_TICKS as f64 * 0.008,
        ..Default::default()
    };
    ok.validate().unwrap();
}

#[test]
fn the_commanded_gait_step_is_bounded() {
    let p = WalkParams::preset("walk").unwrap();
    for dt in [1e-300, 5e-324, 1e-7, 10.0] {
        let e = p.commanded_gait(dt).unwrap_err().to_string();
        assert!(e.contains("`control_period`"), "{dt}: {e}");
    }
    assert!(p.commanded_gait(0.002).is_ok());
}

/// A pattern without a period blames what stops it, not the step it was measured at.
#[test]
fn a_pattern_that_does_not_oscillate_names_the_parameter_that_stops_it() {
    let walk = WalkParams::preset("walk").unwrap();
    let blame = |p: WalkParams, dt: f64| p.commanded_gait(dt).unwrap_err().to_string();
    let mut p = walk;
    p.pattern.ax_cm = 0.0;
    let e = blame(p, 0.008);
    assert!(e.starts_with("invalid parameter `ax` = 0: "), "{e}");
    let p = WalkParams { beta: 1e300, ..walk };
    let e = blame(p, 0.008);
    assert!(
        e.starts_with("invalid parameter `beta` = 1e300: the oscillator does not oscillate"),
        "{e}"
    );
    assert!(
        e.contains("(it does with beta = 2.5)") && !e.contains("control_period"),
        "{e}"
    );
    let p = WalkParams { u0: 1e300, ..walk };
    let e = blame(p, 0.008);
    assert!(e.starts_with("invalid parameter `u0` = 1e300: "), "{e}");
    // Neither default alone restores it (a negative tonic input silences every neuron): both are named.
    let p = WalkParams {
        beta: 1e300,
        u0: -1.0,
        ..walk
    };
    let e = blame(p, 0.008);
    assert!(e.starts_with("invalid parameter `beta and u0` = 1e300 and -1: "), "{e}");
    assert!(e.ends_with("(nor with the default beta or u0 alone)"), "{e}");
    // A step too coarse for tau (0.147 s) is still the step's fault.
    let e = blame(walk, 0.5);
    assert!(
        e.starts_with("invalid parameter `control_period` = 0.5: too coarse"),
        "{e}"
    );
}

#[test]
fn thread_counts_are_capped() {
    let e = thread_pool(Some(100_000)).unwrap_err().to_string();
    assert!(e.contains("`threads`") && e.contains(&MAX_THREADS.to_string()), "{e}");
    assert!(thread_pool(Some(2)).is_ok());
}
