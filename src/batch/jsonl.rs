//! The JSONL stream: one [`Record`] per line, written as each asset finishes.
//!
//! Each line is flushed as it is written, so a killed run leaves every finished
//! asset on disk; a half-written last line is skipped when read back.

use super::record::Record;
use std::collections::HashMap;
use std::io::{BufRead, Write};
use std::path::Path;

/// Reads every record; later lines for the same asset replace earlier ones
/// (a resumed run appends fresh results). Unparsable lines are counted, not fatal.
pub fn read(path: &Path) -> std::io::Result<(Vec<Record>, usize)> {
    let f = std::fs::File::open(path)?;
    let mut out: Vec<Record> = Vec::new();
    let mut index: HashMap<String, usize> = HashMap::new();
    let mut bad = 0;
    for line in std::io::BufReader::new(f).lines() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let rec = serde_json::from_str(&line)
            .map_err(|e| e.to_string())
            .and_then(Record::from_json);
        match rec {
            Ok(r) => match index.get(&r.view.asset) {
                Some(&i) => out[i] = r,
                None => {
                    index.insert(r.view.asset.clone(), out.len());
                    out.push(r);
                }
            },
            Err(_) => bad += 1,
        }
    }
    Ok((out, bad))
}

pub struct Writer {
    file: std::fs::File,
}

impl Writer {
    /// `append`: keep what is there (resume), else start afresh.
    pub fn open(path: &Path, append: bool) -> std::io::Result<Writer> {
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .write(true)
            .append(append)
            .truncate(!append)
            .open(path)?;
        if append {
            // Finish a line a killed run left half-written.
            let len = file.metadata()?.len();
            if len > 0 {
                let bytes = std::fs::read(path)?;
                if bytes.last() != Some(&b'\n') {
                    file.write_all(b"\n")?;
                }
            }
        }
        Ok(Writer { file })
    }

    pub fn write(&mut self, record: &Record) -> std::io::Result<()> {
        let mut line = record.line();
        line.push('\n');
        self.file.write_all(line.as_bytes())?;
        self.file.flush()
    }
}
