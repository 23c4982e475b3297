//! README.md's list of checks is generated from the rules themselves and kept in
//! sync here (`UPDATE_README=1 cargo test --test readme` rewrites it); `explain`
//! prints every rule's doc.

use articheck::rules;
use std::path::PathBuf;
use std::process::Command;

const START: &str = "<!-- checks:start -->";
const END: &str = "<!-- checks:end -->";

fn table() -> String {
    let mut s = String::from("| code | name | severity | summary |\n|---|---|---|---|\n");
    for r in rules::all_rules() {
        let cell = |t: &str| code_tags(&t.replace('|', "\\|").replace('\n', " "));
        s.push_str(&format!(
            "| {} | `{}` | {} | {} |\n",
            r.code,
            r.name,
            r.severity.name(),
            cell(r.summary)
        ));
    }
    s
}

/// `<robot>` would be read as HTML by markdown renderers: show it as code.
fn code_tags(t: &str) -> String {
    let mut out = String::new();
    let mut rest = t;
    while let Some(i) = rest.find('<') {
        let Some(j) = rest[i..].find('>') else { break };
        out.push_str(&rest[..i]);
        out.push('`');
        out.push_str(&rest[i..i + j + 1]);
        out.push('`');
        rest = &rest[i + j + 1..];
    }
    out.push_str(rest);
    out
}

#[test]
fn readme_check_list_matches_the_registry() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("README.md");
    let text = std::fs::read_to_string(&path).expect("README.md at the repo root");
    let (Some(a), Some(b)) = (text.find(START), text.find(END)) else {
        panic!("README.md lacks the {START} ... {END} markers around the list of checks");
    };
    assert!(a < b, "markers out of order");
    let current = text[a + START.len()..b].trim();
    let want = table();
    if current == want.trim() {
        return;
    }
    if std::env::var_os("UPDATE_README").is_some_and(|v| v == "1") {
        let new = format!("{}{START}\n{want}{}", &text[..a], &text[b..]);
        std::fs::write(&path, new).unwrap();
        return;
    }
    panic!(
        "README.md's list of checks is out of sync with the registry; rerun with UPDATE_README=1 \
         or paste this between the markers:\n\n{want}"
    );
}

#[test]
fn explain_prints_every_rules_doc() {
    let bin = env!("CARGO_BIN_EXE_articheck");
    for r in rules::all_rules() {
        for key in [
            r.code.to_string(),
            r.name.to_string(),
            r.code.to_lowercase(),
        ] {
            let out = Command::new(bin).args(["explain", &key]).output().unwrap();
            assert_eq!(out.status.code(), Some(0), "explain {key}");
            let text = String::from_utf8(out.stdout).unwrap();
            assert_eq!(text, r.explain(), "explain {key}");
            for part in [r.code, r.name, r.summary, r.why, r.fix] {
                assert!(text.contains(part), "explain {key} lacks {part:?}");
            }
        }
    }
    let out = Command::new(bin).args(["explain"]).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    let list = String::from_utf8(out.stdout).unwrap();
    assert_eq!(list.lines().count(), rules::all_rules().len());
}

#[test]
fn explain_unknown_code_exits_2() {
    let out = Command::new(env!("CARGO_BIN_EXE_articheck"))
        .args(["explain", "NOPE"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("NOPE"));
    assert!(out.stdout.is_empty());
}
