//! Resume equivalence: a run stopped after k generations (stop flag, checkpoint written every
//! generation) and resumed from its checkpoint ends exactly as the uninterrupted run; a checkpoint of a
//! different set-up is refused.

mod optimize_support;

use std::sync::atomic::{AtomicBool, Ordering};

use cpg_core::qea::StopReason;
use hsr_sim::optimize::{Checkpoint, optimize};
use optimize_support::{assert_same, objective, options, record_bits};

fn temp_path(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("hsr_sim_optimize_resume_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn stopping_and_resuming_gives_the_uninterrupted_result() {
    let obj = objective("walk", 3, 3.0, 1, 3);
    let full = optimize(&obj, &options(4, 4, 9, None), None, None, |_| {}).unwrap();
    assert_eq!(full.reason, StopReason::Generations);

    // Stop after generation 1 (two generations evaluated) through the stop flag, as Ctrl-C does.
    let path = temp_path("checkpoint.json");
    let mut opts = options(4, 4, 9, None);
    opts.checkpoint = Some(path.clone());
    let stop = AtomicBool::new(false);
    let part = optimize(&obj, &opts, None, Some(&stop), |q| {
        if q.generation() == 2 {
            stop.store(true, Ordering::Relaxed);
        }
    })
    .unwrap();
    assert_eq!(part.reason, StopReason::Stopped);
    assert_eq!(part.generations, 2);
    assert_eq!(record_bits(&part.history), record_bits(&full.history[..2]));
    assert_eq!(part.fitness, part.history[1].best, "the best so far");

    let checkpoint = Checkpoint::read(&path).unwrap();
    assert_eq!(checkpoint.qea().generation(), 2);
    let resumed = optimize(&obj, &options(4, 4, 9, None), Some(checkpoint), None, |_| {}).unwrap();
    assert_eq!(resumed.reason, StopReason::Generations);
    assert_same(&resumed, &full);
    std::fs::remove_dir_all(path.parent().unwrap()).unwrap();
}

#[test]
fn a_checkpoint_of_another_setup_is_refused() {
    let obj = objective("walk", 3, 3.0, 1, 3);
    let q = cpg_core::qea::Qea::new(obj.space().bounds(), options(4, 4, 9, None).qea).unwrap();
    let c = Checkpoint::from_json(&Checkpoint::new(&obj, &q).to_json().unwrap()).unwrap();
    c.check_matches(&obj, &options(4, 4, 9, None).qea).unwrap();
    // Another episode length, base, or episode seed: the part is named.
    for (other, part) in [
        (objective("walk", 4, 3.0, 1, 3), "episode"),
        (objective("sec3.2", 3, 3.0, 1, 3), "base"),
        (objective("walk", 3, 3.0, 1, 4), "seeds"),
    ] {
        let e = c
            .check_matches(&other, &options(4, 4, 9, None).qea)
            .unwrap_err()
            .to_string();
        assert!(e.contains("`resume`") && e.contains(part), "{e}");
    }
    // Another population or QEA seed.
    let e = c
        .check_matches(&obj, &options(6, 4, 9, None).qea)
        .unwrap_err()
        .to_string();
    assert!(e.contains("QEA options"), "{e}");
    let e = optimize(&obj, &options(4, 4, 8, None), Some(c), None, |_| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("QEA options"), "{e}");
    // Not a checkpoint at all.
    assert!(Checkpoint::from_json("{\"format\": \"x\"}").is_err());
    let e = Checkpoint::read(std::path::Path::new("/nonexistent/checkpoint.json")).unwrap_err();
    assert!(e.to_string().contains("cannot open"), "{e}");
}

#[test]
fn an_edited_damaged_or_old_checkpoint_is_refused() {
    let obj = objective("walk", 3, 3.0, 1, 3);
    let q = cpg_core::qea::Qea::new(obj.space().bounds(), options(4, 4, 9, None).qea).unwrap();
    let json = Checkpoint::new(&obj, &q).to_json().unwrap();
    let good: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(good["sha256"].as_str().map(str::len), Some(64));
    // Re-written with other spacing and key order, the checkpoint still verifies.
    let spaced = serde_json::to_string_pretty(&good).unwrap();
    assert!(Checkpoint::from_json(&spaced).is_ok());
    let refused = |v: &serde_json::Value| Checkpoint::from_json(&v.to_string()).unwrap_err().to_string();
    // A Q-bit angle edited to another valid angle, the checksum removed, the checksum edited.
    let mut edited = good.clone();
    edited["qea"]["theta"][0] = 0.5.into();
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
    // A checkpoint of the older format (no checksum) is refused by name.
    let mut old = missing;
    old["format"] = "cpgwalk.optimize/1".into();
    let e = refused(&old);
    assert!(e.contains("older cpgwalk") && e.contains("cannot be verified"), "{e}");
}
