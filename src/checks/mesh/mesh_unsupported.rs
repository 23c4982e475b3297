use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "M004",
    name: "mesh-unsupported",
    severity: Severity::Error,
    summary: "A mesh is in a format articheck does not read (it reads OBJ, STL, COLLADA .dae, glTF .gltf/.glb).",
    why: "The link's geometry cannot be checked; many simulators support even fewer formats (MuJoCo: STL/OBJ/MSH), so the asset is likely not portable.",
    example: "<mesh filename=\"meshes/door.fbx\"/>",
    fix: "Convert the mesh to OBJ, STL, DAE or GLB.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    for (g, filename, span, _) in mesh_refs(asset) {
        if let Some(Err(MeshError {
            kind: MeshErrorKind::Unsupported(reason),
            ..
        })) = loaded(g)
        {
            out.emit(
                &RULE,
                link_subject(asset, g.link),
                Some(span),
                format!("{}: {reason}", mesh_label(asset, g, filename)),
                Some("convert it to OBJ, STL, DAE or GLB".to_string()),
            );
        }
    }
}
