use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "M009",
    name: "implausible-units",
    severity: Severity::Warning,
    summary: "A mesh is about 1000× (or 1/1000×) the size of the rest of the asset, or the whole asset is implausibly large or small: a units mix-up.",
    why: "CAD exports are often in millimetres while URDF is in metres. A mesh 1000× too large swallows the scene, breaks collision checks and makes inertia absurd; simulators do not warn.",
    example: "<mesh filename=\"handle_mm.stl\"/>   <!-- 120 units long in a 0.8 m cabinet -->",
    fix: "Add scale=\"0.001 0.001 0.001\" to the <mesh> (or re-export in metres).",
};

/// Ratio to the median sibling size above which a mesh is reported (a mm/m slip is
/// 1000×; 100× leaves room for genuinely small parts like screws next to bodies).
const SIBLING_RATIO: f64 = 100.0;

pub fn run(asset: &Asset, out: &mut Sink) {
    let sized: Vec<(&LinkGeometry, f64)> = asset
        .geometry
        .iter()
        .filter_map(|g| {
            g.mesh
                .as_ref()
                .and_then(|m| m.aabb())
                .map(|(lo, hi)| (g, (hi - lo).length() as f64))
        })
        .filter(|(_, d)| *d > 0.0)
        .collect();
    if sized.len() >= 3 {
        let mut sizes: Vec<f64> = sized.iter().map(|(_, d)| *d).collect();
        sizes.sort_by(f64::total_cmp);
        let median = sizes[sizes.len() / 2];
        // URDF primitives are metres by definition, so a tiny <box> is a placeholder,
        // not a units slip: they count towards the median but are not reported.
        for (g, d) in sized
            .iter()
            .filter(|(g, _)| matches!(g.source, GeometrySource::Mesh { .. }))
        {
            let ratio = d / median;
            if ratio >= SIBLING_RATIO || ratio <= 1.0 / SIBLING_RATIO {
                let (dir, scale) = if ratio > 1.0 {
                    ("larger", "0.001")
                } else {
                    ("smaller", "1000")
                };
                out.emit(&RULE, link_subject(asset, g.link), Some(g.span), format!("{} geometry of link `{}` is {:.0}× {dir} than the median of the asset's meshes ({d:.4} vs {median:.4} across); mixed units?", role_name(g.role), link_name(asset, g.link), if ratio > 1.0 { ratio } else { 1.0 / ratio }), Some(format!("if it is in the wrong unit, add scale=\"{scale} {scale} {scale}\"")));
            }
        }
    }
    if let Some(d) = asset_extent(asset)
        && !(0.005..=100.0).contains(&d)
    {
        let guess = if d > 100.0 {
            "millimetres (scale 0.001)"
        } else {
            "kilometres or a wrong scale"
        };
        out.emit(&RULE, Subject::Robot, None, format!("the asset is {d:.4} m across at rest; URDF lengths are metres, so it looks like {guess}"), None);
    }
}

fn asset_extent(asset: &Asset) -> Option<f64> {
    let kin = asset.kinematics.as_ref()?;
    let (q, _) = kin.reference();
    let (lo, hi) = asset.posed_bounds(&kin.link_poses(&q))?;
    Some((hi - lo).length())
}
