//! A scan of the URDF's XML text, before and beside urdf-rs: the tags in order (comments,
//! CDATA, processing instructions and the DOCTYPE skipped), for the nesting depth, checked
//! before parsing (the XML parser recurses once per level, so a file nested 200,000 deep
//! would overflow the stack), and for the joint or link around a malformed vector attribute
//! (urdf-rs reports the value, not where it is).
//!
//! The scan reads well-formed XML exactly; on malformed text it may stop early, which is
//! harmless: the parser refuses that text anyway, before it nests any deeper.

/// One start or end tag.
#[derive(Debug, Clone, PartialEq)]
struct Tag<'a> {
    /// The element's name.
    name: &'a str,
    /// The raw text after the name (attributes), without a trailing `/`.
    attrs: &'a str,
    /// 1-based line of the `<`.
    line: usize,
    /// `</name>`.
    end: bool,
    /// `<name ... />`.
    self_closing: bool,
}

/// The tags of `text` in order.
struct Tags<'a> {
    text: &'a str,
    pos: usize,
    line: usize,
    /// Where `line` was counted up to.
    counted: usize,
}

impl<'a> Tags<'a> {
    fn new(text: &'a str) -> Self {
        Self {
            text,
            pos: 0,
            line: 1,
            counted: 0,
        }
    }

    /// The byte after the first `end` at or after `from`, if any.
    fn past(&self, from: usize, end: &str) -> Option<usize> {
        self.text[from..].find(end).map(|i| from + i + end.len())
    }

    /// The byte after the `>` that closes the markup starting at `from` (`<!DOCTYPE`, a tag):
    /// quoted text and, for a DOCTYPE, its bracketed internal subset skipped.
    fn close(&self, from: usize) -> Option<usize> {
        let bytes = self.text.as_bytes();
        let mut quote = None;
        let mut brackets = 0usize;
        for (i, &b) in bytes.iter().enumerate().skip(from) {
            match (quote, b) {
                (Some(q), _) if b == q => quote = None,
                (Some(_), _) => {}
                (None, b'"' | b'\'') => quote = Some(b),
                (None, b'[') => brackets += 1,
                (None, b']') => brackets = brackets.saturating_sub(1),
                (None, b'>') if brackets == 0 => return Some(i + 1),
                _ => {}
            }
        }
        None
    }
}

impl<'a> Iterator for Tags<'a> {
    type Item = Tag<'a>;

    fn next(&mut self) -> Option<Tag<'a>> {
        loop {
            let start = self.pos + self.text[self.pos..].find('<')?;
            let rest = &self.text[start..];
            let skip_to = if rest.starts_with("<!--") {
                self.past(start, "-->")
            } else if rest.starts_with("<![CDATA[") {
                self.past(start, "]]>")
            } else if rest.starts_with("<?") {
                self.past(start, "?>")
            } else if rest.starts_with("<!") {
                self.close(start)
            } else {
                None
            };
            if rest.starts_with("<!") || rest.starts_with("<?") {
                self.pos = skip_to?;
                continue;
            }
            let end_at = self.close(start)?;
            self.line += self.text[self.counted..start].matches('\n').count();
            self.counted = start;
            self.pos = end_at;
            let inner = &self.text[start + 1..end_at - 1];
            let (end, inner) = match inner.strip_prefix('/') {
                Some(i) => (true, i),
                None => (false, inner),
            };
            let (self_closing, inner) = match inner.strip_suffix('/') {
                Some(i) => (true, i),
                None => (false, inner),
            };
            let name_len = inner
                .find(|c: char| c.is_whitespace())
                .unwrap_or(inner.len());
            return Some(Tag {
                name: &inner[..name_len],
                attrs: &inner[name_len..],
                line: self.line,
                end,
                self_closing,
            });
        }
    }
}

/// The attributes `(name, raw value)` of a tag's attribute text.
fn attributes(mut s: &str) -> impl Iterator<Item = (&str, &str)> {
    std::iter::from_fn(move || {
        let (name, rest) = s.split_once('=')?;
        let rest = rest.trim_start();
        let quote = rest.chars().next().filter(|c| *c == '"' || *c == '\'')?;
        let (value, after) = rest[1..].split_once(quote)?;
        s = after;
        Some((name.trim(), value))
    })
}

/// `Err(line)` of the first element nested deeper than `limit` levels (the root is level 1).
pub(super) fn check_depth(text: &str, limit: usize) -> Result<(), usize> {
    let mut depth = 0usize;
    for t in Tags::new(text) {
        if t.end {
            depth = depth.saturating_sub(1);
        } else if !t.self_closing {
            depth += 1;
            if depth > limit {
                return Err(t.line);
            }
        }
    }
    Ok(())
}

/// URDF's vector attributes and their lengths.
const VECTORS: [(&str, usize); 5] = [
    ("xyz", 3),
    ("rpy", 3),
    ("size", 3),
    ("scale", 3),
    ("rgba", 4),
];

/// Where the malformed vector of urdf-rs's error `message` ("... for [VALUE]") is: the first
/// vector attribute whose value is quoted in the message and does not hold its count of
/// numbers (counted as urdf-rs does), as `joint `NAME` (line L): <TAG ATTR="VALUE">`, the
/// joint or link being the innermost around it. `None` when there is no such attribute.
pub(super) fn locate_bad_vector(text: &str, message: &str) -> Option<String> {
    let mut open: Vec<(&str, Option<&str>)> = Vec::new();
    for t in Tags::new(text) {
        if t.end {
            open.pop();
            continue;
        }
        let attrs: Vec<(&str, &str)> = attributes(t.attrs).collect();
        let named = attrs.iter().find(|(k, _)| *k == "name").map(|(_, v)| *v);
        let bad = attrs.iter().find(|(k, v)| {
            VECTORS.iter().any(|(name, n)| {
                name == k
                    && message.contains(&format!("for [{v}]"))
                    && v.split_whitespace()
                        .filter(|x| x.parse::<f64>().is_ok())
                        .count()
                        != *n
            })
        });
        if let Some((k, v)) = bad {
            let owner = open
                .iter()
                .chain(std::iter::once(&(t.name, named)))
                .rev()
                .find(|(tag, _)| matches!(*tag, "joint" | "link" | "material"))
                .map(|(tag, name)| format!("{tag} `{}` ", name.unwrap_or("?")))
                .unwrap_or_default();
            return Some(format!(
                "{owner}(line {}): <{} {k}=\"{v}\">",
                t.line, t.name
            ));
        }
        if !t.self_closing {
            open.push((t.name, named));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tags_skip_comments_cdata_instructions_and_quoted_brackets() {
        let t = "<?xml version=\"1.0\"?>\n<!DOCTYPE r [<!ENTITY e \"<x>\">]>\n<r a=\"1 > 0\">\n<!-- <c> -->\n<![CDATA[<d>]]><b/>\n</r>";
        let tags: Vec<(&str, usize, bool, bool)> = Tags::new(t)
            .map(|t| (t.name, t.line, t.end, t.self_closing))
            .collect();
        assert_eq!(
            tags,
            [
                ("r", 3, false, false),
                ("b", 5, false, true),
                ("r", 6, true, false)
            ]
        );
    }

    #[test]
    fn depth_counts_open_elements_only() {
        let t = "<a>\n<b/><b></b>\n<c><d/></c></a>";
        assert_eq!(check_depth(t, 2), Ok(()));
        assert_eq!(check_depth(t, 1), Err(2));
        let deep = format!("{}{}", "<x>".repeat(100), "</x>".repeat(100));
        assert_eq!(check_depth(&deep, 100), Ok(()));
        assert_eq!(check_depth(&deep, 99), Err(1));
    }

    #[test]
    fn a_bad_vector_is_found_with_its_joint() {
        let t = "<robot>\n<link name=\"a\"><visual><origin xyz=\"1 0\"/></visual></link>\n<joint name=\"j\" type=\"fixed\">\n<axis xyz=\"1 0\"/></joint></robot>";
        assert_eq!(
            locate_bad_vector(
                t,
                "Wrong vector element count, expected 3 found 2 for [1 0]"
            )
            .as_deref(),
            Some("link `a` (line 2): <origin xyz=\"1 0\">")
        );
        let t = t.replace("<origin xyz=\"1 0\"/>", "");
        assert_eq!(
            locate_bad_vector(&t, "... for [1 0]").as_deref(),
            Some("joint `j` (line 4): <axis xyz=\"1 0\">")
        );
        assert_eq!(locate_bad_vector(&t, "for [1 0 0]"), None);
    }
}
