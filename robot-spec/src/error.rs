//! Errors in a robot description: where (file, line, column, key path), what is wrong, what
//! would be valid. Parsing ([`crate::parse`]) and validation ([`crate::validate`]) build them;
//! this module only holds and renders them.
//!
//! A proc macro cannot point the compiler at a line of a YAML file, so each error carries its
//! own rendering, in the style of rustc:
//!
//! ```text
//! error: joints[1].link.mass: mass must be positive, found -3
//!  --> robots/arm.yaml:25:13
//!   |
//! 25 |       mass: -3.0
//!   |             ^^^^
//!   = help: a link's mass is in kg; use 0 only for a massless link with zero inertia
//! ```

use core::fmt;

/// The text an error points into, and the file it came from (as the caller names it).
#[derive(Clone, Copy, Debug)]
pub struct Source<'a> {
    /// The file, as messages name it.
    pub file: &'a str,
    /// Its contents.
    pub text: &'a str,
}

/// Where an error points: 1-based line and column (in characters), and how many characters to
/// underline. Line 0 means no position.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Span {
    /// 1-based line; 0 for none.
    pub line: usize,
    /// 1-based column, characters; 0 for none.
    pub column: usize,
    /// Characters to underline (at least 1 is shown).
    pub width: usize,
}

impl Span {
    /// No position (an error about the file as a whole, or where the parser gave none).
    pub const NONE: Span = Span {
        line: 0,
        column: 0,
        width: 1,
    };

    /// `line:column`, underlining `width` characters.
    pub fn new(line: usize, column: usize, width: usize) -> Span {
        Span {
            line,
            column,
            width,
        }
    }

    /// The position and extent of a value the YAML parser located.
    pub fn of(loc: &serde_saphyr::Location) -> Span {
        Span::new(
            loc.line() as usize,
            loc.column() as usize,
            loc.span().len() as usize,
        )
    }

    /// The start of a located value, underlining one character (a mapping that lacks a key).
    pub fn start_of(loc: &serde_saphyr::Location) -> Span {
        Span::new(loc.line() as usize, loc.column() as usize, 1)
    }
}

/// One problem in a robot description.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SpecError {
    /// The file, as the caller named it.
    pub file: String,
    /// 1-based line; 0 when the error has no position (e.g. the file could not be read).
    pub line: usize,
    /// 1-based column, in characters; 0 when the error has no position.
    pub column: usize,
    /// Key path of the offending value, e.g. `joints[2].link.inertia`; empty when the error
    /// concerns no particular key (syntax errors, unreadable files).
    pub path: String,
    /// What is wrong.
    pub message: String,
    /// What would be valid, or how to fix it.
    pub help: Option<String>,
    /// The source line at `line` (for display), if known.
    pub source_line: Option<String>,
    /// Width of the caret under the offending text, characters (at least 1).
    pub width: usize,
}

impl SpecError {
    /// An error at `span` of `source`.
    pub fn at(
        source: &Source<'_>,
        span: Span,
        path: impl Into<String>,
        message: impl Into<String>,
        help: Option<String>,
    ) -> SpecError {
        let source_line = if span.line == 0 {
            None
        } else {
            source.text.lines().nth(span.line - 1).map(str::to_owned)
        };
        SpecError {
            file: source.file.to_owned(),
            line: span.line,
            column: span.column,
            path: path.into(),
            message: message.into(),
            help,
            source_line,
            width: span.width.max(1),
        }
    }

    /// An error about the file as a whole (no position).
    pub fn without_location(file: &str, message: impl Into<String>, help: Option<String>) -> Self {
        SpecError {
            file: file.to_owned(),
            line: 0,
            column: 0,
            path: String::new(),
            message: message.into(),
            help,
            source_line: None,
            width: 1,
        }
    }

    /// True when the error points at a line and column of the file.
    pub fn has_location(&self) -> bool {
        self.line > 0 && self.column > 0
    }
}

/// At most this many characters of a source line are shown; longer lines (a whole robot on
/// one line, a generated file) are cropped around the error.
const MAX_SHOWN: usize = 100;

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.path.is_empty() {
            writeln!(f, "error: {}", self.message)?;
        } else {
            writeln!(f, "error: {}: {}", self.path, self.message)?;
        }
        let gutter = if self.has_location() {
            self.line.to_string().len()
        } else {
            1
        };
        let pad = " ".repeat(gutter);
        if self.has_location() {
            write!(f, "{pad}--> {}:{}:{}", self.file, self.line, self.column)?;
        } else {
            write!(f, "{pad}--> {}", self.file)?;
        }
        if let (true, Some(src)) = (self.has_location(), &self.source_line) {
            // Tabs become one space each, so that the caret stays under its column.
            let chars: Vec<char> = src
                .chars()
                .map(|c| if c == '\t' { ' ' } else { c })
                .collect();
            let col = (self.column - 1).min(chars.len());
            let (start, prefix) = if chars.len() > MAX_SHOWN && col > MAX_SHOWN / 2 {
                (col - MAX_SHOWN / 2, "...")
            } else {
                (0, "")
            };
            let end = (start + MAX_SHOWN).min(chars.len());
            let suffix = if end < chars.len() { "..." } else { "" };
            let shown: String = chars[start..end].iter().collect();
            let caret_at = prefix.len() + (col - start);
            let width = self.width.min(end.saturating_sub(col).max(1));
            write!(
                f,
                "\n{pad} |\n{} | {prefix}{}{suffix}\n{pad} | {}{}",
                self.line,
                shown.trim_end(),
                " ".repeat(caret_at),
                "^".repeat(width)
            )?;
        }
        if let Some(help) = &self.help {
            write!(f, "\n{pad} = help: {help}")?;
        }
        Ok(())
    }
}

impl std::error::Error for SpecError {}

/// Every problem found in one robot description, in file order (at least one).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SpecErrors {
    /// The errors, in file order.
    pub errors: Vec<SpecError>,
}

impl SpecErrors {
    /// The file could not be read.
    pub fn io(file: &str, err: &std::io::Error) -> SpecErrors {
        let help = match err.kind() {
            std::io::ErrorKind::NotFound => {
                Some("check the path, or give the name of a shipped robot".to_owned())
            }
            _ => None,
        };
        SpecError::without_location(file, format!("cannot read `{file}`: {err}"), help).into()
    }

    /// Number of errors.
    pub fn len(&self) -> usize {
        self.errors.len()
    }

    /// Always false: a `SpecErrors` holds at least one error.
    pub fn is_empty(&self) -> bool {
        self.errors.is_empty()
    }

    /// The errors, in file order.
    pub fn iter(&self) -> core::slice::Iter<'_, SpecError> {
        self.errors.iter()
    }
}

impl From<SpecError> for SpecErrors {
    fn from(e: SpecError) -> Self {
        SpecErrors { errors: vec![e] }
    }
}

impl<'a> IntoIterator for &'a SpecErrors {
    type Item = &'a SpecError;
    type IntoIter = core::slice::Iter<'a, SpecError>;
    fn into_iter(self) -> Self::IntoIter {
        self.errors.iter()
    }
}

impl fmt::Display for SpecErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, e) in self.errors.iter().enumerate() {
            if i > 0 {
                f.write_str("\n\n")?;
            }
            write!(f, "{e}")?;
        }
        if self.errors.len() > 1 {
            write!(
                f,
                "\n\nerror: {} errors in `{}`",
                self.errors.len(),
                self.errors[0].file
            )?;
        }
        Ok(())
    }
}

impl std::error::Error for SpecErrors {}

/// Levenshtein distance between two short names.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, &cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The candidate nearest to `name`, if it is near enough to be a plausible typo (for "did you
/// mean" help; the command line uses it for robot names too).
pub fn nearest<'a>(name: &str, candidates: &[&'a str]) -> Option<&'a str> {
    let lower = name.to_lowercase();
    let common_prefix = |c: &str| {
        lower
            .chars()
            .zip(c.chars())
            .take_while(|(a, b)| a == b)
            .count()
    };
    candidates
        .iter()
        .map(|c| (edit_distance(&lower, c), *c))
        .filter(|(d, c)| {
            *d <= (c.chars().count() / 3).max(2)
                || (c.len() >= 3 && lower.contains(c))
                || (lower.len() >= 3 && c.starts_with(&lower))
        })
        // A name cut short is the likeliest typo (`gear` is `gear_ratio`, not `lead`); among
        // equally near names, the one sharing the longest prefix (`psi` is `psi_m`, not `rs`).
        .min_by_key(|(d, c)| {
            let cut_short = lower.len() >= 3 && c.starts_with(&lower);
            (!cut_short, *d, usize::MAX - common_prefix(c))
        })
        .map(|(_, c)| c)
}

fn list(candidates: &[&str]) -> String {
    candidates
        .iter()
        .map(|c| format!("`{c}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// "did you mean `psi_m`? valid fields here: ...": the help for a name that is not one of
/// `candidates` (`what` names them).
pub fn suggestion(name: &str, candidates: &[&str], what: &str) -> String {
    match nearest(name, candidates) {
        Some(best) => format!("did you mean `{best}`? valid {what}: {}", list(candidates)),
        None => format!("valid {what}: {}", list(candidates)),
    }
}

/// User text for a message: control characters escaped, at most 60 characters (a 3 MB name
/// must not become a 3 MB message).
pub fn clip(s: &str) -> String {
    let escaped = s.escape_debug().to_string();
    if escaped.chars().count() <= 60 {
        escaped
    } else {
        let head: String = escaped.chars().take(57).collect();
        format!("{head}...")
    }
}

/// `x` rounded to 12 significant digits, for messages (no `0.021500000000000002`).
pub fn num(x: f64) -> String {
    format!("{x:.11e}")
        .parse::<f64>()
        .map_or_else(|_| x.to_string(), |r| r.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_suggests_plausible_typos_only() {
        let fields = ["pole_pairs", "rs", "ld", "lq", "psi_m", "j", "b"];
        assert_eq!(nearest("psi", &fields), Some("psi_m"));
        assert_eq!(nearest("polepairs", &fields), Some("pole_pairs"));
        assert_eq!(nearest("Rs", &fields), Some("rs"));
        assert_eq!(nearest("resistance", &fields), None);
        assert_eq!(nearest("joint", &["joints", "name"]), Some("joints"));
        assert_eq!(nearest("kr5", &["kr5_arc", "panda"]), Some("kr5_arc"));
    }

    #[test]
    fn long_lines_are_cropped_around_the_column() {
        let text = format!("{}bad{}", "x".repeat(300), "y".repeat(300));
        let source = Source {
            file: "f.yaml",
            text: &text,
        };
        let e = SpecError::at(&source, Span::new(1, 301, 3), "", "here", None);
        let shown = e.to_string();
        let lines: Vec<&str> = shown.lines().collect();
        assert!(lines[3].len() < 120, "{shown}");
        // The caret sits under `bad`.
        let col = lines[4].find('^').unwrap();
        assert_eq!(&lines[3][col..col + 3], "bad");
    }

    #[test]
    fn clip_escapes_and_shortens() {
        assert_eq!(clip("a\tb"), "a\\tb");
        let long = "x".repeat(1000);
        assert_eq!(clip(&long).chars().count(), 60);
        assert!(clip(&long).ends_with("..."));
    }

    #[test]
    fn num_rounds_float_noise() {
        assert_eq!(num(0.001 + 0.0205), "0.0215");
        assert_eq!(num(-2.5), "-2.5");
        assert_eq!(num(1e-5), "0.00001");
    }
}
