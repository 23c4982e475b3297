//! Vertex welding: merging bit-identical positions into one shared vertex.
use super::TriMesh;
use crate::fxhash::FxHashMap;
use glam::Vec3;
use std::collections::HashMap;
use std::hash::{Hash, Hasher};

/// Merges bit-identical vertices (STL and some OBJ exporters repeat every corner),
/// so that edge-sharing can be read off the indices. `-0.0` and `0.0` are treated
/// as the same coordinate; NaN coordinates merge only with the identical NaN bits.
/// Triangle order and count are kept; vertices keep their first-seen order. Linear time.
pub fn weld_vertices(mesh: &TriMesh) -> TriMesh {
    let mut welder = Welder::with_capacity(mesh.vertices.len());
    let remap: Vec<u32> = mesh.vertices.iter().map(|&v| welder.insert(v)).collect();
    let triangles = mesh
        .triangles
        .iter()
        // Welding only shrinks the vertex list, so an index that was out of range stays so.
        .map(|t| t.map(|i| remap.get(i as usize).copied().unwrap_or(i)))
        .collect();
    TriMesh {
        vertices: welder.into_vertices(),
        triangles,
    }
}

/// Incremental welder, so loaders can weld while reading instead of building
/// an unwelded copy first.
pub(crate) struct Welder {
    index: FxHashMap<Key, u32>,
    vertices: Vec<Vec3>,
}

impl Welder {
    pub(crate) fn with_capacity(n: usize) -> Welder {
        Welder {
            index: HashMap::with_capacity_and_hasher(n, Default::default()),
            vertices: Vec::with_capacity(n),
        }
    }

    /// Returns the index of `v`, adding it if no bit-identical vertex exists yet.
    pub(crate) fn insert(&mut self, v: Vec3) -> u32 {
        let next = self.vertices.len() as u32;
        let id = *self.index.entry(key(v)).or_insert(next);
        if id == next {
            self.vertices.push(v);
        }
        id
    }

    pub(crate) fn into_vertices(self) -> Vec<Vec3> {
        self.vertices
    }
}

/// Bit pattern of a position, hashed as one mixed word instead of through the
/// generic slice path (length prefix plus a byte loop).
#[derive(PartialEq, Eq)]
struct Key([u32; 3]);

impl Hash for Key {
    fn hash<H: Hasher>(&self, state: &mut H) {
        // Mixed before the Fx hasher sees it: Fx's low bits (the table's bucket) depend
        // only on its input's low bits, so the corners of a regular grid shared a few
        // thousand buckets and a 10M-triangle STL took 150 s to weld.
        let [x, y, z] = self.0;
        let word = mix(x as u64 | (y as u64) << 32) ^ z as u64;
        state.write_u64(mix(word));
    }
}

/// splitmix64's finaliser: every output bit depends on every input bit.
fn mix(mut v: u64) -> u64 {
    v = (v ^ (v >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    v = (v ^ (v >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    v ^ (v >> 31)
}

/// Bit pattern of `v` with `-0.0` folded onto `0.0` (adding 0.0 does exactly that
/// and leaves every other value, NaN payloads included, unchanged).
fn key(v: Vec3) -> Key {
    Key([
        (v.x + 0.0).to_bits(),
        (v.y + 0.0).to_bits(),
        (v.z + 0.0).to_bits(),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merges_identical_and_signed_zero() {
        let mesh = TriMesh {
            vertices: vec![
                Vec3::ZERO,
                Vec3::X,
                Vec3::Y,
                Vec3::new(-0.0, 0.0, -0.0),
                Vec3::Y,
                Vec3::Z,
            ],
            triangles: vec![[0, 1, 2], [3, 4, 5]],
        };
        let w = weld_vertices(&mesh);
        assert_eq!(w.vertices, vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z]);
        assert_eq!(w.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    }

    #[test]
    fn keeps_nearly_equal_apart() {
        let a = Vec3::new(1.0, 0.0, 0.0);
        let b = Vec3::new(f32::from_bits(1.0f32.to_bits() + 1), 0.0, 0.0);
        let mesh = TriMesh {
            vertices: vec![a, b, Vec3::Y],
            triangles: vec![[0, 1, 2]],
        };
        assert_eq!(weld_vertices(&mesh).vertices.len(), 3);
    }

    #[test]
    fn out_of_range_indices_survive_unchanged() {
        let mesh = TriMesh {
            vertices: vec![Vec3::ZERO],
            triangles: vec![[0, 7, 0]],
        };
        assert_eq!(weld_vertices(&mesh).triangles, vec![[0, 7, 0]]);
    }
}
