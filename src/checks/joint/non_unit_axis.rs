use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "J007",
    name: "non-unit-axis",
    severity: Severity::Warning,
    summary: "A joint axis does not have unit length.",
    why: "Tools disagree on what it means. KDL (robot_state_publisher, MoveIt) and MuJoCo normalise it; yourdfpy, PyBullet and SAPIEN move |axis|·q (measured for `0 0 0.1` at q = 1: PyBullet 3.2.7 and yourdfpy 0.0.60 put the child at 0.1, MuJoCo 4.0.1 at 1.0; SAPIEN not measured), so a prismatic axis `0 0 0.1` with upper 0.88 travels 0.88 in one tool and 0.088 in another. articheck normalises, like the URDF spec's 'normalized' wording and KDL.",
    example: "<axis xyz=\"0 0 0.1\"/>",
    fix: "Write the unit vector (here `0 0 1`) and, if the shorter travel was intended, scale the limits instead.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for j in robot.joints.iter().filter(|j| j.kind.is_single_dof()) {
        let n = j.axis.length();
        if j.unit_axis().is_none() || (n - 1.0).abs() <= 1e-6 {
            continue;
        }
        let u = j.axis / n;
        let unit = if j.kind == JointType::Prismatic {
            ""
        } else {
            " rad"
        };
        let travel = match j.declared_limits() {
            Some((lo, hi)) if j.kind.needs_limits() => format!(
                "; articheck moves along the unit axis ({:.4} {:.4} {:.4}), so the range [{lo}, {hi}] is {lo}..{hi}{unit} of travel, whereas tools that do not normalise (yourdfpy, PyBullet) move {:.4}..{:.4}{unit}",
                u.x,
                u.y,
                u.z,
                lo * n,
                hi * n
            ),
            _ => format!(
                "; articheck moves along the unit axis ({:.4} {:.4} {:.4})",
                u.x, u.y, u.z
            ),
        };
        out.emit(
            &RULE,
            Subject::Joint(j.name.clone()),
            j.axis_span.or(Some(j.span)),
            format!("joint `{}` has an axis of length {n:.4}{travel}", j.name),
            Some(format!("write xyz=\"{:.6} {:.6} {:.6}\"", u.x, u.y, u.z)),
        );
    }
}
