//! Thread independence: 1 and 2 worker threads give bit-identical histories, best solutions and final
//! Q-bits, on the sphere and on a slow objective whose evaluation times vary so that the workers finish
//! out of order; on 2 threads, two evaluations provably run at once.

use std::collections::HashSet;
use std::sync::{Condvar, Mutex};
use std::thread::ThreadId;
use std::time::{Duration, Instant};

use cpg_core::qea::{Qea, QeaOptions, Termination};

/// Everything a run produces except wall time, as bit patterns.
#[derive(Debug, PartialEq)]
struct Fingerprint {
    history: Vec<(u64, u64, u64, u64, u64)>,
    best_x: Vec<u64>,
    best_f: u64,
    theta: Vec<u64>,
    reason: &'static str,
}

fn run<F: Fn(&[f64]) -> f64 + Sync>(objective: &F, threads: usize, qea: QeaOptions, generations: u64) -> Fingerprint {
    let mut q = Qea::new(&[(-5.0, 5.0); 8], qea).unwrap();
    let term = Termination {
        generations: Some(generations),
        ..Default::default()
    };
    let reason = q.run(objective, &term, Some(threads), None, |_| {}).unwrap();
    let best = q.best().unwrap();
    Fingerprint {
        history: q
            .history()
            .iter()
            .map(|h| {
                (
                    h.generation,
                    h.best.to_bits(),
                    h.mean.to_bits(),
                    h.worst.to_bits(),
                    h.evaluations,
                )
            })
            .collect(),
        best_x: best.x.iter().map(|v| v.to_bits()).collect(),
        best_f: best.fitness.to_bits(),
        theta: q.theta().iter().map(|t| t.to_bits()).collect(),
        reason: reason.as_str(),
    }
}

fn sphere(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum()
}

#[test]
fn sphere_is_bit_identical_on_1_and_2_threads() {
    for qea in [
        QeaOptions::default(),
        QeaOptions {
            seed: 11,
            gray: true,
            h_epsilon: Some(0.01),
            global_period: Some(7),
            ..Default::default()
        },
    ] {
        let one = run(&sphere, 1, qea.clone(), 300);
        let two = run(&sphere, 2, qea, 300);
        assert_eq!(one.history.len(), 300);
        assert_eq!(one, two);
    }
}

/// Only guards against a hang: how long the first evaluation waits for a second one at the same time.
const HANG_GUARD: Duration = Duration::from_secs(120);

/// The first two evaluations of a run wait for each other. The first blocks its thread until the second
/// arrives, so the second can only come from another worker evaluating at the same time: meeting proves
/// that two evaluations ran concurrently, whatever the scheduler does (rayon need not give both workers
/// work on its own, a loaded machine can let one worker take a whole generation). With one worker the
/// first would wait for ever; [`HANG_GUARD`] turns that into a failure.
#[derive(Default)]
struct Rendezvous {
    arrived: Mutex<Vec<ThreadId>>,
    met: Condvar,
}

impl Rendezvous {
    fn arrive(&self) {
        let mut arrived = self.arrived.lock().unwrap();
        if arrived.len() >= 2 {
            return;
        }
        arrived.push(std::thread::current().id());
        if arrived.len() == 2 {
            self.met.notify_all();
            return;
        }
        let (_arrived, wait) = self
            .met
            .wait_timeout_while(arrived, HANG_GUARD, |a| a.len() < 2)
            .unwrap();
        assert!(
            !wait.timed_out(),
            "no second evaluation started while the first waited {HANG_GUARD:?}: the workers do not run in parallel"
        );
    }

    /// The threads of the two evaluations that met.
    fn met_on(&self) -> Vec<ThreadId> {
        self.arrived.lock().unwrap().clone()
    }
}

#[test]
fn slow_objective_is_bit_identical_on_1_and_2_threads() {
    // Busy-waits 0-190 us depending on x, so evaluation order differs from index order on 2 threads.
    let threads_seen = Mutex::new(HashSet::new());
    let slow = |x: &[f64]| {
        threads_seen.lock().unwrap().insert(std::thread::current().id());
        let wait = Duration::from_micros(((x[0] + 5.0) * 19.0) as u64 * 10 % 200);
        let start = Instant::now();
        while start.elapsed() < wait {
            std::hint::spin_loop();
        }
        sphere(x)
    };
    let qea = QeaOptions {
        seed: 3,
        ..Default::default()
    };
    let one = run(&slow, 1, qea.clone(), 40);
    assert_eq!(threads_seen.lock().unwrap().len(), 1);
    threads_seen.lock().unwrap().clear();
    let rendezvous = Rendezvous::default();
    let meeting = |x: &[f64]| {
        rendezvous.arrive();
        slow(x)
    };
    let two = run(&meeting, 2, qea, 40);
    let met = rendezvous.met_on();
    assert!(
        met.len() == 2 && met[0] != met[1],
        "two evaluations ran at once on two workers"
    );
    // The pool has exactly 2 workers, and both evaluated (the meeting needs both).
    assert_eq!(threads_seen.lock().unwrap().len(), 2);
    assert_eq!(one, two);
}
