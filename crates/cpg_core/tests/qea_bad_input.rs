//! Bad input is an `Error` naming the argument, never a panic; NaN from the objective follows the
//! documented policy (scored +inf, counted).

use cpg_core::qea::{MinimizeOptions, Qea, QeaOptions, StopReason, Termination, minimize};

fn err_of(bounds: &[(f64, f64)], qea: QeaOptions) -> String {
    Qea::new(bounds, qea).unwrap_err().to_string()
}

#[test]
fn bad_bounds_and_options_are_named_errors() {
    let d = QeaOptions::default;
    assert!(err_of(&[(0.0, 1.0), (2.0, 2.0)], d()).contains("`bounds[1]` = (2, 2)"));
    assert!(err_of(&[(3.0, 1.0)], d()).contains("lower bound must be < upper bound"));
    assert!(err_of(&[(f64::NAN, 1.0)], d()).contains("`bounds[0]` = (NaN, 1)"));
    assert!(err_of(&[(0.0, f64::NAN)], d()).contains("finite"));
    assert!(err_of(&[], d()).contains("bounds"));
    assert!(err_of(&[(0.0, 1.0)], QeaOptions { population: 0, ..d() }).contains("`population` = 0"));
    assert!(err_of(&[(0.0, 1.0)], QeaOptions { bits: 0, ..d() }).contains("`bits` = 0"));
    assert!(err_of(&[(0.0, 1.0)], QeaOptions { bits: 53, ..d() }).contains("`bits` = 53"));
    assert!(
        err_of(
            &[(0.0, 1.0)],
            QeaOptions {
                delta: f64::INFINITY,
                ..d()
            }
        )
        .contains("`delta` = inf")
    );
    assert!(err_of(&[(0.0, 1.0)], QeaOptions { delta: f64::NAN, ..d() }).contains("`delta` = NaN"));
}

#[test]
fn bad_run_settings_are_errors() {
    let f = |x: &[f64]| x[0];
    let bounds = [(0.0, 1.0)];
    let opts = |termination, threads| MinimizeOptions {
        termination,
        threads,
        ..Default::default()
    };
    let gens = Termination {
        generations: Some(3),
        ..Default::default()
    };
    // `threads` = 0 is one worker per core, like `None`.
    assert_eq!(
        minimize(&f, &bounds, &opts(gens, Some(0))).unwrap().best,
        minimize(&f, &bounds, &opts(gens, None)).unwrap().best
    );
    let e = minimize(&f, &bounds, &opts(Termination::default(), None))
        .unwrap_err()
        .to_string();
    assert!(e.contains("generations"), "{e}");
    let few = Termination {
        max_evaluations: Some(5),
        ..Default::default()
    };
    assert!(
        minimize(&f, &bounds, &opts(few, None))
            .unwrap_err()
            .to_string()
            .contains("max_evaluations")
    );
    let mut q = Qea::new(&bounds, QeaOptions::default()).unwrap();
    let e = q
        .run_with(&gens, None, |_| Some(vec![0.0; 3]), |_| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("wrong shape for `fitness`: expected (10,), got (3,)"), "{e}");
    assert_eq!(q.generation(), 0);
}

#[test]
fn nan_objective_is_scored_worst_and_counted() {
    // NaN on half of the domain: the optimizer avoids it and reports how often it was hit.
    let f = |x: &[f64]| if x[0] < 0.0 { f64::NAN } else { (x[0] - 1.0).powi(2) };
    let opts = MinimizeOptions {
        termination: Termination {
            generations: Some(100),
            ..Default::default()
        },
        ..Default::default()
    };
    let r = minimize(&f, &[(-5.0, 5.0)], &opts).unwrap();
    assert!(r.nan_evaluations > 0 && r.nan_evaluations < r.evaluations);
    assert!(r.best.x[0] >= 0.0 && r.best.fitness < 1e-3, "{:?}", r.best);
    assert!(r.history.iter().all(|h| h.best.is_finite()));

    // Only NaN: no crash, best is +inf and every evaluation is counted.
    let r = minimize(&|_: &[f64]| f64::NAN, &[(-5.0, 5.0)], &opts).unwrap();
    assert_eq!(
        (r.best.fitness, r.nan_evaluations, r.evaluations),
        (f64::INFINITY, 1000, 1000)
    );
    assert_eq!(r.reason, StopReason::Generations);
}

#[test]
fn an_aborting_evaluator_stops_cleanly() {
    let mut q = Qea::new(&[(0.0, 1.0)], QeaOptions::default()).unwrap();
    let gens = Termination {
        generations: Some(10),
        ..Default::default()
    };
    let mut calls = 0;
    let reason = q
        .run_with(
            &gens,
            None,
            |xs| {
                calls += 1;
                (calls < 4).then(|| xs.iter().map(|x| x[0]).collect())
            },
            |_| {},
        )
        .unwrap();
    assert_eq!((reason, q.generation()), (StopReason::Aborted, 3));
    assert!(q.result(reason).is_ok());
    assert!(
        Qea::new(&[(0.0, 1.0)], QeaOptions::default())
            .unwrap()
            .result(reason)
            .is_err()
    );
}
