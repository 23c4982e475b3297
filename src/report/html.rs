//! The HTML report (`articheck check --report DIR`): per asset a folder with one contact
//! sheet PNG per swept joint and a self-contained `index.html`, plus a top-level `index.html`
//! listing every asset, sortable by status.
//!
//! Self-contained means: inline CSS, a few lines of inline JS (sorting only), no external
//! scripts, fonts or images; pictures are referenced relatively from the asset's folder, so
//! the whole `DIR` can be copied or zipped and opened offline.

use super::{AssetReport, Status};
use crate::diagnostic::Severity;
use crate::model::Asset;
use crate::render::asset::{AssetView, joint_sheet};
use crate::sweep::{Contact, JointSweep};
use std::fmt::Write;
use std::io;
use std::path::{Path, PathBuf};

/// Tile size of the per-joint contact sheets.
pub const TILE_WIDTH: u32 = 384;
pub const TILE_HEIGHT: u32 = 288;

/// Escapes text for HTML element content and attribute values.
pub fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A file-name-safe form of `s` (ASCII alphanumerics, `-`, `_`, `.`; the rest becomes `_`).
pub fn slug(s: &str) -> String {
    let out: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect();
    let out = out.trim_start_matches('.').to_string();
    if out.is_empty() { "_".into() } else { out }
}

/// Folder name of the `i`-th asset of a batch: index, parent folder and file stem, so
/// `…/12036_refrigerator/mobility.urdf` reads as `000-12036_refrigerator-mobility`.
pub fn asset_folder_name(i: usize, path: &Path) -> String {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let parent = path
        .parent()
        .and_then(|p| p.file_name())
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = if parent.is_empty() {
        stem
    } else {
        format!("{parent}-{stem}")
    };
    format!("{i:03}-{}", slug(&name))
}

/// A joint's picture in an asset folder.
#[derive(Clone, Debug, PartialEq)]
pub struct Picture {
    pub joint: String,
    /// Relative to the asset folder.
    pub file: String,
}

/// Renders every swept joint's contact sheet into `dir` (created) and returns the pictures
/// written. Joints that were not swept get none.
pub fn write_pictures(dir: &Path, report: &AssetReport, asset: &Asset) -> io::Result<Vec<Picture>> {
    std::fs::create_dir_all(dir)?;
    let Some(sweep) = &report.sweep else {
        return Ok(Vec::new());
    };
    let Ok(view) = AssetView::new(asset) else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    for (i, js) in sweep.sweeps.iter().enumerate() {
        if js.status.upper == crate::sweep::Status::NotSwept
            && js.status.lower == crate::sweep::Status::NotSwept
        {
            continue;
        }
        let Some(img) = joint_sheet(&view, js, None, TILE_WIDTH, TILE_HEIGHT) else {
            continue;
        };
        let file = format!("joint-{i:02}-{}.png", slug(&js.joint));
        img.save_png(&dir.join(&file)).map_err(io::Error::other)?;
        out.push(Picture {
            joint: js.joint.clone(),
            file,
        });
    }
    Ok(out)
}

/// Writes one asset's folder: pictures (when the asset is given) and `index.html`.
pub fn write_asset_report(
    dir: &Path,
    report: &AssetReport,
    asset: Option<&Asset>,
) -> io::Result<Vec<Picture>> {
    std::fs::create_dir_all(dir)?;
    let pictures = match asset {
        Some(a) => write_pictures(dir, report, a)?,
        None => Vec::new(),
    };
    let html = asset_page(report, &pictures, Some("../index.html"));
    crate::fsutil::write_atomic(&dir.join("index.html"), html.as_bytes())?;
    Ok(pictures)
}

/// Checks every file (keeping each asset only while its pictures are drawn) and writes the
/// whole report under `dir`: one folder per asset and the top-level `index.html` (returned).
pub fn check_batch(
    files: &[PathBuf],
    options: &crate::pipeline::CheckOptions,
    dir: &Path,
) -> io::Result<(Vec<AssetReport>, PathBuf)> {
    let mut reports = Vec::new();
    let mut hrefs = Vec::new();
    for (i, f) in files.iter().enumerate() {
        let (r, asset) = crate::pipeline::check_file_keep(f, options);
        let folder = asset_folder_name(i, f);
        write_asset_report(&dir.join(&folder), &r, asset.as_ref())?;
        reports.push(r);
        hrefs.push(format!("{folder}/index.html"));
    }
    let entries: Vec<_> = reports
        .iter()
        .zip(hrefs)
        .map(|(report, href)| IndexEntry { report, href })
        .collect();
    let index = write_index(dir, &entries)?;
    Ok((reports, index))
}

/// One row of the batch index: the report and its page relative to the index.
pub struct IndexEntry<'a> {
    pub report: &'a AssetReport,
    pub href: String,
}

/// Writes the batch's top-level `index.html` into `dir`.
pub fn write_index(dir: &Path, entries: &[IndexEntry]) -> io::Result<PathBuf> {
    std::fs::create_dir_all(dir)?;
    let path = dir.join("index.html");
    crate::fsutil::write_atomic(&path, index_page(entries).as_bytes())?;
    Ok(path)
}

const CSS: &str = r#"
body{font:14px/1.45 system-ui,-apple-system,"Segoe UI",Roboto,Helvetica,Arial,sans-serif;margin:24px;color:#1b1b1b;background:#fafafa}
h1{font-size:20px;margin:0 0 4px}h2{font-size:17px;margin:28px 0 8px;border-bottom:1px solid #ddd;padding-bottom:4px}
h3{font-size:15px;margin:20px 0 6px}code,.mono{font-family:ui-monospace,Menlo,Consolas,monospace;font-size:13px}
table{border-collapse:collapse;margin:6px 0 12px;background:#fff}th,td{border:1px solid #d8d8d8;padding:4px 8px;text-align:left;vertical-align:top}
th{background:#f0f0f0}th.sort{cursor:pointer;user-select:none}th.sort:after{content:" \2195";color:#888}
.badge{display:inline-block;padding:1px 8px;border-radius:10px;font-weight:600;font-size:12px;color:#fff}
.pass{background:#2e7d32}.fail{background:#c62828}.error{background:#6a1b9a}
.sev-error{color:#c62828;font-weight:600}.sev-warning{color:#b26a00;font-weight:600}.sev-info{color:#1565c0}
.hint{color:#555}.muted{color:#777}.ok{color:#2e7d32}.bad{color:#c62828;font-weight:600}
img.sheet{max-width:100%;border:1px solid #ccc;background:#e8e8e8;display:block;margin:6px 0}
pre{overflow-x:auto}.plots{display:flex;flex-wrap:wrap;gap:8px}.plots svg{background:#fff;border:1px solid #e0e0e0}
.legend span{display:inline-block;width:12px;height:12px;margin:0 4px 0 12px;vertical-align:middle;border:1px solid #999}
"#;

fn head(title: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
<title>{}</title><style>{CSS}</style></head><body>\n",
        esc(title)
    )
}

fn status_badge(s: Status) -> String {
    let (class, text) = match s {
        Status::Pass => ("pass", "PASS"),
        Status::Fail => ("fail", "FAIL"),
        Status::Error => ("error", "ERROR"),
    };
    format!("<span class=\"badge {class}\">{text}</span>")
}

fn status_rank(s: Status) -> u8 {
    match s {
        Status::Error => 0,
        Status::Fail => 1,
        Status::Pass => 2,
    }
}

fn fmt_q(kind: &str, q: f64) -> String {
    if kind == "prismatic" {
        format!("{q:.4} m")
    } else {
        format!("{q:.4} rad ({:.1}&deg;)", q.to_degrees())
    }
}

fn fmt_range(kind: &str, r: Option<[f64; 2]>) -> String {
    match r {
        Some([a, b]) => format!("{} … {}", fmt_q(kind, a), fmt_q(kind, b)),
        None => "<span class=\"muted\">—</span>".into(),
    }
}

fn fmt_contact(kind: &str, c: &Option<Contact>) -> String {
    match c {
        None => "<span class=\"muted\">none</span>".into(),
        Some(c) => format!(
            "{}<br><span class=\"mono\">{} ↔ {}</span><br><span class=\"muted mono\">at ({:.4}, {:.4}, {:.4})</span>",
            fmt_q(kind, c.q),
            esc(&c.links[0]),
            esc(&c.links[1]),
            c.point[0],
            c.point[1],
            c.point[2]
        ),
    }
}

fn fmt_status(s: crate::sweep::Status) -> String {
    let name = crate::label::label(s);
    let class = if s == crate::sweep::Status::Ok {
        "ok"
    } else if s == crate::sweep::Status::NotSwept {
        "muted"
    } else {
        "bad"
    };
    format!("<span class=\"{class}\">{}</span>", esc(&name))
}

/// Whether a direction was proven clear between its samples, or the first
/// stretch it left to them and why.
fn fmt_proof(kind: &str, why: &Option<crate::sweep::proof::Uncertified>) -> String {
    let Some(w) = why else {
        return "yes: nothing skipped between samples".into();
    };
    let reason = crate::label::label(w.reason);
    let links = w
        .links
        .as_ref()
        .map(|[a, b]| {
            format!(
                " <span class=\"mono\">{}</span>–<span class=\"mono\">{}</span>",
                esc(a),
                esc(b)
            )
        })
        .unwrap_or_default();
    let stretch = w
        .stretch
        .map(|[a, b]| format!(" from {} to {}", fmt_q(kind, a), fmt_q(kind, b)))
        .unwrap_or_default();
    let hint = match w.reason {
        crate::sweep::proof::GapKind::Sampled => {
            "; <code>--certify</code> proves it or finds the contact"
        }
        crate::sweep::proof::GapKind::UntestedRestPair => "; C008: no measure covers the pair",
        _ => "",
    };
    format!(
        "no: {}{links}{stretch} ({} interval(s) left to samples{hint})",
        esc(&reason),
        w.intervals
    )
}

fn joint_table(out: &mut String, js: &JointSweep) {
    let k = js.kind.as_str();
    let _ = write!(
        out,
        "<table><tr><th>type</th><td>{}</td><th>moving links</th><td class=\"mono\">{}</td></tr>\
<tr><th>declared limits</th><td>{}</td><th>reference</th><td>{}</td></tr>\
<tr><th>collision-free</th><td>{}</td><th>searched</th><td>{}</td></tr>\
<tr><th>first contact (upper)</th><td>{}</td><th>status (upper)</th><td>{}</td></tr>\
<tr><th>first contact (lower)</th><td>{}</td><th>status (lower)</th><td>{}</td></tr>",
        esc(k),
        esc(&js.moving_links.join(", ")),
        fmt_range(k, js.declared),
        fmt_q(k, js.reference),
        fmt_range(k, js.free),
        fmt_range(k, js.searched),
        fmt_contact(k, &js.first_contact.upper),
        fmt_status(js.status.upper),
        fmt_contact(k, &js.first_contact.lower),
        fmt_status(js.status.lower),
    );
    if js.reason.is_none() {
        let _ = write!(
            out,
            "<tr><th>proven (upper)</th><td colspan=\"3\">{}</td></tr>\
<tr><th>proven (lower)</th><td colspan=\"3\">{}</td></tr>",
            fmt_proof(k, &js.uncertified.upper),
            fmt_proof(k, &js.uncertified.lower),
        );
    }
    if let Some(r) = &js.reason {
        let _ = write!(
            out,
            "<tr><th>note</th><td colspan=\"3\">{}</td></tr>",
            esc(r)
        );
    }
    let _ = writeln!(
        out,
        "<tr><th>samples</th><td>{} ({} pair tests, {} pairs)</td><th>time</th><td>{:.1} ms</td></tr></table>",
        js.samples, js.pair_tests, js.pairs, js.time_ms
    );
}

/// One asset's page. `back` is the link to the batch index, if any.
pub fn asset_page(report: &AssetReport, pictures: &[Picture], back: Option<&str>) -> String {
    let name = report.asset.display().to_string();
    let mut out = head(&format!("articheck: {name}"));
    if let Some(b) = back {
        let _ = writeln!(out, "<p><a href=\"{}\">← all assets</a></p>", esc(b));
    }
    let _ = writeln!(
        out,
        "<h1>{} <span class=\"mono\">{}</span></h1>",
        status_badge(report.status),
        esc(&name)
    );
    let movable = report.joints.iter().filter(|j| j.kind != "fixed").count();
    let _ = writeln!(
        out,
        "<p>robot <code>{}</code>: {} links, {} joints ({} movable). \
{} error(s), {} warning(s), {} info. Load {:.0} ms, checks {:.0} ms, sweep {:.0} ms.</p>",
        esc(report.robot.as_deref().unwrap_or("")),
        report.links.len(),
        report.joints.len(),
        movable,
        report.count(Severity::Error),
        report.count(Severity::Warning),
        report.count(Severity::Info),
        report.timing_ms.load,
        report.timing_ms.checks,
        report.timing_ms.sweep,
    );

    out.push_str("<h2>Diagnostics</h2>\n");
    if report.diagnostics.is_empty() {
        out.push_str("<p class=\"ok\">No findings.</p>\n");
    } else {
        out.push_str(
            "<table><tr><th>severity</th><th>code</th><th>subject</th><th>message</th><th>location</th></tr>\n",
        );
        // Errors first, then warnings, then info; the pipeline's order within each.
        let mut sorted: Vec<_> = report.diagnostics.iter().collect();
        sorted.sort_by_key(|d| std::cmp::Reverse(d.severity));
        for d in sorted {
            let hint = d
                .hint
                .as_ref()
                .map(|h| format!("<br><span class=\"hint\">hint: {}</span>", esc(h)))
                .unwrap_or_default();
            let loc = d
                .location
                .as_ref()
                .map(|l| format!("line {}:{}", l.line, l.column))
                .unwrap_or_default();
            let _ = writeln!(
                out,
                "<tr><td class=\"sev-{s}\">{s}</td><td class=\"mono\">{} {}</td><td>{}</td><td>{}{hint}</td><td class=\"mono\">{}</td></tr>",
                d.code,
                esc(d.name),
                esc(&d.subject.to_string()),
                esc(&d.message),
                esc(&loc),
                s = d.severity.name(),
            );
        }
        out.push_str("</table>\n");
    }

    match &report.sweep {
        None => out.push_str("<h2>Sweep</h2><p class=\"muted\">Not run.</p>\n"),
        Some(sweep) => {
            let s = &sweep.sweep_setup;
            let _ = writeln!(
                out,
                "<h2>Joint sweeps</h2>\n<p>Tolerance {:.3e} (asset units), bounding-box diagonal {:.4}. \
Pictures: reference pose, states through the range, first contact in each direction \
(contact point in red), and declared limits that lie past a contact.</p>\
<p class=\"legend\">colours:<span style=\"background:#b8b8b8\"></span>static body\
<span style=\"background:#4d85e6\"></span>moving part<span style=\"background:#dc0000\"></span>contact point</p>",
                s.tolerance, s.diagonal
            );
            if !s.clamped.is_empty() {
                let _ = writeln!(
                    out,
                    "<p>Joints whose 0 lies outside their limits (reference clamped): <code>{}</code></p>",
                    esc(&s.clamped.join(", "))
                );
            }
            if !s.visual_geometry.is_empty() {
                let _ = writeln!(
                    out,
                    "<p>Links swept with their visual geometry (no collision elements): <code>{}</code></p>",
                    esc(&s.visual_geometry.join(", "))
                );
            }
            if !s.open_meshes.is_empty() {
                let _ = writeln!(
                    out,
                    "<p>Open meshes (no containment test): <code>{}</code></p>",
                    esc(&s.open_meshes.join(", "))
                );
            }
            if sweep.sweeps.is_empty() {
                out.push_str("<p class=\"muted\">No movable joints.</p>\n");
            }
            for js in &sweep.sweeps {
                let _ = writeln!(out, "<h3>Joint <code>{}</code></h3>", esc(&js.joint));
                joint_table(&mut out, js);
                if let Some(svg) = super::depth_plot::depth_svg(js) {
                    out.push_str(&svg);
                    out.push('\n');
                }
                for p in pictures.iter().filter(|p| p.joint == js.joint) {
                    let _ = writeln!(
                        out,
                        "<img class=\"sheet\" src=\"{}\" alt=\"contact sheet of joint {}\">",
                        esc(&p.file),
                        esc(&js.joint)
                    );
                }
            }
            out.push_str("<h2>Contacts at rest</h2>\n");
            if sweep.rest_contacts.is_empty() {
                out.push_str("<p class=\"muted\">No link pairs touch at the reference pose.</p>\n");
            } else {
                out.push_str("<table><tr><th>links</th><th>kind</th><th>overlap</th></tr>\n");
                for r in &sweep.rest_contacts {
                    let overlap = r
                        .overlap
                        .map(|o| format!("{o:.3e}"))
                        .unwrap_or_else(|| "inseparable".into());
                    let _ = writeln!(
                        out,
                        "<tr><td class=\"mono\">{} ↔ {}</td><td>{}</td><td>{}</td></tr>",
                        esc(&r.links[0]),
                        esc(&r.links[1]),
                        esc(&crate::label::label(r.kind)),
                        overlap
                    );
                }
                out.push_str("</table>\n");
            }
            if !sweep.copies.is_empty() {
                out.push_str("<h2>Duplicated or fused parts</h2>\n<table><tr><th>links</th><th>kind</th><th>coverage</th><th>why</th></tr>\n");
                for c in &sweep.copies {
                    let _ = writeln!(
                        out,
                        "<tr><td class=\"mono\">{} / {}</td><td>{}</td><td>{:.0}% / {:.0}%</td><td>{}</td></tr>",
                        esc(&c.links[0]),
                        esc(&c.links[1]),
                        esc(c.kind),
                        100.0 * c.coverage[0],
                        100.0 * c.coverage[1],
                        esc(&c.reason)
                    );
                }
                out.push_str("</table>\n");
            }
        }
    }
    if let Some(d) = &report.dynamics {
        super::dynamics_plot::section(&mut out, d);
    }
    out.push_str("</body></html>\n");
    out
}

/// The batch index: every asset with its status, counts and a link to its page; click a
/// header to sort (status sorts error, fail, pass).
pub fn index_page(entries: &[IndexEntry]) -> String {
    let mut out = head("articheck report");
    let count = |s: Status| entries.iter().filter(|e| e.report.status == s).count();
    let _ = writeln!(
        out,
        "<h1>articheck report</h1>\n<p>{} asset(s): {} pass, {} fail, {} error.</p>",
        entries.len(),
        count(Status::Pass),
        count(Status::Fail),
        count(Status::Error)
    );
    out.push_str(
        "<table id=\"assets\"><thead><tr><th class=\"sort\" data-type=\"num\">#</th>\
<th class=\"sort\" data-type=\"num\">status</th><th class=\"sort\">asset</th>\
<th class=\"sort\" data-type=\"num\">errors</th><th class=\"sort\" data-type=\"num\">warnings</th>\
<th class=\"sort\" data-type=\"num\">joints swept</th><th class=\"sort\" data-type=\"num\">sweep ms</th></tr></thead><tbody>\n",
    );
    for (i, e) in entries.iter().enumerate() {
        let r = e.report;
        let swept = r.sweep.as_ref().map_or(0, |s| s.sweeps.len());
        let _ = writeln!(
            out,
            "<tr><td data-v=\"{i}\">{i}</td><td data-v=\"{}\">{}</td><td><a href=\"{}\">{}</a></td>\
<td data-v=\"{e_}\">{e_}</td><td data-v=\"{w}\">{w}</td><td data-v=\"{swept}\">{swept}</td><td data-v=\"{t:.0}\">{t:.0}</td></tr>",
            status_rank(r.status),
            status_badge(r.status),
            esc(&e.href),
            esc(&r.asset.display().to_string()),
            e_ = r.count(Severity::Error),
            w = r.count(Severity::Warning),
            t = r.timing_ms.sweep,
        );
    }
    out.push_str("</tbody></table>\n");
    out.push_str(
        r#"<script>
(function(){var t=document.getElementById('assets');if(!t)return;var hs=t.tHead.rows[0].cells;
for(let c=0;c<hs.length;c++){let dir=1;hs[c].addEventListener('click',function(){
var b=t.tBodies[0],rows=Array.prototype.slice.call(b.rows),num=hs[c].dataset.type==='num';
rows.sort(function(x,y){var a=x.cells[c],d=y.cells[c];
var u=num?parseFloat(a.dataset.v):a.textContent,v=num?parseFloat(d.dataset.v):d.textContent;
return (u<v?-1:u>v?1:0)*dir;});dir=-dir;rows.forEach(function(r){b.appendChild(r);});});}})();
</script>
"#,
    );
    out.push_str("</body></html>\n");
    out
}
