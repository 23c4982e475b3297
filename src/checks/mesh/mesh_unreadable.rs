use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "M003",
    name: "mesh-unreadable",
    severity: Severity::Error,
    summary: "A mesh file exists but cannot be read or decoded (permissions, truncation, malformed data).",
    why: "The geometry is lost exactly as if the file were missing, but the cause is the file's content: a truncated upload, a bad export, a text file saved as binary.",
    example: "meshes/door.stl is 80 bytes long: a binary STL header with no triangle count",
    fix: "Re-export the mesh; the message gives the line or byte where decoding failed.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    for (g, filename, span, _) in mesh_refs(asset) {
        if let Some(Err(
            e @ MeshError {
                kind: MeshErrorKind::Unreadable(_) | MeshErrorKind::Malformed { .. },
                ..
            },
        )) = loaded(g)
        {
            out.emit(
                &RULE,
                link_subject(asset, g.link),
                Some(span),
                format!("{} cannot be read: {e}", mesh_label(asset, g, filename)),
                None,
            );
        }
    }
}
