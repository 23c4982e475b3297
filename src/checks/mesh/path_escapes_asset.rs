use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "M008",
    name: "path-escapes-asset",
    severity: Severity::Warning,
    summary: "A mesh path points outside the asset folder (`../../..`, an absolute path).",
    why: "The asset is not self-contained, so it breaks when copied; and a URDF from an untrusted source can make tools read arbitrary files (`../../../etc/passwd`). Under `--sandbox` such files are not read and this is an error.",
    example: "<mesh filename=\"../../../etc/passwd\"/>",
    fix: "Copy the mesh into the asset folder and reference it relatively, or use package://. The asset folder is --asset-root, else the folder above the URDF's.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    for (g, filename, span, resolved) in mesh_refs(asset) {
        let GeometrySource::Mesh { escapes: true, .. } = &g.source else {
            continue;
        };
        let Ok(path) = resolved else { continue };
        let (severity, tail) = if asset.sandbox {
            (Severity::Error, "; not read because of --sandbox")
        } else {
            (RULE.severity, "")
        };
        out.emit_with_severity(
            &RULE,
            severity,
            link_subject(asset, g.link),
            Some(span),
            format!(
                "mesh `{filename}` of link `{}` resolves to {}, outside the asset folder {}{tail}",
                link_name(asset, g.link),
                package::normalize(path).display(),
                asset.asset_root.display()
            ),
            Some(
                "keep meshes inside the asset folder; pass --asset-root if the folder is larger"
                    .to_string(),
            ),
        );
    }
}
