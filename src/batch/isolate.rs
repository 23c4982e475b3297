//! One bad asset never stops a batch: panics are caught and timeouts abandoned.
//!
//! A panic while checking an asset becomes a `status: error` report whose
//! message is `panic: <message> at <file>:<line>`; the default panic hook is
//! kept quiet for those (other threads' panics print as usual).
//!
//! With a timeout each asset runs on a thread of its own; when it has not
//! finished in time the batch records `timeout after N s` and moves on. Rust
//! cannot kill a thread, so a stuck check keeps its thread (and its CPU and
//! memory) until the process exits: the batch finishes, but many hanging
//! assets in one run slow the rest down.
//!
//! Fault injection, for tests: [`check_with`] takes the check function, so a
//! test can pass one that panics or hangs for chosen paths. The CLI honours
//! `ARTICHECK_FAULT=panic:SUBSTR,hang:SUBSTR` only when built with the cargo
//! feature `fault-injection` (off by default, so it cannot trigger in a
//! release build).

use crate::pipeline::CheckOptions;
use crate::report::AssetReport;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

/// The function that checks one asset (normally [`crate::pipeline::check_file`]).
pub type Checker = Arc<dyn Fn(&Path, &CheckOptions) -> AssetReport + Send + Sync>;

/// The production checker, with the fault-injection hook when the feature is on.
pub fn default_checker() -> Checker {
    #[cfg(feature = "fault-injection")]
    {
        if let Ok(spec) = std::env::var("ARTICHECK_FAULT") {
            return Arc::new(move |p: &Path, o: &CheckOptions| {
                inject(&spec, p);
                crate::pipeline::check_file(p, o)
            });
        }
    }
    Arc::new(crate::pipeline::check_file)
}

/// Panics or hangs when `path` contains a substring named in `spec`
/// (`panic:SUBSTR` / `hang:SUBSTR`, comma-separated).
pub fn inject(spec: &str, path: &Path) {
    let p = path.to_string_lossy();
    for rule in spec.split(',') {
        match rule.split_once(':') {
            Some(("panic", s)) if !s.is_empty() && p.contains(s) => {
                panic!("injected fault for {p}")
            }
            Some(("hang", s)) if !s.is_empty() && p.contains(s) => loop {
                std::thread::sleep(Duration::from_secs(3600));
            },
            _ => {}
        }
    }
}

/// Runs `checker` on `path`, turning a panic into an error report.
pub fn catching(checker: &Checker, path: &Path, options: &CheckOptions) -> AssetReport {
    crate::panic::quietly(|| checker(path, options))
        .unwrap_or_else(|caught| AssetReport::error(path.to_path_buf(), caught.to_string()))
}

/// Checks one asset, catching panics and, with `timeout`, giving up waiting.
pub fn check_with(
    checker: &Checker,
    path: &Path,
    options: &Arc<CheckOptions>,
    timeout: Option<Duration>,
) -> AssetReport {
    let Some(limit) = timeout else {
        return catching(checker, path, options);
    };
    let (tx, rx) = std::sync::mpsc::sync_channel(1);
    let (c, p, o): (Checker, PathBuf, Arc<CheckOptions>) =
        (checker.clone(), path.to_path_buf(), options.clone());
    let spawned = std::thread::Builder::new()
        .name("articheck-asset".into())
        .spawn(move || {
            let _ = tx.send(catching(&c, &p, &o));
        });
    if let Err(e) = spawned {
        return AssetReport::error(path.to_path_buf(), format!("cannot start a thread: {e}"));
    }
    match rx.recv_timeout(limit) {
        Ok(r) => r,
        Err(_) => AssetReport::error(
            path.to_path_buf(),
            format!("timeout after {} s", limit.as_secs_f64()),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn faulty() -> Checker {
        Arc::new(|p: &Path, o: &CheckOptions| {
            inject("panic:boom,hang:stuck", p);
            crate::pipeline::check_file(p, o)
        })
    }

    #[test]
    fn panic_becomes_error() {
        let r = catching(
            &faulty(),
            Path::new("x/boom.urdf"),
            &CheckOptions::default(),
        );
        assert_eq!(r.status, crate::report::Status::Error);
        assert!(
            r.diagnostics[0]
                .message
                .starts_with("panic: injected fault")
        );
    }

    #[test]
    fn hang_times_out() {
        let o = Arc::new(CheckOptions::default());
        let r = check_with(
            &faulty(),
            Path::new("x/stuck.urdf"),
            &o,
            Some(Duration::from_millis(200)),
        );
        assert_eq!(r.status, crate::report::Status::Error);
        assert!(r.diagnostics[0].message.starts_with("timeout"));
    }
}
