//! The two bodies a joint's snap looks at, posed at the reference: the moving part
//! (the child's subtree) and the structure it is attached to (the parent link and
//! every link welded to it by fixed joints).

use crate::mesh::TriMesh;
use crate::model::urdf::JointType;
use crate::model::{Asset, Kinematics};
use glam::{DAffine3, DVec3};
use rapier3d::parry::query::PointQuery;

pub struct Part {
    /// The moving part's collision geometry (visual where it has none), asset frame.
    pub moving: TriMesh,
    /// The parent's rigid body, asset frame.
    pub parent: TriMesh,
    /// Diagonal of the moving part's bounding box: the scale of every threshold.
    pub size: f64,
}

impl Part {
    pub fn gather(asset: &Asset, kin: &Kinematics, ji: usize, poses: &[Option<DAffine3>]) -> Part {
        let Some(j) = &kin.joints[ji] else {
            return Part::empty();
        };
        let moving_links = kin.subtree(j.child);
        let mesh_of = |links: &[usize]| {
            let mut m = TriMesh::default();
            for &l in links {
                let Some(pose) = poses[l] else { continue };
                let (local, _) = asset.collision_mesh(l);
                m.append(&local.transformed(&crate::model::asset::to_f32(&pose)));
            }
            m
        };
        let moving = mesh_of(&moving_links);
        let parent = mesh_of(&welded_group(kin, j.parent, &moving_links));
        let size = moving
            .aabb()
            .map(|(lo, hi)| (hi - lo).as_dvec3().length())
            .unwrap_or(0.0);
        Part {
            moving,
            parent,
            size,
        }
    }

    fn empty() -> Part {
        Part {
            moving: TriMesh::default(),
            parent: TriMesh::default(),
            size: 0.0,
        }
    }
}

/// `link` and every link joined to it through fixed joints, up and down the tree,
/// leaving out `exclude`.
fn welded_group(kin: &Kinematics, link: usize, exclude: &[usize]) -> Vec<usize> {
    let mut out = vec![link];
    let mut i = 0;
    while i < out.len() {
        let l = out[i];
        i += 1;
        let up = kin.parent_joint[l]
            .and_then(|ji| kin.joints[ji].as_ref())
            .filter(|j| j.kind == JointType::Fixed)
            .map(|j| j.parent);
        let down = kin.child_joints[l]
            .iter()
            .filter_map(|&ji| kin.joints[ji].as_ref())
            .filter(|j| j.kind == JointType::Fixed)
            .map(|j| j.child);
        for n in up.into_iter().chain(down) {
            if !out.contains(&n) && !exclude.contains(&n) {
                out.push(n);
            }
        }
    }
    out
}

/// Distances to a triangle surface (parry's BVH point projection).
pub struct Surface {
    shape: Option<rapier3d::geometry::TriMesh>,
}

impl Surface {
    pub fn new(mesh: &TriMesh) -> Surface {
        let usable: Vec<[u32; 3]> = mesh
            .triangles
            .iter()
            .copied()
            .filter(|t| {
                let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
                (b - a).cross(c - a).length_squared() > 0.0 && (a + b + c).is_finite()
            })
            .collect();
        let shape = (!usable.is_empty())
            .then(|| rapier3d::geometry::TriMesh::new(mesh.vertices.clone(), usable).ok())
            .flatten();
        Surface { shape }
    }

    /// Whether `p` lies within `tolerance` of the surface: a projection that gives up
    /// beyond it, much cheaper than [`Surface::distance`] for points far away.
    pub fn within(&self, p: DVec3, tolerance: f64) -> bool {
        use rapier3d::parry::query::PointQuery;
        self.shape.as_ref().is_some_and(|s| {
            s.project_local_point_with_max_dist(p.as_vec3(), false, tolerance as f32)
                .is_some()
        })
    }

    /// Distance from `p` to the surface; infinite when there is no surface.
    pub fn distance(&self, p: DVec3) -> f64 {
        match &self.shape {
            Some(s) => {
                let q = p.as_vec3();
                (s.project_local_point(q, false).point - q).length() as f64
            }
            None => f64::INFINITY,
        }
    }
}

/// One triangle with area: its area, unit normal and centroid.
#[derive(Clone, Copy, Debug)]
pub struct Facet {
    pub area: f64,
    pub normal: DVec3,
    pub centroid: DVec3,
}

/// The triangles of `mesh` that have a finite, non-zero area.
pub fn facets(mesh: &TriMesh) -> impl Iterator<Item = Facet> + '_ {
    mesh.triangles.iter().filter_map(|t| {
        let [a, b, c] = t.map(|i| mesh.vertices[i as usize].as_dvec3());
        let cross = (b - a).cross(c - a);
        let twice = cross.length();
        (twice.is_finite() && twice > 0.0).then(|| Facet {
            area: 0.5 * twice,
            normal: cross / twice,
            centroid: (a + b + c) / 3.0,
        })
    })
}
