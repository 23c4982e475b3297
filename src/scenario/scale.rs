//! Large kinematic trees for testing that every stage stays near-linear in the number
//! of links: a single chain (deep) and a flat star (wide). Scene-scale URDFs, cable and
//! chain models, and multi-object scenes exported as one robot look like these.
//!
//! Written as text directly, since the builder's per-link bookkeeping is not what is
//! being measured. Every link carries a box collision and a mass, every joint is a
//! revolute one with limits, so the static checks have nothing to report.

use std::fmt::Write;

/// `links` links in one chain, each a 0.1 m box hanging 0.12 m below its parent.
pub fn chain(links: usize) -> String {
    tree(links, |i| i.checked_sub(1), |_| [0.0, 0.0, -0.12])
}

/// One base link and `links - 1` children hung from it side by side.
pub fn star(links: usize) -> String {
    tree(
        links,
        |i| (i > 0).then_some(0),
        |i| [0.12 * i as f64, 0.0, 0.0],
    )
}

fn tree(
    links: usize,
    parent: impl Fn(usize) -> Option<usize>,
    origin: impl Fn(usize) -> [f64; 3],
) -> String {
    let mut s = String::with_capacity(links * 700);
    s.push_str("<?xml version=\"1.0\"?>\n<robot name=\"scale\">\n");
    for i in 0..links {
        let _ = writeln!(
            s,
            "  <link name=\"l{i}\">\n    <inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial>\n    <collision><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision>\n  </link>"
        );
        if let Some(p) = parent(i) {
            let [x, y, z] = origin(i);
            let _ = writeln!(
                s,
                "  <joint name=\"j{i}\" type=\"revolute\">\n    <parent link=\"l{p}\"/><child link=\"l{i}\"/>\n    <origin xyz=\"{x} {y} {z}\"/><axis xyz=\"0 1 0\"/>\n    <limit lower=\"-0.1\" upper=\"0.1\" effort=\"10\" velocity=\"1\"/>\n  </joint>",
            );
        }
    }
    s.push_str("</robot>\n");
    s
}

/// Writes `out/<kind>_<links>/<kind>_<links>.urdf` for kind `chain` or `star`.
pub fn write(
    kind: &str,
    links: usize,
    out: &std::path::Path,
) -> Result<std::path::PathBuf, String> {
    let text = match kind {
        "chain" => chain(links),
        "star" => star(links),
        other => return Err(format!("`{other}` is not a scale scenario (chain, star)")),
    };
    let dir = out.join(format!("{kind}_{links}"));
    let path = dir.join(format!("{kind}_{links}.urdf"));
    std::fs::create_dir_all(&dir)
        .and_then(|()| std::fs::write(&path, text))
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(path)
}
