use crate::checks::prelude::*;

pub static RULE: Rule = Rule {
    code: "J010",
    name: "continuous-with-limits",
    severity: Severity::Info,
    summary: "A continuous joint carries lower/upper limits, which URDF ignores for this type.",
    why: "Readers differ: most ignore the bounds, some (older urdf-rs users, custom loaders) apply them, so a wheel may be locked in one tool and free in another. articheck sweeps one full turn each way.",
    example: "<joint name=\"wheel\" type=\"continuous\">...<limit lower=\"0\" upper=\"0\" effort=\"1\" velocity=\"1\"/></joint>",
    fix: "Drop lower/upper from the <limit> (keep effort/velocity), or make the joint revolute if the bounds are real.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    for j in robot
        .joints
        .iter()
        .filter(|j| j.kind == JointType::Continuous)
    {
        if let Some(l) = j
            .limit
            .as_ref()
            .filter(|l| l.lower.is_some() || l.upper.is_some())
        {
            out.emit(
                &RULE,
                Subject::Joint(j.name.clone()),
                Some(l.span),
                format!(
                    "continuous joint `{}` declares lower/upper [{}, {}], which are ignored",
                    j.name,
                    l.lower.unwrap_or(0.0),
                    l.upper.unwrap_or(0.0)
                ),
                None,
            );
        }
    }
}
