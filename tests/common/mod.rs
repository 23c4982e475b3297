//! Shared helpers for integration tests.
use std::path::PathBuf;

/// The shared real-asset corpus (`../shared/assets` from the repo root), if present.
///
/// Absent corpus: the caller should skip, after the clear message printed here,
/// except on CI (`CI=true`), where a missing corpus means a broken setup and panics.
pub fn shared_assets() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/assets");
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!(
            "shared assets not found at {} (required when CI=true)",
            dir.display()
        );
    }
    eprintln!(
        "SKIP: shared assets not found at {}; real-asset tests not run",
        dir.display()
    );
    None
}
