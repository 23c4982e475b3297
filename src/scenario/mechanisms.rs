//! Scenarios for the sweep whose first contacts are known in closed form.
//!
//! Truth files give, per joint and direction, `first_contact` as a number, `null`
//! (nothing is touched in that direction), `"tolerance"` (a rest contact that
//! grows at once: the contact lies within the tolerance travel of the reference),
//! or `"any"` (a contact exists but its value is not specified),
//! and the expected `status` (a string, or a list of acceptable ones).

use super::builder::{AssetSpec, Cuboid, JointSpec};
use super::cabinet::Dims;
use super::contact::rotating_face_hits_corner;
use crate::mesh::primitive;
use glam::{DVec2, DVec3, Vec3};
use serde_json::{Value, json};

fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

pub(super) fn truth(
    kind: &str,
    scale: f64,
    diagonal: f64,
    joints: Value,
    codes: &[&str],
    forbid: &[&str],
) -> Value {
    json!({
        "schema": "articheck.truth/1",
        "kind": kind,
        "scale": scale,
        "diagonal": diagonal,
        "expect_codes": codes,
        "forbid_codes": forbid,
        "joints": joints,
    })
}

pub(super) fn contact(
    upper: Value,
    lower: Value,
    status_upper: Value,
    status_lower: Value,
    links: [&str; 2],
) -> Value {
    json!({
        "first_contact": {"upper": upper, "lower": lower},
        "status": {"upper": status_upper, "lower": status_lower},
        "contact_links": links,
    })
}

/// A cabinet door on a hinge, with its limits, thickness and the wall it may meet chosen.
pub struct Door {
    pub scale: f64,
    pub thickness: f64,
    pub limits: (f64, f64),
    pub wall: Option<f64>,
    pub wall_thickness: f64,
}

impl Door {
    pub fn new(scale: f64) -> Door {
        Door {
            scale,
            thickness: 0.02 * scale,
            limits: (0.0, 2.0),
            wall: Some(0.05 * scale),
            wall_thickness: 0.02 * scale,
        }
    }

    /// The spec and the angle at which the door's far outer corner meets the wall.
    pub fn build(&self, name: &str) -> (AssetSpec, Dims, Option<f64>) {
        let dims = Dims::new(self.scale, 0);
        let (w, h, t) = (dims.w, dims.h, self.thickness);
        let mut base = dims.carcass(true);
        let mut q_wall = None;
        if let Some(c) = self.wall {
            base.push(Cuboid::new(
                v(-c - self.wall_thickness, -1.5 * w, 0.0),
                v(-c, 0.0, h),
            ));
            q_wall = Some((-c / (w * w + t * t).sqrt()).acos() - t.atan2(w));
        }
        let mut spec = AssetSpec {
            name: name.into(),
            ..Default::default()
        };
        spec.link("base", base)
            .link("door", vec![Cuboid::new(v(0.0, -t, 0.0), v(w, 0.0, h))])
            .joint(
                JointSpec::new("door_hinge", "revolute", "base", "door")
                    .axis(DVec3::NEG_Z)
                    .limits(self.limits.0, self.limits.1),
            );
        (spec, dims, q_wall)
    }
}

/// The cabinet door at `scale` (0.08: a 5 cm box lid; 6: a 5 m wardrobe).
pub fn door_at_scale(scale: f64, name: &str) -> (AssetSpec, Value) {
    let (spec, dims, q) = Door::new(scale).build(name);
    let joints = json!({"door_hinge": contact(json!(q), json!("tolerance"), json!("limit-past-contact"), json!("ok"), ["door", "base"])});
    (
        spec,
        truth(
            "cabinet_door",
            scale,
            dims.diagonal(),
            joints,
            &["C001"],
            &["C002", "C003", "C004"],
        ),
    )
}

/// A door whose limits allow the wrong sign: swinging inward it enters the cabinet at once.
pub fn door_wrong_sign() -> (AssetSpec, Value) {
    let mut d = Door::new(1.0);
    d.limits = (-1.0, 1.2);
    let (spec, dims, q) = d.build("door_wrong_sign");
    let joints = json!({"door_hinge": contact(json!(q), json!("tolerance"), json!("free-past-limit"), json!("blocked-at-reference"), ["door", "base"])});
    (
        spec,
        truth(
            "door_wrong_sign",
            1.0,
            dims.diagonal(),
            joints,
            &["C002", "C006"],
            &["C001"],
        ),
    )
}

/// 1 mm door and a 1 mm square post: a 64-step sweep steps right over the post.
pub fn thin_panels() -> (AssetSpec, Value) {
    let mut d = Door::new(1.0);
    d.thickness = 0.001;
    d.wall = None;
    let (mut spec, dims, _) = d.build("thin_panels");
    let (r, theta, s): (f64, f64, f64) = (0.4, 1.0, 0.001);
    let c = DVec2::new(r * theta.cos(), -r * theta.sin());
    spec.links[0]
        .boxes
        .push(Cuboid::new(v(c.x, c.y - s, 0.0), v(c.x + s, c.y, dims.h)));
    let corners = [
        c,
        c + DVec2::new(s, 0.0),
        c + DVec2::new(0.0, -s),
        c + DVec2::new(s, -s),
    ];
    let q = rotating_face_hits_corner(-d.thickness, dims.w, &corners);
    let joints = json!({"door_hinge": contact(json!(q), json!("tolerance"), json!("limit-past-contact"), json!("ok"), ["door", "base"])});
    (
        spec,
        truth("thin_panels", 1.0, dims.diagonal(), joints, &["C001"], &[]),
    )
}

/// The door hung on a pin concentric with its axis that runs 10 mm deep into
/// blocks of the frame above and below: a deep overlap that rotation never grows.
pub fn hinge_pin() -> (AssetSpec, Value) {
    let mut d = Door::new(1.0);
    d.limits = (0.0, 1.4);
    let (mut spec, dims, q) = d.build("hinge_pin");
    let (r, depth, half) = (0.006f32, 0.01, 0.025);
    let h = dims.h;
    let pin = primitive::cylinder(r, (h + 2.0 * depth) as f32).transformed(
        &glam::Affine3A::from_translation(Vec3::new(0.0, 0.0, h as f32 / 2.0)),
    );
    spec.with_mesh("door", pin);
    spec.links[0].boxes.push(Cuboid::new(
        v(-half, -half, -2.0 * depth),
        v(half, half, 0.0),
    ));
    spec.links[0].boxes.push(Cuboid::new(
        v(-half, -half, h),
        v(half, half, h + 2.0 * depth),
    ));
    let joints = json!({"door_hinge": contact(json!(q), json!("tolerance"), json!("free-past-limit"), json!("ok"), ["door", "base"])});
    (
        spec,
        truth(
            "hinge_pin",
            1.0,
            dims.diagonal(),
            joints,
            &["C006"],
            &["C001", "C002", "C003", "C004"],
        ),
    )
}

/// A lid hinged at the box's back top edge that opens into a wall behind the box.
pub fn lid_past_contact() -> (AssetSpec, Value) {
    let (w, dpt, h, t, c) = (0.4, 0.3, 0.2, 0.01, 0.04);
    let mut spec = AssetSpec {
        name: "lid_past_contact".into(),
        ..Default::default()
    };
    let body = vec![
        Cuboid::new(v(0.0, 0.0, 0.0), v(w, dpt, h)),
        Cuboid::new(v(0.0, dpt + c, 0.0), v(w, dpt + c + 0.02, h + dpt + 0.2)),
    ];
    spec.link("body", body)
        .link("lid", vec![Cuboid::new(v(0.0, -dpt, 0.0), v(w, 0.0, t))])
        .joint(
            JointSpec::new("lid_hinge", "revolute", "body", "lid")
                .at(v(0.0, dpt, h))
                .axis(DVec3::NEG_X)
                .limits(0.0, 2.5),
        );
    // Rotated by q about −x, the lid's far top corner (y', z') = (−D, t) has
    // y = t sin q − D cos q = R sin(q − α), α = atan2(D, t); it meets the wall at y = c.
    let rr = (dpt * dpt + t * t).sqrt();
    let q = dpt.atan2(t) + (c / rr).asin();
    let joints = json!({"lid_hinge": contact(json!(q), json!("tolerance"), json!("limit-past-contact"), json!("ok"), ["lid", "body"])});
    (
        spec,
        truth(
            "lid_past_contact",
            1.0,
            v(w, dpt + c + 0.02, h + dpt + 0.2).length(),
            joints,
            &["C001"],
            &[],
        ),
    )
}

/// A drawer whose tray rests on the carcass bottom (the rails): sliding out along
/// them must not count as a collision.
pub fn drawer_on_rails() -> (AssetSpec, Value) {
    let dims = Dims::new(1.0, 0);
    let Dims { w, d, h, p } = dims;
    let (g, gb) = (0.005, 0.03);
    let (x0, x1, z0) = (p + g, w - p - g, p);
    let depth = d - p - gb;
    let tray = vec![
        Cuboid::new(v(x0, 0.0, z0), v(x1, p, h * 0.4)),
        Cuboid::new(v(x0, depth - p, z0), v(x1, depth, h * 0.3)),
        Cuboid::new(v(x0, p, z0), v(x1, depth - p, z0 + p)),
    ];
    let mut spec = AssetSpec {
        name: "drawer_on_rails".into(),
        ..Default::default()
    };
    spec.link("base", dims.carcass(true))
        .link("drawer", tray)
        .joint(
            JointSpec::new("drawer_slide", "prismatic", "base", "drawer")
                .axis(DVec3::NEG_Y)
                .limits(0.0, 0.8 * depth),
        );
    let joints = json!({"drawer_slide": contact(Value::Null, json!(-gb), json!("free-past-limit"), json!("free-past-limit"), ["drawer", "base"])});
    (
        spec,
        truth(
            "drawer_on_rails",
            1.0,
            dims.diagonal(),
            joints,
            &[],
            &["C001", "C002", "C003", "C004", "C005"],
        ),
    )
}

/// A cart wheel on a continuous axle, clear of the body: free a full turn both ways.
pub fn wheel() -> (AssetSpec, Value) {
    let mut spec = AssetSpec {
        name: "wheel_continuous".into(),
        ..Default::default()
    };
    spec.link(
        "cart",
        vec![Cuboid::new(v(-0.3, -0.2, 0.15), v(0.3, 0.2, 0.25))],
    )
    .link("wheel", vec![]);
    let wheel = primitive::cylinder(0.1, 0.04).transformed(&glam::Affine3A::from_rotation_x(
        std::f32::consts::FRAC_PI_2,
    ));
    spec.with_mesh("wheel", wheel);
    spec.joint(
        JointSpec::new("axle", "continuous", "cart", "wheel")
            .at(v(0.2, 0.25, 0.0))
            .axis(DVec3::Y),
    );
    let joints = json!({"axle": contact(Value::Null, Value::Null, json!("ok"), json!("ok"), ["wheel", "cart"])});
    (
        spec,
        truth(
            "wheel_continuous",
            1.0,
            v(0.6, 0.5, 0.35).length(),
            joints,
            &[],
            &["C001", "C002", "C005"],
        ),
    )
}

/// The drawer also left inside the static body (a segmentation leftover).
pub fn ghost_drawer() -> (AssetSpec, Value) {
    let (mut spec, mut t) = super::cabinet::drawer(1.0, 0, "ghost_drawer");
    let copy = spec.links[1].boxes.clone();
    spec.links[0].boxes.extend(copy);
    spec.joints[0].limits = Some((-0.01, 0.3));
    t["kind"] = json!("ghost_drawer");
    t["expect_codes"] = json!(["C003"]);
    t["forbid_codes"] = json!([]);
    t["joints"] = json!({"drawer_slide": contact(json!("tolerance"), json!("tolerance"), json!("blocked-at-reference"), json!("blocked-at-reference"), ["drawer", "base"])});
    (spec, t)
}

/// A door whose mesh also carries the whole carcass (the parts were never split).
pub fn fused_door() -> (AssetSpec, Value) {
    let (mut spec, dims, _) = Door::new(1.0).build("fused_door");
    let carcass = spec.links[0].boxes.clone();
    spec.links[1].boxes.extend(carcass);
    let joints = json!({"door_hinge": {"status": {"upper": ["blocked-at-reference", "limit-past-contact"], "lower": ["ok", "blocked-at-reference"]}}});
    (
        spec,
        truth("fused_door", 1.0, dims.diagonal(), joints, &["C004"], &[]),
    )
}

/// A small closed box wholly inside a closed crate: contained at rest, it slides
/// until its faces reach the crate's walls from inside.
pub fn contained_box() -> (AssetSpec, Value) {
    let (l, x0, x1) = (1.0, 0.3, 0.5);
    let mut spec = AssetSpec {
        name: "contained_box".into(),
        ..Default::default()
    };
    spec.link("crate", vec![Cuboid::new(v(0.0, 0.0, 0.0), v(l, 0.6, 0.6))])
        .link("block", vec![Cuboid::new(v(x0, 0.2, 0.2), v(x1, 0.4, 0.4))])
        .joint(
            JointSpec::new("slide", "prismatic", "crate", "block")
                .axis(DVec3::X)
                .limits(-1.0, 1.0),
        );
    let joints = json!({"slide": contact(json!(l - x1), json!(-x0), json!("limit-past-contact"), json!("limit-past-contact"), ["block", "crate"])});
    (
        spec,
        truth(
            "contained_box",
            1.0,
            v(l, 0.6, 0.6).length(),
            joints,
            &["C001", "C005"],
            &[],
        ),
    )
}

/// A door carrying a lever handle on its own joint; the lever turns down onto a stop on the door.
pub fn handle_chain() -> (AssetSpec, Value) {
    let mut d = Door::new(1.0);
    d.wall = None;
    d.limits = (0.0, 1.0);
    let (mut spec, dims, _) = d.build("handle_chain");
    let t = d.thickness;
    let (px, pz, e, len, b) = (dims.w - 0.1, dims.h * 0.5, 0.03, 0.12, 0.02);
    // The lever lies along −x from its pivot, in front of the door; the stop sits below it.
    let lever = Cuboid::new(v(-len, -b, -b / 2.0), v(0.0, 0.0, b / 2.0));
    let stop_x = (-0.09, -0.07);
    let stop_z = (-0.06, -0.04);
    spec.links[1].boxes.push(Cuboid::new(
        v(px + stop_x.0, -t - e - b, pz + stop_z.0),
        v(px + stop_x.1, -t, pz + stop_z.1),
    ));
    spec.link("lever", vec![lever]);
    spec.joint(
        JointSpec::new("lever_pivot", "revolute", "door", "lever")
            .at(v(px, -t - e, pz))
            .axis(DVec3::NEG_Y)
            .limits(0.0, 1.2),
    );
    // About −y the lever (pointing to −x) tips down. In the plane (x', y') = (−x, z)
    // that is the solver's clockwise face rotation, with the lower face at y' = −b/2.
    let corners: Vec<DVec2> = [stop_x.0, stop_x.1]
        .iter()
        .flat_map(|&x| [stop_z.0, stop_z.1].map(|z| DVec2::new(-x, z)))
        .collect();
    let q = rotating_face_hits_corner(-b / 2.0, len, &corners);
    let joints = json!({
        "lever_pivot": contact(json!(q), Value::Null, json!("limit-past-contact"), json!("free-past-limit"), ["lever", "door"]),
        "door_hinge": {"status": {"upper": ["ok", "free-past-limit"], "lower": ["ok"]}},
    });
    (
        spec,
        truth("handle_chain", 1.0, dims.diagonal(), joints, &["C001"], &[]),
    )
}

/// Two gripper fingers, the second mimicking the first, closing on each other.
pub fn mimic_gripper() -> (AssetSpec, Value) {
    let (gap, fw) = (0.04, 0.01);
    let mut spec = AssetSpec {
        name: "mimic_gripper".into(),
        ..Default::default()
    };
    spec.link(
        "palm",
        vec![Cuboid::new(v(-0.05, -0.05, -0.02), v(0.05, 0.05, 0.0))],
    )
    .link(
        "finger_l",
        vec![Cuboid::new(
            v(-0.01, gap / 2.0, 0.001),
            v(0.01, gap / 2.0 + fw, 0.06),
        )],
    )
    .link(
        "finger_r",
        vec![Cuboid::new(
            v(-0.01, -gap / 2.0 - fw, 0.001),
            v(0.01, -gap / 2.0, 0.06),
        )],
    )
    .joint(
        JointSpec::new("finger_l_joint", "prismatic", "palm", "finger_l")
            .axis(DVec3::NEG_Y)
            .limits(0.0, 0.8 * gap),
    )
    .joint(
        JointSpec::new("finger_r_joint", "prismatic", "palm", "finger_r")
            .axis(DVec3::Y)
            .limits(0.0, 0.8 * gap)
            .mimic("finger_l_joint", 1.0, 0.0),
    );
    let joints = json!({"finger_l_joint": contact(json!(gap / 2.0), Value::Null, json!("limit-past-contact"), json!("free-past-limit"), ["finger_l", "finger_r"])});
    (
        spec,
        truth(
            "mimic_gripper",
            1.0,
            v(0.1, 0.1, 0.08).length(),
            joints,
            &["C001"],
            &[],
        ),
    )
}

/// A single-sided quad (two triangles) with corners `c` in order.
fn sheet(c: [DVec3; 4]) -> crate::mesh::TriMesh {
    crate::mesh::TriMesh {
        vertices: c.iter().map(|p| p.as_vec3()).collect(),
        triangles: vec![[0, 1, 2], [0, 2, 3]],
    }
}

/// The refrigerator case: the cabinet door resting at exactly distance 0 on a
/// carcass made of open single sheets (left, right, top, bottom, back; no
/// thickness, no inside), whose front edges lie in the door's back face. The
/// pair is a rest pair (distance 0 ≤ tolerance), so opening is free until the
/// door meets the wall beside the cabinet, at the same angle as the boxed door.
pub fn door_on_sheet_frame() -> (AssetSpec, Value) {
    let door = Door::new(1.0);
    let (mut spec, dims, _) = door.build("door_on_sheet_frame");
    let Dims { w, d, h, .. } = dims;
    // Keep only the wall (the last box) and replace the carcass by sheets.
    let wall = *spec.links[0].boxes.last().expect("the door has a wall");
    spec.links[0].boxes = vec![wall];
    // The door stops 2 mm short of the right sheet: closing inward, a full-width
    // door's outer corner would dip t²/2W (0.33 mm) past it, a contact at some
    // tolerances and not others. Its far outer corner meets the wall at x = −c.
    let (t, c, dw) = (door.thickness, door.wall.expect("a wall"), w - 0.002);
    spec.links[1].boxes = vec![Cuboid::new(v(0.0, -t, 0.0), v(dw, 0.0, h))];
    let q = (-c / (dw * dw + t * t).sqrt()).acos() - t.atan2(dw);
    for quad in [
        [
            v(0.0, 0.0, 0.0),
            v(0.0, d, 0.0),
            v(0.0, d, h),
            v(0.0, 0.0, h),
        ],
        [v(w, 0.0, 0.0), v(w, 0.0, h), v(w, d, h), v(w, d, 0.0)],
        [
            v(0.0, 0.0, 0.0),
            v(w, 0.0, 0.0),
            v(w, d, 0.0),
            v(0.0, d, 0.0),
        ],
        [v(0.0, 0.0, h), v(0.0, d, h), v(w, d, h), v(w, 0.0, h)],
        [v(0.0, d, 0.0), v(w, d, 0.0), v(w, d, h), v(0.0, d, h)],
    ] {
        spec.with_mesh("base", sheet(quad));
    }
    // Closing inward, the door swings into the open carcass without meeting
    // anything within the searched quarter range (it reaches the back sheet at
    // asin(D/W'), 0.99 rad).
    let joints = json!({"door_hinge": contact(json!(q), Value::Null, json!("limit-past-contact"), json!("free-past-limit"), ["door", "base"])});
    (
        spec,
        truth(
            "door_on_sheet_frame",
            1.0,
            dims.diagonal(),
            joints,
            &["C001", "C006"],
            &["C002", "C003", "C004", "C008"],
        ),
    )
}

/// Every sweep scenario with its directory name.
pub fn all() -> Vec<(&'static str, (AssetSpec, Value))> {
    vec![
        ("door_small", door_at_scale(0.08, "door_small")),
        ("wardrobe_door", door_at_scale(6.0, "wardrobe_door")),
        ("door_wrong_sign", door_wrong_sign()),
        ("thin_panels", thin_panels()),
        ("hinge_pin", hinge_pin()),
        ("lid_past_contact", lid_past_contact()),
        ("drawer_on_rails", drawer_on_rails()),
        ("wheel_continuous", wheel()),
        ("ghost_drawer", ghost_drawer()),
        ("fused_door", fused_door()),
        ("contained_box", contained_box()),
        ("handle_chain", handle_chain()),
        ("mimic_gripper", mimic_gripper()),
        ("door_on_sheet_frame", door_on_sheet_frame()),
    ]
}
