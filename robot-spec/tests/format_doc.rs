//! docs/robot-format.md against the format's tables (`robot_spec::schema::robot`): every
//! mapping of the format has one table in the document, with the same fields in the same
//! order, the same required fields, units and defaults; and the document describes no field
//! the format lacks. The check itself is `robot_spec::schema::doc`.

use robot_spec::schema::{
    self, Table,
    doc::{Row, problems, row_problems},
    robot::ROBOT,
};

const DOC: &str = "docs/robot-format.md";

fn text() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/robot-format.md");
    std::fs::read_to_string(path).expect("docs/robot-format.md")
}

#[test]
fn the_document_describes_the_format_as_the_tables_do() {
    let p = problems(&ROBOT, DOC, &text());
    assert!(p.is_empty(), "{}", p.join("\n"));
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
    assert_eq!(row_problems(DOC, &row, &[rs]).len(), 1);
    let row = Row {
        unit: "ohm".into(),
        required: "no, default 0".into(),
        ..row
    };
    // Required and default both wrong.
    assert_eq!(row_problems(DOC, &row, &[rs]).len(), 2);
}

#[test]
fn a_changed_document_or_table_is_caught() {
    let text = text();
    let edited = text.replace("| `rs` | yes | ohm |", "| `rs` | yes | mohm |");
    assert_ne!(edited, text);
    assert_eq!(problems(&ROBOT, DOC, &edited).len(), 1);
    // A table of the format with one unit changed: the unchanged document fails against it.
    let fields: Vec<schema::Field> = ROBOT
        .fields
        .iter()
        .map(|f| match f.name {
            "tcp" => schema::Field { unit: "mm", ..*f },
            _ => *f,
        })
        .collect();
    let changed: &'static Table = Box::leak(Box::new(Table {
        what: ROBOT.what,
        many: ROBOT.many,
        fields: Box::leak(fields.into_boxed_slice()),
    }));
    let p = problems(changed, DOC, &text);
    assert!(p.iter().any(|p| p.contains("`tcp`: unit `m`")), "{p:?}");
}
