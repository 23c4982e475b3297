//! Progress while a batch runs, on standard error.
//!
//! On a terminal: an indicatif bar with done/total, rate, ETA and failures so
//! far (uncoloured under `NO_COLOR`). Otherwise, or under `--quiet`, plain
//! lines: one per asset (`--quiet`: only the failing ones).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::{IsTerminal, Write};

pub enum Progress {
    Bar(ProgressBar),
    Lines { total: usize, only_failures: bool },
    Silent,
}

pub fn no_color() -> bool {
    std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty())
}

impl Progress {
    /// A bar on a terminal unless `quiet`; plain lines otherwise.
    pub fn auto(total: usize, quiet: bool) -> Progress {
        if !quiet && std::io::stderr().is_terminal() {
            Progress::bar(total, no_color())
        } else {
            Progress::Lines {
                total,
                only_failures: quiet,
            }
        }
    }

    pub fn bar(total: usize, plain: bool) -> Progress {
        let template = if plain {
            "{elapsed_precise} [{bar:30}] {pos}/{len} {rate} ETA {eta} {msg}"
        } else {
            "{elapsed_precise} [{bar:30.cyan/blue}] {pos}/{len} {rate} ETA {eta} {msg}"
        };
        let pb = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
        pb.set_style(
            ProgressStyle::with_template(template)
                .expect("valid template")
                .with_key(
                    "rate",
                    |s: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                        let _ = write!(w, "{:.1} assets/s", s.per_sec());
                    },
                )
                .progress_chars("=> "),
        );
        Progress::Bar(pb)
    }

    pub fn update(&self, done: usize, failures: usize, status: &str, asset: &str) {
        match self {
            Progress::Bar(pb) => {
                pb.set_position(done as u64);
                if failures > 0 {
                    pb.set_message(format!("{failures} failing"));
                }
            }
            Progress::Lines {
                total,
                only_failures,
            } => {
                if *only_failures && status == "pass" {
                    return;
                }
                let _ = writeln!(
                    std::io::stderr().lock(),
                    "[{done}/{total}] {} {asset}",
                    status.to_uppercase()
                );
            }
            Progress::Silent => {}
        }
    }

    /// Runs `f` with the bar hidden, so output to the same terminal stays clean.
    pub fn suspend<R>(&self, f: impl FnOnce() -> R) -> R {
        match self {
            Progress::Bar(pb) => pb.suspend(f),
            _ => f(),
        }
    }

    pub fn finish(&self) {
        if let Progress::Bar(pb) = self {
            pb.finish_and_clear();
        }
    }
}
