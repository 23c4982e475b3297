//! `scenarios/` is exactly what `articheck gen defaults` writes, so the bundled
//! demo and its truth files never drift from the generator.

use std::path::Path;

fn files(root: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            if e.path().is_dir() {
                stack.push(e.path());
            } else {
                out.push(e.path().strip_prefix(root).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn bundled_scenarios_match_the_generator() {
    let dir = tempfile::tempdir().unwrap();
    articheck::scenario::generate("defaults", dir.path(), 0).unwrap();
    let bundled = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    assert_eq!(
        files(&bundled),
        files(dir.path()),
        "regenerate with `articheck gen defaults --out scenarios`"
    );
    for f in files(dir.path()) {
        assert_eq!(
            std::fs::read(bundled.join(&f)).unwrap(),
            std::fs::read(dir.path().join(&f)).unwrap(),
            "{} differs; regenerate with `articheck gen defaults --out scenarios`",
            f.display()
        );
    }
}
