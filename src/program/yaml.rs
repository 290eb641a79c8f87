//! The program file as a generic YAML tree with the position of every key and value, and the
//! located errors the reader of that tree reports.
//!
//! The program format is read in two steps: serde-saphyr turns the text into this tree (only
//! YAML syntax and the budgets against hostile documents can fail here), then the format's
//! tables ([`super::schema`]) and [`super::parse`] walk it. Every problem of the file is
//! reported at once, each with file, line, column, key path and what would be valid, in the
//! same rendering as robot-description errors ([`robot_spec::SpecError`]).

use robot_spec::{Source, Span, SpecError, SpecErrors};
use serde_saphyr::Spanned;

/// Largest accepted program file, bytes (a program with the most robots and moves the format
/// allows is a few hundred KiB).
pub const MAX_INPUT_BYTES: usize = 1024 * 1024;
/// Budget on YAML nodes (16 robots of 256 entries with a few values each need about 40 000).
const MAX_NODES: usize = 100_000;
/// Budget on parser events.
const MAX_EVENTS: usize = 200_000;
/// Budget on nesting depth (the schema is five levels deep).
const MAX_DEPTH: usize = 16;
/// Budget on aliases and anchors.
const MAX_ALIASES: usize = 1_000;
/// Budget on events replayed from aliases (alias bombs grow exponentially).
const MAX_REPLAYED_EVENTS: usize = 20_000;

/// The program file as a YAML tree with positions: the same generic tree the robot format's
/// field checks walk.
pub use robot_spec::schema::tree::{Node, Value};

fn options() -> serde_saphyr::Options {
    let mut budget = serde_saphyr::Budget::default();
    budget.max_nodes = MAX_NODES;
    budget.max_events = MAX_EVENTS;
    budget.max_depth = MAX_DEPTH;
    budget.max_aliases = MAX_ALIASES;
    budget.max_anchors = MAX_ALIASES;
    budget.max_documents = 1;
    budget.max_total_scalar_bytes = MAX_INPUT_BYTES;
    budget.max_recorded_anchor_events = MAX_REPLAYED_EVENTS;
    budget.max_merge_keys = MAX_ALIASES;
    budget.max_reader_input_bytes = Some(MAX_INPUT_BYTES);
    let mut alias_limits = serde_saphyr::options::AliasLimits::default();
    alias_limits.max_total_replayed_events = MAX_REPLAYED_EVENTS;
    alias_limits.max_replay_stack_depth = MAX_DEPTH;
    let mut options = serde_saphyr::Options::default();
    options.budget = Some(budget);
    options.alias_limits = alias_limits;
    options.duplicate_keys = serde_saphyr::DuplicateKeyPolicy::Error;
    options.with_snippet = false;
    options
}

/// `text` (the contents of `file`) as a tree. Errors: size, YAML syntax, duplicate keys,
/// exhausted budgets; each located where the parser stopped.
pub fn tree(text: &str, file: &str) -> Result<Node, SpecErrors> {
    if text.len() > MAX_INPUT_BYTES {
        return Err(SpecError::without_location(
            file,
            format!(
                "file is too large: {} bytes, the limit is {MAX_INPUT_BYTES} bytes",
                text.len()
            ),
            Some("a program file is a few KiB of YAML; is this the right file?".into()),
        )
        .into());
    }
    serde_saphyr::from_str_with_options::<Node>(text, options()).map_err(|e| {
        let mut inner = e.without_snippet();
        if let serde_saphyr::Error::AliasError { error, .. } = inner {
            inner = error.without_snippet();
        }
        let (line, column) = inner
            .location()
            .filter(|l| l.line() > 0)
            .map_or((0, 0), |l| (l.line() as usize, l.column() as usize));
        let (message, help) = match inner {
            serde_saphyr::Error::DuplicateMappingKey { key, .. } => (
                match key {
                    Some(k) => format!("duplicate key `{}`", clip(k)),
                    None => "duplicate key".to_owned(),
                },
                Some("each key may appear only once in a mapping; remove or rename one".into()),
            ),
            serde_saphyr::Error::Budget { .. }
            | serde_saphyr::Error::AliasReplayLimitExceeded { .. }
            | serde_saphyr::Error::AliasExpansionLimitExceeded { .. }
            | serde_saphyr::Error::AliasReplayStackDepthExceeded { .. } => (
                "the document exceeds the program parser's limits (too large, too deep, or \
                 too many aliases)"
                    .to_owned(),
                Some("a program file is a few KiB of plain YAML; is this the right file?".into()),
            ),
            serde_saphyr::Error::Eof { .. } => (
                "the file is empty or truncated".to_owned(),
                Some("a program needs at least `robots:` (see docs/program-format.md)".into()),
            ),
            other => (
                format!("not valid YAML: {}", clip(&other.to_string())),
                None,
            ),
        };
        if line == 0 {
            SpecError::without_location(file, message, help).into()
        } else {
            SpecError::at(
                &Source { file, text },
                Span::new(line, column, 1),
                "",
                message,
                help,
            )
            .into()
        }
    })
}

/// At most 60 characters of user text in a message.
pub fn clip(s: &str) -> String {
    let mut out: String = s.chars().take(60).collect();
    if s.chars().count() > 60 {
        out.push_str("...");
    }
    out.escape_debug().to_string()
}

/// Collects located errors for one file.
pub struct Errors<'a> {
    /// The file's text.
    pub text: &'a str,
    /// The file, as named in messages.
    pub file: &'a str,
    /// The errors so far.
    pub list: Vec<SpecError>,
}

impl<'a> Errors<'a> {
    /// A collector for `file` with contents `text`.
    pub fn new(text: &'a str, file: &'a str) -> Self {
        Errors {
            text,
            file,
            list: Vec::new(),
        }
    }

    /// An error at `loc`, underlining `width` characters.
    pub fn at(
        &mut self,
        loc: &serde_saphyr::Location,
        width: usize,
        path: &str,
        message: impl Into<String>,
        help: Option<String>,
    ) {
        self.list.push(SpecError::at(
            &Source {
                file: self.file,
                text: self.text,
            },
            Span::new(loc.line() as usize, loc.column() as usize, width),
            path,
            message,
            help,
        ));
    }

    /// An error at a value, underlining its text.
    pub fn value(
        &mut self,
        node: &Node,
        path: &str,
        message: impl Into<String>,
        help: Option<String>,
    ) {
        let width = (node.referenced.span().len() as usize).max(1);
        let loc = node.referenced;
        self.at(&loc, width, path, message, help);
    }

    /// An error at a key.
    pub fn key(
        &mut self,
        key: &Spanned<String>,
        path: &str,
        message: impl Into<String>,
        help: Option<String>,
    ) {
        let loc = key.referenced;
        self.at(&loc, key.value.chars().count(), path, message, help);
    }

    /// Errors in another file (a robot description the program names), kept as they are.
    pub fn extend(&mut self, errs: SpecErrors) {
        self.list.extend(errs.errors);
    }

    /// `Ok` when nothing was reported; else the errors of this file in file order, then
    /// those of the robot descriptions it names.
    pub fn finish(mut self) -> Result<(), SpecErrors> {
        let file = self.file;
        self.list
            .sort_by_key(|e| (e.file != file, e.file.clone(), e.line, e.column));
        if self.list.is_empty() {
            Ok(())
        } else {
            Err(SpecErrors { errors: self.list })
        }
    }
}

/// `path.key`, or `key` at the top.
pub fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_owned()
    } else {
        format!("{path}.{key}")
    }
}

/// A "valid ..." help listing `candidates`, with the nearest one first when `name` looks like
/// a typo of it (the same help as the robot format's).
pub use robot_spec::error::suggestion;
