//! STL, binary and ASCII. Vertices are welded on the way in (STL repeats every
//! corner per facet) so that topology checks can see shared edges.
use super::weld::Welder;
use super::{Budget, LoadedMesh, MeshError, TriMesh};
use glam::Vec3;
use std::io::Read;
use std::path::Path;

const HEADER: usize = 80;
const RECORD: usize = 50;

/// Refuses a binary STL whose triangles are over the budget from its 84-byte
/// header and its length, before the file is read: its count is then a fact (the
/// records are all there), and a 10 M triangle file is 500 MB to read for nothing.
/// Anything else (ASCII, a length that does not match) is left to [`load`].
pub fn admit_from_header(path: &Path, budget: Budget) -> std::io::Result<Result<(), MeshError>> {
    let mut file = std::fs::File::open(path)?;
    let len = file.metadata()?.len();
    let mut head = Vec::with_capacity(HEADER + 4);
    file.by_ref()
        .take((HEADER + 4) as u64)
        .read_to_end(&mut head)?;
    Ok(match binary_count(&head) {
        Some(n) if exact_binary_size(n) == len => budget.admit(n as usize),
        _ => Ok(()),
    })
}

/// The length of a binary STL of `n` triangles.
fn exact_binary_size(n: u32) -> u64 {
    (HEADER + 4) as u64 + RECORD as u64 * n as u64
}

pub fn load(bytes: &[u8], path: &Path, budget: Budget) -> Result<LoadedMesh, MeshError> {
    if bytes.is_empty() {
        return Err(MeshError::malformed(path, None, "empty file"));
    }
    // The exact size match is the reliable signal: plenty of binary exporters
    // start their 80-byte header with "solid", so the keyword alone proves nothing.
    if let Some(n) = binary_count(bytes)
        && exact_binary_size(n) == bytes.len() as u64
    {
        budget.admit(n as usize)?;
        return Ok(read_binary(bytes, n as usize));
    }
    if looks_ascii(bytes) {
        return read_ascii(bytes, path, budget);
    }
    let Some(n) = binary_count(bytes) else {
        return Err(MeshError::malformed(
            path,
            None,
            format!(
                "binary STL truncated: {} bytes, shorter than the 84-byte header",
                bytes.len()
            ),
        ));
    };
    let need = HEADER + 4 + RECORD * n as usize;
    if bytes.len() < need {
        return Err(MeshError::malformed(
            path,
            None,
            format!(
                "binary STL truncated: header says {n} triangles ({need} bytes) but the file has {} bytes",
                bytes.len()
            ),
        ));
    }
    budget.admit(n as usize)?;
    let mut loaded = read_binary(bytes, n as usize);
    loaded.notes.push(format!(
        "binary STL has {} trailing bytes after its {n} triangles; ignored",
        bytes.len() - need
    ));
    Ok(loaded)
}

fn binary_count(bytes: &[u8]) -> Option<u32> {
    let count: [u8; 4] = bytes.get(HEADER..HEADER + 4)?.try_into().ok()?;
    Some(u32::from_le_bytes(count))
}

/// ASCII STL starts with "solid" and, unlike a binary header, is plain text throughout.
fn looks_ascii(bytes: &[u8]) -> bool {
    let start = bytes
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(bytes.len());
    let text = &bytes[start..];
    text.len() >= 5
        && text[..5].eq_ignore_ascii_case(b"solid")
        && text
            .iter()
            .take(4096)
            .all(|&b| b.is_ascii_graphic() || b.is_ascii_whitespace())
}

fn read_binary(bytes: &[u8], n: usize) -> LoadedMesh {
    let mut welder = Welder::with_capacity(n.min(1 << 24) / 2 + 3);
    let mut triangles = Vec::with_capacity(n);
    for record in bytes[HEADER + 4..].chunks_exact(RECORD).take(n) {
        // Bytes 0..12 are the facet normal, which we recompute from winding anyway.
        let mut corner = |k: usize| {
            let f = |j: usize| {
                let o = 12 + 12 * k + 4 * j;
                f32::from_le_bytes([record[o], record[o + 1], record[o + 2], record[o + 3]])
            };
            welder.insert(Vec3::new(f(0), f(1), f(2)))
        };
        let tri = [corner(0), corner(1), corner(2)];
        triangles.push(tri);
    }
    let mesh = TriMesh {
        vertices: welder.into_vertices(),
        triangles,
    };
    let notes = if n == 0 {
        vec!["binary STL declares zero triangles".to_string()]
    } else {
        Vec::new()
    };
    LoadedMesh { mesh, notes }
}

fn read_ascii(bytes: &[u8], path: &Path, budget: Budget) -> Result<LoadedMesh, MeshError> {
    let mut welder = Welder::with_capacity(bytes.len() / 64);
    let mut triangles = Vec::new();
    let mut polygon: Vec<u32> = Vec::with_capacity(3);
    let mut notes = Vec::new();
    let mut oversized = 0usize;
    let mut ended = false;
    for (i, line) in bytes.split(|&b| b == b'\n').enumerate() {
        let line_no = i + 1;
        let mut words = line
            .split(|b| b.is_ascii_whitespace())
            .filter(|w| !w.is_empty());
        let Some(keyword) = words.next() else {
            continue;
        };
        match keyword.to_ascii_lowercase().as_slice() {
            b"vertex" => {
                let mut c = [0f32; 3];
                for slot in &mut c {
                    *slot = parse_f32(words.next(), line_no, path)?;
                }
                polygon.push(welder.insert(Vec3::from_array(c)));
            }
            b"endloop" => {
                if polygon.len() < 3 {
                    return Err(MeshError::malformed(
                        path,
                        Some(line_no),
                        format!(
                            "facet loop has {} vertices, needs at least 3",
                            polygon.len()
                        ),
                    ));
                }
                if polygon.len() > 3 {
                    oversized += 1;
                }
                budget.admit(triangles.len() + polygon.len() - 2)?;
                // Some writers emit planar polygons; a fan keeps them usable.
                for k in 1..polygon.len() - 1 {
                    triangles.push([polygon[0], polygon[k], polygon[k + 1]]);
                }
                polygon.clear();
            }
            b"endsolid" => ended = true,
            b"solid" | b"facet" | b"outer" | b"endfacet" => {}
            other => {
                return Err(MeshError::malformed(
                    path,
                    Some(line_no),
                    format!(
                        "unexpected keyword {:?} in ASCII STL",
                        String::from_utf8_lossy(other)
                    ),
                ));
            }
        }
    }
    if !polygon.is_empty() {
        return Err(MeshError::malformed(
            path,
            None,
            "ASCII STL ends inside a facet loop (missing endloop)",
        ));
    }
    if oversized > 0 {
        notes.push(format!(
            "{oversized} ASCII STL facets had more than 3 vertices; fan-triangulated"
        ));
    }
    match (triangles.is_empty(), ended) {
        // Text that merely begins with "solid" (or a cut-off file) is not an empty mesh.
        (true, false) => {
            return Err(MeshError::malformed(
                path,
                None,
                "ASCII STL has no facets and no endsolid",
            ));
        }
        (true, true) => notes.push("ASCII STL contains no facets".to_string()),
        (false, false) => notes.push("ASCII STL lacks endsolid (truncated?)".to_string()),
        (false, true) => {}
    }
    let mesh = TriMesh {
        vertices: welder.into_vertices(),
        triangles,
    };
    Ok(LoadedMesh { mesh, notes })
}

fn parse_f32(word: Option<&[u8]>, line: usize, path: &Path) -> Result<f32, MeshError> {
    let word =
        word.ok_or_else(|| MeshError::malformed(path, Some(line), "vertex needs 3 coordinates"))?;
    std::str::from_utf8(word)
        .ok()
        .and_then(|s| s.parse().ok())
        .ok_or_else(|| {
            MeshError::malformed(
                path,
                Some(line),
                format!("not a number: {:?}", String::from_utf8_lossy(word)),
            )
        })
}

#[cfg(test)]
mod tests {
    use super::super::MeshErrorKind;
    use super::*;

    fn p() -> &'static Path {
        Path::new("t.stl")
    }

    fn load(bytes: &[u8], path: &Path) -> Result<LoadedMesh, MeshError> {
        super::load(bytes, path, Budget::unlimited(path))
    }

    pub(crate) fn binary(tris: &[[[f32; 3]; 3]], header: &[u8]) -> Vec<u8> {
        let mut out = vec![0u8; HEADER];
        out[..header.len()].copy_from_slice(header);
        out.extend_from_slice(&(tris.len() as u32).to_le_bytes());
        for t in tris {
            out.extend_from_slice(&[0u8; 12]);
            for c in t {
                for x in c {
                    out.extend_from_slice(&x.to_le_bytes());
                }
            }
            out.extend_from_slice(&[0, 0]);
        }
        out
    }

    #[test]
    fn binary_starting_with_solid_is_binary() {
        let t = [
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            [[-0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]],
        ];
        let m = load(&binary(&t, b"solid but really binary"), p())
            .unwrap()
            .mesh;
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 1]]);
        assert_eq!(m.vertices.len(), 3);
    }

    #[test]
    fn ascii_with_nan_is_kept() {
        let s = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 nan\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n";
        let m = load(s.as_bytes(), p()).unwrap().mesh;
        assert_eq!(m.triangles.len(), 1);
        assert!(m.vertices[1].z.is_nan());
    }

    #[test]
    fn ascii_errors_carry_line() {
        let s = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 zero 0\n";
        let e = load(s.as_bytes(), p()).unwrap_err();
        assert!(
            matches!(e.kind, MeshErrorKind::Malformed { line: Some(5), .. }),
            "{e}"
        );
    }

    /// The budget stops an ASCII file at the facet that passes it, and a binary
    /// one before its first record; at the budget exactly, both read whole.
    #[test]
    fn budget_stops_both_forms() {
        let facet = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
        let ascii = format!("solid x\n{}endsolid x\n", facet.repeat(3));
        let t = [[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]; 3];
        let binary = binary(&t, b"");
        for bytes in [ascii.as_bytes(), &binary[..]] {
            let within = |max| super::load(bytes, p(), Budget { path: p(), max });
            assert_eq!(within(3).unwrap().mesh.triangle_count(), 3);
            let e = within(2).unwrap_err();
            assert_eq!(e.kind, MeshErrorKind::OverBudget { read: 3, max: 2 }, "{e}");
        }
    }

    #[test]
    fn truncated_and_tiny_inputs() {
        let t = [[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]];
        let mut b = binary(&t, b"");
        b.truncate(b.len() - 7);
        for input in [&b[..], &b[..50], &[0u8][..], &[][..]] {
            let e = load(input, p()).unwrap_err();
            assert!(
                matches!(e.kind, MeshErrorKind::Malformed { line: None, .. }),
                "{e}"
            );
        }
    }
}
