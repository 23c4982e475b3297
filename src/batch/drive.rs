//! A whole batch: run the workers, stream JSONL, show progress, write the
//! report in input order, and return the summary.

use super::isolate::Checker;
use super::jsonl;
use super::output::{Format, Ordered, TextOptions};
use super::progress::Progress;
use super::runner::{self, BatchOptions, Item};
use super::summary::Summary;
use std::io::Write;

pub struct Outputs<'a, W: Write> {
    pub format: Format,
    pub text: TextOptions,
    pub report: W,
    pub jsonl: Option<&'a mut jsonl::Writer>,
    pub progress: &'a Progress,
}

/// Runs `items` and writes everything; the first I/O error ends the writing
/// (the batch itself still completes).
pub fn drive<W: Write>(
    items: &[Item],
    options: &BatchOptions,
    checker: &Checker,
    mut out: Outputs<'_, W>,
) -> std::io::Result<(Summary, W)> {
    let (format, text) = (out.format, out.text);
    let render = move |r: &super::record::Record, rep: Option<&crate::report::AssetReport>| {
        format.asset(r, rep, text)
    };
    let mut ordered = Ordered::new(out.report, format)?;
    let mut summary = Summary::default();
    let mut first_error: Option<std::io::Error> = None;
    let mut done = 0;
    runner::run(items, options, checker, &render, |o| {
        done += 1;
        summary.add(&o.record, o.resumed);
        out.progress.update(
            done,
            summary.failures(),
            &o.record.view.status,
            &o.record.view.asset,
        );
        if first_error.is_some() {
            return;
        }
        if let Some(j) = out.jsonl.as_deref_mut()
            && !o.resumed
            && let Err(e) = j.write(&o.record)
        {
            first_error = Some(e);
            return;
        }
        let progress = out.progress;
        if let Err(e) = progress.suspend(|| ordered.push(o.index, o.rendered)) {
            first_error = Some(e);
        }
    });
    out.progress.finish();
    if let Some(e) = first_error {
        return Err(e);
    }
    let w = ordered.finish(&summary)?;
    Ok((summary, w))
}
