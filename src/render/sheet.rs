//! Contact sheets: several rendered tiles in a grid, each captioned with a built-in 5×7
//! bitmap font (upper-case letters, digits and a little punctuation; lower case is drawn as
//! upper case, anything else as `?`). Small enough to keep pictures self-describing without
//! a font dependency.

use super::image::RgbImage;

#[derive(Clone, Debug)]
pub struct Tile {
    pub caption: String,
    pub image: RgbImage,
}

/// Layout knobs; the defaults suit 256–1024 px tiles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SheetOptions {
    pub columns: usize,
    /// Font pixel size multiplier (glyphs are 5×7 cells, advancing 6 cells).
    pub text_scale: u32,
    pub gap: u32,
    pub background: [u8; 3],
    pub text_rgb: [u8; 3],
}

impl Default for SheetOptions {
    fn default() -> SheetOptions {
        SheetOptions {
            columns: 4,
            text_scale: 2,
            gap: 6,
            background: [232, 232, 232],
            text_rgb: [20, 20, 20],
        }
    }
}

const GLYPH_W: u32 = 5;
const GLYPH_H: u32 = 7;
const ADVANCE: u32 = 6;

/// Tiles in row-major order, every cell sized to the largest tile plus a caption
/// band tall enough for the longest caption wrapped to the cell's width.
pub fn contact_sheet(tiles: &[Tile], opts: &SheetOptions) -> RgbImage {
    let columns = opts.columns.clamp(1, tiles.len().max(1));
    let rows = tiles.len().div_ceil(columns);
    let cell_w = tiles.iter().map(|t| t.image.width).max().unwrap_or(0);
    let max_chars = (cell_w / (ADVANCE * opts.text_scale)).max(1) as usize;
    let captions: Vec<Vec<String>> = tiles.iter().map(|t| wrap(&t.caption, max_chars)).collect();
    let lines = captions.iter().map(Vec::len).max().unwrap_or(1).max(1) as u32;
    // Lines are a glyph plus two rows apart; one line keeps the band it always had.
    let line_h = (GLYPH_H + 2) * opts.text_scale;
    let band = lines * line_h - 2 * opts.text_scale + 2 * opts.gap;
    let cell_h = tiles.iter().map(|t| t.image.height).max().unwrap_or(0) + band;
    let width = opts.gap + columns as u32 * (cell_w + opts.gap);
    let height = opts.gap + rows as u32 * (cell_h + opts.gap);
    let mut sheet = RgbImage::new(width, height, opts.background);
    for (i, (tile, caption)) in tiles.iter().zip(&captions).enumerate() {
        let x = opts.gap + (i % columns) as u32 * (cell_w + opts.gap);
        let y = opts.gap + (i / columns) as u32 * (cell_h + opts.gap);
        sheet.blit(&tile.image, x, y);
        for (k, line) in caption.iter().enumerate() {
            let text_y = y + tile.image.height + opts.gap + k as u32 * line_h;
            draw_text(&mut sheet, x, text_y, line, opts.text_scale, opts.text_rgb);
        }
    }
    sheet
}

/// `text` broken at spaces into lines of at most `width` characters (a longer
/// word is split), so no part of a caption is lost.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let mut word: Vec<char> = word.chars().collect();
        while word.len() > width {
            if !line.is_empty() {
                lines.push(std::mem::take(&mut line));
            }
            lines.push(word.drain(..width).collect());
        }
        let word: String = word.into_iter().collect();
        let fits =
            line.chars().count() + usize::from(!line.is_empty()) + word.chars().count() <= width;
        if !fits && !line.is_empty() {
            lines.push(std::mem::take(&mut line));
        }
        if !word.is_empty() {
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(&word);
        }
    }
    if !line.is_empty() || lines.is_empty() {
        lines.push(line);
    }
    lines
}

/// Draws `text` with its top-left at `(x, y)`, clipped to the image.
pub fn draw_text(img: &mut RgbImage, x: u32, y: u32, text: &str, scale: u32, rgb: [u8; 3]) {
    for (i, c) in text.chars().enumerate() {
        let Some(rows) = glyph(c) else { continue };
        let gx = x + i as u32 * ADVANCE * scale;
        for (row, bits) in rows.iter().enumerate() {
            for col in 0..GLYPH_W {
                if bits & (1 << (GLYPH_W - 1 - col)) != 0 {
                    fill(img, gx + col * scale, y + row as u32 * scale, scale, rgb);
                }
            }
        }
    }
}

/// Pixel width of `text` at `scale`.
pub fn text_width(text: &str, scale: u32) -> u32 {
    (text.chars().count() as u32 * ADVANCE).saturating_sub(ADVANCE - GLYPH_W) * scale
}

fn fill(img: &mut RgbImage, x0: u32, y0: u32, size: u32, rgb: [u8; 3]) {
    for y in y0..(y0 + size).min(img.height) {
        for x in x0..(x0 + size).min(img.width) {
            img.put(x, y, rgb);
        }
    }
}

/// `None` for a space (nothing to draw).
fn glyph(c: char) -> Option<&'static [u8; 7]> {
    if c == ' ' {
        return None;
    }
    let c = c.to_ascii_uppercase();
    let find = |c: char| GLYPHS.iter().find(|(g, _)| *g == c).map(|(_, rows)| rows);
    find(c).or_else(|| find('?'))
}

const GLYPHS: &[(char, [u8; 7])] = &[
    ('A', [0x0e, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11]),
    ('B', [0x1e, 0x11, 0x11, 0x1e, 0x11, 0x11, 0x1e]),
    ('C', [0x0e, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0e]),
    ('D', [0x1e, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1e]),
    ('E', [0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x1f]),
    ('F', [0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x10]),
    ('G', [0x0e, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0f]),
    ('H', [0x11, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11]),
    ('I', [0x0e, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0e]),
    ('J', [0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0c]),
    ('K', [0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11]),
    ('L', [0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1f]),
    ('M', [0x11, 0x1b, 0x15, 0x15, 0x11, 0x11, 0x11]),
    ('N', [0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11]),
    ('O', [0x0e, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e]),
    ('P', [0x1e, 0x11, 0x11, 0x1e, 0x10, 0x10, 0x10]),
    ('Q', [0x0e, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0d]),
    ('R', [0x1e, 0x11, 0x11, 0x1e, 0x14, 0x12, 0x11]),
    ('S', [0x0f, 0x10, 0x10, 0x0e, 0x01, 0x01, 0x1e]),
    ('T', [0x1f, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04]),
    ('U', [0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e]),
    ('V', [0x11, 0x11, 0x11, 0x11, 0x11, 0x0a, 0x04]),
    ('W', [0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0a]),
    ('X', [0x11, 0x11, 0x0a, 0x04, 0x0a, 0x11, 0x11]),
    ('Y', [0x11, 0x11, 0x11, 0x0a, 0x04, 0x04, 0x04]),
    ('Z', [0x1f, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1f]),
    ('0', [0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e]),
    ('1', [0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e]),
    ('2', [0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f]),
    ('3', [0x1f, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0e]),
    ('4', [0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02]),
    ('5', [0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e]),
    ('6', [0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e]),
    ('7', [0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08]),
    ('8', [0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e]),
    ('9', [0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c]),
    ('-', [0x00, 0x00, 0x00, 0x1f, 0x00, 0x00, 0x00]),
    ('_', [0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1f]),
    ('.', [0x00, 0x00, 0x00, 0x00, 0x00, 0x0c, 0x0c]),
    (':', [0x00, 0x0c, 0x0c, 0x00, 0x0c, 0x0c, 0x00]),
    ('/', [0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00]),
    ('(', [0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02]),
    (')', [0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08]),
    ('=', [0x00, 0x00, 0x1f, 0x00, 0x1f, 0x00, 0x00]),
    ('+', [0x00, 0x04, 0x04, 0x1f, 0x04, 0x04, 0x00]),
    (',', [0x00, 0x00, 0x00, 0x00, 0x0c, 0x04, 0x08]),
    ('%', [0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03]),
    ('#', [0x0a, 0x0a, 0x1f, 0x0a, 0x1f, 0x0a, 0x0a]),
    ('?', [0x0e, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04]),
];

#[cfg(test)]
mod tests {
    use super::wrap;

    #[test]
    fn captions_wrap_at_spaces_and_lose_nothing() {
        assert_eq!(
            wrap("limit upper 90.0 deg (past)", 12),
            ["limit upper", "90.0 deg", "(past)"]
        );
        assert_eq!(wrap("short", 12), ["short"]);
        assert_eq!(wrap("", 12), [""]);
        // A word longer than the line is split, not dropped.
        let long = wrap("contact r_gripper_l_finger_tip_link", 10);
        assert!(long.iter().all(|l| l.chars().count() <= 10), "{long:?}");
        assert_eq!(
            long.concat().replace(' ', ""),
            "contactr_gripper_l_finger_tip_link"
        );
    }
}
