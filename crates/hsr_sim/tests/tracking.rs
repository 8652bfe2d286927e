//! Tracking with the torso held in the air: the ankles (FK of the measured joints) follow the pattern
//! generator's commanded positions at the paper's timing (A_tau 1.5).

use std::sync::Arc;

use cpg_core::ik::{LegGeometry, Side, leg_fk};
use hsr_sim::controller::{CpgController, StartUp};
use hsr_sim::model::RobotModel;
use hsr_sim::params::WalkParams;
use hsr_sim::sim::{SimParams, Simulation};

/// Runs `params` in the air for 6 s with the servo gain scaled by `kp_scale` and returns (rms, max) of the
/// ankle position error after the ramp, m, comparing the command of tick k with the FK of the joints
/// measured one control period later (a target takes effect one tick after it is computed).
fn track(params: &WalkParams, kp_scale: f64) -> (f64, f64) {
    let mut model = RobotModel::hsr9();
    for j in model.joints.iter_mut() {
        j.servo.kp *= kp_scale;
    }
    let m = Arc::new(model);
    let mut sp = SimParams::default();
    sp.world.fixed_base = true;
    sp.stand_height = params.pattern.zc_m();
    let mut sim = Simulation::new(m.clone(), sp).unwrap();
    let mut ctl = CpgController::new(&m, params, StartUp::default(), None).unwrap();
    let l = m.legs;
    let g = LegGeometry {
        hip_offset_y: l.hip_offset_y,
        thigh: l.thigh,
        shank: l.shank,
        ankle_height: l.ankle_height,
    };
    let dt = sp.control_period;
    let (mut sq, mut n, mut max) = (0.0, 0.0, 0.0_f64);
    let mut prev_cmd: Option<([f64; 3], [f64; 3])> = None;
    for _ in 0..(6.0 / dt) as usize {
        let tick = ctl.tick(dt, &[[0.0; 4]; 2]).unwrap();
        let obs = sim.step(&tick.targets).unwrap();
        if let Some((cl, cr)) = prev_cmd.filter(|_| obs.time > 2.5) {
            for (s, (side, c)) in [(Side::Left, cl), (Side::Right, cr)].into_iter().enumerate() {
                let q: [f64; 6] = std::array::from_fn(|k| obs.joint_angles[s * 6 + k]);
                let p = leg_fk(&g, side, &q).translation.vector;
                let e = (p - nalgebra::Vector3::from(c)).norm();
                sq += e * e;
                n += 1.0;
                max = max.max(e);
            }
        }
        if obs.time > 0.49 && obs.time < 0.5 {
            // Standing still in the air: only gravity sag.
            let q: [f64; 6] = std::array::from_fn(|k| obs.joint_angles[k]);
            let c = tick.command.ankle_positions(l.hip_offset_y).0;
            let e = leg_fk(&g, Side::Left, &q).translation.vector - nalgebra::Vector3::from(c);
            assert!(e.norm() < 0.5e-3, "static sag {e:?}");
        }
        prev_cmd = Some(tick.command.ankle_positions(l.hip_offset_y));
        // The measured multibody ankle equals the FK of the measured joints.
        let a = sim.ankle_positions();
        let q: [f64; 6] = std::array::from_fn(|k| obs.joint_angles[k]);
        assert!((a[0] - leg_fk(&g, Side::Left, &q).translation.vector).norm() < 1e-9);
    }
    ((sq / n).sqrt(), max)
}

#[test]
fn ankles_follow_the_commanded_positions_in_the_air() {
    // Section 3.1's pattern (AX 2, AY 3, AZ 1 cm, A_tau 1.5: a 0.87 s period). Measured: rms 4.8 mm, max
    // 8.0 mm with the OP3 servo (kp 21.1 N m/rad: about 3 Hz joint bandwidth, so a phase lag at the gait
    // frequency), the static sag under 0.5 mm; the bounds below leave 25 % margin.
    let p = WalkParams::preset("sec3.1").unwrap();
    let (rms, max) = track(&p, 1.0);
    println!(
        "sec3.1 in the air: ankle error rms {:.2} mm, max {:.2} mm",
        rms * 1e3,
        max * 1e3
    );
    assert!(rms < 6.0e-3 && max < 10.0e-3);
    // The error is servo lag: a 4x stiffer servo tracks much better.
    let (rms4, max4) = track(&p, 4.0);
    println!(
        "sec3.1 in the air, kp x4: ankle error rms {:.2} mm, max {:.2} mm",
        rms4 * 1e3,
        max4 * 1e3
    );
    assert!(rms4 < 0.5 * rms && max4 < 0.5 * max);
}
