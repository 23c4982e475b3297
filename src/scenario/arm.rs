//! A folded seven-link arm of finely tessellated capsules in COLLADA: the stand-in
//! for robot descriptions whose meshes are large (15,552 triangles a link,
//! 108,864 in all) and whose links overlap around every joint at rest.
//!
//! Each link is a capsule of radius `R` along its own x axis, its cap centres at
//! x = 0 and x = `L`, and a pin of radius R/2 along its joint's axis (z) from its
//! own first cap centre down to its parent's far cap centre. Joint k (continuous,
//! about z) sits at its parent's far cap centre raised by `LAYER`, and turns its
//! child by ±160° at the reference, so the arm folds back and forth in layers.
//! Truth, in closed form:
//! - each pin reaches into its parent (its end cap and cylinder): six rest pairs,
//!   each a cylinder turning about its own axis, so its overlap stays what it was
//!   (up to the faceting, R/2 (1 − cos(π/96)) ≈ 1e-5 m): no contact;
//! - the capsules of consecutive links are `LAYER` − 2R = R/5 apart in z, and of
//!   links further apart more, whatever the joints do: no contact either.
//!
//! Every direction is free; what the scenario measures is the cost.

use std::fmt::Write;
use std::path::{Path, PathBuf};

const R: f64 = 0.04;
/// Height of a joint above its parent's far cap centre.
const LAYER: f64 = 2.2 * R;
const L: f64 = 0.3;

/// An arm of `links` links, each capsule `segments` facets round (half as many
/// along its cylinder, a sixth per quarter circle of a cap).
#[derive(Clone, Copy, Debug)]
pub struct Arm {
    pub links: usize,
    pub segments: usize,
}

impl Arm {
    /// The large-mesh stand-in: 7 links of 15,552 triangles.
    pub const STAND_IN: Arm = Arm {
        links: 7,
        segments: 96,
    };

    /// One link, wound outwards: `(vertices, triangles)`, the capsule then the pin.
    pub fn capsule(&self) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let (segments, along, latitudes) = (self.segments, self.segments / 2, self.segments / 6);
        use std::f64::consts::FRAC_PI_2;
        // Rings from the pole at x = −R to the pole at x = L + R: (x, ring radius).
        let mut rings = Vec::new();
        for k in 1..=latitudes {
            let theta = -FRAC_PI_2 + FRAC_PI_2 * k as f64 / latitudes as f64;
            rings.push((R * theta.sin(), R * theta.cos()));
        }
        for m in 1..along {
            rings.push((L * m as f64 / along as f64, R));
        }
        for k in 0..latitudes {
            let theta = FRAC_PI_2 * k as f64 / latitudes as f64;
            rings.push((L + R * theta.sin(), R * theta.cos()));
        }
        let mut vertices = vec![[-R, 0.0, 0.0]];
        for &(x, radius) in &rings {
            for j in 0..segments {
                let phi = std::f64::consts::TAU * j as f64 / segments as f64;
                vertices.push([x, radius * phi.cos(), radius * phi.sin()]);
            }
        }
        vertices.push([L + R, 0.0, 0.0]);
        let last = vertices.len() as u32 - 1;
        let at = |ring: usize, j: usize| (1 + ring * segments + j % segments) as u32;
        let mut triangles = Vec::new();
        for j in 0..segments {
            triangles.push([0, at(0, j + 1), at(0, j)]);
            for ring in 0..rings.len() - 1 {
                let (a, b) = (at(ring, j), at(ring, j + 1));
                let (c, d) = (at(ring + 1, j), at(ring + 1, j + 1));
                triangles.push([a, b, d]);
                triangles.push([a, d, c]);
            }
            let top = rings.len() - 1;
            triangles.push([at(top, j), at(top, j + 1), last]);
        }
        // The pin: two rings about z, from the parent's cap centre up to this link's own.
        let base = vertices.len() as u32;
        for z in [-LAYER, 0.0] {
            vertices.push([0.0, 0.0, z]);
            for j in 0..segments {
                let phi = std::f64::consts::TAU * j as f64 / segments as f64;
                vertices.push([0.5 * R * phi.cos(), 0.5 * R * phi.sin(), z]);
            }
        }
        let ring =
            |end: u32, j: usize| base + end * (segments as u32 + 1) + 1 + (j % segments) as u32;
        let (bottom, top) = (base, base + segments as u32 + 1);
        for j in 0..segments {
            let (a, b) = (ring(0, j), ring(0, j + 1));
            let (c, d) = (ring(1, j), ring(1, j + 1));
            triangles.push([bottom, b, a]);
            triangles.push([a, b, d]);
            triangles.push([a, d, c]);
            triangles.push([top, c, d]);
        }
        (vertices, triangles)
    }

    /// The capsule as a COLLADA document (metres, Z up).
    pub fn capsule_dae(&self) -> String {
        let (vertices, triangles) = self.capsule();
        let mut s = String::with_capacity(vertices.len() * 40 + triangles.len() * 24);
        s.push_str(
            "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n\
         <COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n\
         <asset><unit name=\"meter\" meter=\"1\"/><up_axis>Z_UP</up_axis></asset>\n\
         <library_geometries><geometry id=\"capsule\"><mesh>\n",
        );
        let _ = write!(
            s,
            "<source id=\"p\"><float_array id=\"pa\" count=\"{}\">",
            vertices.len() * 3
        );
        for v in &vertices {
            let _ = write!(s, "{} {} {} ", v[0], v[1], v[2]);
        }
        let _ = write!(
            s,
            "</float_array><technique_common><accessor source=\"#pa\" count=\"{}\" stride=\"3\">\
         <param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/>\
         </accessor></technique_common></source>\n\
         <vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\n\
         <triangles count=\"{}\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>",
            vertices.len(),
            triangles.len()
        );
        for t in &triangles {
            let _ = write!(s, "{} {} {} ", t[0], t[1], t[2]);
        }
        s.push_str(
            "</p></triangles>\n</mesh></geometry></library_geometries>\n\
         <library_visual_scenes><visual_scene id=\"scene\"><node id=\"capsule-node\">\
         <instance_geometry url=\"#capsule\"/></node></visual_scene></library_visual_scenes>\n\
         <scene><instance_visual_scene url=\"#scene\"/></scene>\n</COLLADA>\n",
        );
        s
    }

    /// The arm's URDF, every link's geometry `meshes/capsule.dae`.
    pub fn urdf(&self) -> String {
        // A solid capsule of density 1000: the cylinder and the two caps (one sphere).
        let (cylinder, sphere) = (
            1000.0 * std::f64::consts::PI * R * R * L,
            1000.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3),
        );
        let mass = cylinder + sphere;
        let ixx = cylinder * R * R / 2.0 + sphere * 2.0 * R * R / 5.0;
        // About the centre: the cylinder's, and each half sphere's centroid 3R/8 past the
        // cylinder's end (parallel axes, its own moment about its centroid 83/320 m R²).
        let half = sphere / 2.0;
        let cap_arm = L / 2.0 + 3.0 * R / 8.0;
        let iyy = cylinder * (3.0 * R * R + L * L) / 12.0
            + 2.0 * (half * 83.0 / 320.0 * R * R + half * cap_arm * cap_arm);
        let mut s = String::from(
            "<?xml version=\"1.0\"?>\n<!-- generated by `articheck gen arm` -->\n<robot name=\"arm\">\n",
        );
        for i in 0..self.links {
            let geometry = "<geometry><mesh filename=\"meshes/capsule.dae\"/></geometry>";
            let _ = writeln!(
                s,
                "  <link name=\"link_{i}\">\n    <inertial><origin xyz=\"{} 0 0\"/><mass value=\"{mass}\"/>\
             <inertia ixx=\"{ixx}\" ixy=\"0\" ixz=\"0\" iyy=\"{iyy}\" iyz=\"0\" izz=\"{iyy}\"/></inertial>\n    \
             <visual>{geometry}</visual>\n    <collision>{geometry}</collision>\n  </link>",
                L / 2.0
            );
            if i > 0 {
                let yaw = if i % 2 == 1 { 160.0_f64 } else { -160.0 }.to_radians();
                let _ = writeln!(
                    s,
                    "  <joint name=\"joint_{i}\" type=\"continuous\">\n    <parent link=\"link_{}\"/><child link=\"link_{i}\"/>\n    \
                 <origin xyz=\"{L} 0 {}\" rpy=\"0 0 {yaw}\"/><axis xyz=\"0 0 1\"/>\n    \
                 <limit effort=\"10\" velocity=\"1\"/>\n  </joint>",
                    i - 1,
                    LAYER
                );
            }
        }
        s.push_str("</robot>\n");
        s
    }

    /// Writes `out/arm/arm.urdf` and `out/arm/meshes/capsule.dae`.
    pub fn write(&self, out: &Path) -> std::io::Result<PathBuf> {
        let dir = out.join("arm");
        std::fs::create_dir_all(dir.join("meshes"))?;
        std::fs::write(dir.join("meshes/capsule.dae"), self.capsule_dae())?;
        let path = dir.join("arm.urdf");
        std::fs::write(&path, self.urdf())?;
        Ok(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_link_is_closed_outward_and_fifteen_thousand_triangles() {
        let (v, t) = Arm::STAND_IN.capsule();
        assert_eq!(t.len(), 15_552);
        // Closed: every directed edge once, and its reverse once.
        let mut edges = std::collections::HashSet::new();
        for tri in &t {
            for k in 0..3 {
                assert!(edges.insert((tri[k], tri[(k + 1) % 3])));
            }
        }
        assert!(edges.iter().all(|&(a, b)| edges.contains(&(b, a))));
        // Outward: the signed volume is the solid capsule's, less the faceting.
        let volume: f64 = t
            .iter()
            .map(|tri| {
                let [a, b, c] = tri.map(|i| glam::DVec3::from_array(v[i as usize]));
                a.dot(b.cross(c)) / 6.0
            })
            .sum();
        let exact = std::f64::consts::PI * R * R * (L + 4.0 / 3.0 * R + LAYER / 4.0);
        assert!(
            volume > 0.99 * exact && volume < exact,
            "{volume} vs {exact}"
        );
    }
}
