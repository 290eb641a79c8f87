//! A format's Markdown document checked against its tables: the test that keeps
//! `docs/robot-format.md` (and robot-energy's `docs/program-format.md`) describing the format
//! the readers accept.
//!
//! The document describes each mapping in a Markdown table whose header row starts with
//! `field` and whose first three columns are the field names (backticked, several per row
//! allowed: `` `a`, `d` ``), whether the field is required (`yes`, `no`, `no, default X`,
//! `if <condition>`) and the unit (one for the row, or one per name separated by `, `). The
//! paragraph before a table names the field that holds the mapping (its first backticked
//! name); the top-level table's paragraph names none.

use super::{Field, Kind, Required, Table, tables};

/// One row of a field table in the document: the fields it names and its cells.
#[derive(Clone, Debug)]
pub struct Row {
    /// 1-based line in the document.
    pub line: usize,
    /// The backticked field names of the first cell.
    pub names: Vec<String>,
    /// The "required" cell.
    pub required: String,
    /// The "unit" cell.
    pub unit: String,
}

/// A field table of the document: the field whose value it describes (the first backticked
/// name of the paragraph that introduces it, `None` for the top level) and its rows.
struct DocTable {
    of: Option<String>,
    rows: Vec<Row>,
}

/// The backticked names of a cell (`` `a`, `d` `` -> `a`, `d`).
fn names(cell: &str) -> Vec<String> {
    cell.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_owned)
        .collect()
}

/// Every table of the document whose header starts with `field`.
fn doc_tables(text: &str) -> Vec<DocTable> {
    let mut out = Vec::new();
    let mut current: Option<DocTable> = None;
    let mut paragraph: Option<&str> = None;
    let mut previous_blank = true;
    for (i, line) in text.lines().enumerate() {
        let cells: Vec<&str> = line.trim().split('|').map(str::trim).collect();
        if !line.trim_start().starts_with('|') || cells.len() < 5 {
            if let Some(t) = current.take() {
                out.push(t);
            }
            if previous_blank && !line.trim().is_empty() {
                paragraph = Some(line);
            }
            previous_blank = line.trim().is_empty();
            continue;
        }
        let (first, required, unit) = (cells[1], cells[2], cells[3]);
        if first == "field" {
            current = Some(DocTable {
                of: paragraph.and_then(|p| names(p).into_iter().next()),
                rows: Vec::new(),
            });
        } else if first.starts_with("---") {
        } else if let Some(t) = current.as_mut().map(|t| &mut t.rows) {
            t.push(Row {
                line: i + 1,
                names: names(first),
                required: required.to_owned(),
                unit: unit.to_owned(),
            });
        }
    }
    out.extend(current);
    out
}

/// The problems of one row of `doc` describing `fields`: unit, required and default, each as
/// `doc:line: ...`.
pub fn row_problems(doc: &str, row: &Row, fields: &[&Field]) -> Vec<String> {
    let mut problems = Vec::new();
    let at = |what: String| format!("{doc}:{}: {what}", row.line);
    let units: Vec<&str> = row.unit.split(", ").collect();
    for (k, f) in fields.iter().enumerate() {
        let unit = if units.len() == fields.len() {
            units[k]
        } else {
            row.unit.as_str()
        };
        if unit != f.unit {
            problems.push(at(format!(
                "`{}`: unit `{unit}` in the document, `{}` in the format",
                f.name, f.unit
            )));
        }
        let req = row.required.as_str();
        let ok = match f.required {
            Required::Yes => req == "yes" || req.starts_with("yes,"),
            Required::No => req == "no" || req.starts_with("no,"),
            Required::If(cond) => req == format!("if {cond}"),
        };
        if !ok {
            problems.push(at(format!(
                "`{}`: required `{req}` in the document, {:?} in the format",
                f.name, f.required
            )));
        }
        let doc_default = req
            .split_once("default ")
            .map(|(_, d)| d.trim_matches('`').to_owned());
        if doc_default.as_deref() != f.default {
            problems.push(at(format!(
                "`{}`: default {doc_default:?} in the document, {:?} in the format",
                f.name, f.default
            )));
        }
    }
    problems
}

/// The field that holds mapping `t` of the format `root` (`None` for `root` itself): a field
/// whose value is that mapping or a list of them, else a mapping from names to them.
fn holder(root: &'static Table, t: &'static Table) -> Option<String> {
    let all = tables(root);
    let find = |named: bool| {
        all.iter().find_map(|p| {
            p.fields.iter().find_map(|f| match f.kind {
                Kind::Map(c) | Kind::List(c) if !named && std::ptr::eq(c, t) => {
                    Some(f.name.to_owned())
                }
                Kind::NamedMaps { table: c, .. } if named && std::ptr::eq(c, t) => {
                    Some(f.name.to_owned())
                }
                _ => None,
            })
        })
    };
    find(false).or_else(|| find(true))
}

/// Every way the document `text` (named `doc` in the problems) differs from the format whose
/// top-level mapping is `root`: a mapping without a table, a table listing other fields, a
/// row with another unit, required-ness or default, a table of no mapping of the format.
/// Empty when the document describes the format exactly.
pub fn problems(root: &'static Table, doc: &str, text: &str) -> Vec<String> {
    let found = doc_tables(text);
    let mut problems = Vec::new();
    let mut matched = vec![false; found.len()];
    for t in tables(root) {
        let holder = holder(root, t);
        let Some(i) = found.iter().position(|d| d.of == holder) else {
            problems.push(format!(
                "no table in {doc} for {} (introduced by a paragraph naming {holder:?})",
                t.what
            ));
            continue;
        };
        matched[i] = true;
        let mut documented: Vec<&str> = found[i]
            .rows
            .iter()
            .flat_map(|r| r.names.iter().map(String::as_str))
            .collect();
        let mut want = t.names();
        documented.sort_unstable();
        want.sort_unstable();
        if documented != want {
            problems.push(format!(
                "{doc}:{}: the table of {} lists {documented:?}, the format has {want:?}",
                found[i].rows.first().map_or(0, |r| r.line),
                t.what
            ));
            continue;
        }
        for row in &found[i].rows {
            let fields: Vec<&Field> = row.names.iter().filter_map(|n| t.field(n)).collect();
            problems.extend(row_problems(doc, row, &fields));
        }
    }
    for (d, matched) in found.iter().zip(&matched) {
        if !matched {
            problems.push(format!(
                "{doc}:{}: a field table of {:?}, which is no mapping of the format",
                d.rows.first().map_or(0, |r| r.line),
                d.of
            ));
        }
    }
    problems
}
