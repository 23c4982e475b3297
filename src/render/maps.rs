//! Depth and normal maps derived from a [`HitBuffer`], with PNG and `.npy` output.
//!
//! Conventions (the same for PNG and `.npy`):
//! - **Depth** is z-depth: distance from the eye *along the camera's view axis* (not along
//!   the ray), in world units (metres). For an orthographic camera it is measured from the
//!   plane the rays start on. **Background is 0** (no surface is ever at depth 0: it would be
//!   inside the eye).
//! - **Normals** are the unit geometric normals as wound (not flipped towards the viewer),
//!   in the frame chosen by [`NormalFrame`]. **Background is (0, 0, 0)**, which is not a unit
//!   vector and so cannot be mistaken for one.

use super::camera::Camera;
use super::image::RgbImage;
use super::raycast::HitBuffer;
use glam::Vec3;
use std::io::{self, Cursor};
use std::path::Path;

/// One z-depth per pixel, row-major, metres, 0 = background.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthMap {
    pub width: u32,
    pub height: u32,
    pub data: Vec<f32>,
}

/// A 16-bit depth PNG and the factor that turns its values back into metres:
/// `depth_m = value as f32 * depth_scale`, value 0 = background.
pub struct DepthPng {
    pub png: Vec<u8>,
    pub depth_scale: f32,
}

/// Millimetres: exact enough for assets of a few metres, and what depth tools expect.
pub const DEFAULT_DEPTH_SCALE: f32 = 0.001;

impl DepthMap {
    pub fn from_hits(hits: &HitBuffer) -> DepthMap {
        let data = hits
            .hits
            .iter()
            .map(|h| h.map_or(0.0, |h| h.depth))
            .collect();
        DepthMap {
            width: hits.width,
            height: hits.height,
            data,
        }
    }

    pub fn get(&self, x: u32, y: u32) -> f32 {
        self.data[(y * self.width + x) as usize]
    }

    /// Millimetres ([`DEFAULT_DEPTH_SCALE`]) unless the far end would overflow 16 bits, in
    /// which case the scale grows to fit the farthest depth into 65535.
    pub fn depth_scale(&self) -> f32 {
        let max = self.data.iter().copied().fold(0.0f32, f32::max);
        DEFAULT_DEPTH_SCALE.max(max / u16::MAX as f32)
    }

    /// Quantised to `depth_scale`; a surface that would round to 0 is stored as 1 so it
    /// cannot be confused with background.
    pub fn to_png16(&self) -> Result<DepthPng, image::ImageError> {
        let depth_scale = self.depth_scale();
        let quantise = |d: f32| {
            if d > 0.0 {
                (d / depth_scale).round().clamp(1.0, u16::MAX as f32) as u16
            } else {
                0
            }
        };
        let values: Vec<u16> = self.data.iter().map(|&d| quantise(d)).collect();
        let buf = image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_raw(
            self.width,
            self.height,
            values,
        )
        .expect("buffer size matches dimensions");
        let mut out = Cursor::new(Vec::new());
        buf.write_to(&mut out, image::ImageFormat::Png)?;
        Ok(DepthPng {
            png: out.into_inner(),
            depth_scale,
        })
    }

    /// Writes the 16-bit PNG and returns its `depth_scale` (metres per unit).
    pub fn save_png16(&self, path: &Path) -> Result<f32, image::ImageError> {
        let DepthPng { png, depth_scale } = self.to_png16()?;
        std::fs::write(path, png).map_err(image::ImageError::IoError)?;
        Ok(depth_scale)
    }

    /// `float32` array of shape `(height, width)`.
    pub fn to_npy(&self) -> Vec<u8> {
        npy_f32(&[self.height as usize, self.width as usize], &self.data)
    }

    pub fn save_npy(&self, path: &Path) -> io::Result<()> {
        std::fs::write(path, self.to_npy())
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NormalFrame {
    /// World coordinates (URDF, Z up): comparable across views.
    #[default]
    World,
    /// Camera coordinates, OpenGL style: +X right, +Y up, +Z towards the viewer, so surfaces
    /// facing the camera have positive Z.
    Camera,
}

/// One unit normal per pixel, row-major, (0, 0, 0) = background.
#[derive(Clone, Debug, PartialEq)]
pub struct NormalMap {
    pub width: u32,
    pub height: u32,
    pub frame: NormalFrame,
    pub data: Vec<Vec3>,
}

impl NormalMap {
    pub fn from_hits(hits: &HitBuffer, frame: NormalFrame) -> NormalMap {
        let to_frame = frame_transform(&hits.camera, frame);
        let data = hits
            .hits
            .iter()
            .map(|h| h.map_or(Vec3::ZERO, |h| to_frame(h.normal)))
            .collect();
        NormalMap {
            width: hits.width,
            height: hits.height,
            frame,
            data,
        }
    }

    pub fn get(&self, x: u32, y: u32) -> Vec3 {
        self.data[(y * self.width + x) as usize]
    }

    /// Each component mapped from [−1, 1] to [0, 255] as `round((n + 1) / 2 · 255)`;
    /// background stays (0, 0, 0). Decode with `n = v / 255 · 2 − 1` (error ≤ 1/255).
    pub fn to_rgb8(&self) -> RgbImage {
        let enc = |v: f32| (((v + 1.0) * 0.5).clamp(0.0, 1.0) * 255.0).round() as u8;
        let data = self
            .data
            .iter()
            .flat_map(|n| {
                if *n == Vec3::ZERO {
                    [0, 0, 0]
                } else {
                    [enc(n.x), enc(n.y), enc(n.z)]
                }
            })
            .collect();
        RgbImage {
            width: self.width,
            height: self.height,
            data,
        }
    }

    /// `float32` array of shape `(height, width, 3)`.
    pub fn to_npy(&self) -> Vec<u8> {
        let flat: Vec<f32> = self.data.iter().flat_map(|n| n.to_array()).collect();
        npy_f32(&[self.height as usize, self.width as usize, 3], &flat)
    }

    pub fn save_npy(&self, path: &Path) -> io::Result<()> {
        std::fs::write(path, self.to_npy())
    }
}

fn frame_transform(camera: &Camera, frame: NormalFrame) -> impl Fn(Vec3) -> Vec3 {
    let b = camera.basis();
    move |n| match frame {
        NormalFrame::World => n,
        NormalFrame::Camera => Vec3::new(n.dot(b.right), n.dot(b.up), -n.dot(b.forward)),
    }
}

/// NPY format v1.0, little-endian `float32`, C order. The header is padded with spaces so
/// the data starts on a 64-byte boundary, as numpy itself writes it.
pub fn npy_f32(shape: &[usize], data: &[f32]) -> Vec<u8> {
    assert_eq!(
        shape.iter().product::<usize>(),
        data.len(),
        "npy shape does not match data"
    );
    let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
    // A 1-d shape needs the trailing comma to be a Python tuple.
    let shape_txt = if dims.len() == 1 {
        format!("({},)", dims[0])
    } else {
        format!("({})", dims.join(", "))
    };
    let mut header = format!("{{'descr': '<f4', 'fortran_order': False, 'shape': {shape_txt}, }}");
    let unpadded = 10 + header.len() + 1;
    header.push_str(&" ".repeat(unpadded.next_multiple_of(64) - unpadded));
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + 4 * data.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    for v in data {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out
}
