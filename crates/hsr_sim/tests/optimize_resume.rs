//! Resume equivalence: a run stopped after k generations (stop flag, checkpoint written every
//! generation) and resumed from its checkpoint ends exactly as the uninterrupted run; a checkpoint of a
//! different set-up is refused.

mod optimize_support;

use std::sync::atomic::{AtomicBool, Ordering};

use cpg_core::qea::StopReason;
use hsr_sim::optimize::{AskTell, Checkpoint};
use optimize_support::{assert_same, objective, options, record_bits};

fn temp_path(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("hsr_sim_optimize_resume_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn stopping_and_resuming_gives_the_uninterrupted_result() {
    let obj = objective("walk", 3, 3.0, 1, 3);
    let full = options(4, 4, 9, None).optimize(&obj, None, None, |_| {}).unwrap();
    assert_eq!(full.reason, StopReason::Generations);

    // Stop after generation 1 (two generations evaluated) through the stop flag, as Ctrl-C does.
    let path = temp_path("checkpoint.json");
    let mut opts = options(4, 4, 9, None);
    opts.options.checkpoint = Some(path.clone());
    let stop = AtomicBool::new(false);
    let part = opts
        .optimize(&obj, None, Some(&stop), |r| {
            if r.generation == 1 {
                stop.store(true, Ordering::Relaxed);
            }
        })
        .unwrap();
    assert_eq!(part.reason, StopReason::Stopped);
    assert_eq!(part.generations, 2);
    assert_eq!(record_bits(&part.history), record_bits(&full.history[..2]));
    assert_eq!(part.fitness, part.history[1].best, "the best so far");

    let checkpoint = Checkpoint::read(&path).unwrap();
    assert_eq!(checkpoint.run().generation, 2);
    assert_eq!(checkpoint.optimizer(), "qea");
    assert_eq!(checkpoint.optimizer_state()["generation"], 2);
    let resumed = options(4, 4, 9, None)
        .optimize(&obj, Some(checkpoint), None, |_| {})
        .unwrap();
    assert_eq!(resumed.reason, StopReason::Generations);
    assert_same(&resumed, &full);
    std::fs::remove_dir_all(path.parent().unwrap()).unwrap();
}

/// The checkpoint a one-generation QEA run of `obj` (population 4, seed 9) writes.
fn checkpoint_of(obj: &hsr_sim::optimize::WalkingObjective, file: &str) -> Checkpoint {
    let path = temp_path(file);
    let mut run = options(4, 1, 9, None);
    run.options.checkpoint = Some(path.clone());
    run.optimize(obj, None, None, |_| {}).unwrap();
    let c = Checkpoint::read(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    c
}

#[test]
fn a_checkpoint_of_another_setup_is_refused() {
    let obj = objective("walk", 3, 3.0, 1, 3);
    let c = checkpoint_of(&obj, "setup.json");
    let q = options(4, 4, 9, None).optimizer(&obj).unwrap();
    c.check_matches(&obj, 9, &q).unwrap();
    // Another episode length, base, or episode seed: the part is named.
    for (other, part) in [
        (objective("walk", 4, 3.0, 1, 3), "episode"),
        (objective("sec3.2", 3, 3.0, 1, 3), "base"),
        (objective("walk", 3, 3.0, 1, 4), "seeds"),
    ] {
        let e = c.check_matches(&other, 9, &q).unwrap_err().to_string();
        assert!(e.contains("`resume`") && e.contains(part), "{e}");
    }
    // Another population: the optimizer settings differ.
    let six = options(6, 4, 9, None).optimizer(&obj).unwrap();
    let e = c.check_matches(&obj, 9, &six).unwrap_err().to_string();
    assert!(e.contains("optimizer settings"), "{e}");
    // Another run seed.
    let e = options(4, 4, 8, None)
        .optimize(&obj, Some(c.clone()), None, |_| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("optimizer settings"), "{e}");
    let e = c.check_matches(&obj, 8, &q).unwrap_err().to_string();
    assert!(e.contains("different seed"), "{e}");
    // Another optimizer.
    struct Other;
    impl AskTell for Other {
        fn name(&self) -> String {
            "other".into()
        }
        fn settings(&self) -> hsr_sim::Result<serde_json::Value> {
            Ok(serde_json::Value::Null)
        }
        fn ask(&mut self) -> hsr_sim::Result<Vec<Vec<f64>>> {
            unreachable!("a refused checkpoint runs nothing")
        }
        fn tell(&mut self, _: &[Vec<f64>], _: &[f64]) -> hsr_sim::Result<()> {
            unreachable!("a refused checkpoint runs nothing")
        }
        fn state(&self) -> hsr_sim::Result<serde_json::Value> {
            Ok(serde_json::Value::Null)
        }
        fn restore(&mut self, _: serde_json::Value) -> hsr_sim::Result<()> {
            unreachable!("a refused checkpoint runs nothing")
        }
    }
    let e = c.check_matches(&obj, 9, &Other).unwrap_err().to_string();
    assert!(e.contains("different optimizer: qea; this run: other"), "{e}");
    // Not a checkpoint at all.
    assert!(Checkpoint::from_json("{\"format\": \"x\"}").is_err());
    let e = Checkpoint::read(std::path::Path::new("/nonexistent/checkpoint.json")).unwrap_err();
    assert!(e.to_string().contains("cannot open"), "{e}");
}

#[test]
fn an_edited_damaged_or_old_checkpoint_is_refused() {
    let obj = objective("walk", 3, 3.0, 1, 3);
    let json = checkpoint_of(&obj, "edited.json").to_json().unwrap();
    let good: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(good["sha256"].as_str().map(str::len), Some(64));
    // Re-written with other spacing and key order, the checkpoint still verifies.
    let spaced = serde_json::to_string_pretty(&good).unwrap();
    assert!(Checkpoint::from_json(&spaced).is_ok());
    let refused = |v: &serde_json::Value| Checkpoint::from_json(&v.to_string()).unwrap_err().to_string();
    // A Q-bit angle edited to another valid angle, the checksum removed, the checksum edited.
    let mut edited = good.clone();
    edited["optimizer"]["state"]["theta"][0] = 0.5.into();
    let e = refused(&edited);
    assert!(
        e.contains("`checkpoint` = (sha256)") && e.contains("modified or damaged"),
        "{e}"
    );
    let mut missing = good.clone();
    missing.as_object_mut().unwrap().remove("sha256");
    assert!(refused(&missing).contains("missing: the file was modified or damaged"));
    let mut wrong = good.clone();
    wrong["sha256"] = "0".repeat(64).into();
    assert!(refused(&wrong).contains("modified or damaged"));
    // Checkpoints of the older formats (no checksum; QEA only) are refused by name.
    for format in ["cpgwalk.optimize/1", "cpgwalk.optimize/2"] {
        let mut old = missing.clone();
        old["format"] = format.into();
        let e = refused(&old);
        assert!(e.contains("older cpgwalk") && e.contains(format), "{e}");
    }
}
