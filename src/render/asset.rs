//! Pictures of a loaded [`Asset`]: posed scenes at a joint vector, single renders, and the
//! per-joint contact sheets of a sweep.
//!
//! Visual geometry is drawn (collision geometry for links without visuals), posed by forward
//! kinematics. The links a chosen joint moves are tinted [`PartStyle::Moving`], the rest is
//! neutral, and contact points (asset frame, as the sweep reports them) are red markers.

use super::camera::{Camera, ViewSpec};
use super::image::RgbImage;
use super::maps::{DepthMap, NormalFrame, NormalMap};
use super::raycast::{HitBuffer, SceneBvh};
use super::scene::{PartStyle, Scene};
use super::shade::{self, ShadeOptions};
use super::{ao, sheet};
use crate::mesh::TriMesh;
use crate::model::Asset;
use crate::model::asset::to_f32;
use crate::model::kinematics::Kinematics;
use crate::model::urdf::{GeometryRole, JointType};
use crate::sweep::{JointSweep, Status};
use glam::Vec3;

/// What the camera is framed to.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Framing {
    /// Every part (and marker) in the picture.
    #[default]
    Whole,
    /// Only the tinted (moving) parts and the markers; falls back to the whole scene when
    /// nothing is tinted.
    Moving,
}

impl std::str::FromStr for Framing {
    type Err = String;
    fn from_str(s: &str) -> Result<Framing, String> {
        match s {
            "whole" | "asset" => Ok(Framing::Whole),
            "moving" | "part" => Ok(Framing::Moving),
            _ => Err(format!("framing `{s}`: expected `whole` or `moving`")),
        }
    }
}

/// An asset ready to be posed: its kinematics and one link-frame mesh per link.
pub struct AssetView<'a> {
    pub asset: &'a Asset,
    pub kin: &'a Kinematics,
    /// Per link, in the link frame: visual geometry, or collision geometry when it has none.
    pub meshes: Vec<TriMesh>,
}

impl<'a> AssetView<'a> {
    /// `Err` when the asset has no kinematic tree (nothing to pose).
    pub fn new(asset: &'a Asset) -> Result<AssetView<'a>, String> {
        let kin = asset
            .kinematics
            .as_ref()
            .ok_or_else(|| "the asset has no kinematic tree to pose".to_string())?;
        let meshes = (0..kin.link_names.len())
            .map(|li| {
                let m = asset.link_mesh(li, GeometryRole::Visual);
                if m.is_empty() {
                    asset.link_mesh(li, GeometryRole::Collision)
                } else {
                    m
                }
            })
            .collect();
        Ok(AssetView { asset, kin, meshes })
    }

    /// Independent joint values of the reference pose (0 clamped into the limits).
    pub fn reference(&self) -> Vec<f64> {
        self.kin.reference().0
    }

    /// The reference pose with `assignments` (joint name, value) applied. Followers of a
    /// mimic cannot be set (their leader can), nor can joints that are not in the tree.
    pub fn joint_vector(&self, assignments: &[(String, f64)]) -> Result<Vec<f64>, String> {
        let mut q = self.reference();
        for (name, value) in assignments {
            let Some(&ji) = self.kin.joint_index.get(name) else {
                let known: Vec<&str> = self
                    .kin
                    .joints
                    .iter()
                    .flatten()
                    .filter(|j| is_movable(&j.kind))
                    .map(|j| j.name.as_str())
                    .collect();
                return Err(format!(
                    "no joint `{name}` (movable joints: {})",
                    known.join(", ")
                ));
            };
            let Some(j) = &self.kin.joints[ji] else {
                return Err(format!("joint `{name}` is not part of the kinematic tree"));
            };
            if let Some((leader, ..)) = j.mimic {
                let leader = self.kin.joints[leader]
                    .as_ref()
                    .map_or("?", |l| l.name.as_str());
                return Err(format!(
                    "joint `{name}` mimics `{leader}`; set `{leader}` instead"
                ));
            }
            if !value.is_finite() {
                return Err(format!("joint `{name}`: value {value} is not finite"));
            }
            q[ji] = *value;
        }
        Ok(q)
    }

    /// The asset posed at independent joint values `q`: links in `moving` tinted, a marker
    /// of radius `marker_radius` at each contact point (asset frame).
    pub fn scene(
        &self,
        q: &[f64],
        moving: &[usize],
        contacts: &[Vec3],
        marker_radius: f32,
    ) -> Scene {
        let poses = self.kin.link_poses(q);
        let mut scene = Scene::new();
        for (li, mesh) in self.meshes.iter().enumerate() {
            let Some(pose) = poses[li] else { continue };
            if mesh.is_empty() {
                continue;
            }
            let style = if moving.contains(&li) {
                PartStyle::Moving
            } else {
                PartStyle::Static
            };
            scene = scene.with_part(
                &self.kin.link_names[li],
                mesh.transformed(&to_f32(&pose)),
                style,
            );
        }
        for &c in contacts {
            scene = scene.with_marker(c, marker_radius);
        }
        scene
    }

    /// A marker radius that reads at any asset size: 1.8 % of the reference diagonal.
    pub fn marker_radius(&self) -> f32 {
        let s = self.scene(&self.reference(), &[], &[], 0.0);
        s.aabb()
            .map_or(0.01, |(lo, hi)| 0.018 * (hi - lo).length().max(1e-6))
    }
}

pub fn is_movable(kind: &JointType) -> bool {
    matches!(
        kind,
        JointType::Revolute | JointType::Continuous | JointType::Prismatic
    )
}

/// Bounds a camera is framed to.
pub fn framing_bounds(scene: &Scene, framing: Framing) -> (Vec3, Vec3) {
    let fallback = (Vec3::splat(-1.0), Vec3::splat(1.0));
    let whole = scene.aabb().unwrap_or(fallback);
    if framing == Framing::Whole {
        return whole;
    }
    let moving = scene
        .parts
        .iter()
        .filter(|p| p.style == PartStyle::Moving)
        .filter_map(|p| p.mesh.aabb())
        .chain(
            scene
                .markers
                .iter()
                .map(|m| (m.position - m.radius, m.position + m.radius)),
        )
        .reduce(|(a0, a1), (b0, b1)| (a0.min(b0), a1.max(b1)));
    moving.unwrap_or(whole)
}

/// One render: the picture, the per-pixel hits (for depth and normal maps) and the camera.
pub struct Rendered {
    pub image: RgbImage,
    pub hits: HitBuffer,
    pub camera: Camera,
}

impl Rendered {
    pub fn depth(&self) -> DepthMap {
        DepthMap::from_hits(&self.hits)
    }

    /// Camera-frame normals (the convention depth+normal predictors consume), turned to face
    /// the camera: real meshes often have inconsistent winding, and a predictor never sees
    /// a back face.
    pub fn normals(&self) -> NormalMap {
        let (w, h) = (self.hits.width, self.hits.height);
        let mut hits = HitBuffer {
            width: w,
            height: h,
            camera: self.hits.camera,
            hits: self.hits.hits.clone(),
            occlusion: None,
        };
        for (i, hit) in hits.hits.iter_mut().enumerate() {
            if let Some(hit) = hit {
                let (x, y) = ((i as u32 % w) as f32 + 0.5, (i as u32 / w) as f32 + 0.5);
                let (_, dir) = self.camera.ray(x, y, w, h);
                if hit.normal.dot(dir) > 0.0 {
                    hit.normal = -hit.normal;
                }
            }
        }
        NormalMap::from_hits(&hits, NormalFrame::Camera)
    }
}

/// Renders `scene` (traced with `bvh`) at `width × height` from `camera`; `ao_samples` 0
/// turns ambient occlusion off.
pub fn render_view(
    scene: &Scene,
    bvh: &SceneBvh,
    camera: &Camera,
    width: u32,
    height: u32,
    ao_samples: u32,
) -> Rendered {
    let camera = *camera;
    let mut hits = bvh.trace(&camera, width, height);
    if ao_samples > 0
        && let Some(aabb) = scene.aabb()
    {
        ao::add_occlusion(bvh, &mut hits, ao_samples, ao::default_radius(aabb));
    }
    let image = shade::shade(scene, &camera, &hits, &ShadeOptions::default());
    Rendered {
        image,
        hits,
        camera,
    }
}

/// Ambient occlusion only where it is cheap (see [`super::SHEET_AO_SAMPLES`]).
pub fn cheap_ao_samples(triangles: usize, pixels: u64) -> u32 {
    if triangles <= 50_000 && pixels <= 1 << 20 {
        super::SHEET_AO_SAMPLES
    } else {
        0
    }
}

/// One tile of a joint's contact sheet: a caption, a joint value and its contact (if any).
#[derive(Clone, Debug, PartialEq)]
pub struct SheetState {
    pub caption: String,
    pub q: f64,
    pub contact: Option<Vec3>,
}

/// The states a joint's sheet shows: the reference, three states through the range, the
/// first contact in each direction (contact marked), and each declared limit that lies past
/// its contact.
pub fn sheet_states(sweep: &JointSweep) -> Vec<SheetState> {
    let fmt = |q: f64| {
        if sweep.kind == "prismatic" {
            format!("{q:.3} m")
        } else {
            format!("{:.1} deg", q.to_degrees())
        }
    };
    let mut out = vec![SheetState {
        caption: format!("reference {}", fmt(sweep.reference)),
        q: sweep.reference,
        contact: None,
    }];
    let declared = sweep.limits();
    let range = declared.or(sweep.searched).or(sweep.free);
    if let Some([lo, hi]) = range
        && hi > lo
    {
        for f in [0.25, 0.5, 0.75] {
            let q = lo + f * (hi - lo);
            out.push(SheetState {
                caption: format!("{:.0}% {}", f * 100.0, fmt(q)),
                q,
                contact: None,
            });
        }
    }
    for (dir, contact, status, limit) in [
        (
            "upper",
            &sweep.first_contact.upper,
            sweep.status.upper,
            declared.map(|d| d[1]),
        ),
        (
            "lower",
            &sweep.first_contact.lower,
            sweep.status.lower,
            declared.map(|d| d[0]),
        ),
    ] {
        if let Some(c) = contact {
            out.push(SheetState {
                caption: format!("contact {dir} {}", fmt(c.q)),
                q: c.q,
                contact: Some(Vec3::from_array(c.point.map(|x| x as f32)))
                    .filter(|p| p.is_finite()),
            });
        }
        if status == Status::LimitPastContact
            && let Some(l) = limit
        {
            out.push(SheetState {
                caption: format!("limit {dir} {} (past)", fmt(l)),
                q: l,
                contact: None,
            });
        }
    }
    out
}

/// Candidate automatic view directions (eye → target): from above, one per horizontal
/// quadrant, the iso preset's first.
pub const AUTO_VIEW_DIRS: [[f32; 3]; 4] = [
    [-1.0, 1.0, -0.8],
    [-1.0, -1.0, -0.8],
    [1.0, 1.0, -0.8],
    [1.0, -1.0, -0.8],
];

/// The perspective camera, among [`AUTO_VIEW_DIRS`] framed to `bounds`, that shows the most
/// of the moving parts over all `scenes` (counted on small test renders), so doors are seen
/// from the side they open to.
pub fn auto_camera(scenes: &[(&Scene, &SceneBvh)], bounds: (Vec3, Vec3), aspect: f32) -> Camera {
    let (w, h) = ((64.0 * aspect).round().max(8.0) as u32, 64);
    let cameras = AUTO_VIEW_DIRS.map(|d| {
        Camera::frame(
            bounds,
            Vec3::from_array(d),
            aspect,
            super::camera::DEFAULT_FOV_Y_DEG,
        )
    });
    let score = |camera: &Camera| -> usize {
        scenes
            .iter()
            .map(|(scene, bvh)| {
                bvh.trace(camera, w, h)
                    .hits
                    .iter()
                    .flatten()
                    .filter(|hit| scene.parts[hit.part as usize].style == PartStyle::Moving)
                    .count()
            })
            .sum()
    };
    let mut best = (0, score(&cameras[0]));
    for (i, c) in cameras.iter().enumerate().skip(1) {
        let s = score(c);
        // Only a clear gain moves away from the usual iso view.
        if s as f64 > 1.15 * best.1 as f64 {
            best = (i, s);
        }
    }
    cameras[best.0]
}

/// A joint's contact sheet for `view` (`None`: [`auto_camera`]), every tile from the same camera
/// (framed to the union of all states) so the tiles compare directly.
pub fn joint_sheet(
    view: &AssetView,
    sweep: &JointSweep,
    spec: Option<&ViewSpec>,
    tile_width: u32,
    tile_height: u32,
) -> Option<RgbImage> {
    let ji = *view.kin.joint_index.get(&sweep.joint)?;
    let moving = view.kin.moving_links(ji);
    let radius = view.marker_radius();
    let base = view.reference();
    let scenes: Vec<(String, Scene)> = sheet_states(sweep)
        .into_iter()
        .map(|s| {
            let mut q = base.clone();
            q[ji] = s.q;
            let contacts: Vec<Vec3> = s.contact.into_iter().collect();
            (s.caption, view.scene(&q, &moving, &contacts, radius))
        })
        .collect();
    let bounds = scenes
        .iter()
        .filter_map(|(_, s)| s.aabb())
        .reduce(|(a0, a1), (b0, b1)| (a0.min(b0), a1.max(b1)))?;
    let aspect = tile_width as f32 / tile_height as f32;
    let bvhs: Vec<SceneBvh> = scenes.iter().map(|(_, s)| SceneBvh::build(s)).collect();
    let camera = match spec {
        Some(s) => s.camera(bounds, aspect),
        None => {
            let refs: Vec<(&Scene, &SceneBvh)> = scenes.iter().map(|(_, s)| s).zip(&bvhs).collect();
            auto_camera(&refs, bounds, aspect)
        }
    };
    let tiles = scenes
        .iter()
        .zip(&bvhs)
        .map(|((caption, scene), bvh)| {
            let ao = cheap_ao_samples(
                scene.triangle_count(),
                tile_width as u64 * tile_height as u64,
            );
            let r = render_view(scene, bvh, &camera, tile_width, tile_height, ao);
            sheet::Tile {
                caption: caption.clone(),
                image: r.image,
            }
        })
        .collect::<Vec<_>>();
    Some(sheet::contact_sheet(
        &tiles,
        &sheet::SheetOptions::default(),
    ))
}

/// What `articheck render` draws.
#[derive(Clone, Debug)]
pub struct RenderJob {
    /// Joint values over the reference pose; the links these joints move are tinted.
    pub joints: Vec<(String, f64)>,
    pub width: u32,
    pub height: u32,
    /// `None`: [`auto_camera`] (the quadrant that shows the tinted parts best).
    pub view: Option<ViewSpec>,
    pub framing: Framing,
    /// Extra red markers (asset frame).
    pub marks: Vec<Vec3>,
    pub ao_samples: u32,
}

/// Poses, frames and renders `asset` for `job`.
pub fn render_asset(asset: &Asset, job: &RenderJob) -> Result<Rendered, String> {
    let view = AssetView::new(asset)?;
    let q = view.joint_vector(&job.joints)?;
    let mut moving = Vec::new();
    for (name, _) in &job.joints {
        if let Some(&ji) = view.kin.joint_index.get(name) {
            for l in view.kin.moving_links(ji) {
                if !moving.contains(&l) {
                    moving.push(l);
                }
            }
        }
    }
    let scene = view.scene(&q, &moving, &job.marks, view.marker_radius());
    if scene.parts.is_empty() {
        return Err("the asset has no geometry to render".into());
    }
    let bvh = SceneBvh::build(&scene);
    let bounds = framing_bounds(&scene, job.framing);
    let aspect = job.width as f32 / job.height.max(1) as f32;
    let camera = match &job.view {
        Some(v) => v.camera(bounds, aspect),
        None => auto_camera(&[(&scene, &bvh)], bounds, aspect),
    };
    Ok(render_view(
        &scene,
        &bvh,
        &camera,
        job.width,
        job.height,
        job.ao_samples,
    ))
}

/// Parses `NAME=VALUE` with an optional `deg` suffix on the value (`door=90deg`).
pub fn parse_joint_assignment(s: &str) -> Result<(String, f64), String> {
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| format!("expected NAME=VALUE, got `{s}`"))?;
    let value = value.trim();
    let (number, scale) = match value.strip_suffix("deg") {
        Some(v) => (v.trim(), std::f64::consts::PI / 180.0),
        None => (value, 1.0),
    };
    let v: f64 = number
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite())
        .ok_or_else(|| format!("`{value}` is not a number (rad, m, or e.g. 90deg)"))?;
    if name.trim().is_empty() {
        return Err(format!("expected NAME=VALUE, got `{s}`"));
    }
    Ok((name.trim().to_string(), v * scale))
}

/// Parses `WxH` (`800x600`).
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WxH, got `{s}`"))?;
    let p = |v: &str| {
        v.trim()
            .parse::<u32>()
            .ok()
            .filter(|&v| (1..=16384).contains(&v))
    };
    match (p(w), p(h)) {
        (Some(w), Some(h)) => Ok((w, h)),
        _ => Err(format!("size `{s}`: width and height must be 1..=16384")),
    }
}

/// Writes a depth map by extension: `.npy` float32 metres-from-eye (z-depth), anything else
/// a 16-bit PNG (returns its depth scale then).
pub fn save_depth(rendered: &Rendered, path: &std::path::Path) -> Result<Option<f32>, String> {
    let d = rendered.depth();
    if is_npy(path) {
        d.save_npy(path).map_err(|e| e.to_string())?;
        Ok(None)
    } else {
        d.save_png16(path).map(Some).map_err(|e| e.to_string())
    }
}

/// Writes a camera-frame normal map by extension: `.npy` float32 `H×W×3`, or an RGB PNG.
pub fn save_normals(rendered: &Rendered, path: &std::path::Path) -> Result<(), String> {
    let n = rendered.normals();
    if is_npy(path) {
        n.save_npy(path).map_err(|e| e.to_string())
    } else {
        n.to_rgb8().save_png(path).map_err(|e| e.to_string())
    }
}

fn is_npy(path: &std::path::Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("npy"))
}

/// Writes the picture to `image`, and the depth and normal maps when asked (by extension, see
/// [`save_depth`] and [`save_normals`]); returns the depth PNG's scale if one was written.
pub fn save_outputs(
    rendered: &Rendered,
    image: &std::path::Path,
    depth: Option<&std::path::Path>,
    normals: Option<&std::path::Path>,
) -> Result<Option<f32>, String> {
    rendered.image.save_png(image).map_err(|e| e.to_string())?;
    let scale = match depth {
        Some(p) => save_depth(rendered, p)?,
        None => None,
    };
    if let Some(p) = normals {
        save_normals(rendered, p)?;
    }
    Ok(scale)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::Contact;

    /// A joint that meets something `q` into its upper direction, past a declared
    /// upper limit of 0 (`declared`), searched one turn either way.
    fn past_its_limit(kind: &str, q: f64) -> JointSweep {
        let mut s = JointSweep::blank("j", kind, 0.0, Some([0.0, 0.0]));
        s.searched = Some([-std::f64::consts::TAU, std::f64::consts::TAU]);
        s.status.upper = Status::LimitPastContact;
        s.first_contact.upper = Some(Contact {
            q,
            links: ["a".into(), "b".into()],
            point: [0.0; 3],
        });
        s
    }

    #[test]
    fn a_continuous_joint_shows_its_turn_and_contact_but_no_limit() {
        let captions = |s: &JointSweep| -> Vec<String> {
            sheet_states(s).into_iter().map(|s| s.caption).collect()
        };
        // The pendulum's second link: `<limit lower="0" upper="0">` on a continuous
        // joint, ignored (J010); the sheet showed the reference again as "limit (past)".
        let turn = captions(&past_its_limit("continuous", 2.778));
        assert_eq!(
            turn,
            [
                "reference 0.0 deg",
                "25% -180.0 deg",
                "50% 0.0 deg",
                "75% 180.0 deg",
                "contact upper 159.2 deg",
            ]
        );
        // A revolute joint's declared limit past its contact is shown.
        let hinge = captions(&past_its_limit("revolute", -0.5));
        assert!(
            hinge.contains(&"limit upper 0.0 deg (past)".to_string()),
            "{hinge:?}"
        );
    }
}
