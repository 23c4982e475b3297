//! Report formats, written as a stream in input order.
//!
//! Every format is a header, one chunk per asset and a footer, so a batch of
//! any size is written without holding the reports: [`Ordered`] buffers only
//! the chunks that finished ahead of a slower asset before them.

use super::record::Record;
use super::summary::Summary;
use crate::report::AssetReport;
use std::collections::{BTreeMap, HashMap};
use std::fmt::Write as _;
use std::io::Write;
use std::path::PathBuf;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Text,
    Json,
    Junit,
    Sarif,
}

/// Options of the text rendering.
#[derive(Clone, Copy, Debug, Default)]
pub struct TextOptions {
    pub style: crate::report::text::Style,
    /// Leave passing assets out (`--quiet`).
    pub only_failures: bool,
}

impl Format {
    pub fn begin(self) -> String {
        match self {
            Format::Text => String::new(),
            Format::Json => format!(
                "{{\n  \"schema\": \"{}\",\n  \"tool\": {{\n    \"name\": \"articheck\",\n    \"version\": \"{}\"\n  }},\n  \"assets\": [\n",
                crate::report::SCHEMA,
                env!("CARGO_PKG_VERSION")
            ),
            Format::Junit => super::junit::begin(),
            Format::Sarif => super::sarif::begin(),
        }
    }

    /// Between two non-empty asset chunks.
    pub fn separator(self) -> &'static str {
        match self {
            Format::Json | Format::Sarif => ",\n",
            _ => "",
        }
    }

    /// One asset's chunk; `report` gives the text format its link tree and snippets.
    pub fn asset(self, r: &Record, report: Option<&AssetReport>, text: TextOptions) -> String {
        match self {
            Format::Text => {
                if text.only_failures && r.is("pass") {
                    return String::new();
                }
                match report {
                    Some(rep) => {
                        // Each file read and split into lines once, however many
                        // diagnostics point into it.
                        let files: std::cell::RefCell<HashMap<PathBuf, Option<Vec<String>>>> =
                            Default::default();
                        let line = |p: &std::path::Path, n: usize| {
                            let mut files = files.borrow_mut();
                            let lines = files.entry(p.to_path_buf()).or_insert_with(|| {
                                std::fs::read_to_string(p)
                                    .ok()
                                    .map(|t| t.lines().map(str::to_string).collect())
                            });
                            lines.as_ref()?.get(n.checked_sub(1)?).cloned()
                        };
                        crate::report::text::render(rep, text.style, &line)
                    }
                    None => text_record(r),
                }
            }
            Format::Json => {
                // Indented two levels: one element of the `assets` array.
                r.pretty("    ")
            }
            Format::Junit => super::junit::asset(r),
            Format::Sarif => super::sarif::asset(r),
        }
    }

    pub fn end(self, s: &Summary) -> String {
        match self {
            Format::Text => s.table(0.0),
            Format::Json => format!(
                "\n  ],\n  \"summary\": {{\n    \"assets\": {},\n    \"pass\": {},\n    \"fail\": {},\n    \"error\": {}\n  }}\n}}\n",
                s.assets, s.pass, s.fail, s.error
            ),
            Format::Junit => super::junit::end(s),
            Format::Sarif => super::sarif::end(s),
        }
    }
}

/// A short text rendering from a stored record (merge, resumed assets).
pub fn text_record(r: &Record) -> String {
    let v = &r.view;
    let mut s = format!("{} {}\n", v.status.to_uppercase(), v.asset);
    for d in &v.diagnostics {
        let _ = writeln!(s, "  {}[{}]: {}: {}", d.severity, d.code, d.name, d.message);
        if let Some(l) = &d.location {
            let _ = writeln!(s, "    --> {}:{}:{}", l.file, l.line, l.column);
        }
        if let Some(h) = &d.hint {
            let _ = writeln!(s, "    hint: {h}");
        }
    }
    s.push('\n');
    s
}

/// Writes chunks in input order whatever order they arrive in.
pub struct Ordered<W: Write> {
    out: W,
    format: Format,
    next: usize,
    pending: BTreeMap<usize, String>,
    wrote_any: bool,
}

impl<W: Write> Ordered<W> {
    pub fn new(mut out: W, format: Format) -> std::io::Result<Ordered<W>> {
        out.write_all(format.begin().as_bytes())?;
        Ok(Ordered {
            out,
            format,
            next: 0,
            pending: BTreeMap::new(),
            wrote_any: false,
        })
    }

    pub fn push(&mut self, index: usize, chunk: String) -> std::io::Result<()> {
        self.pending.insert(index, chunk);
        while let Some(chunk) = self.pending.remove(&self.next) {
            self.next += 1;
            if chunk.is_empty() {
                continue;
            }
            if self.wrote_any {
                self.out.write_all(self.format.separator().as_bytes())?;
            }
            self.out.write_all(chunk.as_bytes())?;
            self.wrote_any = true;
        }
        Ok(())
    }

    pub fn finish(mut self, summary: &Summary) -> std::io::Result<W> {
        debug_assert!(self.pending.is_empty(), "missing chunks");
        self.out.write_all(self.format.end(summary).as_bytes())?;
        self.out.flush()?;
        Ok(self.out)
    }
}

/// A file written in place of `path` only when complete (like
/// [`crate::fsutil::write_atomic`], streamed).
pub struct AtomicFile {
    tmp: std::path::PathBuf,
    path: std::path::PathBuf,
    file: Option<std::io::BufWriter<std::fs::File>>,
}

impl AtomicFile {
    pub fn create(path: &std::path::Path) -> std::io::Result<AtomicFile> {
        let dir = path
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(std::path::Path::new("."));
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let tmp = dir.join(format!(".{name}.articheck-{}.tmp", std::process::id()));
        let file = Some(std::io::BufWriter::new(std::fs::File::create(&tmp)?));
        Ok(AtomicFile {
            tmp,
            path: path.to_path_buf(),
            file,
        })
    }

    pub fn commit(mut self) -> std::io::Result<()> {
        let f = self.file.take().expect("open until commit");
        let f = f.into_inner().map_err(|e| e.into_error())?;
        f.sync_all()?;
        std::fs::rename(&self.tmp, &self.path)
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.file.as_mut().expect("open until commit").write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.file.as_mut().expect("open until commit").flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.tmp);
    }
}
