//! Look-at cameras, framing a box, view presets and the `--view` string syntax.
//!
//! Screen convention: pixel `(0, 0)` is the top-left corner, x grows right, y grows down;
//! `aspect = width / height` and pixels are square.

use glam::{Vec2, Vec3};
use std::fmt;
use std::str::FromStr;

/// Field of view used when a view string does not give one.
pub const DEFAULT_FOV_Y_DEG: f32 = 40.0;

/// Fraction of the half-screen left empty around a framed box, so silhouettes never touch
/// the image border (edge pixels are where anti-aliasing-free renders look worst).
pub const FRAME_MARGIN: f32 = 0.08;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// Pinhole camera; the full vertical opening angle in degrees.
    Perspective { fov_y_deg: f32 },
    /// Parallel projection; half the visible height in world units. Rays start on the plane
    /// through the eye perpendicular to the view axis, so geometry behind that plane is
    /// not seen.
    Orthographic { half_height: f32 },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub eye: Vec3,
    pub target: Vec3,
    /// Approximate up; re-orthogonalised against the view axis.
    pub up: Vec3,
    pub projection: Projection,
}

/// Orthonormal camera frame: `right × up = -forward`, i.e. a right-handed frame looking
/// down its own −Z, like OpenGL's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Basis {
    pub right: Vec3,
    pub up: Vec3,
    pub forward: Vec3,
}

/// The up vector used when none is given: world +Z (URDF), or +Y when looking straight
/// along Z, where +Z would be degenerate. For a top view that puts +X right and +Y up.
pub fn default_up(forward: Vec3) -> Vec3 {
    if forward.normalize_or_zero().z.abs() > 0.999 {
        Vec3::Y
    } else {
        Vec3::Z
    }
}

impl Camera {
    pub fn look_at(eye: Vec3, target: Vec3, up: Vec3, projection: Projection) -> Camera {
        Camera {
            eye,
            target,
            up,
            projection,
        }
    }

    pub fn perspective(eye: Vec3, target: Vec3, fov_y_deg: f32) -> Camera {
        let up = default_up(target - eye);
        Camera::look_at(eye, target, up, Projection::Perspective { fov_y_deg })
    }

    pub fn orthographic(eye: Vec3, target: Vec3, half_height: f32) -> Camera {
        let up = default_up(target - eye);
        Camera::look_at(eye, target, up, Projection::Orthographic { half_height })
    }

    pub fn basis(&self) -> Basis {
        let forward = (self.target - self.eye).normalize_or(Vec3::NEG_Z);
        let mut right = forward.cross(self.up).normalize_or_zero();
        if right == Vec3::ZERO {
            right = forward.cross(default_up(forward)).normalize();
        }
        Basis {
            right,
            up: right.cross(forward),
            forward,
        }
    }

    /// Half extents of the image plane at unit distance (perspective) or in world units
    /// (orthographic): `(half_width, half_height)`.
    fn half_extents(&self, aspect: f32) -> Vec2 {
        let hh = match self.projection {
            Projection::Perspective { fov_y_deg } => (fov_y_deg.to_radians() * 0.5).tan(),
            Projection::Orthographic { half_height } => half_height,
        };
        Vec2::new(hh * aspect, hh)
    }

    /// The ray through continuous pixel coordinates `(sx, sy)` (pixel centres at `+0.5`):
    /// `(origin, unit direction)`.
    pub fn ray(&self, sx: f32, sy: f32, width: u32, height: u32) -> (Vec3, Vec3) {
        let b = self.basis();
        let ndc = Vec2::new(
            2.0 * sx / width as f32 - 1.0,
            1.0 - 2.0 * sy / height as f32,
        );
        let h = ndc * self.half_extents(width as f32 / height as f32);
        match self.projection {
            Projection::Perspective { .. } => (
                self.eye,
                (b.forward + h.x * b.right + h.y * b.up).normalize(),
            ),
            Projection::Orthographic { .. } => (self.eye + h.x * b.right + h.y * b.up, b.forward),
        }
    }

    /// Where a world point lands: continuous pixel coordinates and its z-depth (distance along
    /// the view axis from the eye). `None` when the point is behind the camera.
    pub fn project(&self, p: Vec3, width: u32, height: u32) -> Option<(Vec2, f32)> {
        let b = self.basis();
        let rel = p - self.eye;
        let z = rel.dot(b.forward);
        let h = self.half_extents(width as f32 / height as f32);
        let xy = Vec2::new(rel.dot(b.right), rel.dot(b.up));
        let ndc = match self.projection {
            Projection::Perspective { .. } if z > 0.0 => xy / (z * h),
            Projection::Orthographic { .. } if z >= 0.0 => xy / h,
            _ => return None,
        };
        let s = Vec2::new(
            (ndc.x + 1.0) * 0.5 * width as f32,
            (1.0 - ndc.y) * 0.5 * height as f32,
        );
        Some((s, z))
    }

    /// Pixels per world unit for something at z-depth `z`, for an image `height` pixels tall.
    pub fn pixels_per_unit(&self, z: f32, height: u32) -> f32 {
        let hh = self.half_extents(1.0).y;
        match self.projection {
            Projection::Perspective { .. } => height as f32 / (2.0 * hh * z.max(1e-9)),
            Projection::Orthographic { .. } => height as f32 / (2.0 * hh),
        }
    }

    /// A perspective camera looking along `view_dir` that fits the whole box in view with
    /// [`FRAME_MARGIN`] to spare. The distance is solved per box corner, not from a bounding
    /// sphere, so the box fills the frame as far as the margin allows.
    pub fn frame(aabb: (Vec3, Vec3), view_dir: Vec3, aspect: f32, fov_y_deg: f32) -> Camera {
        let (center, corners, basis) = framing_frame(aabb, view_dir);
        let th = (fov_y_deg.to_radians() * 0.5).tan() * (1.0 - FRAME_MARGIN);
        let tw = th * aspect;
        let extent = (aabb.1 - aabb.0).length().max(1e-6);
        // Corner (x, y, z) relative to the centre is at depth d + z; it fits when
        // |x| <= (d + z) tw and |y| <= (d + z) th.
        let d = corners
            .iter()
            .map(|&(x, y, z)| (x.abs() / tw).max(y.abs() / th) - z)
            .chain(corners.iter().map(|&(_, _, z)| 1e-3 * extent - z))
            .fold(0.0f32, f32::max);
        let eye = center - basis.forward * d;
        Camera::look_at(eye, center, basis.up, Projection::Perspective { fov_y_deg })
    }

    /// The orthographic counterpart of [`Camera::frame`]. The eye sits outside the box so
    /// every part of it is in front of the ray origins.
    pub fn frame_ortho(aabb: (Vec3, Vec3), view_dir: Vec3, aspect: f32) -> Camera {
        let (center, corners, basis) = framing_frame(aabb, view_dir);
        let half = corners
            .iter()
            .map(|&(x, y, _)| y.abs().max(x.abs() / aspect))
            .fold(0.0, f32::max);
        let radius = (aabb.1 - aabb.0).length() * 0.5;
        let half_height = (half / (1.0 - FRAME_MARGIN)).max(1e-6);
        let eye = center - basis.forward * (2.0 * radius + 1e-3);
        Camera::look_at(
            eye,
            center,
            basis.up,
            Projection::Orthographic { half_height },
        )
    }
}

/// Box centre, its corners in the camera basis (relative to the centre) and the basis.
fn framing_frame(aabb: (Vec3, Vec3), view_dir: Vec3) -> (Vec3, [(f32, f32, f32); 8], Basis) {
    let (lo, hi) = aabb;
    let center = (lo + hi) * 0.5;
    let forward = view_dir.normalize_or(Vec3::NEG_X);
    let basis = Camera::look_at(
        center - forward,
        center,
        default_up(forward),
        Projection::Perspective {
            fov_y_deg: DEFAULT_FOV_Y_DEG,
        },
    )
    .basis();
    let corners = std::array::from_fn(|i| {
        let c = Vec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        ) - center;
        (c.dot(basis.right), c.dot(basis.up), c.dot(basis.forward))
    });
    (center, corners, basis)
}

/// Named views. Directions follow REP-103 (the usual URDF convention): +X forward, +Y left,
/// +Z up, so `front` looks at the face an asset presents along +X.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Preset {
    /// From front-right-above, eye direction (1, −1, 1).
    Iso,
    /// Eye on +X looking −X.
    Front,
    /// Eye on −X looking +X.
    Back,
    /// Eye on +Y (the asset's left) looking −Y. `side` is an alias.
    Left,
    /// Eye on −Y looking +Y.
    Right,
    /// Eye on +Z looking down; +X right, +Y up on screen.
    Top,
    /// Eye on −Z looking up.
    Bottom,
}

impl Preset {
    pub const ALL: [Preset; 7] = [
        Preset::Iso,
        Preset::Front,
        Preset::Back,
        Preset::Left,
        Preset::Right,
        Preset::Top,
        Preset::Bottom,
    ];

    /// Direction the camera looks in (eye → target).
    pub fn view_dir(self) -> Vec3 {
        match self {
            Preset::Iso => Vec3::new(-1.0, 1.0, -1.0).normalize(),
            Preset::Front => Vec3::NEG_X,
            Preset::Back => Vec3::X,
            Preset::Left => Vec3::NEG_Y,
            Preset::Right => Vec3::Y,
            Preset::Top => Vec3::NEG_Z,
            Preset::Bottom => Vec3::Z,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Preset::Iso => "iso",
            Preset::Front => "front",
            Preset::Back => "back",
            Preset::Left => "left",
            Preset::Right => "right",
            Preset::Top => "top",
            Preset::Bottom => "bottom",
        }
    }

    fn parse(word: &str) -> Option<Preset> {
        let word = if word == "side" { "left" } else { word };
        Preset::ALL.into_iter().find(|p| p.name() == word)
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lens {
    Perspective {
        fov_y_deg: f32,
    },
    /// `None`: choose the half-height that frames the scene.
    Orthographic {
        half_height: Option<f32>,
    },
}

/// A parsed `--view` string; turned into a [`Camera`] once the scene bounds are known.
///
/// Syntax: `;`-separated items, each a bare word or `key=value`:
/// - a preset name (`iso`, `front`, `back`, `left`/`side`, `right`, `top`, `bottom`), framed
///   to the scene;
/// - `eye=x,y,z` (explicit look-at), with optional `target=x,y,z` (default: scene centre)
///   and `up=x,y,z` (default: +Z, or +Y when looking along Z);
/// - `fov=deg` (perspective, the default, 40°), `ortho` (framed) or `ortho=half_height`.
///
/// Examples: `iso`, `front;ortho`, `eye=2,-2,1.5;target=0,0,0.5;fov=40`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewSpec {
    pub preset: Option<Preset>,
    pub eye: Option<Vec3>,
    pub target: Option<Vec3>,
    pub up: Option<Vec3>,
    pub lens: Lens,
}

impl ViewSpec {
    pub fn preset(preset: Preset) -> ViewSpec {
        ViewSpec {
            preset: Some(preset),
            eye: None,
            target: None,
            up: None,
            lens: Lens::Perspective {
                fov_y_deg: DEFAULT_FOV_Y_DEG,
            },
        }
    }

    /// The camera for a scene with bounds `aabb`, rendered at `aspect = width / height`.
    pub fn camera(&self, aabb: (Vec3, Vec3), aspect: f32) -> Camera {
        let center = (aabb.0 + aabb.1) * 0.5;
        let Some(eye) = self.eye else {
            let dir = self.preset.unwrap_or(Preset::Iso).view_dir();
            return match self.lens {
                Lens::Perspective { fov_y_deg } => Camera::frame(aabb, dir, aspect, fov_y_deg),
                Lens::Orthographic { half_height: None } => Camera::frame_ortho(aabb, dir, aspect),
                Lens::Orthographic {
                    half_height: Some(h),
                } => {
                    let framed = Camera::frame_ortho(aabb, dir, aspect);
                    Camera {
                        projection: Projection::Orthographic { half_height: h },
                        ..framed
                    }
                }
            };
        };
        let target = self.target.unwrap_or(center);
        let up = self.up.unwrap_or_else(|| default_up(target - eye));
        let projection = match self.lens {
            Lens::Perspective { fov_y_deg } => Projection::Perspective { fov_y_deg },
            Lens::Orthographic {
                half_height: Some(h),
            } => Projection::Orthographic { half_height: h },
            Lens::Orthographic { half_height: None } => {
                let framed = Camera::frame_ortho(aabb, target - eye, aspect);
                framed.projection
            }
        };
        Camera::look_at(eye, target, up, projection)
    }
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseViewError(pub String);

impl fmt::Display for ParseViewError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid view: {}", self.0)
    }
}

impl std::error::Error for ParseViewError {}

impl FromStr for ViewSpec {
    type Err = ParseViewError;

    fn from_str(s: &str) -> Result<ViewSpec, ParseViewError> {
        let mut spec = ViewSpec {
            preset: None,
            ..ViewSpec::preset(Preset::Iso)
        };
        for item in s.split(';').map(str::trim).filter(|i| !i.is_empty()) {
            let (key, value) = match item.split_once('=') {
                Some((k, v)) => (k.trim().to_ascii_lowercase(), Some(v.trim())),
                None => (item.to_ascii_lowercase(), None),
            };
            match (key.as_str(), value) {
                ("eye", Some(v)) => spec.eye = Some(parse_vec3(v)?),
                ("target", Some(v)) => spec.target = Some(parse_vec3(v)?),
                ("up", Some(v)) => spec.up = Some(parse_vec3(v)?),
                ("fov", Some(v)) => {
                    spec.lens = Lens::Perspective {
                        fov_y_deg: parse_fov(v)?,
                    }
                }
                ("ortho", v) => {
                    let half_height = v.map(|v| parse_positive(v, "ortho")).transpose()?;
                    spec.lens = Lens::Orthographic { half_height };
                }
                (word, None) => match Preset::parse(word) {
                    Some(p) if spec.preset.is_none() => spec.preset = Some(p),
                    Some(_) => {
                        return Err(ParseViewError(format!("more than one preset in `{s}`")));
                    }
                    None => return Err(ParseViewError(format!("unknown view `{word}`"))),
                },
                (key, Some(_)) => return Err(ParseViewError(format!("unknown key `{key}`"))),
            }
        }
        if spec.eye.is_some() && spec.preset.is_some() {
            return Err(ParseViewError(
                "give either a preset or eye=, not both".into(),
            ));
        }
        if spec.eye.is_none() && (spec.target.is_some() || spec.up.is_some()) {
            return Err(ParseViewError("target= and up= need eye=".into()));
        }
        if spec.eye.is_none() && spec.preset.is_none() {
            spec.preset = Some(Preset::Iso);
        }
        if let (Some(e), Some(t)) = (spec.eye, spec.target)
            && (t - e).length() < 1e-9
        {
            return Err(ParseViewError("eye and target coincide".into()));
        }
        Ok(spec)
    }
}

fn parse_vec3(v: &str) -> Result<Vec3, ParseViewError> {
    let parts: Vec<f32> = v
        .split(',')
        .map(|c| c.trim().parse::<f32>().ok().filter(|x| x.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(|| ParseViewError(format!("`{v}` is not x,y,z")))?;
    match parts[..] {
        [x, y, z] => Ok(Vec3::new(x, y, z)),
        _ => Err(ParseViewError(format!("`{v}` is not x,y,z"))),
    }
}

fn parse_positive(v: &str, what: &str) -> Result<f32, ParseViewError> {
    v.parse::<f32>()
        .ok()
        .filter(|x| x.is_finite() && *x > 0.0)
        .ok_or_else(|| ParseViewError(format!("{what}={v} must be a positive number")))
}

fn parse_fov(v: &str) -> Result<f32, ParseViewError> {
    let fov = parse_positive(v, "fov")?;
    if fov >= 179.0 {
        return Err(ParseViewError(format!("fov={v} must be below 179 degrees")));
    }
    Ok(fov)
}
