//! Byte-preserving edits of URDF text: attribute values replaced or added, small
//! elements inserted, every other byte kept as it was.
//!
//! urdf-rs's writer drops comments, `<gazebo>` and `<transmission>`, adds zero-mass
//! inertials and reorders elements, so no writer of ours re-serialises the model:
//! `calibrate` and `snap` both collect [`Splices`] on the parsed document and apply
//! them to the original text.

use std::ops::Range;

#[derive(Debug)]
pub struct PatchError(pub String);

impl std::fmt::Display for PatchError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// Replacements of byte ranges of one text, applied back to front so that earlier
/// ranges stay valid.
#[derive(Debug, Default)]
pub struct Splices {
    edits: Vec<(Range<usize>, String)>,
}

impl Splices {
    /// Sets attribute `name` of `node` to `value`: its value is replaced in place, or
    /// the attribute is added right after the tag name when absent.
    pub fn set_attribute(&mut self, node: roxmltree::Node, name: &str, value: &str) {
        match node.attributes().find(|a| a.name() == name) {
            Some(a) => self.edits.push((a.range_value(), value.to_string())),
            None => {
                let at = node.range().start + 1 + node.tag_name().name().len();
                self.edits.push((at..at, format!(" {name}=\"{value}\"")));
            }
        }
    }

    /// Inserts `element` (one line of XML) as the first child of `parent`, indented
    /// like the existing first child. `parent` must not be self-closing.
    pub fn insert_first_child(
        &mut self,
        text: &str,
        parent: roxmltree::Node,
        element: &str,
    ) -> Result<(), PatchError> {
        let tag = parent.tag_name().name();
        let end = start_tag_end(text, parent.range().start)
            .ok_or_else(|| PatchError(format!("unterminated <{tag}> start tag")))?;
        if text[..end].ends_with("/>") {
            return Err(PatchError(format!(
                "<{tag}> is self-closing; cannot add a child"
            )));
        }
        match parent.children().find(|c| c.is_element()) {
            Some(first) => {
                // The whitespace in front of the first child, so the new line lines up.
                let at = first.range().start;
                let line_start = text[..at].rfind('\n').map(|i| i + 1).unwrap_or(end);
                let indent = &text[line_start.max(end)..at];
                let indent = if indent.trim().is_empty() { indent } else { "" };
                let sep = if line_start > end { "\n" } else { "" };
                self.edits.push((at..at, format!("{element}{sep}{indent}")));
            }
            None => self.edits.push((end..end, element.to_string())),
        }
        Ok(())
    }

    /// Replaces the whole of `node` (start tag to end tag) with `element`.
    pub fn replace_node(&mut self, node: roxmltree::Node, element: &str) {
        self.edits.push((node.range(), element.to_string()));
    }

    pub fn is_empty(&self) -> bool {
        self.edits.is_empty()
    }

    /// The text with every splice applied.
    pub fn apply(mut self, text: &str) -> String {
        // Insertions at the same offset keep their order of registration.
        let mut indexed: Vec<(usize, (Range<usize>, String))> =
            self.edits.drain(..).enumerate().collect();
        indexed.sort_by_key(|(i, (r, _))| (std::cmp::Reverse(r.start), std::cmp::Reverse(*i)));
        let mut out = text.to_string();
        for (_, (range, value)) in indexed {
            out.replace_range(range, &value);
        }
        out
    }
}

/// The byte just past the `>` that ends the start tag beginning at `start`
/// (quoted attribute values may hold `>`).
fn start_tag_end(text: &str, start: usize) -> Option<usize> {
    let mut quote: Option<u8> = None;
    for (i, &b) in text.as_bytes().iter().enumerate().skip(start) {
        match (quote, b) {
            (Some(q), _) if b == q => quote = None,
            (Some(_), _) => {}
            (None, b'"' | b'\'') => quote = Some(b),
            (None, b'>') => return Some(i + 1),
            _ => {}
        }
    }
    None
}

/// The document `text`, or why it cannot be edited.
pub fn parse(text: &str) -> Result<roxmltree::Document<'_>, PatchError> {
    roxmltree::Document::parse(text).map_err(|e| PatchError(format!("cannot parse the URDF: {e}")))
}

/// The top-level `<joint>` named `name`, or an error saying it is missing.
pub fn joint<'a, 'i>(
    doc: &'a roxmltree::Document<'i>,
    name: &str,
) -> Result<roxmltree::Node<'a, 'i>, PatchError> {
    find_joint(doc, name).ok_or_else(|| PatchError(format!("joint `{name}` not found")))
}

/// The top-level `<joint>` named `name`.
pub fn find_joint<'a, 'i>(
    doc: &'a roxmltree::Document<'i>,
    name: &str,
) -> Option<roxmltree::Node<'a, 'i>> {
    top_level(doc, "joint", name)
}

/// The top-level `<link>` named `name`.
pub fn find_link<'a, 'i>(
    doc: &'a roxmltree::Document<'i>,
    name: &str,
) -> Option<roxmltree::Node<'a, 'i>> {
    top_level(doc, "link", name)
}

fn top_level<'a, 'i>(
    doc: &'a roxmltree::Document<'i>,
    tag: &str,
    name: &str,
) -> Option<roxmltree::Node<'a, 'i>> {
    doc.root_element()
        .children()
        .find(|n| n.has_tag_name(tag) && n.attribute("name") == Some(name))
}

/// The first child element of `node` called `tag`.
pub fn child<'a, 'i>(node: roxmltree::Node<'a, 'i>, tag: &str) -> Option<roxmltree::Node<'a, 'i>> {
    node.children().find(|n| n.has_tag_name(tag))
}

/// Enough digits to round-trip nine decimals, without trailing zeros (limits).
pub fn format_value(v: f64) -> String {
    trim(format!("{v:.9}"))
}

/// Twelve decimals, without trailing zeros: poses written this way compose to
/// within 1e-11 of the exact value, far below the 1e-9 `snap` promises.
pub fn format_precise(v: f64) -> String {
    trim(format!("{v:.12}"))
}

fn trim(s: String) -> String {
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" || s.is_empty() {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// Three values as a URDF vector attribute.
pub fn format_vec3(v: glam::DVec3) -> String {
    format!(
        "{} {} {}",
        format_precise(v.x),
        format_precise(v.y),
        format_precise(v.z)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inserts_a_child_with_the_siblings_indentation_and_adds_missing_attributes() {
        let text = "<robot name=\"r\">\n  <link name=\"a\" note=\"x>y\">\n    <visual/>\n  </link>\n</robot>\n";
        let doc = roxmltree::Document::parse(text).unwrap();
        let link = find_link(&doc, "a").unwrap();
        let mut s = Splices::default();
        s.insert_first_child(text, link, "<origin xyz=\"1 2 3\"/>")
            .unwrap();
        s.set_attribute(link, "type", "t");
        s.set_attribute(link, "note", "z");
        let out = s.apply(text);
        assert_eq!(
            out,
            "<robot name=\"r\">\n  <link type=\"t\" name=\"a\" note=\"z\">\n    <origin xyz=\"1 2 3\"/>\n    <visual/>\n  </link>\n</robot>\n"
        );
        let selfclosing = "<robot><link name=\"a\"/></robot>";
        let doc = roxmltree::Document::parse(selfclosing).unwrap();
        let mut s = Splices::default();
        assert!(
            s.insert_first_child(selfclosing, find_link(&doc, "a").unwrap(), "<x/>")
                .is_err()
        );
    }

    #[test]
    fn formats_without_trailing_zeros() {
        assert_eq!(format_value(1.5), "1.5");
        assert_eq!(format_value(-0.0000000001), "0");
        assert_eq!(format_precise(0.1 + 0.2), "0.3");
        assert_eq!(format_vec3(glam::DVec3::new(1.0, -2.0, 0.25)), "1 -2 0.25");
    }
}
