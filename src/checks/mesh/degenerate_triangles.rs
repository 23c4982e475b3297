use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "M006",
    name: "degenerate-triangles",
    severity: Severity::Warning,
    summary: "A mesh has triangles with zero area (repeated vertices or collinear corners).",
    why: "They have no normal: collision libraries skip or mis-handle them (parry's default flags delete them, changing the mesh), inertia from the mesh is off, and they often mark a broken export.",
    example: "f 1 1 2   <!-- a triangle using vertex 1 twice -->",
    fix: "Clean the mesh (e.g. Blender: Merge by Distance, Delete Loose / Degenerate Dissolve).",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    for (g, filename, span, _) in mesh_refs(asset) {
        let Some(Ok(m)) = loaded(g) else { continue };
        let n = count_degenerate(&m.mesh);
        if n > 0 {
            out.emit(
                &RULE,
                link_subject(asset, g.link),
                Some(span),
                format!(
                    "{} has {n} degenerate triangle(s) of {}",
                    mesh_label(asset, g, filename),
                    m.mesh.triangle_count()
                ),
                None,
            );
        }
    }
}

/// Zero-area triangles: repeated indices, or an area below f32 resolution relative
/// to the longest edge (collinear corners).
pub fn count_degenerate(mesh: &TriMesh) -> usize {
    (0..mesh.triangles.len())
        .filter(|&i| {
            let t = mesh.triangles[i];
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                return true;
            }
            let Some([a, b, c]) = mesh.corners(i) else {
                return true;
            };
            if ![a, b, c].iter().all(|v| v.is_finite()) {
                return false; // counted by M007
            }
            let longest = (b - a)
                .length_squared()
                .max((c - b).length_squared())
                .max((a - c).length_squared());
            let twice_area = (b - a).cross(c - a).length();
            twice_area <= longest * 1e-7 || longest == 0.0
        })
        .count()
}
