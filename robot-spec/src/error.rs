//! Errors in a robot description: where (file, line, column, key path), what is wrong, what
//! would be valid.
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
    /// An error at `line:column` of `text`, underlining `width` characters.
    #[allow(clippy::too_many_arguments)]
    pub fn at(
        file: &str,
        text: &str,
        line: usize,
        column: usize,
        width: usize,
        path: impl Into<String>,
        message: impl Into<String>,
        help: Option<String>,
    ) -> SpecError {
        let source_line = if line == 0 {
            None
        } else {
            text.lines().nth(line - 1).map(str::to_owned)
        };
        SpecError {
            file: file.to_owned(),
            line,
            column,
            path: path.into(),
            message: message.into(),
            help,
            source_line,
            width: width.max(1),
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
        // Among equally near names, the one sharing the longest prefix is the likelier typo
        // (`psi` is `psi_m`, not `rs`).
        .min_by_key(|(d, c)| (*d, usize::MAX - common_prefix(c)))
        .map(|(_, c)| c)
}

fn list(candidates: &[&str]) -> String {
    candidates
        .iter()
        .map(|c| format!("`{c}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

pub(crate) fn suggestion(name: &str, candidates: &[&str], what: &str) -> String {
    match nearest(name, candidates) {
        Some(best) => format!("did you mean `{best}`? valid {what}: {}", list(candidates)),
        None => format!("valid {what}: {}", list(candidates)),
    }
}

/// What a field of the schema holds, for "missing field" help.
pub(crate) fn field_doc(field: &str, parent: Option<&str>) -> &'static str {
    match field {
        "name" => match parent {
            Some("") => "the robot's name, a snake_case identifier such as `kr5_arc`",
            Some(p) if p.starts_with("joints") => "the joint's name, e.g. `a1`",
            _ => "a name",
        },
        "dh_convention" => "`standard` or `modified` (which DH table the joints use)",
        "joints" => "the list of joints, base to tool",
        "a" => "DH link length in m",
        "alpha" => "DH link twist in rad (or `deg(...)`)",
        "d" => "DH link offset in m",
        "link" => "the link's `mass`, `com` and `inertia`",
        "mass" => "the mass in kg",
        "com" => "the centre of mass `[x, y, z]` in m, in the link frame",
        "gravity" => "the gravity vector `[x, y, z]` in m/s^2, base frame",
        "tcp" => "the tool centre point `[x, y, z]` in m, in the last frame",
        "q_limits" => "the joint position limits `[min, max]` in rad",
        "inertia" => "`{xx, yy, zz, xy, xz, yz}` in kg m^2, about the centre of mass",
        "xx" | "yy" | "zz" | "xy" | "xz" | "yz" => "an inertia tensor entry in kg m^2",
        "gear_ratio" => "motor revolutions per joint revolution (non-zero)",
        "motor" => "the PMSM constants",
        "pole_pairs" => "the number of pole pairs (a positive integer)",
        "rs" => "the phase resistance in ohm",
        "ld" => "the d-axis inductance in H",
        "lq" => "the q-axis inductance in H",
        "psi_m" => "the permanent-magnet flux linkage in Wb",
        "j" => "the rotor inertia in kg m^2",
        "b" => "the viscous friction at the motor shaft in N m s/rad",
        "v_threshold" => "the threshold voltage of a conducting inverter device in V",
        "r_on" => "the on-state resistance of a conducting inverter device in ohm",
        _ => "a value",
    }
}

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
            crate::parse::MAX_NODES,
            crate::parse::MAX_JOINTS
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

/// Converts a serde-saphyr error for `text` (the contents of `file`) into a [`SpecError`].
///
/// `tree` is the document as generic YAML (for key paths), if it parses as such.
pub(crate) fn from_yaml(
    err: &serde_saphyr::Error,
    text: &str,
    file: &str,
    tree: Option<&crate::parse::Tree>,
) -> SpecError {
    use serde_saphyr::Error as E;
    let path_at =
        |line: usize, column: usize| tree.and_then(|t| crate::parse::path_in(t, line, column));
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
            let parent = location
                .and_then(|l| path_at(l.line() as usize, l.column() as usize))
                .map(|(p, on_key)| parent_path(&p, on_key).to_owned());
            (
                format!("missing field `{field}`"),
                Some(format!(
                    "add `{field}`: {}",
                    field_doc(field, parent.as_deref())
                )),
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
            let (message, help) = match path.as_deref().and_then(|p| Some((p, expected_kind(p)?))) {
                Some((p, kind)) => (
                    format!("wrong type: expected {kind}, found {found}{detail}"),
                    field_help(last_key(p), parent_path(p, true)),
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
    SpecError::at(file, text, line, column, width, path, message, help)
}

/// User text for a message: control characters escaped, at most 60 characters (a 3 MB name
/// must not become a 3 MB message).
pub(crate) fn clip(s: &str) -> String {
    let escaped = s.escape_debug().to_string();
    if escaped.chars().count() <= 60 {
        escaped
    } else {
        let head: String = escaped.chars().take(57).collect();
        format!("{head}...")
    }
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

/// The last key of a path (`joints[2].link.mass` -> `mass`, `poses.home[1]` -> `home`).
fn last_key(path: &str) -> &str {
    let key = path.rsplit('.').next().unwrap_or(path);
    key.split('[').next().unwrap_or(key)
}

/// What the schema expects at `path`.
fn expected_kind(path: &str) -> Option<&'static str> {
    let indexed = path.ends_with(']');
    let parent_is_pose = path.starts_with("poses.");
    let key = last_key(path);
    if indexed && key == "joints" {
        return Some("a joint (a mapping with `name`, `a`, `alpha`, `d`, `link`)");
    }
    if indexed {
        return Some("a number");
    }
    if parent_is_pose && path.matches('.').count() == 1 {
        return Some("a list of joint values in rad");
    }
    Some(match key {
        "a"
        | "alpha"
        | "d"
        | "theta_offset"
        | "qd_max"
        | "qdd_max"
        | "mass"
        | "xx"
        | "yy"
        | "zz"
        | "xy"
        | "xz"
        | "yz"
        | "gear_ratio"
        | "gear_efficiency"
        | "pole_pairs"
        | "rs"
        | "ld"
        | "lq"
        | "psi_m"
        | "j"
        | "b"
        | "tau_c"
        | "i_max"
        | "speed_max"
        | "dc_bus"
        | "auxiliary_power"
        | "gear_efficiency_backward"
        | "winding_temperature"
        | "copper_coefficient"
        | "supply_efficiency"
        | "coulomb"
        | "viscous"
        | "v_threshold"
        | "r_on"
        | "switching_energy"
        | "switching_frequency" => "a number",
        "gravity" | "tcp" | "com" => "a list of 3 numbers such as `[0.0, 0.0, 0.0]`",
        "q_limits" => "a list `[min, max]` in rad",
        "joints" => "a list of joints",
        "link" | "inertia" | "drive" | "motor" | "cabinet" | "payload" | "friction"
        | "inverter" => "a mapping of `key: value` pairs",
        "poses" => "a mapping from pose names to lists of joint values",
        "name" => "a name",
        "dh_convention" => "`standard` or `modified`",
        "dc_link" => "`shared` or `per_drive`",
        "" => "a robot description (a mapping with `name`, `dh_convention`, `joints`, ...)",
        _ => return None,
    })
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

/// Help for a wrongly typed field.
fn field_help(key: &str, parent: &str) -> Option<String> {
    match field_doc(key, Some(parent)) {
        "a value" => None,
        doc => Some(format!("`{key}` is {doc}")),
    }
}

/// `x` rounded to 12 significant digits, for messages (no `0.021500000000000002`).
pub(crate) fn num(x: f64) -> String {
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
        let e = SpecError::at("f.yaml", &text, 1, 301, 3, "", "here", None);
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
