//! Wavefront OBJ: positions and faces only. Every `o`/`g` group lands in one
//! mesh (a URDF mesh reference means the whole file); materials, texture
//! coordinates, normals, lines and points are irrelevant to geometry checks.
use super::{Budget, LoadedMesh, MeshError, TriMesh};
use glam::Vec3;
use std::path::Path;

pub fn load(bytes: &[u8], path: &Path, budget: Budget) -> Result<LoadedMesh, MeshError> {
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(MeshError::malformed(path, None, "empty file"));
    }
    let mut parser = Parser::new(path, bytes.len(), budget);
    for (i, line) in bytes.split(|&b| b == b'\n').enumerate() {
        parser.line(line, i + 1)?;
    }
    parser.finish()
}

struct Parser<'p> {
    path: &'p Path,
    budget: Budget<'p>,
    mesh: TriMesh,
    /// Positive indices may point at vertices defined further down the file;
    /// those faces are checked once the vertex count is final.
    forward_refs: Vec<(usize, i64)>,
    polygon: Vec<u32>,
    notes: Vec<String>,
    short_faces: usize,
}

impl<'p> Parser<'p> {
    fn new(path: &'p Path, len: usize, budget: Budget<'p>) -> Parser<'p> {
        // Typical OBJ lines are 25-40 bytes; reserving avoids most regrowth.
        let mut mesh = TriMesh::default();
        mesh.vertices.reserve(len / 64);
        mesh.triangles.reserve(len / 48);
        Parser {
            path,
            budget,
            mesh,
            forward_refs: Vec::new(),
            polygon: Vec::with_capacity(8),
            notes: Vec::new(),
            short_faces: 0,
        }
    }

    fn line(&mut self, line: &[u8], line_no: usize) -> Result<(), MeshError> {
        let mut words = Words(line);
        match words.next() {
            Some(b"v") => self.vertex(words, line_no),
            Some(b"f") => self.face(words, line_no),
            Some(b"mtllib") => {
                self.check_mtllib(words);
                Ok(())
            }
            _ => Ok(()),
        }
    }

    fn vertex<'a>(
        &mut self,
        mut words: impl Iterator<Item = &'a [u8]>,
        line_no: usize,
    ) -> Result<(), MeshError> {
        let mut c = [0f32; 3];
        for slot in &mut c {
            let word = words.next().ok_or_else(|| {
                MeshError::malformed(self.path, Some(line_no), "vertex needs 3 coordinates")
            })?;
            // Non-finite values parse fine ("nan", "inf") and are kept for the checks to report.
            *slot = parse_f32(word).ok_or_else(|| self.not_a_number(word, line_no))?;
        }
        self.mesh.vertices.push(Vec3::from_array(c));
        Ok(())
    }

    fn face<'a>(
        &mut self,
        words: impl Iterator<Item = &'a [u8]>,
        line_no: usize,
    ) -> Result<(), MeshError> {
        self.polygon.clear();
        let defined = self.mesh.vertices.len() as i64;
        for word in words {
            // Only the position index matters: "v", "v/vt", "v//vn", "v/vt/vn".
            let v = word
                .iter()
                .position(|&b| b == b'/')
                .map_or(word, |slash| &word[..slash]);
            let raw = parse_index(v).ok_or_else(|| self.not_a_number(word, line_no))?;
            let index = match raw {
                0 => {
                    return Err(MeshError::malformed(
                        self.path,
                        Some(line_no),
                        "face index 0 (OBJ indices start at 1)",
                    ));
                }
                r if r < 0 => defined + r,
                r => {
                    if r > defined {
                        self.forward_refs.push((line_no, r));
                    }
                    r - 1
                }
            };
            if index < 0 || index >= u32::MAX as i64 {
                return Err(MeshError::malformed(
                    self.path,
                    Some(line_no),
                    format!("face index {raw} is out of range ({defined} vertices defined so far)"),
                ));
            }
            self.polygon.push(index as u32);
        }
        if self.polygon.len() < 3 {
            self.short_faces += 1;
            return Ok(());
        }
        // One face fans into as many triangles as it has corners, less two.
        self.budget
            .admit(self.mesh.triangles.len() + self.polygon.len() - 2)?;
        let first = self.polygon[0];
        self.mesh
            .triangles
            .extend(self.polygon.windows(2).skip(1).map(|w| [first, w[0], w[1]]));
        Ok(())
    }

    /// A missing material library only loses colours, so it is a note, not an error.
    fn check_mtllib<'a>(&mut self, words: impl Iterator<Item = &'a [u8]>) {
        let dir = self.path.parent().unwrap_or(Path::new(""));
        for name in words {
            let name = String::from_utf8_lossy(name);
            if !dir.join(name.as_ref()).is_file() {
                self.notes
                    .push(format!("material library {name:?} not found (ignored)"));
            }
        }
    }

    fn not_a_number(&self, word: &[u8], line_no: usize) -> MeshError {
        MeshError::malformed(
            self.path,
            Some(line_no),
            format!("not a number: {:?}", String::from_utf8_lossy(word)),
        )
    }

    fn finish(mut self) -> Result<LoadedMesh, MeshError> {
        let n = self.mesh.vertices.len() as i64;
        if let Some(&(line, raw)) = self.forward_refs.iter().find(|(_, raw)| *raw > n) {
            return Err(MeshError::malformed(
                self.path,
                Some(line),
                format!("face index {raw} is out of range (the file defines {n} vertices)"),
            ));
        }
        if self.short_faces > 0 {
            self.notes.push(format!(
                "{} faces with fewer than 3 vertices skipped",
                self.short_faces
            ));
        }
        Ok(LoadedMesh {
            mesh: self.mesh,
            notes: self.notes,
        })
    }
}

/// Whitespace-separated words of a line, ending at a `#` comment. Hand-rolled
/// because the split/filter/take_while chain was the parser's main cost.
struct Words<'a>(&'a [u8]);

impl<'a> Iterator for Words<'a> {
    type Item = &'a [u8];

    fn next(&mut self) -> Option<&'a [u8]> {
        let start = self.0.iter().position(|b| !b.is_ascii_whitespace())?;
        let rest = &self.0[start..];
        if rest[0] == b'#' {
            self.0 = &[];
            return None;
        }
        let end = rest
            .iter()
            .position(|b| b.is_ascii_whitespace())
            .unwrap_or(rest.len());
        self.0 = &rest[end..];
        Some(&rest[..end])
    }
}

/// Clinger's fast path: when the decimal digits form an integer below 2^24 and
/// the power of ten is at most 10^10, both are exact in f32 and one IEEE division
/// gives the correctly rounded result, the same value `str::parse` returns.
/// Everything else (exponents, long mantissas, nan/inf) goes to `str::parse`.
fn parse_f32(word: &[u8]) -> Option<f32> {
    const POW10: [f32; 11] = [1.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10];
    let (negative, digits) = match word {
        [b'-', rest @ ..] => (true, rest),
        [b'+', rest @ ..] => (false, rest),
        _ => (false, word),
    };
    let (mut mantissa, mut decimals, mut seen_point, mut count) = (0u32, 0usize, false, 0usize);
    for &b in digits {
        match b {
            b'0'..=b'9' if mantissa < 1 << 24 => {
                mantissa = mantissa * 10 + (b - b'0') as u32;
                decimals += seen_point as usize;
                count += 1;
            }
            b'.' if !seen_point => seen_point = true,
            _ => return std::str::from_utf8(word).ok()?.parse().ok(),
        }
    }
    if count == 0 || mantissa >= 1 << 24 || decimals >= POW10.len() {
        return std::str::from_utf8(word).ok()?.parse().ok();
    }
    let value = mantissa as f32 / POW10[decimals];
    Some(if negative { -value } else { value })
}

/// A signed decimal face index; `None` on anything else or on i64 overflow.
fn parse_index(word: &[u8]) -> Option<i64> {
    let (negative, digits) = match word {
        [b'-', rest @ ..] => (true, rest),
        [b'+', rest @ ..] => (false, rest),
        _ => (false, word),
    };
    if digits.is_empty() {
        return None;
    }
    let mut value = 0i64;
    for &b in digits {
        if !b.is_ascii_digit() {
            return None;
        }
        value = value.checked_mul(10)?.checked_add((b - b'0') as i64)?;
    }
    Some(if negative { -value } else { value })
}

#[cfg(test)]
mod tests {
    use super::super::MeshErrorKind;
    use super::*;

    fn obj(s: &str) -> Result<LoadedMesh, MeshError> {
        let path = Path::new("/nonexistent/t.obj");
        load(s.as_bytes(), path, Budget::unlimited(path))
    }

    fn line_of(e: MeshError) -> Option<usize> {
        match e.kind {
            MeshErrorKind::Malformed { line, .. } => line,
            k => panic!("expected Malformed, got {k:?}"),
        }
    }

    #[test]
    fn index_forms_and_negative_indices() {
        let m = obj("v 0 0 0 1\nv 1 0 0 0.5 0.5 0.5\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1 2//1 3/1/1 4\nf -4 -2 -1\n")
            .unwrap()
            .mesh;
        assert_eq!(m.vertices.len(), 4);
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 2, 3]]);
    }

    #[test]
    fn groups_merge_and_extras_are_ignored() {
        let l = obj("mtllib missing.mtl\no a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3 # tri\ng b\nv 0 0 1\nl 1 4\np 4\ns off\nf 1 3 4\n")
            .unwrap();
        assert_eq!(l.mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        assert!(l.notes.iter().any(|n| n.contains("missing.mtl")));
    }

    #[test]
    fn forward_reference_is_allowed() {
        let m = obj("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n").unwrap().mesh;
        assert_eq!(m.triangles, vec![[0, 1, 2]]);
    }

    #[test]
    fn non_finite_coordinates_are_kept() {
        let m = obj("v nan 0 0\nv inf 0 0\nv 0 -inf 0\nf 1 2 3\n")
            .unwrap()
            .mesh;
        assert!(m.vertices[0].x.is_nan() && m.vertices[1].x.is_infinite());
    }

    #[test]
    fn malformed_lines_are_reported() {
        assert_eq!(
            line_of(obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n").unwrap_err()),
            Some(4)
        );
        assert_eq!(
            line_of(obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n").unwrap_err()),
            Some(4)
        );
        assert_eq!(line_of(obj("v 0 0 0\n\nf 1 -2 1\n").unwrap_err()), Some(3));
        assert_eq!(line_of(obj("v 0 0 0\nv 1 x 0\n").unwrap_err()), Some(2));
        assert_eq!(line_of(obj("v 0 0\n").unwrap_err()), Some(1));
        assert_eq!(line_of(obj("v 0 0 0\nf 1 a 1\n").unwrap_err()), Some(2));
        assert_eq!(
            line_of(obj("f 1 2 99999999999999999999\n").unwrap_err()),
            Some(1)
        );
        assert_eq!(line_of(obj("").unwrap_err()), None);
        assert_eq!(line_of(obj(" \n\n").unwrap_err()), None);
    }

    #[test]
    fn fast_float_path_matches_std() {
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        let mut words: Vec<String> = [
            "0", "-0", "1.", ".5", "-.25", "16777215", "16777216", "0.1", "123.456", "1e3", "NaN",
            "-inf", "007.50",
        ]
        .map(String::from)
        .to_vec();
        for _ in 0..20000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let digits = state % 100_000_000;
            let point = ((state >> 40) % 10) as usize;
            let s = format!("{digits:08}");
            words.push(format!(
                "{}{}.{}",
                if state >> 63 == 1 { "-" } else { "" },
                &s[..8 - point.min(8)],
                &s[8 - point.min(8)..]
            ));
        }
        for w in &words {
            let want: f32 = w.parse().unwrap();
            let got = parse_f32(w.as_bytes()).unwrap();
            assert!(
                got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                "{w}: {got} vs {want}"
            );
        }
        for bad in ["", "-", ".", "1..2", "1.2.3", "abc", "1,5"] {
            assert_eq!(
                parse_f32(bad.as_bytes()),
                bad.parse::<f32>().ok(),
                "{bad:?}"
            );
        }
    }

    #[test]
    fn binary_garbage_does_not_panic() {
        let junk: Vec<u8> = (0..4096u32)
            .map(|i| (i.wrapping_mul(2654435761) >> 13) as u8)
            .collect();
        let path = Path::new("junk.obj");
        let _ = load(&junk, path, Budget::unlimited(path));
    }
}
