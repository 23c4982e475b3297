//! Adjacent links as MoveIt's setup assistant defines them (its "Adjacent"
//! reason for disabling a collision pair): links joined by a joint, where a link
//! without geometry is bridged, so its neighbours count as joined to each other.
//!
//! Robot descriptions give neighbouring links collision hulls that overlap
//! around the joint and grow into each other as it turns; MoveIt, PyBullet and
//! Genesis ignore those pairs by default. `check --skip-adjacent` does too.

use crate::model::Kinematics;
use std::collections::HashSet;

/// Unordered pairs `(a, b)`, `a < b`, of adjacent links that both have geometry.
pub fn adjacent_pairs(
    kin: &Kinematics,
    has_geometry: &dyn Fn(usize) -> bool,
) -> HashSet<(usize, usize)> {
    let n = kin.link_names.len();
    let mut neighbours: Vec<HashSet<usize>> = vec![HashSet::new(); n];
    for j in kin.joints.iter().flatten() {
        if j.parent != j.child && j.parent < n && j.child < n {
            neighbours[j.parent].insert(j.child);
            neighbours[j.child].insert(j.parent);
        }
    }
    // Bridge every geometry-less link: its neighbours become each other's.
    for l in (0..n).filter(|&l| !has_geometry(l)) {
        let around: Vec<usize> = neighbours[l].iter().copied().collect();
        for &a in &around {
            neighbours[a].remove(&l);
            for &b in &around {
                if a != b {
                    neighbours[a].insert(b);
                }
            }
        }
        neighbours[l].clear();
    }
    let mut out = HashSet::new();
    for (a, around) in neighbours.iter().enumerate() {
        for &b in around {
            if has_geometry(a) && has_geometry(b) {
                out.insert((a.min(b), a.max(b)));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::urdf::parse;

    #[test]
    fn geometry_less_links_are_bridged() {
        // base - (mount, no geometry) - arm - hand; base also holds a sensor.
        let text = r#"<robot name="r">
          <link name="base"/><link name="mount"/><link name="arm"/><link name="hand"/><link name="sensor"/>
          <joint name="m" type="fixed"><parent link="base"/><child link="mount"/></joint>
          <joint name="a" type="revolute"><parent link="mount"/><child link="arm"/><axis xyz="0 0 1"/><limit lower="-1" upper="1"/></joint>
          <joint name="h" type="revolute"><parent link="arm"/><child link="hand"/><axis xyz="0 0 1"/><limit lower="-1" upper="1"/></joint>
          <joint name="s" type="fixed"><parent link="base"/><child link="sensor"/></joint>
        </robot>"#;
        let kin = Kinematics::build(&parse(text).0.unwrap());
        let id = |n: &str| kin.link_index[n];
        let pairs = adjacent_pairs(&kin, &|l| kin.link_names[l] != "mount");
        let key = |a: &str, b: &str| (id(a).min(id(b)), id(a).max(id(b)));
        let want: HashSet<_> = [
            key("base", "arm"),
            key("arm", "hand"),
            key("base", "sensor"),
        ]
        .into_iter()
        .collect();
        assert_eq!(pairs, want);
    }
}
