//! serde-saphyr's errors in the words of the robot format: what the key at the position holds
//! (from the format's tables, [`crate::schema::robot`]), the key path, and what would be
//! valid, instead of the library's internal wording.

use crate::error::{Source, Span, SpecError, clip, suggestion};
use crate::schema::{self, robot::ROBOT};

fn describe_breach(breach: &serde_saphyr::budget::BudgetBreach) -> (String, String) {
    use serde_saphyr::budget::BudgetBreach as B;
    let help = match breach {
        B::Documents { .. } => "remove the `---` document separator and what follows it",
        B::Depth { .. } => "a robot description nests at most a few levels; check the indentation",
        B::Aliases { .. }
        | B::Anchors { .. }
        | B::AliasAnchorRatio { .. }
        | B::RecordedAnchorEvents { .. }
        | B::RecordedAnchorBytes { .. } => {
            "use anchors and aliases only for a few small repeated values"
        }
        _ => "is this the right file?",
    };
    let message = match breach {
        B::Nodes { .. } => format!(
            "document too large: more than {} YAML values (a robot description has at most \
             {} joints and needs a few thousand)",
            super::MAX_NODES,
            super::MAX_JOINTS
        ),
        B::Events { events } => format!("document too large: more than {events} YAML events"),
        B::Depth { depth } => format!(
            "document nested too deeply ({depth} levels); a robot description is at most 5 levels deep"
        ),
        B::Aliases { aliases } => format!("too many aliases ({aliases})"),
        B::Anchors { anchors } => format!("too many anchors ({anchors})"),
        B::AliasAnchorRatio { aliases, anchors } => format!(
            "too many aliases ({aliases}) for the anchors defined ({anchors}): this looks like an alias bomb"
        ),
        B::RecordedAnchorEvents { .. } | B::RecordedAnchorBytes { .. } => {
            "anchored values too large: this looks like an alias bomb".to_owned()
        }
        B::Documents { documents } => format!(
            "{documents} YAML documents in one file; a robot description is a single document"
        ),
        B::ScalarBytes { total_scalar_bytes } => {
            format!("document too large: {total_scalar_bytes} bytes of values")
        }
        B::InputBytes { input_bytes } => format!("file too large: {input_bytes} bytes"),
        other => format!("document exceeds the parser's limits ({other:?})"),
    };
    (message, help.to_owned())
}

/// A serde-saphyr error in `source` as a [`SpecError`].
///
/// `tree` is the document as generic YAML (for key paths), if it parses as such.
pub(super) fn translate(
    err: &serde_saphyr::Error,
    source: &Source<'_>,
    tree: Option<&super::Tree>,
) -> SpecError {
    let text = source.text;
    use serde_saphyr::Error as E;
    let path_at = |line: usize, column: usize| tree.and_then(|t| super::path_in(t, line, column));
    let mut err = err.without_snippet();
    // An error inside an aliased value is reported where the alias is used (the path is the
    // use site's too); the message is the inner error's.
    let location = err.location().filter(|l| l.line() > 0);
    if let E::AliasError { error, .. } = err {
        err = error.without_snippet();
    }
    let (message, help): (String, Option<String>) = match err {
        E::SerdeUnknownField {
            field, expected, ..
        } => (
            format!("unknown field `{}`", clip(field)),
            Some(suggestion(field, expected, "fields here")),
        ),
        E::SerdeUnknownVariant {
            variant, expected, ..
        } => (
            format!("unknown value `{}`", clip(variant)),
            Some(suggestion(variant, expected, "values")),
        ),
        E::SerdeMissingField { field, .. } => {
            let table = location
                .and_then(|l| path_at(l.line() as usize, l.column() as usize))
                .and_then(|(p, on_key)| schema::table_at(&ROBOT, parent_path(&p, on_key)));
            (
                format!("missing field `{field}`"),
                Some(schema::missing_help(&ROBOT, table, field)),
            )
        }
        E::DuplicateMappingKey { key, .. } => (
            match key {
                Some(k) => format!("duplicate key `{}`", clip(k)),
                None => "duplicate key".to_owned(),
            },
            Some("each key may appear only once in a mapping; remove or rename one".to_owned()),
        ),
        E::SerdeInvalidType { .. }
        | E::SerdeInvalidValue { .. }
        | E::Unexpected { .. }
        | E::InvalidScalar { .. }
        | E::NullIntoString { .. }
        | E::HookError { .. } => {
            // The library's wording ("expected string scalar") describes its internals; the
            // schema knows what this key holds.
            let detail = match err {
                E::HookError { msg, .. } => format!(" ({})", sanitize(msg)),
                _ => String::new(),
            };
            let (line, column) =
                location.map_or((0, 0), |l| (l.line() as usize, l.column() as usize));
            let found = found_text(text, line, column);
            // A type error is never about a key: at a key's position it is about the block
            // mapping that starts there.
            let path = path_at(line, column).map(|(p, on_key)| parent_path(&p, on_key).to_owned());
            let (message, help) = match path
                .as_deref()
                .and_then(|p| Some((p, schema::expected_at(&ROBOT, p)?)))
            {
                Some((p, kind)) => (
                    format!("wrong type: expected {kind}, found {found}{detail}"),
                    field_help(p),
                ),
                None => (format!("wrong type: found {found}{detail}"), None),
            };
            // `90deg` as the command line writes it: say how a file writes it.
            let unit = found
                .trim_matches('`')
                .strip_suffix("deg")
                .map(|n| (n.trim(), "deg"))
                .or_else(|| {
                    found
                        .trim_matches('`')
                        .strip_suffix("rad")
                        .map(|n| (n.trim(), "rad"))
                });
            match unit {
                Some((n, unit)) if n.parse::<f64>().is_ok() => (
                    message,
                    Some(format!(
                        "in a robot file the unit is written as a function: `{unit}({n})`"
                    )),
                ),
                _ => (message, help),
            }
        }
        E::SerdeInvalidLength { len, expected, .. } => (
            format!("wrong length: expected {expected}, found {len} entries"),
            None,
        ),
        E::Budget { breach, .. } => {
            let (message, help) = describe_breach(breach);
            (message, Some(help))
        }
        E::AliasReplayLimitExceeded { .. }
        | E::AliasExpansionLimitExceeded { .. }
        | E::AliasReplayStackDepthExceeded { .. } => (
            "aliases expand to too much data: this looks like an alias bomb".to_owned(),
            Some("use anchors and aliases only for small repeated values".to_owned()),
        ),
        E::MultipleDocuments { .. } => (
            "more than one YAML document in the file".to_owned(),
            Some("a robot description is a single document; remove the `---` separator".to_owned()),
        ),
        E::UnknownAnchor { .. } => (
            "alias to an anchor that is not defined".to_owned(),
            Some(
                "define the anchor (`&name value`) before its first use (`*name`), or write the \
                 value out"
                    .to_owned(),
            ),
        ),
        E::Eof { .. } => (
            "unexpected end of file".to_owned(),
            Some("the file is empty or truncated".to_owned()),
        ),
        E::InvalidUtf8Input => ("the file is not valid UTF-8 text".to_owned(), None),
        other => {
            use serde_saphyr::MessageFormatter as _;
            let m = sanitize(&serde_saphyr::UserMessageFormatter.format_message(other));
            let help = if m.contains("tab") {
                "YAML does not allow tabs in indentation; indent with spaces"
            } else if m.contains("recursion") || m.contains("nesting") {
                "a robot description nests at most a few levels of `[...]`, `{...}` or indentation"
            } else {
                "this is not valid YAML; check the indentation, colons and brackets here and on \
                 the lines above (an unclosed `[` or `{` is reported where the parser gives up)"
            };
            (m, Some(help.to_owned()))
        }
    };
    let mut message = message;
    let (mut line, mut column, mut width) = match location {
        Some(loc) => (
            loc.line() as usize,
            loc.column().max(1) as usize,
            loc.span().len() as usize,
        ),
        _ => (0, 0, 1),
    };
    if line > 0 && message.contains("tab") {
        // The scanner reports the token it was reading; the tab that broke it may be on a
        // later line, and that is what the user has to fix.
        if let Some((l, c)) = first_tab_from(text, line, column) {
            (line, column, width) = (l, c, 1);
            message = "tab character in the indentation".to_owned();
        }
    }
    let path = match path_at(line, column) {
        // A missing field is reported at the first key of its mapping: the path is the
        // mapping's.
        Some((p, on_key))
            if matches!(
                err,
                E::SerdeMissingField { .. }
                    | E::SerdeInvalidType { .. }
                    | E::SerdeInvalidValue { .. }
                    | E::Unexpected { .. }
                    | E::InvalidScalar { .. }
                    | E::NullIntoString { .. }
                    | E::HookError { .. }
            ) =>
        {
            parent_path(&p, on_key).to_owned()
        }
        Some((p, _)) => p,
        None => String::new(),
    };
    SpecError::at(source, Span::new(line, column, width), path, message, help)
}

/// Removes control characters (they could come from the input) before text reaches a terminal.
fn sanitize(m: &str) -> String {
    m.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect()
}

/// The first tab at or after `line:column` (1-based), as a position.
fn first_tab_from(text: &str, line: usize, column: usize) -> Option<(usize, usize)> {
    for (i, l) in text.lines().enumerate().skip(line - 1) {
        let skip = if i + 1 == line { column - 1 } else { 0 };
        if let Some(c) = l.chars().skip(skip).position(|c| c == '\t') {
            return Some((i + 1, skip + c + 1));
        }
    }
    None
}

/// What the text at `line:column` is, for a "found ..." message.
fn found_text(text: &str, line: usize, column: usize) -> String {
    let Some(src) = line.checked_sub(1).and_then(|l| text.lines().nth(l)) else {
        return "something else".to_owned();
    };
    let rest: String = src.chars().skip(column.saturating_sub(1)).collect();
    // An empty value is reported at the colon of its key.
    let rest = rest.strip_prefix(':').unwrap_or(&rest).trim();
    if rest.starts_with('[') || rest.starts_with("- ") || rest == "-" {
        "a list".to_owned()
    } else if rest.starts_with('{') {
        "a mapping".to_owned()
    } else if rest.is_empty() || rest.starts_with('#') {
        "nothing (an empty value or a nested block)".to_owned()
    } else {
        let token: String = rest
            .chars()
            .take_while(|c| !matches!(c, ',' | ']' | '}' | '#'))
            .take(40)
            .collect();
        let token = token.trim();
        if token.ends_with(':') || rest.contains(": ") {
            "a mapping".to_owned()
        } else {
            format!("`{}`", sanitize(token))
        }
    }
}

/// The path of the mapping a key belongs to, when `path` ends on that key.
fn parent_path(path: &str, on_key: bool) -> &str {
    if !on_key {
        return path;
    }
    match path.rfind('.') {
        Some(i) => &path[..i],
        None => "",
    }
}

/// Help for a wrongly typed field: what it holds.
fn field_help(path: &str) -> Option<String> {
    // An item of a list, or a number of a list: the list's field.
    let mut list = path;
    while let Some(i) = list.strip_suffix(']').and_then(|p| p.rfind('[')) {
        list = &list[..i];
    }
    let field = schema::field_at(&ROBOT, list)?;
    Some(format!("`{}` is {}", field.name, field.doc))
}
