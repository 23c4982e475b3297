//! Diagnostics and the rules that produce them.

use crate::model::{Asset, Location, Span, Subject};
use serde::Serialize;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Info,
    Warning,
    Error,
}

impl Severity {
    pub fn name(self) -> &'static str {
        match self {
            Severity::Info => "info",
            Severity::Warning => "warning",
            Severity::Error => "error",
        }
    }
}

/// A rule: what one check finds. The code is stable forever; the name is a
/// readable alias accepted wherever codes are.
#[derive(Debug)]
pub struct Rule {
    pub code: &'static str,
    pub name: &'static str,
    pub severity: Severity,
    /// One line: what it finds.
    pub summary: &'static str,
    /// Why it matters.
    pub why: &'static str,
    /// A minimal URDF fragment that triggers it.
    pub example: &'static str,
    /// How to fix it.
    pub fix: &'static str,
}

impl Rule {
    /// The text `articheck explain CODE` prints.
    pub fn explain(&self) -> String {
        format!(
            "{} {} ({})\n\n{}\n\nWhy it matters\n  {}\n\nExample\n{}\n\nHow to fix\n  {}\n",
            self.code,
            self.name,
            self.severity.name(),
            self.summary,
            self.why,
            self.example
                .lines()
                .map(|l| format!("  {l}"))
                .collect::<Vec<_>>()
                .join("\n"),
            self.fix
        )
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Diagnostic {
    pub code: &'static str,
    pub name: &'static str,
    pub severity: Severity,
    pub message: String,
    pub subject: Subject,
    pub location: Option<Location>,
    pub hint: Option<String>,
}

/// Collects diagnostics for one asset, turning spans into file:line:column.
pub struct Sink<'a> {
    asset: &'a Asset,
    pub diagnostics: Vec<Diagnostic>,
}

impl<'a> Sink<'a> {
    pub fn new(asset: &'a Asset) -> Sink<'a> {
        Sink {
            asset,
            diagnostics: Vec::new(),
        }
    }

    /// Reports `rule` about `subject`. `span` points at the offending element.
    pub fn emit(
        &mut self,
        rule: &'static Rule,
        subject: Subject,
        span: Option<Span>,
        message: impl Into<String>,
        hint: impl Into<Option<String>>,
    ) {
        self.emit_with_severity(rule, rule.severity, subject, span, message, hint);
    }

    /// For the few rules whose severity depends on context (e.g. the sandbox).
    pub fn emit_with_severity(
        &mut self,
        rule: &'static Rule,
        severity: Severity,
        subject: Subject,
        span: Option<Span>,
        message: impl Into<String>,
        hint: impl Into<Option<String>>,
    ) {
        let location = match span {
            Some(s) if !self.asset.source.text.is_empty() => Some(self.asset.location(s)),
            _ => Some(Location {
                file: self.asset.path.clone(),
                line: 1,
                column: 1,
            })
            .filter(|_| span.is_some()),
        };
        self.diagnostics.push(Diagnostic {
            code: rule.code,
            name: rule.name,
            severity,
            message: message.into(),
            subject,
            location,
            hint: hint.into(),
        });
    }
}
