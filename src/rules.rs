//! Every rule of every stage, in report order: the static checks, then the sweep's.
//! It sits above the stages so that none of them has to know the others; `explain`,
//! the README table, SARIF and JUnit read the list from here.

use crate::diagnostic::Rule;

pub fn all_rules() -> Vec<&'static Rule> {
    crate::checks::REGISTRY
        .iter()
        .map(|c| c.rule)
        .chain(crate::sweep::rules::ALL.iter().copied())
        .chain(crate::snap::rules::ALL.iter().copied())
        .chain(crate::sim::rules::ALL.iter().copied())
        .collect()
}

/// A rule by code (`J004`) or name (`reference-outside-limits`), case-insensitive.
pub fn find_rule(key: &str) -> Option<&'static Rule> {
    all_rules()
        .into_iter()
        .find(|r| r.code.eq_ignore_ascii_case(key) || r.name.eq_ignore_ascii_case(key))
}
