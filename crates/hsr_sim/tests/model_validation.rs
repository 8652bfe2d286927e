//! The model loader: the built-in robot matches the leg IK, and models that cannot be simulated are
//! refused with an error that names what is wrong.

use cpg_core::ik::{LegGeometry, Side, leg_fk};
use hsr_sim::Error;
use hsr_sim::model::{HSR9_URDF, LEG_JOINT_NAMES, RobotModel, ServoConfig};
use hsr_sim::random::Random;

fn load(text: &str) -> Result<RobotModel, Error> {
    RobotModel::from_urdf_str(text, "<test>", None)
}

/// The built-in URDF with the first occurrence of `from` replaced by `to`.
fn edited(from: &str, to: &str) -> String {
    assert!(HSR9_URDF.contains(from), "test edit target missing: {from}");
    HSR9_URDF.replacen(from, to, 1)
}

#[test]
fn builtin_model_has_the_assumed_numbers() {
    let m = RobotModel::hsr9();
    assert!((m.total_mass() - 3.85).abs() < 1e-9, "{}", m.total_mass());
    let l = m.legs;
    assert_eq!((l.hip_offset_y, l.thigh, l.shank), (0.035, 0.110, 0.110));
    assert!((l.ankle_height - 0.0305).abs() < 1e-12);
    assert_eq!(m.joints.len(), 12);
    assert_eq!(m.bodies.len(), 13, "torso (with head and arms merged) + 12 leg bodies");
    assert_eq!(m.links.len(), 16);
    for (j, name) in m.joints.iter().zip(LEG_JOINT_NAMES) {
        assert_eq!(j.name, name);
        assert_eq!((j.effort, j.servo.kp), (4.1, 21.1));
    }
}

#[test]
fn model_kinematics_equal_the_leg_fk_of_the_ik() {
    let m = RobotModel::hsr9();
    let g = LegGeometry {
        hip_offset_y: m.legs.hip_offset_y,
        thigh: m.legs.thigh,
        shank: m.legs.shank,
        ankle_height: m.legs.ankle_height,
    };
    let mut rng = Random::new(3, 0);
    for _ in 0..1000 {
        let q: [f64; 12] = std::array::from_fn(|k| {
            let j = &m.joints[k];
            j.lower + (j.upper - j.lower) * rng.uniform()
        });
        let poses = m.body_poses(&q);
        for (s, side) in [Side::Left, Side::Right].into_iter().enumerate() {
            let ankle = &m.joints[s * 6 + 5];
            let model_ankle = poses[ankle.parent] * ankle.origin;
            let foot = poses[ankle.child];
            let leg: [f64; 6] = std::array::from_fn(|k| q[s * 6 + k]);
            let fk = leg_fk(&g, side, &leg);
            assert!((model_ankle.translation.vector - fk.translation.vector).norm() < 1e-12);
            assert!(foot.rotation.angle_to(&fk.rotation) < 1e-9);
        }
    }
}

#[test]
fn missing_joint_and_sensor_are_named() {
    let e = load(&edited(r#"joint name="l_knee""#, r#"joint name="l_knee_x""#)).unwrap_err();
    assert_eq!(e, Error::MissingJoint("l_knee".into()));
    assert!(e.to_string().contains("l_knee"));
    let e = load(&edited(r#"collision name="r_fsr_bl""#, r#"collision name="r_fsr_xx""#)).unwrap_err();
    assert_eq!(e, Error::MissingSensor("r_fsr_bl".into()));
}

#[test]
fn invalid_numbers_are_refused_naming_the_element() {
    let cases = [
        (
            edited(r#"<mass value="0.12"/>"#, r#"<mass value="-0.12"/>"#),
            "l_shank",
            "mass",
        ),
        (
            edited(r#"<mass value="0.12"/>"#, r#"<mass value="NaN"/>"#),
            "l_shank",
            "mass",
        ),
        (edited(r#"ixx="0.00675""#, r#"ixx="-0.00675""#), "torso", "inertia"),
        (edited(r#"ixx="0.00675""#, r#"ixx="0.5""#), "torso", "triangle"),
        (
            edited(
                r#"<origin xyz="0 0 -0.11" rpy="0 0 0"/>"#,
                r#"<origin xyz="0 NaN -0.11" rpy="0 0 0"/>"#,
            ),
            "l_knee",
            "non-finite",
        ),
        (
            edited(r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="1 0 0"/>"#),
            "l_hip_pitch",
            "axis",
        ),
        (edited(r#"effort="4.1""#, r#"effort="0""#), "l_hip_yaw", "effort"),
        (
            edited(r#"<sphere radius="0.004"/>"#, r#"<sphere radius="-0.004"/>"#),
            "l_fsr_fl",
            "> 0",
        ),
    ];
    for (text, what, reason) in cases {
        let e = load(&text).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, Error::InvalidModel { .. }), "{msg}");
        assert!(
            msg.contains(what) && msg.contains(reason),
            "expected `{what}` and `{reason}` in: {msg}"
        );
    }
}

#[test]
fn malformed_urdf_and_servo_config_are_read_errors() {
    let e = load("<robot name=\"x\"><link name=\"a\">").unwrap_err();
    assert!(matches!(e, Error::Read { .. }), "{e}");
    let e = load("not xml at all").unwrap_err();
    assert!(e.to_string().contains("cannot read model"), "{e}");
    let e = RobotModel::from_urdf_file(std::path::Path::new("/nonexistent/robot.urdf"), None).unwrap_err();
    assert!(matches!(e, Error::File { not_found: true, .. }), "{e}");
    let e = ServoConfig::from_json(r#"{"kp": 1}"#, "servo.json").unwrap_err();
    assert!(e.to_string().contains("servo.json"), "{e}");
}

#[test]
fn a_user_urdf_with_the_same_names_loads() {
    // A heavier torso and a longer shank are a different robot with the same interface.
    let text = edited(r#"<mass value="1.8"/>"#, r#"<mass value="2.2"/>"#);
    let m = load(&text).unwrap();
    assert!((m.total_mass() - 4.25).abs() < 1e-9);
    let e = load(&edited(
        r#"<origin xyz="0 0 -0.11" rpy="0 0 0"/>"#,
        r#"<origin xyz="0 0 -0.12" rpy="0 0 0"/>"#,
    ))
    .unwrap_err();
    assert!(e.to_string().contains("legs"), "asymmetric legs refused: {e}");
}

#[test]
fn deeply_nested_xml_is_refused_before_parsing() {
    // A million nested elements would overflow the parser's stack (a crash, not an error).
    let depth = 1_000_000;
    let text = format!(
        "<robot name=\"r\">{}{}</robot>",
        "<a>".repeat(depth),
        "</a>".repeat(depth)
    );
    let e = load(&text).unwrap_err().to_string();
    assert!(e.contains("nested deeper than 64"), "{e}");
    // Comments and quoted `>` do not count as nesting: the real model still loads with them.
    let deep_comment = format!("<!-- {} -->", "<a>".repeat(100));
    let decorated = HSR9_URDF.replacen("<robot ", "<robot note=\"a > b\" ", 1).replacen(
        "</robot>",
        &format!("{deep_comment}</robot>"),
        1,
    );
    assert!(load(&decorated).is_ok());
    let flat = format!("<robot name=\"r\">{}</robot>", "<a/>".repeat(depth));
    let e = load(&flat).unwrap_err().to_string();
    assert!(!e.contains("nested deeper"), "{e}");
}

/// The built-in model's fingerprint: a change of the URDF, the servo config, or of how either is serialized
/// (see `hsr_sim::model::fingerprint`) shows here.
const HSR9_FINGERPRINT: &str = "9aff50b826ef637be1177e53ba4b583089b32af8a814fa73520e761058d4b432";

#[test]
fn the_fingerprint_is_a_stable_digest_of_urdf_text_and_servo_settings() {
    let builtin = RobotModel::hsr9();
    assert_eq!(builtin.fingerprint, HSR9_FINGERPRINT);
    // The same file loaded from disk (servo.json found next to it), under another source name.
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/hsr9/hsr9.urdf");
    let from_file = RobotModel::from_urdf_file(&path, None).unwrap();
    assert_ne!(from_file.source, builtin.source);
    assert_eq!(from_file.fingerprint, HSR9_FINGERPRINT);
    // The same servo settings written differently: no `_doc`, other key order and spacing, integers.
    let servo = ServoConfig::from_json(
        r#"{"joints": {}, "torque_model": {"type": "constant"}, "friction": 0.03, "damping": 1.084,
            "armature": 0.045, "kd": 0, "kp": 21.1}"#,
        "<test>",
    )
    .unwrap();
    assert_eq!(load_with(HSR9_URDF, &servo).fingerprint, HSR9_FINGERPRINT);
    // One servo setting changed, a per-joint override, the URDF text changed (even a comment).
    let kp = ServoConfig::from_json(&hsr_sim::model::HSR9_SERVO.replace("21.1", "21.2"), "<test>").unwrap();
    let joint = ServoConfig::from_json(
        &hsr_sim::model::HSR9_SERVO.replace(r#""joints": {}"#, r#""joints": {"l_knee": {"kp": 21.1}}"#),
        "<test>",
    )
    .unwrap();
    let changed = [
        load_with(HSR9_URDF, &kp).fingerprint,
        load_with(HSR9_URDF, &joint).fingerprint,
        load(&edited("</robot>", "<!-- edited --></robot>"))
            .unwrap()
            .fingerprint,
    ];
    for f in &changed {
        assert_eq!(f.len(), 64);
        assert!(
            f.bytes().all(|b| b.is_ascii_hexdigit() && !b.is_ascii_uppercase()),
            "{f}"
        );
        assert_ne!(f, HSR9_FINGERPRINT);
    }
    assert_ne!(changed[0], changed[1]);
    assert_ne!(changed[1], changed[2]);
}

fn load_with(text: &str, servo: &ServoConfig) -> RobotModel {
    RobotModel::from_urdf_str(text, "<test>", Some(servo)).unwrap()
}
