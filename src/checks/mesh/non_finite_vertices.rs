use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "M007",
    name: "non-finite-vertices",
    severity: Severity::Error,
    summary: "A mesh has vertices with NaN or infinite coordinates.",
    why: "Bounding volumes become NaN, so collision detection and rendering fail for the whole mesh, sometimes the whole scene.",
    example: "v nan 0.0 1.0",
    fix: "Re-export the mesh; NaN coordinates usually come from a division by zero in the exporter (normalising a zero-length vector).",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    for (g, filename, span, _) in mesh_refs(asset) {
        let Some(Ok(m)) = loaded(g) else { continue };
        let n = m.mesh.vertices.iter().filter(|v| !v.is_finite()).count();
        if n > 0 {
            out.emit(
                &RULE,
                link_subject(asset, g.link),
                Some(span),
                format!(
                    "{} has {n} non-finite vertex coordinate(s)",
                    mesh_label(asset, g, filename)
                ),
                Some("triangles using them are ignored by the sweep".to_string()),
            );
        }
    }
}
