//! Scenarios for the dynamics stage (`articheck gen dynamics`), each with its answer
//! in closed form in `truth.json`: a compound pendulum, a slider on an incline, a
//! two-link arm's holding torques, mass properties of a box, a cylinder and an
//! L-shaped prism, an open shell, and a pair interpenetrating at rest (and separated).

use super::builder::Cuboid;
use super::builder::boxes_obj;
use crate::sim::hold::GRAVITY;
use glam::{DMat3, DQuat, DVec3};
use serde_json::{Value, json};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

pub const DENSITY: f64 = crate::sim::inertial::DEFAULT_DENSITY;

/// Writes every dynamics scenario under `out/dynamics/`.
pub fn write_all(out: &Path) -> std::io::Result<Vec<PathBuf>> {
    let dir = out.join("dynamics");
    let mut written = Vec::new();
    for (name, urdf, meshes, truth) in all() {
        let d = dir.join(name);
        std::fs::create_dir_all(d.join("meshes"))?;
        for (file, text) in &meshes {
            std::fs::write(d.join("meshes").join(file), text)?;
        }
        let path = d.join(format!("{name}.urdf"));
        std::fs::write(&path, urdf)?;
        std::fs::write(
            d.join("truth.json"),
            serde_json::to_string_pretty(&truth)? + "\n",
        )?;
        written.push(path);
    }
    Ok(written)
}

type Scenario = (&'static str, String, Vec<(String, String)>, Value);

pub fn all() -> Vec<Scenario> {
    vec![
        pendulum(),
        incline(),
        two_link_arm(),
        mass_box(),
        mass_cylinder(),
        mass_l_prism(),
        open_shell(),
        pair(true),
        pair(false),
    ]
}

fn inertial(mass: f64, xyz: DVec3, rpy: DVec3, diag: DVec3) -> String {
    format!(
        "<inertial><origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/><mass value=\"{mass}\"/>\
         <inertia ixx=\"{}\" ixy=\"0\" ixz=\"0\" iyy=\"{}\" iyz=\"0\" izz=\"{}\"/></inertial>",
        xyz.x, xyz.y, xyz.z, rpy.x, rpy.y, rpy.z, diag.x, diag.y, diag.z
    )
}

fn rotation(rpy: DVec3) -> DMat3 {
    DMat3::from_quat(
        DQuat::from_rotation_z(rpy.z)
            * DQuat::from_rotation_y(rpy.y)
            * DQuat::from_rotation_x(rpy.x),
    )
}

/// Complete elliptic integral of the first kind K(k), by the arithmetic–geometric mean.
pub fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, (1.0 - k * k).sqrt());
    for _ in 0..40 {
        let (an, bn) = ((a + b) / 2.0, (a * b).sqrt());
        a = an;
        b = bn;
    }
    std::f64::consts::PI / (2.0 * a)
}

/// A bob on a hinge about y, centre of mass off the axis at angle `alpha` from
/// straight down, inertia given in a rotated frame.
fn pendulum() -> Scenario {
    let (m, d, alpha): (f64, f64, f64) = (2.0, 0.3, 0.5);
    let com = DVec3::new(d * alpha.sin(), 0.04, -d * alpha.cos());
    let rpy = DVec3::new(0.4, -0.3, 0.7);
    let diag = DVec3::new(0.03, 0.05, 0.07);
    let i_com = rotation(rpy) * DMat3::from_diagonal(diag) * rotation(rpy).transpose();
    let i_o = i_com.y_axis.y + m * (com.x * com.x + com.z * com.z);
    let w2 = m * GRAVITY * d / i_o;
    let small = std::f64::consts::TAU / w2.sqrt();
    let amplitude = std::f64::consts::FRAC_PI_2;
    let large = 4.0 / w2.sqrt() * elliptic_k((amplitude / 2.0).sin());
    let urdf = format!(
        r#"<?xml version="1.0"?>
<robot name="pendulum">
  <link name="frame"/>
  <link name="bob">
    {}
    <visual><origin xyz="{} 0 {}"/><geometry><sphere radius="0.05"/></geometry></visual>
  </link>
  <joint name="hinge" type="continuous">
    <parent link="frame"/><child link="bob"/><axis xyz="0 1 0"/>
  </joint>
</robot>
"#,
        inertial(m, com, rpy, diag),
        com.x,
        com.z
    );
    let truth = json!({
        "kind": "pendulum",
        "joint": "hinge",
        "mass": m, "com_distance": d, "inertia_about_axis": i_o,
        "equilibrium": alpha,
        "period_small_angle": small,
        "release_amplitude": amplitude,
        "period_at_amplitude": large,
        "formula": "T0 = 2π√(I_O/(m g d)); T(θ0) = 4√(I_O/(m g d))·K(sin(θ0/2))",
    });
    ("pendulum", urdf, vec![], truth)
}

fn incline() -> Scenario {
    let slope = 30f64.to_radians();
    let urdf = format!(
        r#"<?xml version="1.0"?>
<robot name="incline">
  <link name="ramp"/>
  <link name="slider">
    {}
    <collision><geometry><box size="0.1 0.1 0.05"/></geometry></collision>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="ramp"/><child link="slider"/>
    <origin rpy="0 {slope} 0"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="10" effort="100" velocity="100"/>
  </joint>
</robot>
"#,
        inertial(1.5, DVec3::ZERO, DVec3::ZERO, DVec3::splat(0.002))
    );
    let truth = json!({
        "kind": "incline", "joint": "slide", "slope": slope,
        "acceleration": GRAVITY * slope.sin(),
        "formula": "a = g sin 30°, along +q (down the slope)",
    });
    ("incline", urdf, vec![], truth)
}

/// Shoulder and elbow about −y, lifting for positive angles; see `sim::hold` tests.
fn two_link_arm() -> Scenario {
    let (l1, r1, m1, r2, m2) = (0.7, 0.3, 2.5, 0.25, 1.2);
    let poses = [(0.0, 0.0), (0.6, -1.1), (-2.2, 0.4)];
    let torques: Vec<Value> = poses
        .iter()
        .map(|&(q1, q2): &(f64, f64)| {
            let t2 = m2 * GRAVITY * r2 * (q1 + q2).cos();
            let t1 = m1 * GRAVITY * r1 * q1.cos()
                + m2 * GRAVITY * (l1 * q1.cos() + r2 * (q1 + q2).cos());
            json!({"pose": {"shoulder": q1, "elbow": q2}, "shoulder": t1, "elbow": t2})
        })
        .collect();
    let urdf = format!(
        r#"<?xml version="1.0"?>
<robot name="two_link_arm">
  <link name="base"/>
  <link name="upper">{}</link>
  <link name="fore">{}</link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 -1 0"/>
    <limit lower="-3.1" upper="3.1" effort="40" velocity="2"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/><origin xyz="{l1} 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2" velocity="2"/>
  </joint>
</robot>
"#,
        inertial(
            m1,
            DVec3::new(r1, 0.0, 0.0),
            DVec3::ZERO,
            DVec3::splat(0.01)
        ),
        inertial(
            m2,
            DVec3::new(r2, 0.0, 0.0),
            DVec3::ZERO,
            DVec3::splat(0.01)
        ),
    );
    let truth = json!({
        "kind": "hold",
        "formula": "τ2 = m2 g r2 cos(q1+q2); τ1 = m1 g r1 cos q1 + m2 g (L1 cos q1 + r2 cos(q1+q2))",
        "torques": torques,
        "elbow_effort": 2.0,
    });
    ("two_link_arm", urdf, vec![], truth)
}

fn mass_truth(kind: &str, mass: f64, com: DVec3, inertia: DMat3, approximate: bool) -> Value {
    let t = inertia.transpose();
    json!({
        "kind": kind, "density": DENSITY, "link": "part",
        "mass": mass, "com": com.to_array(),
        "inertia": [t.x_axis.to_array(), t.y_axis.to_array(), t.z_axis.to_array()],
        "approximate": approximate,
    })
}

/// One link `part` without `<inertial>` whose collision is `geometry`.
fn part_urdf(name: &str, geometry: &str, origin: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="{name}">
  <link name="part">
    <collision>{origin}<geometry>{geometry}</geometry></collision>
  </link>
</robot>
"#
    )
}

// Dyadic sizes and offsets, so the f32 mesh holds them exactly.
fn mass_box() -> Scenario {
    let (lo, hi) = (DVec3::new(0.25, -0.125, 0.5), DVec3::new(0.75, 0.125, 1.25));
    let s = hi - lo;
    let p = crate::sim::mass::MassProperties::solid_box(s, DENSITY);
    let truth = mass_truth("mass", p.mass, (lo + hi) / 2.0, p.inertia, false);
    let obj = boxes_obj(&[Cuboid::new(lo, hi)]);
    let urdf = part_urdf("mass_box", r#"<mesh filename="meshes/part.obj"/>"#, "");
    ("mass_box", urdf, vec![("part.obj".into(), obj)], truth)
}

fn mass_cylinder() -> Scenario {
    let (r, h) = (0.15, 0.6);
    let m = DENSITY * std::f64::consts::PI * r * r * h;
    let side = m * (3.0 * r * r + h * h) / 12.0;
    // Lying along x: the URDF cylinder's z axis turned by 90° about y.
    let inertia = DMat3::from_diagonal(DVec3::new(m * r * r / 2.0, side, side));
    let truth = mass_truth("mass", m, DVec3::new(0.1, 0.2, 0.3), inertia, false);
    let urdf = part_urdf(
        "mass_cylinder",
        &format!(r#"<cylinder radius="{r}" length="{h}"/>"#),
        r#"<origin xyz="0.1 0.2 0.3" rpy="0 1.5707963267948966 0"/>"#,
    );
    ("mass_cylinder", urdf, vec![], truth)
}

/// An L-shaped prism (a 0.5 × 0.25 foot with a 0.25 × 0.5 upright, 0.25 deep) as
/// one closed OBJ surface. Closed form: the sum of its two boxes.
fn mass_l_prism() -> Scenario {
    let foot = Cuboid::new(DVec3::ZERO, DVec3::new(0.5, 0.25, 0.25));
    let upright = Cuboid::new(DVec3::new(0.0, 0.25, 0.0), DVec3::new(0.25, 0.75, 0.25));
    let parts: Vec<_> = [foot, upright]
        .iter()
        .map(|c| {
            crate::sim::mass::MassProperties::solid_box(c.max - c.min, DENSITY)
                .transformed(&glam::DAffine3::from_translation((c.min + c.max) / 2.0))
        })
        .collect();
    let p = crate::sim::mass::MassProperties::combine(&parts);
    let truth = mass_truth("mass", p.mass, p.com, p.inertia, false);
    // The L's outline, counter-clockwise, extruded along z.
    let outline = [
        (0.0, 0.0),
        (0.5, 0.0),
        (0.5, 0.25),
        (0.25, 0.25),
        (0.25, 0.75),
        (0.0, 0.75),
    ];
    let mut obj = String::new();
    for z in [0.0, 0.25] {
        for (x, y) in outline {
            let _ = writeln!(obj, "v {x} {y} {z}");
        }
    }
    let n = outline.len();
    // Caps fanned from the inner corner (index 3), which sees every edge.
    for i in 0..n {
        let j = (i + 1) % n;
        if i != 3 && j != 3 {
            let _ = writeln!(obj, "f {} {} {}", 4, j + 1, i + 1);
            let _ = writeln!(obj, "f {} {} {}", n + 4, n + i + 1, n + j + 1);
        }
    }
    for i in 0..n {
        let j = (i + 1) % n;
        let _ = writeln!(obj, "f {} {} {}", i + 1, j + 1, n + j + 1);
        let _ = writeln!(obj, "f {} {} {}", i + 1, n + j + 1, n + i + 1);
    }
    let urdf = part_urdf("mass_l_prism", r#"<mesh filename="meshes/part.obj"/>"#, "");
    ("mass_l_prism", urdf, vec![("part.obj".into(), obj)], truth)
}

/// A box with no lid: an open shell, whose mass properties can only be approximated
/// (articheck uses its convex hull, the closed box).
fn open_shell() -> Scenario {
    let obj = boxes_obj(&[Cuboid::new(DVec3::ZERO, DVec3::splat(0.5))]);
    // Drop the two triangles of the top face (z = 0.5, all four corners up).
    let verts: Vec<&str> = obj.lines().filter(|l| l.starts_with("v ")).collect();
    let top = |i: usize| verts[i - 1].split_whitespace().nth(3) == Some("0.5");
    let kept: String = obj
        .lines()
        .filter(|l| {
            !l.starts_with("f ")
                || !l
                    .split_whitespace()
                    .skip(1)
                    .all(|t| top(t.split('/').next().unwrap().parse().unwrap()))
        })
        .map(|l| format!("{l}\n"))
        .collect();
    let p = crate::sim::mass::MassProperties::solid_box(DVec3::splat(0.5), DENSITY);
    let truth = mass_truth("mass", p.mass, DVec3::splat(0.25), p.inertia, true);
    let urdf = part_urdf("open_shell", r#"<mesh filename="meshes/part.obj"/>"#, "");
    ("open_shell", urdf, vec![("part.obj".into(), kept)], truth)
}

/// Two blocks on their own joints from a common base; `overlap`: they interpenetrate
/// by 4 cm at rest, otherwise 2 cm apart.
fn pair(overlap: bool) -> Scenario {
    let name = if overlap {
        "overlap_pair"
    } else {
        "separated_pair"
    };
    let gap = if overlap { -0.04 } else { 0.02 };
    let right_x = 0.2 + gap;
    let urdf = format!(
        r#"<?xml version="1.0"?>
<robot name="{name}">
  <link name="base"/>
  <link name="left">{}
    <collision><origin xyz="0.1 0 0"/><geometry><box size="0.2 0.2 0.2"/></geometry></collision>
  </link>
  <link name="right">{}
    <collision><origin xyz="0.1 0 0"/><geometry><box size="0.2 0.2 0.2"/></geometry></collision>
  </link>
  <joint name="left_hinge" type="revolute">
    <parent link="base"/><child link="left"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="50" velocity="2"/>
  </joint>
  <joint name="right_slide" type="prismatic">
    <parent link="base"/><child link="right"/><origin xyz="{right_x} 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="50" velocity="1"/>
  </joint>
</robot>
"#,
        inertial(
            8.0,
            DVec3::new(0.1, 0.0, 0.0),
            DVec3::ZERO,
            DVec3::splat(0.0533)
        ),
        inertial(
            8.0,
            DVec3::new(0.1, 0.0, 0.0),
            DVec3::ZERO,
            DVec3::splat(0.0533)
        ),
    );
    let truth = json!({
        "kind": "settle", "exploded": overlap,
        "pair": ["left", "right"], "overlap": -gap,
    });
    (name, urdf, vec![], truth)
}
