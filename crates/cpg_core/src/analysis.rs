//! Period and phase lag of sampled periodic signals (used to check the oscillator against the paper).
//!
//! Signals are uniformly sampled, sample `k` at time `k dt`. Discard the transient before calling (slice
//! the signal): both functions assume the whole signal is periodic.
//!
//! - [`period`]: mean spacing of the upward mean-crossings, each located by linear interpolation between
//!   samples. A crossing only counts after the signal has dipped below the mean by 5% of its
//!   peak-to-peak range since the previous one (hysteresis), so noise near the mean is not counted.
//! - [`phase_lag`]: the phase of the fundamental Fourier component of each signal, integrated over the
//!   whole periods of the first signal between its first and last upward crossing; positive when the
//!   second signal lags the first.

use std::f64::consts::PI;

use crate::error::{Error, Result, ensure_all_finite, ensure_positive};

/// Hysteresis band below the mean, as a fraction of the peak-to-peak range.
const HYSTERESIS: f64 = 0.05;
/// Fewest whole periods [`period`] and [`phase_lag`] accept.
pub const MIN_PERIODS: usize = 2;

fn check_signal(name: &str, x: &[f64], dt: f64) -> Result<()> {
    ensure_positive("dt", dt)?;
    if x.len() < 3 {
        return Err(Error::shape(name, "at least 3 samples", format!("({},)", x.len())));
    }
    // Sample times must be finite and distinct, or periods and lags come out NaN.
    if dt < f64::MIN_POSITIVE {
        return Err(Error::invalid(
            "dt",
            format!("{dt:e}"),
            format!(
                "too small: below {:e}, sample times lose their precision",
                f64::MIN_POSITIVE
            ),
        ));
    }
    if !((x.len() - 1) as f64 * dt).is_finite() {
        return Err(Error::invalid(
            "dt",
            format!("{dt:e}"),
            format!("too large: {} samples span more seconds than a float holds", x.len()),
        ));
    }
    ensure_all_finite(name, x)
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Times (s, from the first sample) of the upward crossings of the mean, linearly interpolated, with
/// the hysteresis described in the module docs. Empty for a constant signal.
pub fn upward_crossings(signal: &[f64], dt: f64) -> Result<Vec<f64>> {
    check_signal("signal", signal, dt)?;
    let m = mean(signal);
    let (lo, hi) = signal
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| (l.min(x), h.max(x)));
    let range = hi - lo;
    let mut out = Vec::new();
    if range <= 1e-12 * hi.abs().max(lo.abs()).max(f64::MIN_POSITIVE) {
        return Ok(out);
    }
    let arm_below = m - HYSTERESIS * range;
    let mut armed = signal[0] < arm_below;
    for k in 1..signal.len() {
        let (x0, x1) = (signal[k - 1], signal[k]);
        if armed && x0 < m && x1 >= m {
            let frac = (m - x0) / (x1 - x0);
            out.push(((k - 1) as f64 + frac) * dt);
            armed = false;
        }
        if x1 < arm_below {
            armed = true;
        }
    }
    Ok(out)
}

/// The upward crossings, or an error naming `name` when there are fewer than [`MIN_PERIODS`] whole
/// periods.
fn whole_periods(name: &str, signal: &[f64], dt: f64) -> Result<Vec<f64>> {
    let c = upward_crossings(signal, dt).map_err(|e| rename(e, name))?;
    if c.len() < MIN_PERIODS + 1 {
        return Err(Error::invalid(
            name,
            format!("{} samples with {} upward mean-crossings", signal.len(), c.len()),
            format!("must oscillate over at least {MIN_PERIODS} whole periods (too short or not oscillating)"),
        ));
    }
    Ok(c)
}

fn rename(e: Error, name: &str) -> Error {
    match e {
        Error::Shape { expected, actual, .. } => Error::Shape {
            name: name.to_string(),
            expected,
            actual,
        },
        Error::InvalidParameter { name: n, value, reason } if n.starts_with("signal") => Error::InvalidParameter {
            name: n.replacen("signal", name, 1),
            value,
            reason,
        },
        other => other,
    }
}

/// The period of `signal` sampled every `dt` s, in seconds: the mean spacing of its upward
/// mean-crossings (at least [`MIN_PERIODS`] whole periods needed).
///
/// ```
/// let dt = 1e-3;
/// let x: Vec<f64> = (0..5000).map(|k| (2.0 * std::f64::consts::PI * k as f64 * dt / 0.8).sin()).collect();
/// assert!((cpg_core::analysis::period(&x, dt).unwrap() - 0.8).abs() < 1e-6);
/// ```
pub fn period(signal: &[f64], dt: f64) -> Result<f64> {
    let c = whole_periods("signal", signal, dt)?;
    Ok((c[c.len() - 1] - c[0]) / (c.len() - 1) as f64)
}

/// Value of the linear interpolant of `x` at time `t` (inside the sampled range).
fn interp(x: &[f64], dt: f64, t: f64) -> f64 {
    let s = t / dt;
    let k = (s.floor() as usize).min(x.len() - 2);
    let frac = s - k as f64;
    x[k] + frac * (x[k + 1] - x[k])
}

/// `integral_{t0}^{t1} (x(t) - offset) exp(-i omega t) dt` by the trapezoid rule on the sample grid, with
/// the partial end intervals at interpolated values. Returns (re, im).
fn fourier(x: &[f64], dt: f64, t0: f64, t1: f64, omega: f64, offset: f64) -> (f64, f64) {
    let value = |t: f64, xt: f64| {
        let (s, c) = (omega * t).sin_cos();
        ((xt - offset) * c, -(xt - offset) * s)
    };
    let first = (t0 / dt).floor() as usize + 1;
    let last = ((t1 / dt).ceil() as usize).saturating_sub(1).min(x.len() - 1);
    let mut prev_t = t0;
    let mut prev = value(t0, interp(x, dt, t0));
    let (mut re, mut im) = (0.0, 0.0);
    let mut add = |t: f64, f: (f64, f64)| {
        let h = 0.5 * (t - prev_t);
        re += h * (prev.0 + f.0);
        im += h * (prev.1 + f.1);
        prev_t = t;
        prev = f;
    };
    for (k, &xk) in x.iter().enumerate().take(last + 1).skip(first) {
        let t = k as f64 * dt;
        if t > t0 && t < t1 {
            add(t, value(t, xk));
        }
    }
    add(t1, value(t1, interp(x, dt, t1)));
    (re, im)
}

/// The phase lag of `b` behind `a` (both sampled every `dt` s, same length), radians in (-pi, pi]:
/// positive when `b` lags `a`. From the fundamental Fourier component at `a`'s period, integrated over
/// `a`'s whole periods (at least [`MIN_PERIODS`]).
///
/// ```
/// let dt = 1e-3;
/// let t = |k: usize| k as f64 * dt;
/// let a: Vec<f64> = (0..4000).map(|k| (2.0 * std::f64::consts::PI * t(k)).cos()).collect();
/// let b: Vec<f64> = (0..4000).map(|k| (2.0 * std::f64::consts::PI * t(k) - 0.5).cos()).collect();
/// assert!((cpg_core::analysis::phase_lag(&a, &b, dt).unwrap() - 0.5).abs() < 1e-4);
/// ```
pub fn phase_lag(a: &[f64], b: &[f64], dt: f64) -> Result<f64> {
    check_signal("a", a, dt)?;
    check_signal("b", b, dt)?;
    if b.len() != a.len() {
        return Err(Error::shape(
            "b",
            format!("({},) like a", a.len()),
            format!("({},)", b.len()),
        ));
    }
    // The lag does not depend on the unit of time: computed in samples (dt = 1), so that no product of
    // times and amplitudes underflows (dt = 1e-200 gave 0) or overflows (dt = 1e300 gave NaN).
    let dt = 1.0;
    let c = whole_periods("a", a, dt)?;
    let (t0, t1) = (c[0], c[c.len() - 1]);
    let omega = 2.0 * PI * (c.len() - 1) as f64 / (t1 - t0);
    let (ar, ai) = fourier(a, dt, t0, t1, omega, mean(a));
    let b_mean = mean(b);
    let (br, bi) = fourier(b, dt, t0, t1, omega, b_mean);
    let b_dev = b.iter().fold(0.0_f64, |m, &x| m.max((x - b_mean).abs()));
    // |B| / (t1 - t0) is half the fundamental's amplitude; compare with b's own size.
    if b_dev == 0.0 || (br.hypot(bi) / (t1 - t0)) < 1e-9 * b_dev {
        return Err(Error::invalid(
            "b",
            format!("{} samples", b.len()),
            "has no component at the period of `a` (flat, or not oscillating with a)",
        ));
    }
    // arg(A conj(B)) = arg(A) - arg(B) = phase of a minus phase of b = lag of b behind a.
    let lag = (ai * br - ar * bi).atan2(ar * br + ai * bi);
    Ok(if lag <= -PI { lag + 2.0 * PI } else { lag })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(n: usize, dt: f64, period: f64, phase: f64) -> Vec<f64> {
        (0..n)
            .map(|k| (2.0 * PI * k as f64 * dt / period - phase).sin() + 0.3)
            .collect()
    }

    #[test]
    fn period_of_a_sine_with_offset() {
        let p = period(&sine(7001, 1e-3, 0.7, 0.3), 1e-3).unwrap();
        assert!((p - 0.7).abs() < 1e-7, "{p}");
    }

    #[test]
    fn lag_sign_and_wrap() {
        let dt = 1e-3;
        let a = sine(5000, dt, 0.8, 0.0);
        for lag in [-3.0, -1.0, 0.0, 0.5, 1.2, 3.1] {
            let b = sine(5000, dt, 0.8, lag);
            let m = phase_lag(&a, &b, dt).unwrap();
            assert!((m - lag).abs() < 1e-4, "lag {lag}: measured {m}");
        }
        // Anti-phase maps to +pi, never -pi.
        let b: Vec<f64> = a.iter().map(|x| -x).collect();
        let m = phase_lag(&a, &b, dt).unwrap();
        assert!(m > 0.0 && (m - PI).abs() < 1e-6, "{m}");
    }

    #[test]
    fn noise_near_the_mean_is_not_a_crossing() {
        let dt = 1e-3;
        let x: Vec<f64> = sine(4000, dt, 1.0, 0.0)
            .iter()
            .enumerate()
            .map(|(k, x)| x + if k % 2 == 0 { 0.01 } else { -0.01 })
            .collect();
        let c = upward_crossings(&x, dt).unwrap();
        assert_eq!(c.len(), 3, "{c:?}"); // t = 1, 2, 3 s; the start is not armed
    }

    #[test]
    fn refusals() {
        let dt = 1e-3;
        assert!(matches!(period(&[1.0; 100], dt), Err(Error::InvalidParameter { .. })));
        assert!(matches!(period(&[1.0, 2.0], dt), Err(Error::Shape { .. })));
        assert!(period(&sine(100, dt, 1.0, 0.0), dt).is_err(), "a tenth of a period");
        assert!(period(&sine(3000, dt, 1.0, 0.0), 0.0).is_err());
        let mut x = sine(3000, dt, 0.5, 0.0);
        x[7] = f64::NAN;
        assert!(period(&x, dt).unwrap_err().to_string().contains("`signal[7]`"));
        let a = sine(3000, dt, 0.5, 0.0);
        assert!(phase_lag(&a, &a[..10], dt).unwrap_err().to_string().contains("`b`"));
        assert!(
            phase_lag(&a, &vec![2.0; 3000], dt)
                .unwrap_err()
                .to_string()
                .contains("`b`")
        );
        assert!(
            phase_lag(&vec![2.0; 3000], &a, dt)
                .unwrap_err()
                .to_string()
                .contains("`a`")
        );
    }

    #[test]
    fn the_lag_does_not_depend_on_the_unit_of_time() {
        // 400 samples, period 50 samples, b 7 samples behind a: the same lag whatever dt is.
        let a = sine(400, 1.0, 50.0, 0.0);
        let b = sine(400, 1.0, 50.0, 2.0 * PI * 7.0 / 50.0);
        let lag = phase_lag(&a, &b, 1.0).unwrap();
        for dt in [1e-300, 1e-200, 1e-3, 1e100, 1e300] {
            assert!((phase_lag(&a, &b, dt).unwrap() - lag).abs() < 1e-12, "dt = {dt}");
            assert!((period(&a, dt).unwrap() / dt - 50.0).abs() < 1e-9, "dt = {dt}");
        }
    }

    #[test]
    fn a_dt_whose_sample_times_are_not_normal_floats_is_refused() {
        let a = sine(400, 1.0, 50.0, 0.0);
        for dt in [5e-324, 1e-310, 1e308] {
            for e in [period(&a, dt).unwrap_err(), phase_lag(&a, &a, dt).unwrap_err()] {
                assert!(e.to_string().contains("`dt`"), "{e}");
            }
        }
    }
}
