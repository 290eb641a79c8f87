//! User-supplied strings (joint names from a robot file, file names) as they may be printed
//! to a terminal: control characters (C0, DEL, C1), which could move the cursor, clear the
//! screen or hide text, are shown as escapes; everything else is kept as written.

use std::borrow::Cow;

fn is_control(c: char) -> bool {
    c.is_control()
}

/// `s` with every control character written as `\n`, `\r`, `\t`, `\0` or `\u{..}`.
///
/// ```
/// # use robot_energy::text::escape;
/// assert_eq!(escape("a1"), "a1");
/// assert_eq!(escape("a\u{1b}[2Jb\r"), "a\\u{1b}[2Jb\\r");
/// assert_eq!(escape("Gelenk ä"), "Gelenk ä");
/// ```
pub fn escape(s: &str) -> Cow<'_, str> {
    if !s.chars().any(is_control) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        match c {
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            '\0' => out.push_str("\\0"),
            c if is_control(c) => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
            c => out.push(c),
        }
    }
    Cow::Owned(out)
}

/// Every line of `text` with control characters escaped, the line breaks kept: for output
/// assembled from user strings and our own formatting.
pub fn escape_lines(text: &str) -> Cow<'_, str> {
    if !text.chars().any(|c| is_control(c) && c != '\n') {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for (k, line) in text.split('\n').enumerate() {
        if k > 0 {
            out.push('\n');
        }
        out.push_str(&escape(line));
    }
    Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controls_are_escaped_and_lines_kept() {
        assert_eq!(escape("x\u{0}y\u{7f}\u{9b}"), "x\\0y\\u{7f}\\u{9b}");
        assert_eq!(escape_lines("a\u{1b}\nb\tc\n"), "a\\u{1b}\nb\\tc\n");
        assert!(matches!(escape_lines("plain\ntext\n"), Cow::Borrowed(_)));
    }
}
