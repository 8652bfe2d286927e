//! The model fingerprint: a digest of what a model is loaded from, stable across builds and toolchains,
//! so that processes (the optimizer's workers) can check they simulate the same robot.

use serde::Serialize;
use sha2::{Digest, Sha256};

use super::ServoConfig;

/// The canonical serialization: fields in this order.
#[derive(Serialize)]
struct Canonical<'a> {
    urdf: &'a str,
    servo: &'a ServoConfig,
}

/// The SHA-256, as 64 lowercase hex digits, of the UTF-8 bytes of the compact JSON
/// `{"urdf": <the URDF text as loaded>, "servo": <the servo config>}` written by serde_json.
///
/// The servo config is written from its parsed values, keys in the order `kp`, `kd`, `armature`,
/// `damping`, `friction`, `torque_model` (`{"type": "constant"}` or `{"type": "dc_motor",
/// "min_fraction": x}`), `joints` (by joint name, each with the same six keys, `null` where not
/// overridden); numbers as serde_json writes an f64: the shortest decimal that reads back to the same
/// value, with a fraction or exponent (`10` is written `10.0`). The config's `_doc` text and the model's
/// `source` are left out: the same URDF text and servo settings give the same fingerprint whatever the
/// file's path, or the JSON's spacing, key order and comments.
pub fn fingerprint(urdf: &str, servo: &ServoConfig) -> String {
    let json = serde_json::to_string(&Canonical { urdf, servo }).expect("string keys and f64s always serialize");
    Sha256::digest(json.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}
