//! The parallel batch: a fixed set of worker threads pulling assets in turn.
//!
//! Each worker hashes, checks (or reuses a stored result, under `--resume`)
//! and renders one asset at a time, then drops it, so memory holds at most
//! `jobs` assets at once. Finished assets reach the caller's `on_done` on the
//! calling thread in completion order, each with its input index so outputs
//! can be put back in input order.

use super::hash;
use super::isolate::{self, Checker};
use super::record::Record;
use crate::pipeline::CheckOptions;
use crate::report::AssetReport;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

/// One asset to check, with its shard key.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Item {
    pub path: PathBuf,
    pub key: String,
}

pub struct BatchOptions {
    pub jobs: usize,
    pub timeout: Option<Duration>,
    pub check: Arc<CheckOptions>,
    /// Stored results by [`resume_key`] of the asset path in the record
    /// (`--resume`): reused when hash and config match. Relative paths are taken
    /// as given, so resume from the same working directory.
    pub prior: HashMap<String, Record>,
}

impl BatchOptions {
    pub fn new(check: CheckOptions) -> BatchOptions {
        BatchOptions {
            jobs: default_jobs(),
            timeout: None,
            check: Arc::new(check),
            prior: HashMap::new(),
        }
    }
}

pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// One finished asset.
pub struct Outcome {
    pub index: usize,
    pub record: Record,
    /// What `render` made of it.
    pub rendered: String,
    /// Taken from the stored results instead of checked.
    pub resumed: bool,
}

/// Checks `items` on `options.jobs` threads. `render` runs on the worker with
/// the full report (absent for resumed assets); `on_done` runs here.
pub fn run(
    items: &[Item],
    options: &BatchOptions,
    checker: &Checker,
    render: &(dyn Fn(&Record, Option<&AssetReport>) -> String + Sync),
    mut on_done: impl FnMut(Outcome),
) {
    let config = hash::config_fingerprint(&options.check);
    let next = AtomicUsize::new(0);
    let jobs = options.jobs.clamp(1, items.len().max(1));
    if jobs == 1 {
        // One at a time needs no worker, and a worker costs a large asset time:
        // glibc gives each thread an arena of its own, grown a page range at a time by
        // mprotect (8 % of `check --no-sweep` of a 100,000-link chain).
        for (index, item) in items.iter().enumerate() {
            on_done(one(index, item, options, checker, render, &config));
        }
        return;
    }
    let (tx, rx) = std::sync::mpsc::channel::<Outcome>();
    std::thread::scope(|s| {
        for w in 0..jobs {
            let tx = tx.clone();
            let (next, config) = (&next, &config);
            std::thread::Builder::new()
                .name(format!("articheck-worker-{w}"))
                .spawn_scoped(s, move || {
                    loop {
                        let index = next.fetch_add(1, Ordering::Relaxed);
                        let Some(item) = items.get(index) else { break };
                        let out = one(index, item, options, checker, render, config);
                        if tx.send(out).is_err() {
                            break;
                        }
                    }
                })
                .expect("cannot start a worker thread");
        }
        drop(tx);
        for out in rx {
            on_done(out);
        }
    });
}

/// The path as `--resume` compares it: `.` components dropped and `dir/..`
/// folded, so `./a/b.urdf`, `a/./b.urdf` and `a/c/../b.urdf` are one asset.
/// Lexical only (no symlinks followed), like the paths the records hold.
pub fn resume_key(path: &Path) -> String {
    use std::path::Component;
    let mut parts: Vec<Component> = Vec::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(parts.last(), Some(Component::Normal(_))) => {
                parts.pop();
            }
            c => parts.push(c),
        }
    }
    if parts.is_empty() {
        return ".".into();
    }
    parts
        .iter()
        .collect::<PathBuf>()
        .to_string_lossy()
        .into_owned()
}

fn one(
    index: usize,
    item: &Item,
    options: &BatchOptions,
    checker: &Checker,
    render: &(dyn Fn(&Record, Option<&AssetReport>) -> String + Sync),
    config: &str,
) -> Outcome {
    let h = hash::content_hash(&item.path, &options.check.load);
    let key = resume_key(&item.path);
    if let (Some(prev), Some(h)) = (options.prior.get(&key), &h)
        && prev.view.hash.as_deref() == Some(h.as_str())
        && prev.view.config.as_deref() == Some(config)
    {
        let record = prev.clone();
        let rendered = render(&record, None);
        return Outcome {
            index,
            record,
            rendered,
            resumed: true,
        };
    }
    let report = isolate::check_with(checker, &item.path, &options.check, options.timeout);
    let record = Record::from_report(report, h.as_deref(), config);
    let rendered = render(&record, record.report());
    Outcome {
        index,
        record,
        rendered,
        resumed: false,
    }
}

#[cfg(test)]
mod tests {
    use super::resume_key;
    use std::path::Path;

    #[test]
    fn resume_keys_fold_dot_components_only() {
        for p in ["a/b.urdf", "./a/b.urdf", "a/./b.urdf", "a/c/../b.urdf"] {
            assert_eq!(resume_key(Path::new(p)), "a/b.urdf", "{p}");
        }
        // A leading `..` cannot be folded lexically, and absolute paths stay absolute.
        assert_eq!(resume_key(Path::new("../x/y.urdf")), "../x/y.urdf");
        assert_eq!(resume_key(Path::new("/d/./e/../f.urdf")), "/d/f.urdf");
        assert_eq!(resume_key(Path::new("./")), ".");
    }
}
