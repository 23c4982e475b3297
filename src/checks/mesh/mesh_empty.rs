use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "M005",
    name: "mesh-empty",
    severity: Severity::Error,
    summary: "A mesh file loads but holds no triangles.",
    why: "A link whose mesh is empty has no geometry: collisions pass through it and renders show nothing. Usually an export of the wrong object or of points/lines only.",
    example: "an OBJ with vertices but no `f` lines",
    fix: "Re-export the mesh with its faces.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    for (g, filename, span, _) in mesh_refs(asset) {
        if let Some(Ok(m)) = loaded(g)
            && m.mesh.is_empty()
        {
            out.emit(
                &RULE,
                link_subject(asset, g.link),
                Some(span),
                format!("{} has no triangles", mesh_label(asset, g, filename)),
                None,
            );
        }
    }
}
