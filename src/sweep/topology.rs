//! Mesh preparation for collision: clean triangles, closedness, erosion.

use glam::Vec3;
use std::collections::HashMap;

/// Drops triangles that collision code cannot use (out-of-range indices,
/// non-finite corners, repeated indices) and unused vertices.
pub fn clean(vertices: &[Vec3], triangles: &[[u32; 3]]) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut remap: HashMap<u32, u32> = HashMap::new();
    let mut out_v = Vec::new();
    let mut out_t = Vec::with_capacity(triangles.len());
    for t in triangles {
        let ok = t
            .iter()
            .all(|&i| vertices.get(i as usize).is_some_and(|v| v.is_finite()))
            && t[0] != t[1]
            && t[1] != t[2]
            && t[0] != t[2];
        if !ok {
            continue;
        }
        let mut nt = [0u32; 3];
        for (k, &i) in t.iter().enumerate() {
            nt[k] = *remap.entry(i).or_insert_with(|| {
                out_v.push(vertices[i as usize]);
                (out_v.len() - 1) as u32
            });
        }
        out_t.push(nt);
    }
    (out_v, out_t)
}

/// Closed and consistently oriented: every edge is used exactly twice, once in
/// each direction. Only such meshes have an inside, so only they are tested for
/// containment.
pub fn is_closed(triangles: &[[u32; 3]]) -> bool {
    if triangles.is_empty() {
        return false;
    }
    let mut edges: HashMap<(u32, u32), i32> = HashMap::with_capacity(triangles.len() * 3);
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let (key, sign) = if a < b { ((a, b), 1) } else { ((b, a), -1) };
            let e = edges.entry(key).or_insert(0);
            // Track count and direction balance in one integer: +1/-1 per use, and
            // 10 per use so a third use shows up.
            *e += 10 + sign;
        }
    }
    edges.values().all(|&v| v == 20)
}

/// Moves every vertex `depth` along its erosion direction (from [`erosion_directions`]):
/// inward, or outward for a negative depth.
pub fn erode_along(vertices: &[Vec3], directions: &[Vec3], depth: f32) -> Vec<Vec3> {
    vertices
        .iter()
        .zip(directions)
        .map(|(v, d)| *v - *d * depth)
        .collect()
}

/// Per vertex, the displacement per unit of erosion depth (inward for a positive
/// depth): the angle-weighted pseudo-normal (independent of how faces are split
/// into triangles), lengthened so every adjacent face plane moves by the full
/// depth (a box corner moves √3·depth along the diagonal), at most 3·depth. It
/// does not depend on the depth, so callers trying several depths compute it once.
pub fn erosion_directions(vertices: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
    let mut sum = vec![Vec3::ZERO; vertices.len()];
    let face_normals: Vec<Vec3> = triangles
        .iter()
        .map(|t| {
            let (a, b, c) = (
                vertices[t[0] as usize],
                vertices[t[1] as usize],
                vertices[t[2] as usize],
            );
            (b - a).cross(c - a)
        })
        .collect();
    for (t, n) in triangles.iter().zip(&face_normals) {
        let n = n.normalize_or_zero();
        for k in 0..3 {
            let (i, j, l) = (
                t[k] as usize,
                t[(k + 1) % 3] as usize,
                t[(k + 2) % 3] as usize,
            );
            let angle = (vertices[j] - vertices[i]).angle_between(vertices[l] - vertices[i]);
            if angle.is_finite() {
                sum[i] += n * angle;
            }
        }
    }
    let avg: Vec<Vec3> = sum.iter().map(|s| s.normalize_or_zero()).collect();
    let mut min_cos = vec![1.0f32; vertices.len()];
    for (t, n) in triangles.iter().zip(&face_normals) {
        let n = n.normalize_or_zero();
        for &i in t {
            let c = avg[i as usize].dot(n);
            min_cos[i as usize] = min_cos[i as usize].min(c);
        }
    }
    avg.iter()
        .zip(&min_cos)
        .map(|(a, c)| *a / c.max(1.0 / 3.0))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::TriMesh;

    fn unit_box() -> TriMesh {
        let obj = crate::scenario::builder::boxes_obj(&[crate::scenario::builder::Cuboid::new(
            glam::DVec3::ZERO,
            glam::DVec3::ONE,
        )]);
        let mut m = TriMesh::default();
        for line in obj.lines() {
            let p: Vec<&str> = line.split_whitespace().collect();
            match p.first() {
                Some(&"v") => m.vertices.push(Vec3::new(
                    p[1].parse().unwrap(),
                    p[2].parse().unwrap(),
                    p[3].parse().unwrap(),
                )),
                Some(&"f") => m.triangles.push([
                    p[1].parse::<u32>().unwrap() - 1,
                    p[2].parse::<u32>().unwrap() - 1,
                    p[3].parse::<u32>().unwrap() - 1,
                ]),
                _ => {}
            }
        }
        m
    }

    #[test]
    fn box_is_closed_and_erodes_every_face_by_the_depth() {
        let b = unit_box();
        assert!(is_closed(&b.triangles));
        assert!(!is_closed(&b.triangles[1..]));
        let e = erode_along(
            &b.vertices,
            &erosion_directions(&b.vertices, &b.triangles),
            0.1,
        );
        for v in e {
            for c in v.to_array() {
                assert!((c - 0.1).abs() < 1e-5 || (c - 0.9).abs() < 1e-5, "{v}");
            }
        }
    }
}
