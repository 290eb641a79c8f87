//! A YAML file format as data: every mapping of the format, its fields, and what each holds.
//!
//! One [`Table`] per mapping drives everything that needs to know the format beyond the serde
//! structs that read it: the walk that reports every unknown and missing field of a document at
//! once ([`field_errors`]), the "expected ..." text of a wrongly typed value
//! ([`expected_at`]), the help of a missing or wrongly typed field, and the unit named in
//! messages about a value ([`Table::unit`]). The robot description format is [`robot`];
//! `docs/robot-format.md` is checked against its tables by a test ([`doc::problems`]), and the
//! serde structs of [`crate::parse`] against their field lists and required fields. Other
//! formats (robot-energy's program files) declare their own tables with the same types.
//!
//! The walk runs on [`tree::Node`], a generic YAML tree with the position of every key and
//! value, so any format read with serde-saphyr can use it.

pub mod doc;
pub mod robot;
pub mod tree;

use crate::error::{Source, Span, SpecError, clip, nearest, suggestion};
use tree::{Node, Value};

/// What a field's value is.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    /// A number (plain, an expression such as `pi/4`, or an angle such as `deg(90)`).
    Number,
    /// A list of exactly this many numbers.
    Numbers(usize),
    /// A list `[min, max]`.
    Range,
    /// A name (a string).
    Name,
    /// One of these words.
    Choice(&'static [&'static str]),
    /// A mapping with the fields of the table.
    Map(&'static Table),
    /// A list of mappings with the fields of the table.
    List(&'static Table),
    /// A mapping from names the file chooses (`key`, e.g. "pose") to lists of numbers, one per
    /// `per` (e.g. "joint").
    NamedLists {
        /// What the names name.
        key: &'static str,
        /// What each number of a list belongs to.
        per: &'static str,
    },
    /// A mapping from names the file chooses (`key`, e.g. "joint") to mappings with the
    /// fields of the table.
    NamedMaps {
        /// What the names name.
        key: &'static str,
        /// The mapping each name holds.
        table: &'static Table,
    },
    /// A value the format's reader checks itself (a pose that is a name or a list of angles,
    /// a word or a number); the text says what it is, as "expected ..." messages write it.
    Other(&'static str),
}

/// Whether a field must be given.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Required {
    /// Always.
    Yes,
    /// Never (the default applies).
    No,
    /// Only under a condition on other fields, checked after parsing (the text says which).
    If(&'static str),
}

/// One field of a mapping.
#[derive(Clone, Copy, Debug)]
pub struct Field {
    /// The key, as written in files.
    pub name: &'static str,
    /// What its value is.
    pub kind: Kind,
    /// SI unit of the value (`""` for none), as docs and messages write it.
    pub unit: &'static str,
    /// Whether it must be given.
    pub required: Required,
    /// The value used when it is left out, as the docs write it (`None`: no default, the
    /// quantity is absent).
    pub default: Option<&'static str>,
    /// What it holds, as a noun phrase ("the phase resistance in ohm"): the help of a missing
    /// or wrongly typed field.
    pub doc: &'static str,
}

/// A [`Field`] from its parts in declaration order: the tables of both formats are long lists
/// of these.
pub const fn field(
    name: &'static str,
    kind: Kind,
    unit: &'static str,
    required: Required,
    default: Option<&'static str>,
    doc: &'static str,
) -> Field {
    Field {
        name,
        kind,
        unit,
        required,
        default,
        doc,
    }
}

/// One mapping of a format.
#[derive(Debug)]
pub struct Table {
    /// One such mapping, for messages ("a joint").
    pub what: &'static str,
    /// Several, for messages ("joints").
    pub many: &'static str,
    /// Its fields, in the order the serde struct declares them (and lists them in errors).
    pub fields: &'static [Field],
}

impl Table {
    /// The field named `name`.
    pub fn field(&self, name: &str) -> Option<&'static Field> {
        self.fields.iter().find(|f| f.name == name)
    }

    /// Every field name, in order.
    pub fn names(&self) -> Vec<&'static str> {
        self.fields.iter().map(|f| f.name).collect()
    }

    /// The fields that must always be given, in order.
    pub fn required(&self) -> Vec<&'static str> {
        self.fields
            .iter()
            .filter(|f| f.required == Required::Yes)
            .map(|f| f.name)
            .collect()
    }

    /// The unit of field `name` (`""` for a unitless or unknown field).
    pub fn unit(&self, name: &str) -> &'static str {
        self.field(name).map_or("", |f| f.unit)
    }

    /// "a joint (a mapping with `name`, `a`, ...)": what one such mapping looks like.
    pub fn described(&self) -> String {
        let required: Vec<String> = self.required().iter().map(|f| format!("`{f}`")).collect();
        let more = if required.len() < self.fields.len() {
            ", ..."
        } else {
            ""
        };
        format!(
            "{} (a mapping with {}{more})",
            self.what,
            required.join(", ")
        )
    }
}

impl Kind {
    /// What a value of this kind is, for "expected ..." messages; `unit` is the field's.
    pub fn expected(&self, unit: &str) -> String {
        match self {
            Kind::Number => "a number".to_owned(),
            Kind::Numbers(n) => {
                let zeros = vec!["0.0"; *n].join(", ");
                format!("a list of {n} numbers such as `[{zeros}]`")
            }
            Kind::Range if unit.is_empty() => "a list `[min, max]`".to_owned(),
            Kind::Range => format!("a list `[min, max]` in {unit}"),
            Kind::Name => "a name".to_owned(),
            Kind::Choice(words) => {
                let words: Vec<String> = words.iter().map(|w| format!("`{w}`")).collect();
                words.join(" or ")
            }
            Kind::Map(_) => "a mapping of `key: value` pairs".to_owned(),
            Kind::List(t) => format!("a list of {}", t.many),
            Kind::NamedLists { key, per } => {
                format!("a mapping from {key} names to lists of {per} values")
            }
            Kind::NamedMaps { key, table } => {
                format!("a mapping from {key} names to {}", table.many)
            }
            Kind::Other(what) => (*what).to_owned(),
        }
    }
}

/// One step of a key path: a key or a list index.
enum Step<'a> {
    Key(&'a str),
    Index,
}

/// `joints[2].link.mass` as steps.
fn steps(path: &str) -> Vec<Step<'_>> {
    let mut out = Vec::new();
    for part in path.split('.').filter(|p| !p.is_empty()) {
        let key = part.split('[').next().unwrap_or(part);
        if !key.is_empty() {
            out.push(Step::Key(key));
        }
        out.extend(part.matches('[').map(|_| Step::Index));
    }
    out
}

/// What the format expects at `path` of a document whose top-level mapping is `root`, or
/// `None` when the path is not in the format.
pub fn expected_at(root: &'static Table, path: &str) -> Option<String> {
    /// Where the walk is.
    enum At {
        /// The document.
        Root(&'static Table),
        /// A mapping that is a field's value.
        Map,
        /// A field's value (not a mapping).
        Field(&'static Field),
        /// An item of a list of mappings.
        Item(&'static Table),
        /// One named list of a [`Kind::NamedLists`] field.
        Named(&'static Field),
        /// A number of a list.
        Number,
    }
    let mut tables = vec![root];
    let mut at = At::Root(root);
    for step in steps(path) {
        at = match (at, step) {
            (At::Root(t) | At::Item(t), Step::Key(k)) => At::Field(t.field(k)?),
            (At::Map, Step::Key(k)) => At::Field(tables.last()?.field(k)?),
            (At::Field(f), Step::Key(_)) if matches!(f.kind, Kind::NamedLists { .. }) => {
                At::Named(f)
            }
            (
                At::Field(Field {
                    kind: Kind::NamedMaps { table, .. },
                    ..
                }),
                Step::Key(_),
            ) => {
                tables.push(table);
                At::Map
            }
            (At::Field(f), Step::Index) => match f.kind {
                Kind::List(t) => At::Item(t),
                Kind::Numbers(_) | Kind::Range => At::Number,
                _ => return None,
            },
            (At::Named(_), Step::Index) => At::Number,
            _ => return None,
        };
        if let At::Field(Field {
            kind: Kind::Map(t), ..
        }) = at
        {
            tables.push(t);
            at = At::Map;
        }
        if let At::Item(t) = at {
            tables.push(t);
        }
    }
    Some(match at {
        At::Root(t) | At::Item(t) => t.described(),
        At::Map => "a mapping of `key: value` pairs".to_owned(),
        At::Field(f) => f.kind.expected(f.unit),
        At::Named(f) => match f.kind {
            Kind::NamedLists { per, .. } if !f.unit.is_empty() => {
                format!("a list of {per} values in {}", f.unit)
            }
            Kind::NamedLists { per, .. } => format!("a list of {per} values"),
            _ => "a list of numbers".to_owned(),
        },
        At::Number => "a number".to_owned(),
    })
}

/// The field at the end of `path` (`joints[2].link.mass` -> the link's `mass`), if the path is
/// in the format.
pub fn field_at(root: &'static Table, path: &str) -> Option<&'static Field> {
    let mut table = root;
    let mut field: Option<&'static Field> = None;
    for step in steps(path) {
        match (field.map(|f| f.kind), step) {
            // The rest of the path is a name the file chose (a pose) and an index in its list.
            (Some(Kind::NamedLists { .. }), _) => return field,
            (None, Step::Key(k)) => field = Some(table.field(k)?),
            (Some(Kind::Map(t)), Step::Key(k)) => {
                table = t;
                field = Some(table.field(k)?);
            }
            (Some(Kind::List(t)), Step::Index) => {
                table = t;
                field = None;
            }
            // A name the file chose (a joint), then the fields of its mapping.
            (Some(Kind::NamedMaps { table: t, .. }), Step::Key(_)) => {
                table = t;
                field = None;
            }
            _ => return None,
        }
    }
    field
}

/// The table of the mapping at `path` (`""` is `root`), if the path names a mapping of the
/// format.
pub fn table_at(root: &'static Table, path: &str) -> Option<&'static Table> {
    if path.is_empty() {
        return Some(root);
    }
    if path.ends_with(']') {
        let list = &path[..path.rfind('[')?];
        return match field_at(root, list)?.kind {
            Kind::List(t) => Some(t),
            _ => None,
        };
    }
    if let Some((parent, _)) = path.rsplit_once('.')
        && let Some(Field {
            kind: Kind::NamedMaps { table, .. },
            ..
        }) = field_at(root, parent)
    {
        return Some(table);
    }
    match field_at(root, path)?.kind {
        Kind::Map(t) => Some(t),
        _ => None,
    }
}

/// Every table reachable from `root`, each once, `root` first.
pub fn tables(root: &'static Table) -> Vec<&'static Table> {
    let mut out = vec![root];
    let mut i = 0;
    while let Some(t) = out.get(i).copied() {
        for f in t.fields {
            if let Kind::Map(c) | Kind::List(c) | Kind::NamedMaps { table: c, .. } = f.kind
                && !out.iter().any(|o| std::ptr::eq(*o, c))
            {
                out.push(c);
            }
        }
        i += 1;
    }
    out
}

/// "add `rs`: the phase resistance in ohm": the help of a missing field of the mapping
/// `table`. When the mapping is not known (the document could not be walked), the field is
/// looked up in every table of `root`: its doc if all fields of that name agree, else what
/// they hold if that agrees.
pub fn missing_help(root: &'static Table, table: Option<&'static Table>, field: &str) -> String {
    let candidates: Vec<&Field> = match table {
        Some(t) => t.field(field).into_iter().collect(),
        None => tables(root).iter().filter_map(|t| t.field(field)).collect(),
    };
    let agreed = |texts: Vec<String>| -> Option<String> {
        let first = texts.first()?.clone();
        texts.iter().all(|t| *t == first).then_some(first)
    };
    let doc = agreed(candidates.iter().map(|f| f.doc.to_owned()).collect())
        .or_else(|| agreed(candidates.iter().map(|f| f.kind.expected(f.unit)).collect()))
        .unwrap_or_else(|| "a value".to_owned());
    format!("add `{field}`: {doc}")
}

/// Every unknown and missing field of the document `root_node` (the contents `text` of `file`)
/// against the format whose top-level mapping is `root`, in file order. Serde stops at the
/// first; a typo rarely comes alone.
pub fn field_errors(root_node: &Node, root: &'static Table, source: &Source<'_>) -> Vec<SpecError> {
    let mut errors = Vec::new();
    walk(root_node, root, "", source, &mut errors);
    errors.sort_by_key(|e| (e.line, e.column));
    errors
}

fn walk(
    node: &Node,
    table: &'static Table,
    path: &str,
    source: &Source<'_>,
    out: &mut Vec<SpecError>,
) {
    let join = |key: &str| {
        if path.is_empty() {
            key.to_owned()
        } else {
            format!("{path}.{key}")
        }
    };
    let Value::Map(entries) = &node.value else {
        return;
    };
    let names = table.names();
    for (key, value) in entries {
        let k = key.value.as_str();
        let Some(field) = table.field(k) else {
            out.push(SpecError::at(
                source,
                Span::of(&key.referenced),
                join(k),
                format!("unknown field `{}`", clip(k)),
                Some(suggestion(k, &names, "fields here")),
            ));
            continue;
        };
        match (field.kind, &value.value) {
            (Kind::Map(child), _) => walk(value, child, &join(k), source, out),
            (Kind::List(child), Value::Seq(items)) => {
                for (i, item) in items.iter().enumerate() {
                    walk(item, child, &format!("{}[{i}]", join(k)), source, out);
                }
            }
            (Kind::NamedMaps { table: child, .. }, Value::Map(named)) => {
                for (name, item) in named {
                    let p = format!("{}.{}", join(k), clip(&name.value));
                    walk(item, child, &p, source, out);
                }
            }
            _ => {}
        }
    }
    // A misspelt required field is already reported as unknown, with this name as the
    // suggestion; saying that it is missing too would be noise.
    let suggested: Vec<&str> = entries
        .iter()
        .filter(|(k, _)| table.field(&k.value).is_none())
        .filter_map(|(k, _)| nearest(&k.value, &names))
        .collect();
    for field in table.required() {
        if !entries.iter().any(|(k, _)| k.value == field) && !suggested.contains(&field) {
            out.push(SpecError::at(
                source,
                Span::start_of(&node.referenced),
                path,
                format!("missing field `{field}`"),
                Some(missing_help(table, Some(table), field)),
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::robot::ROBOT;
    use super::*;

    #[test]
    fn expected_text_follows_the_path() {
        let e = |p: &str| expected_at(&ROBOT, p);
        assert_eq!(
            e("").unwrap(),
            "a robot description (a mapping with `name`, ...)"
        );
        assert_eq!(e("drives").unwrap(), "a mapping from joint names to drives");
        assert_eq!(e("drives.a1.motor.rs").unwrap(), "a number");
        assert_eq!(e("joints").unwrap(), "a list of joints");
        assert!(
            e("joints[3]")
                .unwrap()
                .starts_with("a joint (a mapping with `name`")
        );
        assert_eq!(e("joints[0].link.mass").unwrap(), "a number");
        assert_eq!(
            e("joints[0].link").unwrap(),
            "a mapping of `key: value` pairs"
        );
        assert_eq!(e("joints[0].link.com[1]").unwrap(), "a number");
        assert_eq!(
            e("joints[0].q_limits").unwrap(),
            "a list `[min, max]` in rad"
        );
        assert_eq!(
            e("tcp").unwrap(),
            "a list of 3 numbers such as `[0.0, 0.0, 0.0]`"
        );
        assert_eq!(e("poses.home").unwrap(), "a list of joint values in rad");
        assert_eq!(e("poses.home[2]").unwrap(), "a number");
        assert_eq!(e("cabinet.dc_link").unwrap(), "`shared` or `per_drive`");
        assert_eq!(e("joints[0].drive.motor.rs").unwrap(), "a number");
        assert_eq!(e("joints[0].nonsense"), None);
    }

    #[test]
    fn missing_help_uses_the_mapping_or_what_all_agree_on() {
        use super::robot::JOINT;
        assert_eq!(
            missing_help(&ROBOT, Some(&JOINT), "name"),
            "add `name`: the joint's name, e.g. `a1`"
        );
        // Robot and joint names differ in doc but both are names.
        assert_eq!(missing_help(&ROBOT, None, "name"), "add `name`: a name");
        assert_eq!(
            missing_help(&ROBOT, None, "rs"),
            "add `rs`: the phase resistance in ohm"
        );
        assert_eq!(tables(&ROBOT).len(), 10);
    }

    #[test]
    fn fields_and_tables_are_found_by_path() {
        assert_eq!(
            field_at(&ROBOT, "joints[1].drive.motor.rs").map(|f| f.unit),
            Some("ohm")
        );
        assert_eq!(field_at(&ROBOT, "payload.mass").map(|f| f.unit), Some("kg"));
        assert_eq!(
            field_at(&ROBOT, "drives.a1.motor.rs").map(|f| f.unit),
            Some("ohm")
        );
        assert!(std::ptr::eq(
            table_at(&ROBOT, "drives.a1").unwrap(),
            &super::robot::DRIVE
        ));
        assert_eq!(
            field_at(&ROBOT, "poses.a.b[1]").map(|f| f.unit),
            Some("rad")
        );
        assert!(field_at(&ROBOT, "joints[0].link.com.x").is_none());
        assert!(field_at(&ROBOT, "joints.name").is_none());
        assert!(std::ptr::eq(
            table_at(&ROBOT, "joints[4]").unwrap(),
            &super::robot::JOINT
        ));
        assert!(std::ptr::eq(
            table_at(&ROBOT, "joints[4].drive.motor").unwrap(),
            &super::robot::MOTOR
        ));
        assert!(table_at(&ROBOT, "tcp").is_none());
    }
}
