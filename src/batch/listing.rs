//! What a batch runs over: the command line's paths and `--from-list` files,
//! expanded to URDFs with their shard keys.

use super::runner::Item;
use std::path::{Path, PathBuf};

/// Reads a manifest: one path per line, `#` starts a comment, blank lines
/// ignored. Relative paths are taken relative to the manifest's folder.
pub fn read_list(list: &Path) -> Result<Vec<PathBuf>, String> {
    let text = std::fs::read_to_string(list).map_err(|e| format!("{}: {e}", list.display()))?;
    let base = list.parent().unwrap_or(Path::new(""));
    Ok(text
        .lines()
        .map(|l| l.split_once('#').map_or(l, |(a, _)| a).trim())
        .filter(|l| !l.is_empty())
        .map(|l| {
            let p = Path::new(l);
            if p.is_absolute() {
                p.to_path_buf()
            } else {
                base.join(p)
            }
        })
        .collect())
}

/// Expands `paths` (directories recursively, sorted) into items. A URDF found
/// under a directory is keyed by its path relative to that directory; a file
/// given directly by its path as given. Duplicates are dropped (first kept).
pub fn collect(paths: &[PathBuf]) -> Result<Vec<Item>, String> {
    let mut out = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for p in paths {
        let root = std::fs::metadata(p)
            .map_err(|e| format!("{}: {e}", p.display()))?
            .is_dir();
        for f in crate::pipeline::collect_urdfs(std::slice::from_ref(p))? {
            let key = super::shard::key(&f, root.then_some(p.as_path()));
            if seen.insert(f.clone()) {
                out.push(Item { path: f, key });
            }
        }
    }
    Ok(out)
}
