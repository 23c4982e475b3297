//! What gets rendered: posed part meshes with a style, plus contact markers.

use crate::mesh::TriMesh;
use glam::Vec3;

/// How a part is coloured. The palette lives here so pictures from different checks look alike.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PartStyle {
    /// Links that do not move in this picture.
    Static,
    /// The link(s) being articulated.
    Moving,
    /// Whatever a finding points at (a colliding link, a broken mesh).
    Highlight,
}

impl PartStyle {
    /// Linear-ish base colour in 0..1, before lighting.
    pub fn base_color(self) -> Vec3 {
        match self {
            PartStyle::Static => Vec3::new(0.72, 0.72, 0.72),
            PartStyle::Moving => Vec3::new(0.30, 0.52, 0.90),
            PartStyle::Highlight => Vec3::new(0.92, 0.30, 0.25),
        }
    }
}

/// One rigid part, already posed: its vertices are in world coordinates.
#[derive(Clone, Debug)]
pub struct ScenePart {
    pub name: String,
    pub mesh: TriMesh,
    pub style: PartStyle,
}

/// A point of interest (a contact point) drawn as a red disc facing the camera.
///
/// Markers are drawn *on top* of the geometry, without a depth test: contacts usually sit on
/// or inside the surfaces that touch, so a depth-tested marker would be hidden exactly where
/// it matters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Marker {
    pub position: Vec3,
    /// Disc radius in world units (metres); the on-screen size follows the camera projection,
    /// with a floor of a couple of pixels so a far marker never vanishes.
    pub radius: f32,
}

#[derive(Clone, Debug, Default)]
pub struct Scene {
    pub parts: Vec<ScenePart>,
    pub markers: Vec<Marker>,
}

impl Scene {
    pub fn new() -> Scene {
        Scene::default()
    }

    pub fn with_part(mut self, name: &str, mesh: TriMesh, style: PartStyle) -> Scene {
        self.parts.push(ScenePart {
            name: name.to_string(),
            mesh,
            style,
        });
        self
    }

    pub fn with_marker(mut self, position: Vec3, radius: f32) -> Scene {
        self.markers.push(Marker { position, radius });
        self
    }

    pub fn triangle_count(&self) -> usize {
        self.parts.iter().map(|p| p.mesh.triangle_count()).sum()
    }

    /// Bounds of all part geometry and markers (markers included so framing never crops
    /// them), or `None` for an empty scene.
    pub fn aabb(&self) -> Option<(Vec3, Vec3)> {
        let boxes = self.parts.iter().filter_map(|p| p.mesh.aabb());
        let marks = self
            .markers
            .iter()
            .filter(|m| m.position.is_finite())
            .map(|m| {
                (
                    m.position - Vec3::splat(m.radius),
                    m.position + Vec3::splat(m.radius),
                )
            });
        boxes
            .chain(marks)
            .reduce(|(a0, a1), (b0, b1)| (a0.min(b0), a1.max(b1)))
    }
}
