//! The end-of-batch summary: counts by status and by diagnostic code, and the
//! slowest assets. Kept small whatever the batch size.

use super::record::Record;
use std::collections::BTreeMap;
use std::fmt::Write;

const SLOWEST: usize = 5;

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Summary {
    pub assets: usize,
    pub pass: usize,
    pub fail: usize,
    pub error: usize,
    pub resumed: usize,
    /// Diagnostics per code: (code, name) → count.
    pub codes: BTreeMap<(String, String), usize>,
    /// The slowest assets, slowest first: (ms, path).
    pub slowest: Vec<(f64, String)>,
}

impl Summary {
    pub fn add(&mut self, r: &Record, resumed: bool) {
        self.assets += 1;
        match r.view.status.as_str() {
            "pass" => self.pass += 1,
            "fail" => self.fail += 1,
            _ => self.error += 1,
        }
        if resumed {
            self.resumed += 1;
        }
        for d in &r.view.diagnostics {
            *self
                .codes
                .entry((d.code.clone(), d.name.clone()))
                .or_default() += 1;
        }
        let t = r.view.timing_ms.total;
        if !resumed && (self.slowest.len() < SLOWEST || t > self.slowest[SLOWEST - 1].0) {
            self.slowest.push((t, r.view.asset.clone()));
            self.slowest
                .sort_by(|a, b| b.0.total_cmp(&a.0).then_with(|| a.1.cmp(&b.1)));
            self.slowest.truncate(SLOWEST);
        }
    }

    pub fn failures(&self) -> usize {
        self.fail + self.error
    }

    /// The table printed after a batch.
    pub fn table(&self, seconds: f64) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "batch: {} asset(s): {} pass, {} fail, {} error{}",
            self.assets,
            self.pass,
            self.fail,
            self.error,
            if self.resumed > 0 {
                format!(" ({} reused from --resume)", self.resumed)
            } else {
                String::new()
            }
        );
        if seconds > 0.0 {
            let _ = writeln!(
                s,
                "  {:.1} s, {:.0} assets/min",
                seconds,
                (self.assets - self.resumed) as f64 / seconds * 60.0
            );
        }
        if !self.codes.is_empty() {
            let _ = writeln!(s, "  diagnostics by code:");
            for ((code, name), n) in &self.codes {
                let _ = writeln!(s, "    {code}  {name:<34} {n:>7}");
            }
        }
        if !self.slowest.is_empty() {
            let _ = writeln!(s, "  slowest:");
            for (ms, p) in &self.slowest {
                let _ = writeln!(s, "    {:>10.1} ms  {p}", ms);
            }
        }
        s
    }
}
