//! The program file as a generic YAML tree with the position of every key and value, and the
//! located errors the reader of that tree reports.
//!
//! The program format is read in two steps: serde-saphyr turns the text into this tree (only
//! YAML syntax and the budgets against hostile documents can fail here), then
//! [`super::parse`] walks the tree against the schema. The walk reports every problem of the
//! file at once, each with file, line, column, key path and what would be valid, in the same
//! rendering as robot-description errors ([`robot_spec::SpecError`]).

use robot_spec::{SpecError, SpecErrors};
use serde::Deserialize;
use serde::de::{self, MapAccess, SeqAccess, Visitor};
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

/// A YAML value with positions.
#[derive(Debug)]
pub enum Value {
    /// A mapping, in file order.
    Map(Vec<(Spanned<String>, Node)>),
    /// A sequence.
    Seq(Vec<Node>),
    /// A string scalar.
    Str(String),
    /// A number.
    Num(f64),
    /// `true` or `false`.
    Bool(bool),
    /// `~`, `null` or an empty value.
    Null,
}

/// A value and where it is.
pub type Node = Spanned<Value>;

impl Value {
    /// What kind of value this is, for "found ..." messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Value::Map(_) => "a mapping",
            Value::Seq(_) => "a list",
            Value::Str(_) => "a string",
            Value::Num(_) => "a number",
            Value::Bool(_) => "a boolean",
            Value::Null => "nothing",
        }
    }
}

impl<'de> Deserialize<'de> for Value {
    fn deserialize<D: de::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Value;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str("any YAML value")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
                let mut entries = Vec::new();
                while let Some(key) = map.next_key::<Spanned<Key>>()? {
                    let value = map.next_value::<Node>()?;
                    entries.push((
                        Spanned {
                            value: key.value.0,
                            referenced: key.referenced,
                            defined: key.defined,
                        },
                        value,
                    ));
                }
                Ok(Value::Map(entries))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
                let mut items = Vec::new();
                while let Some(item) = seq.next_element::<Node>()? {
                    items.push(item);
                }
                Ok(Value::Seq(items))
            }
            fn visit_bool<E>(self, v: bool) -> Result<Value, E> {
                Ok(Value::Bool(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Value, E> {
                Ok(Value::Num(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Value, E> {
                Ok(Value::Num(v as f64))
            }
            fn visit_i128<E>(self, v: i128) -> Result<Value, E> {
                Ok(Value::Num(v as f64))
            }
            fn visit_u128<E>(self, v: u128) -> Result<Value, E> {
                Ok(Value::Num(v as f64))
            }
            fn visit_f64<E>(self, v: f64) -> Result<Value, E> {
                Ok(Value::Num(v))
            }
            fn visit_str<E>(self, v: &str) -> Result<Value, E> {
                Ok(Value::Str(v.to_owned()))
            }
            fn visit_bytes<E>(self, _: &[u8]) -> Result<Value, E> {
                Ok(Value::Null)
            }
            fn visit_unit<E>(self) -> Result<Value, E> {
                Ok(Value::Null)
            }
            fn visit_none<E>(self) -> Result<Value, E> {
                Ok(Value::Null)
            }
            fn visit_some<D: de::Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
                Value::deserialize(d)
            }
        }
        deserializer.deserialize_any(V)
    }
}

/// Any scalar map key, as text.
struct Key(String);

impl<'de> Deserialize<'de> for Key {
    fn deserialize<D: de::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct K;
        impl Visitor<'_> for K {
            type Value = Key;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str("a scalar key")
            }
            fn visit_str<E>(self, v: &str) -> Result<Key, E> {
                Ok(Key(v.to_owned()))
            }
            fn visit_bool<E>(self, v: bool) -> Result<Key, E> {
                Ok(Key(v.to_string()))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Key, E> {
                Ok(Key(v.to_string()))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Key, E> {
                Ok(Key(v.to_string()))
            }
            fn visit_f64<E>(self, v: f64) -> Result<Key, E> {
                Ok(Key(v.to_string()))
            }
            fn visit_unit<E>(self) -> Result<Key, E> {
                Ok(Key("~".to_owned()))
            }
        }
        deserializer.deserialize_any(K)
    }
}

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
            SpecError::at(file, text, line, column, 1, "", message, help).into()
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
            self.file,
            self.text,
            loc.line() as usize,
            loc.column() as usize,
            width,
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

    /// `Ok` when nothing was reported.
    pub fn finish(self) -> Result<(), SpecErrors> {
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
/// a typo of it.
pub fn suggestion(name: &str, candidates: &[&str], what: &str) -> String {
    let list = candidates
        .iter()
        .map(|c| format!("`{c}`"))
        .collect::<Vec<_>>()
        .join(", ");
    match robot_spec::error::nearest(name, candidates) {
        Some(best) => format!("did you mean `{best}`? valid {what}: {list}"),
        None => format!("valid {what}: {list}"),
    }
}
