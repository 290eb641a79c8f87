//! docs/program-format.md against the program format's tables
//! (`robot_energy::program::schema`), with the robot format's checker
//! (`robot_spec::schema::doc`): one table per mapping, the same fields, required fields, units
//! and defaults, and no field the format lacks.

use robot_energy::program::schema::PROGRAM;
use robot_spec::schema::{Field, Table, doc::problems};

const DOC: &str = "docs/program-format.md";

fn text() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/program-format.md");
    std::fs::read_to_string(path).expect("docs/program-format.md")
}

#[test]
fn the_document_describes_the_format_as_the_tables_do() {
    let p = problems(&PROGRAM, DOC, &text());
    assert!(p.is_empty(), "{}", p.join("\n"));
}

#[test]
fn a_changed_unit_default_or_field_in_the_document_is_caught() {
    let text = text();
    for (from, to) in [
        ("| `duration` | no | s |", "| `duration` | no | ms |"),
        (
            "| `profile` | no, default `trapezoid` |",
            "| `profile` | no, default `scurve` |",
        ),
        ("| `start` | yes | rad |", "| `start` | no | rad |"),
        ("| `dwell` | no | s |", "| `pause` | no | s |"),
    ] {
        let edited = text.replace(from, to);
        assert_ne!(edited, text, "{from}");
        assert!(!problems(&PROGRAM, DOC, &edited).is_empty(), "{to}");
    }
}

/// `PROGRAM` with the field `name` of the mapping `table` replaced by `change(field)`
/// (`None`: removed).
fn changed(
    table: &'static Table,
    name: &str,
    change: fn(Field) -> Option<Field>,
) -> &'static Table {
    fn rebuild(
        t: &'static Table,
        target: &'static Table,
        name: &str,
        change: fn(Field) -> Option<Field>,
    ) -> &'static Table {
        use robot_spec::schema::Kind;
        let fields: Vec<Field> = t
            .fields
            .iter()
            .filter_map(|f| {
                if std::ptr::eq(t, target) && f.name == name {
                    return change(*f);
                }
                let kind = match f.kind {
                    Kind::List(c) => Kind::List(rebuild(c, target, name, change)),
                    Kind::Map(c) => Kind::Map(rebuild(c, target, name, change)),
                    Kind::NamedMaps { key, table } => Kind::NamedMaps {
                        key,
                        table: rebuild(table, target, name, change),
                    },
                    k => k,
                };
                Some(Field { kind, ..*f })
            })
            .collect();
        Box::leak(Box::new(Table {
            what: t.what,
            many: t.many,
            fields: Box::leak(fields.into_boxed_slice()),
        }))
    }
    rebuild(&PROGRAM, table, name, change)
}

#[test]
fn a_changed_unit_default_or_field_in_the_tables_is_caught() {
    use robot_energy::program::schema::{ENTRY, SYNC};
    let text = text();
    let cases: [(&'static Table, &str, fn(Field) -> Option<Field>); 4] = [
        (&ENTRY, "payload_mass", |f| Some(Field { unit: "g", ..f })),
        (&ENTRY, "jerk_fraction", |f| {
            Some(Field {
                default: Some("0.3"),
                ..f
            })
        }),
        (&SYNC, "before", |_| None),
        (&PROGRAM, "regen", |f| {
            Some(Field {
                name: "regeneration",
                ..f
            })
        }),
    ];
    for (table, name, change) in cases {
        let p = problems(changed(table, name, change), DOC, &text);
        assert!(!p.is_empty(), "{name}");
    }
}
