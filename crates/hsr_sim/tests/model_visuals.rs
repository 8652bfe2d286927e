//! What the loader keeps for viewers: every link's visual elements and the sole sensors, so a viewer
//! draws the model the simulation loaded without reading the URDF again.

use hsr_sim::Error;
use hsr_sim::model::{HSR9_URDF, RobotModel, Shape, VisualGeometry};
use nalgebra::Vector3;

#[test]
fn builtin_visuals_are_positive_primitives_on_every_link() {
    let m = RobotModel::hsr9();
    for link in &m.links {
        assert_eq!(link.visuals.len(), 1, "link `{}`", link.name);
        let v = &link.visuals[0];
        let VisualGeometry::Primitive(shape) = &v.geometry else {
            panic!("link `{}`: the built-in model has no meshes", link.name);
        };
        let sizes = match shape {
            Shape::Cuboid { half_extents } => half_extents.iter().copied().collect::<Vec<_>>(),
            Shape::Ball { radius } => vec![*radius],
            Shape::Cylinder { radius, half_length } | Shape::Capsule { radius, half_length } => {
                vec![*radius, *half_length]
            }
        };
        assert!(
            sizes.iter().all(|&s| s > 0.0 && s < 0.2),
            "link `{}`: {sizes:?}",
            link.name
        );
        assert!(v.origin.translation.vector.norm() < 0.2, "link `{}`", link.name);
        assert_eq!(v.rgba, None, "the built-in model names no materials");
    }
    let head = m.links.iter().find(|l| l.name == "head").unwrap();
    assert_eq!(
        head.visuals[0].geometry,
        VisualGeometry::Primitive(Shape::Ball { radius: 0.04 })
    );
    assert_eq!(head.visuals[0].origin.translation.vector, Vector3::new(0.0, 0.0, 0.045));
}

#[test]
fn builtin_sole_sensors_are_four_level_corners_per_foot() {
    let m = RobotModel::hsr9();
    let sensors = m.sole_sensors();
    assert_eq!(sensors.len(), 8);
    for (foot, link) in ["l_foot", "r_foot"].into_iter().enumerate() {
        let s = &sensors[foot * 4..foot * 4 + 4];
        for (corner, sensor) in s.iter().enumerate() {
            assert_eq!((sensor.foot, sensor.corner, sensor.link.as_str()), (foot, corner, link));
            assert_eq!(sensor.name, hsr_sim::model::SENSOR_NAMES[foot][corner]);
            assert_eq!(sensor.radius, 0.004);
            // The contact points are the sole plane, the ankle height below the ankle axes.
            assert!((sensor.contact_point().z + m.legs.ankle_height).abs() < 1e-12);
        }
        let p: Vec<Vector3<f64>> = s.iter().map(|x| x.position).collect();
        assert!(p[0].x > p[2].x && p[1].x > p[3].x, "front ahead of back");
        assert!(p[0].y > p[1].y && p[2].y > p[3].y, "left of right");
    }
    for c in 0..4 {
        let (l, r) = (&sensors[c].position, &sensors[4 + [1, 0, 3, 2][c]].position);
        assert!(
            (l.x - r.x).abs() < 1e-12 && (l.y + r.y).abs() < 1e-12,
            "feet mirror each other"
        );
    }
}

#[test]
fn leg_membership_of_bodies() {
    let m = RobotModel::hsr9();
    assert_eq!(m.body_leg(0), None);
    for (k, j) in m.joints.iter().enumerate() {
        assert_eq!(m.body_leg(j.child), Some(k / 6), "joint `{}`", j.name);
    }
}

/// The built-in URDF with the head's visual replaced by `visual` and a top-level `material` added.
fn with_head_visual(visual: &str, material: &str) -> String {
    let head = "<visual>\n      <origin xyz=\"0 0 0.045\"/>\n      <geometry><sphere radius=\"0.04\"/></geometry>\n    </visual>";
    assert!(HSR9_URDF.contains(head));
    HSR9_URDF.replacen(head, visual, 1).replacen(
        "<robot name=\"hsr9\">",
        &format!("<robot name=\"hsr9\">{material}"),
        1,
    )
}

fn head_visuals(m: &RobotModel) -> &[hsr_sim::model::VisualSpec] {
    &m.links.iter().find(|l| l.name == "head").unwrap().visuals
}

#[test]
fn materials_and_meshes_are_resolved() {
    let dir = std::env::temp_dir().join(format!("hsr_sim_model_visuals_{}", std::process::id()));
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    std::fs::write(dir.join("meshes/head.stl"), b"solid head\nendsolid head\n").unwrap();
    let text = with_head_visual(
        r#"<visual><geometry><mesh filename="meshes/head.stl" scale="2 2 -2"/></geometry><material name="red"/></visual>
        <visual name="own"><geometry><mesh filename="package://robot/meshes/head.stl"/></geometry>
          <material name="blue"><color rgba="0 0 1 0.5"/></material></visual>
        <visual><geometry><mesh filename="meshes/missing.stl"/></geometry><material name="undefined"/></visual>"#,
        r#"<material name="red"><color rgba="1 0 0 1"/></material>"#,
    );
    let urdf = dir.join("robot.urdf");
    std::fs::write(&urdf, &text).unwrap();
    let m = RobotModel::from_urdf_file(&urdf, None).unwrap();
    let v = head_visuals(&m);
    let found = dir.join("meshes/head.stl").canonicalize().unwrap();
    assert_eq!(
        v[0].geometry,
        VisualGeometry::Mesh {
            filename: "meshes/head.stl".into(),
            path: Some(found),
            scale: Vector3::new(2.0, 2.0, -2.0),
        }
    );
    assert_eq!(v[0].rgba, Some([1.0, 0.0, 0.0, 1.0]), "named top-level material");
    assert_eq!(v[1].name.as_deref(), Some("own"));
    assert!(matches!(&v[1].geometry, VisualGeometry::Mesh { path: None, scale, .. } if *scale == Vector3::repeat(1.0)));
    assert_eq!(v[1].rgba, Some([0.0, 0.0, 1.0, 0.5]), "the element's own colour");
    assert!(matches!(&v[2].geometry, VisualGeometry::Mesh { path: None, .. }));
    assert_eq!(v[2].rgba, None);
    // From text there is no folder to look relative paths up in.
    let m = RobotModel::from_urdf_str(&text, "<test>", None).unwrap();
    assert!(matches!(
        &head_visuals(&m)[0].geometry,
        VisualGeometry::Mesh { path: None, .. }
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_visuals_are_refused_naming_the_link() {
    for (visual, reason) in [
        (r#"<visual><geometry><sphere radius="NaN"/></geometry></visual>"#, "> 0"),
        (
            r#"<visual><geometry><box size="0.1 0 0.1"/></geometry></visual>"#,
            "> 0",
        ),
        (
            r#"<visual><origin xyz="0 inf 0"/><geometry><sphere radius="0.1"/></geometry></visual>"#,
            "non-finite",
        ),
        (
            r#"<visual><geometry><mesh filename="a.stl" scale="1 NaN 1"/></geometry></visual>"#,
            "scale",
        ),
        (
            r#"<visual><geometry><sphere radius="0.1"/></geometry><material name="m"><color rgba="1 NaN 0 1"/></material></visual>"#,
            "colour",
        ),
    ] {
        let e = RobotModel::from_urdf_str(&with_head_visual(visual, ""), "<test>", None).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, Error::InvalidModel { .. }), "{msg}");
        assert!(msg.contains("visual 0 of link `head`") && msg.contains(reason), "{msg}");
    }
}
