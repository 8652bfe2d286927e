//! The pattern generator's trajectories are eqs. (4)-(8) applied to the oscillator outputs.

use cpg_core::Error;
use cpg_core::generator::{PRESETS, PatternGenerator, PatternParams, pattern, preset};
use cpg_core::oscillator::{MatsuokaNetwork, MatsuokaParams, WeightVariant};

fn generator(lateral: bool) -> (PatternGenerator, PatternParams) {
    let p = PatternParams::new(3.0, 4.0, 1.2, 19.0, lateral).unwrap();
    let net = MatsuokaNetwork::paper(WeightVariant::Printed, MatsuokaParams::from_a_tau(1.5).unwrap()).unwrap();
    (PatternGenerator::new(net, p).unwrap(), p)
}

#[test]
fn run_is_eqs_4_to_8_of_the_outputs() {
    let (mut g, p) = generator(true);
    let run = g.run(3.0, 1e-3).unwrap();
    assert_eq!(run.len(), 3000);
    assert_eq!(run.outputs.len(), 3000 * 6);
    for k in 0..run.len() {
        let o = &run.outputs[k * 6..(k + 1) * 6];
        let eps = 1e-15;
        // The parameters are cm, the trajectories m.
        let (ax, ay, az, zc) = (p.ax_cm / 100.0, p.ay_cm / 100.0, p.az_cm / 100.0, p.zc_cm / 100.0);
        assert!((run.plx[k] - -ax * (o[0] - o[1])).abs() < eps);
        assert!((run.prx[k] - ax * (o[0] - o[1])).abs() < eps);
        assert!((run.plz[k] - (zc - az * (o[2] - o[3]))).abs() < eps);
        assert!((run.prz[k] - (zc + az * (o[2] - o[3]))).abs() < eps);
        assert!((run.pcohy[k] - ay * (o[4] - o[5])).abs() < eps);
        assert_eq!(run.plx[k], -run.prx[k], "PLX = -PRX");
        assert!((run.plz[k] + run.prz[k] - 2.0 * zc).abs() < 1e-15, "PLZ + PRZ = 2 Zc");
        assert!((run.time[k] - (k + 1) as f64 * 1e-3).abs() < 1e-12);
    }
    // The trajectories move: amplitudes of the order of AX * 0.4.
    let ptp =
        |x: &[f64]| x.iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v)) - x.iter().fold(f64::INFINITY, |m, &v| m.min(v));
    assert!(ptp(&run.plx[1000..]) > 0.005 * p.ax_cm && ptp(&run.plz[1000..]) > 0.005 * p.az_cm);
    assert_eq!(g.time(), 3.0);
}

#[test]
fn lateral_off_gives_zero_pcohy_and_the_same_ankles() {
    let (mut on, _) = generator(true);
    let (mut off, _) = generator(false);
    let (a, b) = (on.run(2.0, 1e-3).unwrap(), off.run(2.0, 1e-3).unwrap());
    assert!(b.pcohy.iter().all(|&y| y == 0.0));
    assert!(a.pcohy.iter().any(|&y| y != 0.0));
    assert_eq!((a.plx, a.plz, a.outputs), (b.plx, b.plz, b.outputs));
}

#[test]
fn step_and_run_agree() {
    let (mut g1, _) = generator(true);
    let (mut g2, _) = generator(true);
    let run = g1.run(0.5, 2e-3).unwrap();
    for k in 0..run.len() {
        let c = g2.step(2e-3, None).unwrap();
        assert_eq!(
            c.to_array(),
            [run.plx[k], run.prx[k], run.plz[k], run.prz[k], run.pcohy[k]]
        );
    }
}

#[test]
fn ankle_positions_follow_the_pcohy_sign_convention() {
    // Left foot lifted (o3 > o4) with in-phase COHY: PCOHY > 0, both ankles shift +y relative to the
    // hip, i.e. the hip moves toward the right (stance) foot.
    let p = PatternParams::new(2.0, 3.0, 1.0, 20.0, true).unwrap();
    let c = pattern(&[0.2, 0.1, 0.4, 0.0, 0.4, 0.0], &p).unwrap();
    assert!(c.plz < c.prz && c.pcohy > 0.0);
    let (l, r) = c.ankle_positions(0.035);
    assert!((l[1] - (0.035 + 0.012)).abs() < 1e-15 && (r[1] - (-0.035 + 0.012)).abs() < 1e-15);
    assert!(
        r[1].abs() < l[1].abs(),
        "the hip centre is closer to the stance (right) foot"
    );
    assert_eq!((l[2], r[2]), (-c.plz, -c.prz));
}

#[test]
fn presets_hold_the_paper_values() {
    let s31 = preset("sec3.1").unwrap();
    assert_eq!((s31.pattern.ax_cm, s31.pattern.az_cm, s31.a_tau), (2.0, 1.0, 1.5));
    let s32 = preset("sec3.2").unwrap();
    assert_eq!((s32.pattern.ax_cm, s32.pattern.az_cm, s32.a_tau), (3.0, 1.2, 1.5));
    let s34 = preset("sec3.4").unwrap();
    assert_eq!(
        (s34.pattern.ax_cm, s34.pattern.ay_cm, s34.pattern.az_cm, s34.a_tau),
        (2.0, 3.0, 0.5, 4.0)
    );
    for p in &PRESETS {
        let mut g = PatternGenerator::from_preset(p, WeightVariant::Printed).unwrap();
        assert_eq!(g.network().params().tau, 0.105 * p.a_tau);
        assert!(g.run(0.1, 1e-3).is_ok());
    }
}

#[test]
fn bad_inputs_are_named() {
    let name = |e: Error| e.to_string();
    for bad in [f64::NAN, f64::INFINITY] {
        assert!(name(PatternParams::new(bad, 1.0, 1.0, 20.0, true).unwrap_err()).contains("`ax`"));
        assert!(name(PatternParams::new(1.0, bad, 1.0, 20.0, true).unwrap_err()).contains("`ay`"));
        assert!(name(PatternParams::new(1.0, 1.0, bad, 20.0, true).unwrap_err()).contains("`az`"));
    }
    for bad in [0.0, -20.0, f64::NAN] {
        assert!(name(PatternParams::new(1.0, 1.0, 1.0, bad, true).unwrap_err()).contains("`zc`"));
    }
    let (mut g, _) = generator(true);
    assert!(name(g.run(0.0, 1e-3).unwrap_err()).contains("`duration`"));
    assert!(name(g.run(1e-4, 1e-3).unwrap_err()).contains("`duration`"));
    assert!(name(g.run(1.0, -1e-3).unwrap_err()).contains("`dt`"));
    assert!(name(g.step(1e-3, Some(&[0.0; 3])).unwrap_err()).contains("`feed`"));
    let two = MatsuokaNetwork::new(
        vec![0.0, 2.0, 2.0, 0.0],
        2,
        MatsuokaParams::default(),
        Default::default(),
    )
    .unwrap();
    assert!(matches!(
        PatternGenerator::new(two, PatternParams::default()),
        Err(Error::Shape { .. })
    ));
    let bad = PatternParams {
        zc_cm: -10.0,
        ..PatternParams::default()
    };
    let net = MatsuokaNetwork::paper(WeightVariant::Printed, MatsuokaParams::default()).unwrap();
    assert!(name(PatternGenerator::new(net, bad).unwrap_err()).contains("`zc`"));
}
