//! Where a field of a TOML text is: the span locator behind every scene and gains-file error
//! that names a line ([`locate`], [`toml_error`]), from `toml_edit`'s spans.

/// The 1-based line of byte offset `offset` in `text`.
pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// The line of a dotted field such as `physics.dt`, `stands[1].width`, `initial.q[6]` or
/// `waypoints[2]` in a TOML text, from the spans of the parsed document (`toml_edit`): the line
/// of the last key of the path, of an `[[array]]` item's header, or of an array element. Text
/// after a part's name or index (`bandwidth[2] (z)`) is ignored. `None` when the text does not
/// parse or does not hold the key (a default value); an index beyond the array gives the line
/// of the array's key.
pub fn locate(text: &str, field: &str) -> Option<usize> {
    let doc = toml_edit::Document::parse(text).ok()?;
    let mut item = doc.as_item();
    let mut span = None;
    for part in field.split('.') {
        let (name, indices) = field_part(part)?;
        let (key, value) = item.as_table_like()?.get_key_value(name)?;
        span = key.span().or(span);
        item = value;
        for i in indices {
            let Some(element) = item.get(i) else {
                return span.map(|s| line_of(text, s.start));
            };
            span = element.span().or(span);
            item = element;
        }
    }
    span.map(|s| line_of(text, s.start))
}

/// A TOML parse or type error `e` of `text` (a scene, a gains file) as `(line, message)`: the
/// 1-based line of its span, and its message on one line, naming the key where the message
/// does not: the key whose value holds the error (a type error, an array of another length),
/// or the key or table given twice.
pub fn toml_error(text: &str, e: &toml::de::Error) -> (Option<usize>, String) {
    let line = e.span().map(|s| line_of(text, s.start));
    let mut message = e.message().trim().replace('\n', " ");
    let key = e.span().and_then(|s| {
        key_at(text, s.start).or_else(|| {
            // A duplicate key does not parse, so it is no value's key: its span is the key.
            let k = text.get(s)?.trim();
            (message.starts_with("duplicate key") && !k.is_empty() && !k.contains('\n'))
                .then(|| k.trim_matches(['"', '\'']).to_string())
        })
    });
    if let Some(key) = key.filter(|k| !message.contains(k.as_str())) {
        message = if message.starts_with("duplicate key") {
            format!("{message} `{key}`: a key or table is given once")
        } else {
            format!("field `{key}`: {message}")
        };
    }
    (line, message)
}

/// The key whose value holds byte `offset` of a TOML text, the innermost where values nest
/// (inline tables, arrays); `None` when the text does not parse or `offset` lies in no value.
fn key_at(text: &str, offset: usize) -> Option<String> {
    let doc = toml_edit::Document::parse(text).ok()?;
    key_in_table(doc.as_table(), offset).map(str::to_string)
}

fn key_in_table(table: &toml_edit::Table, offset: usize) -> Option<&str> {
    table.iter().find_map(|(key, item)| match item {
        toml_edit::Item::Table(t) => key_in_table(t, offset),
        toml_edit::Item::ArrayOfTables(a) => a.iter().find_map(|t| key_in_table(t, offset)),
        toml_edit::Item::Value(v) => key_in_value(key, v, offset),
        toml_edit::Item::None => None,
    })
}

/// `key` if its value `value` holds `offset`, or the innermost key inside it that does.
fn key_in_value<'a>(key: &'a str, value: &'a toml_edit::Value, offset: usize) -> Option<&'a str> {
    if !value.span().is_some_and(|s| s.contains(&offset)) {
        return None;
    }
    let inner = match value {
        toml_edit::Value::InlineTable(t) => t.iter().find_map(|(k, v)| key_in_value(k, v, offset)),
        toml_edit::Value::Array(a) => a.iter().find_map(|v| key_in_value(key, v, offset)),
        _ => None,
    };
    Some(inner.unwrap_or(key))
}

/// One part of a dotted field: its key and the indices after it (`q[6]` -> `("q", [6])`); what
/// follows the name and the bracketed indices is ignored. `None` for an empty key.
fn field_part(part: &str) -> Option<(&str, Vec<usize>)> {
    let end = part.find(['[', ' ']).unwrap_or(part.len());
    let name = &part[..end];
    let mut indices = Vec::new();
    let mut rest = &part[end..];
    while let Some(inner) = rest.strip_prefix('[') {
        let (index, after) = inner.split_once(']')?;
        indices.push(index.trim().parse().ok()?);
        rest = after;
    }
    (!name.is_empty()).then_some((name, indices))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locate_finds_keys_in_tables_and_arrays() {
        let t = "name = \"a\"\n[physics]\ndt = 1\n[[stands]]\nname = \"a\"\nwidth = [1, 1]\n[[stands]]\nname = \"b\"\nwidth = [0, 1]\n";
        assert_eq!(locate(t, "name"), Some(1));
        assert_eq!(locate(t, "physics.dt"), Some(3));
        assert_eq!(locate(t, "stands[1].width"), Some(9));
        assert_eq!(locate(t, "stands[0].width"), Some(6));
        assert_eq!(locate(t, "stands[1]"), Some(7));
        assert_eq!(locate(t, "stands[0].width[1] (y)"), Some(6));
        assert_eq!(locate(t, "stands[5].width"), Some(4));
        assert_eq!(locate(t, "physics.friction"), None);
        assert_eq!(locate(t, ""), None);
    }

    #[test]
    fn locate_follows_the_document_not_the_layout() {
        // Dotted keys, inline tables, a multi-line array and a header with a comment.
        let t = "physics.dt = 1\nwind = { mean_speed = 2 }\n[initial]\nq = [\n  0,\n  1,\n]\n[[waypoints]]   # lift\ntime = 0\n";
        assert_eq!(locate(t, "physics.dt"), Some(1));
        assert_eq!(locate(t, "wind.mean_speed"), Some(2));
        assert_eq!(locate(t, "initial.q"), Some(4));
        assert_eq!(locate(t, "initial.q[1]"), Some(6));
        assert_eq!(locate(t, "initial.q[7]"), Some(4));
        assert_eq!(locate(t, "waypoints[0]"), Some(8));
        assert_eq!(locate(t, "waypoints[0].time"), Some(9));
    }

    #[test]
    fn a_type_error_names_the_key_of_its_value() {
        let at = |t: &str, needle: &str| key_at(t, t.find(needle).unwrap());
        let t = "name = \"a\"\n[physics]\ndt = \"x\"\nwind = { mean_speed = \"y\", gust_std = 1 }\n[[waypoints]]\nposition = [0, \"z\", 1]\n";
        assert_eq!(at(t, "\"x\"").as_deref(), Some("dt"));
        assert_eq!(at(t, "\"y\"").as_deref(), Some("mean_speed"));
        assert_eq!(at(t, "{").as_deref(), Some("wind"));
        assert_eq!(at(t, "\"z\"").as_deref(), Some("position"));
        assert_eq!(at(t, "[physics]"), None);
    }
}
