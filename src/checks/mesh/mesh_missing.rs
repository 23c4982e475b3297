use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "M002",
    name: "mesh-missing",
    severity: Severity::Error,
    summary: "A referenced mesh file does not exist.",
    why: "The link has no geometry: it is invisible and, for collision meshes, passes through everything. Some tools fail, others drop the geometry silently.",
    example: "<mesh filename=\"meshes/door.obj\"/>   <!-- meshes/door.obj is not there -->",
    fix: "Ship the file with the URDF, or correct the path (check case: file systems on Linux are case-sensitive).",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    for (g, filename, span, resolved) in mesh_refs(asset) {
        if let (
            Ok(path),
            Some(Err(MeshError {
                kind: MeshErrorKind::NotFound,
                ..
            })),
        ) = (resolved, loaded(g))
        {
            out.emit(
                &RULE,
                link_subject(asset, g.link),
                Some(span),
                format!(
                    "{} not found at {}",
                    mesh_label(asset, g, filename),
                    path.display()
                ),
                case_hint(path),
            );
        }
    }
}

fn case_hint(path: &std::path::Path) -> Option<String> {
    let dir = path.parent()?;
    let name = path.file_name()?.to_str()?.to_lowercase();
    std::fs::read_dir(dir).ok()?.flatten().find_map(|e| {
        let n = e.file_name().to_string_lossy().into_owned();
        (n.to_lowercase() == name)
            .then(|| format!("a file named `{n}` exists there: the case differs"))
    })
}
