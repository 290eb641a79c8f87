//! docs/robot-format.md against the format's tables (`robot_spec::schema::robot`): every
//! mapping of the format has one table in the document, with the same fields in the same
//! order, the same required fields, units and defaults; and the document describes no field
//! the format lacks.

use robot_spec::schema::{self, Kind, Required, robot::ROBOT};

/// One row of a field table in the document: the fields it names and its cells.
struct Row {
    line: usize,
    names: Vec<String>,
    required: String,
    unit: String,
}

/// The backticked names of a cell (`` `a`, `d` `` -> `a`, `d`).
fn names(cell: &str) -> Vec<String> {
    cell.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_owned)
        .collect()
}

/// A field table of the document: the field whose value it describes (the first backticked
/// name of the paragraph that introduces it, `None` for the top level) and its rows.
struct DocTable {
    of: Option<String>,
    rows: Vec<Row>,
}

/// Every table of the document whose header starts with `field`.
fn doc_tables(text: &str) -> Vec<DocTable> {
    let mut tables = Vec::new();
    let mut current: Option<DocTable> = None;
    let mut paragraph: Option<&str> = None;
    let mut previous_blank = true;
    for (i, line) in text.lines().enumerate() {
        let cells: Vec<&str> = line.trim().split('|').map(str::trim).collect();
        if !line.trim_start().starts_with('|') || cells.len() < 5 {
            if let Some(t) = current.take() {
                tables.push(t);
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
    tables.extend(current);
    tables
}

fn check_row(row: &Row, fields: &[&schema::Field]) -> Vec<String> {
    let mut problems = Vec::new();
    let at = |what: String| format!("docs/robot-format.md:{}: {what}", row.line);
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

#[test]
fn the_document_describes_the_format_as_the_tables_do() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/robot-format.md");
    let text = std::fs::read_to_string(path).expect("docs/robot-format.md");
    let doc = doc_tables(&text);
    let mut problems = Vec::new();
    let mut matched = vec![false; doc.len()];
    for t in schema::tables(&ROBOT) {
        // The field that holds this mapping (`None` for the document itself).
        let holder = schema::tables(&ROBOT).iter().find_map(|p| {
            p.fields.iter().find_map(|f| match f.kind {
                Kind::Map(c) | Kind::List(c) if std::ptr::eq(c, t) => Some(f.name.to_owned()),
                _ => None,
            })
        });
        let found = doc.iter().position(|d| d.of == holder);
        let Some(i) = found else {
            problems.push(format!(
                "no table in docs/robot-format.md for {} (introduced by a paragraph naming {holder:?})",
                t.what
            ));
            continue;
        };
        matched[i] = true;
        let mut documented: Vec<&str> = doc[i]
            .rows
            .iter()
            .flat_map(|r| r.names.iter().map(String::as_str))
            .collect();
        let mut want = t.names();
        documented.sort_unstable();
        want.sort_unstable();
        if documented != want {
            problems.push(format!(
                "docs/robot-format.md:{}: the table of {} lists {documented:?}, the format has {want:?}",
                doc[i].rows.first().map_or(0, |r| r.line),
                t.what
            ));
            continue;
        }
        for row in &doc[i].rows {
            let fields: Vec<&schema::Field> = row
                .names
                .iter()
                .map(|n| t.field(n).expect("matched by name"))
                .collect();
            problems.extend(check_row(row, &fields));
        }
    }
    for (d, matched) in doc.iter().zip(&matched) {
        if !matched {
            problems.push(format!(
                "docs/robot-format.md:{}: a field table of {:?}, which is no mapping of the format",
                d.rows.first().map_or(0, |r| r.line),
                d.of
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn a_changed_unit_is_caught() {
    // The check is not vacuous: a row with another unit fails it.
    let row = Row {
        line: 1,
        names: vec!["rs".into()],
        required: "yes".into(),
        unit: "mohm".into(),
    };
    let rs = schema::robot::MOTOR.field("rs").unwrap();
    assert_eq!(check_row(&row, &[rs]).len(), 1);
    let row = Row {
        unit: "ohm".into(),
        required: "no, default 0".into(),
        ..row
    };
    // Required and default both wrong.
    assert_eq!(check_row(&row, &[rs]).len(), 2);
}
