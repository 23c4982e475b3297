use crate::checks::prelude::*;
use std::collections::{HashMap, HashSet};

pub static RULE: Rule = Rule {
    code: "J009",
    name: "mimic-loop",
    severity: Severity::Error,
    summary: "Mimic joints follow each other in a cycle.",
    why: "No joint in the cycle is free to drive the others, so the values are undefined; solvers that resolve mimic chains recursively can hang.",
    example: "<joint name=\"a\" ...><mimic joint=\"b\"/></joint>\n<joint name=\"b\" ...><mimic joint=\"a\"/></joint>",
    fix: "Remove <mimic> from the joint that should drive the others.",
};

pub fn run(asset: &Asset, out: &mut Sink) {
    let Some(robot) = &asset.robot else { return };
    // Each joint follows at most one leader (the first joint of that name decides),
    // so a walk ends at a joint that mimics nothing, at one an earlier walk settled,
    // or on a loop it is the first to reach: each joint is visited once.
    let mut leader: HashMap<&str, &str> = HashMap::new();
    for j in &robot.joints {
        if let Some(m) = &j.mimic {
            leader.entry(j.name.as_str()).or_insert(m.joint.as_str());
        }
    }
    // Names of joints that exist but mimic nothing end a walk too.
    for j in &robot.joints {
        leader.entry(j.name.as_str()).or_insert("");
    }
    let mut settled: HashSet<&str> = HashSet::new();
    for j in robot
        .joints
        .iter()
        .filter(|j| j.mimic.as_ref().is_some_and(|m| m.joint != j.name))
    {
        let mut chain = vec![j.name.as_str()];
        let mut on_chain: HashMap<&str, usize> = HashMap::from([(j.name.as_str(), 0)]);
        let mut cur = j.name.as_str();
        while !settled.contains(cur) {
            crate::work::steps(1);
            let Some(&next) = leader.get(cur).filter(|n| !n.is_empty()) else {
                break;
            };
            if !leader.contains_key(next) {
                break; // an unknown joint: J008's finding
            }
            if let Some(&pos) = on_chain.get(next) {
                let text = arrow_path(chain[pos..].iter());
                out.emit(
                    &RULE,
                    Subject::Joint(j.name.clone()),
                    j.mimic.as_ref().map(|m| m.span),
                    format!("mimic joints form a loop: {text} -> `{next}`"),
                    Some("the joints on the loop are held at their reference value".to_string()),
                );
                break;
            }
            on_chain.insert(next, chain.len());
            chain.push(next);
            cur = next;
        }
        settled.extend(chain);
    }
}
