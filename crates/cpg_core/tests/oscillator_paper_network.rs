//! The paper's 6-neuron network (section 2.2) measured from generated signals: period against A_tau,
//! the Z-COHY and X-Z phase differences for both weight readings, and the direction of the ankle's
//! sagittal motion while the foot is lifted. Run with `--nocapture` to see the measured values.
//!
//! Signals: X = o1 - o2 (eqs. 4-5), Z = o3 - o4 (eqs. 6-7), COHY = o5 - o6 (eq. 8). The lag of b behind a
//! is [`cpg_core::analysis::phase_lag`]`(a, b)` (positive when b lags).

use cpg_core::analysis::{period, phase_lag};
use cpg_core::generator::{PatternGenerator, PatternParams};
use cpg_core::oscillator::{MatsuokaNetwork, MatsuokaParams, WeightVariant};

const DT: f64 = 1e-3;

/// X, Z and COHY after a transient of `skip_periods` nominal periods, over `keep_periods` more.
fn signals(variant: WeightVariant, a_tau: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let nominal_period = 0.55 * a_tau;
    let skip = (5.0 * nominal_period / DT) as usize;
    let keep = (20.0 * nominal_period / DT) as usize;
    let mut net = MatsuokaNetwork::paper(variant, MatsuokaParams::from_a_tau(a_tau).unwrap()).unwrap();
    let mut out = vec![0.0; (skip + keep) * 6];
    net.run_into(DT, cpg_core::oscillator::FeedSchedule::None, &mut out)
        .unwrap();
    let rows: Vec<&[f64]> = out.chunks_exact(6).skip(skip).collect();
    let x = rows.iter().map(|o| o[0] - o[1]).collect();
    let z = rows.iter().map(|o| o[2] - o[3]).collect();
    let y = rows.iter().map(|o| o[4] - o[5]).collect();
    (x, z, y)
}

#[test]
fn period_is_proportional_to_a_tau() {
    for variant in WeightVariant::ALL {
        let mut per_a_tau = Vec::new();
        println!("{} weights: period against A_tau (dt = {DT} s)", variant.name());
        for a_tau in [0.5, 1.0, 1.5, 2.0, 4.0] {
            let (x, z, _) = signals(variant, a_tau);
            let (px, pz) = (period(&x, DT).unwrap(), period(&z, DT).unwrap());
            println!(
                "  A_tau {a_tau:>3}: period {px:.5} s (X), {pz:.5} s (Z), period / A_tau {:.5} s",
                px / a_tau
            );
            assert!((px - pz).abs() < 1e-4 * px, "X and Z share one period: {px} vs {pz}");
            per_a_tau.push(px / a_tau);
        }
        // A_tau rescales time exactly (tau and tau' are both proportional to it).
        let (lo, hi) = per_a_tau
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(l, h), &p| (l.min(p), h.max(p)));
        assert!((hi - lo) / lo < 1e-4, "period / A_tau varies: {per_a_tau:?}");
        let expected = match variant {
            WeightVariant::Printed => 0.5428,
            WeightVariant::W15 => 0.5133,
        };
        assert!(
            (per_a_tau[2] - expected).abs() < 5e-4,
            "{} period / A_tau = {}",
            variant.name(),
            per_a_tau[2]
        );
    }
}

#[test]
fn z_and_cohy_are_in_phase_for_both_readings() {
    for variant in WeightVariant::ALL {
        let (_, z, y) = signals(variant, 1.5);
        let lag = phase_lag(&z, &y, DT).unwrap();
        let diff = z.iter().zip(&y).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        println!(
            "{}: COHY lags Z by {:.4} deg (paper: 0); max |Z - COHY| = {diff:.2e}",
            variant.name(),
            lag.to_degrees()
        );
        // Neurons 3-4 and 5-6 receive mirror-image inputs: the two pairs synchronise exactly.
        assert!(lag.abs() < 1e-3, "{lag}");
        assert!(diff < 1e-6, "Z and COHY should coincide on the limit cycle: {diff}");
    }
}

#[test]
fn x_z_phase_difference_per_reading() {
    for (variant, expected_deg) in [(WeightVariant::Printed, 75.2), (WeightVariant::W15, 90.0)] {
        let (x, z, _) = signals(variant, 1.5);
        let lag = phase_lag(&x, &z, DT).unwrap().to_degrees();
        println!("{}: Z lags X by {lag:.3} deg (paper asks 90)", variant.name());
        assert!(
            (lag - expected_deg).abs() < 0.3,
            "{}: X-Z lag {lag} deg",
            variant.name()
        );
    }
}

#[test]
fn lag_does_not_depend_on_a_tau() {
    for variant in WeightVariant::ALL {
        let lags: Vec<f64> = [0.5, 1.5, 4.0]
            .iter()
            .map(|&a| {
                let (x, z, _) = signals(variant, a);
                phase_lag(&x, &z, DT).unwrap()
            })
            .collect();
        let spread =
            lags.iter().copied().fold(f64::NEG_INFINITY, f64::max) - lags.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(spread < 0.3_f64.to_radians(), "{}: {lags:?}", variant.name());
    }
}

/// The answer the simulation needs: while the left foot is lifted (o3 - o4 > 0, so PLZ < Zc), does PLX
/// increase (the foot swings forward) or decrease? Measured on a section-3.1 gait.
#[test]
fn the_lifted_foot_swings_forward() {
    for variant in WeightVariant::ALL {
        let params = PatternParams::new(2.0, 3.0, 1.0, 20.0, true).unwrap();
        let network = MatsuokaNetwork::paper(variant, MatsuokaParams::from_a_tau(1.5).unwrap()).unwrap();
        let mut generator = PatternGenerator::new(network, params).unwrap();
        let run = generator.run(12.0, DT).unwrap();
        let start = 4000; // 5 periods of transient
        let (mut lifted, mut forward, mut net_left, mut net_right) = (0usize, 0usize, 0.0, 0.0);
        let (mut right_lifted, mut right_forward) = (0usize, 0usize);
        for k in start..run.len() - 1 {
            let (dplx, dprx) = (run.plx[k + 1] - run.plx[k], run.prx[k + 1] - run.prx[k]);
            if run.plz[k] < params.zc_m() {
                lifted += 1;
                forward += usize::from(dplx > 0.0);
                net_left += dplx;
            }
            if run.prz[k] < params.zc_m() {
                right_lifted += 1;
                right_forward += usize::from(dprx > 0.0);
                net_right += dprx;
            }
        }
        let (fl, fr) = (
            forward as f64 / lifted as f64,
            right_forward as f64 / right_lifted as f64,
        );
        println!(
            "{}: while lifted, PLX increases {:.1}% of the time (net {:+.4} m), PRX {:.1}% (net {:+.4} m)",
            variant.name(),
            100.0 * fl,
            net_left,
            100.0 * fr,
            net_right
        );
        // Printed: the lift window is centred 75 deg after X's peak, so the foot swings forward for most
        // of it; W15: centred at 90 deg, forward for all of it.
        assert!(
            fl > 0.85 && fr > 0.85,
            "{}: forward fraction left {fl}, right {fr}",
            variant.name()
        );
        assert!(net_left > 0.0 && net_right > 0.0);
    }
}
