//! A minimal 8-bit RGB raster and PNG output (through the `image` crate's encoder).

use std::io::Cursor;
use std::path::Path;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RgbImage {
    pub width: u32,
    pub height: u32,
    /// Row-major RGB triples, top row first.
    pub data: Vec<u8>,
}

impl RgbImage {
    pub fn new(width: u32, height: u32, fill: [u8; 3]) -> RgbImage {
        let data = fill.repeat(width as usize * height as usize);
        RgbImage {
            width,
            height,
            data,
        }
    }

    fn index(&self, x: u32, y: u32) -> usize {
        3 * (y as usize * self.width as usize + x as usize)
    }

    pub fn get(&self, x: u32, y: u32) -> [u8; 3] {
        let i = self.index(x, y);
        [self.data[i], self.data[i + 1], self.data[i + 2]]
    }

    pub fn put(&mut self, x: u32, y: u32, rgb: [u8; 3]) {
        let i = self.index(x, y);
        self.data[i..i + 3].copy_from_slice(&rgb);
    }

    /// Copies `src` with its top-left corner at `(x0, y0)`, clipped to this image.
    pub fn blit(&mut self, src: &RgbImage, x0: u32, y0: u32) {
        let w = src.width.min(self.width.saturating_sub(x0)) as usize;
        for y in 0..src.height.min(self.height.saturating_sub(y0)) {
            let s = src.index(0, y);
            let d = self.index(x0, y0 + y);
            self.data[d..d + 3 * w].copy_from_slice(&src.data[s..s + 3 * w]);
        }
    }

    pub fn to_png_bytes(&self) -> Result<Vec<u8>, image::ImageError> {
        let mut out = Cursor::new(Vec::new());
        image::write_buffer_with_format(
            &mut out,
            &self.data,
            self.width,
            self.height,
            image::ExtendedColorType::Rgb8,
            image::ImageFormat::Png,
        )?;
        Ok(out.into_inner())
    }

    pub fn save_png(&self, path: &Path) -> Result<(), image::ImageError> {
        std::fs::write(path, self.to_png_bytes()?).map_err(image::ImageError::IoError)
    }
}
