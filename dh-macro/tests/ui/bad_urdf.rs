// A URDF error is reported like a YAML one: file, line, column, element path, a caret. The
// type's skeleton is named after the file stem (the URDF did not convert).
dh_macro::robot!("tests/ui/bad_urdf.urdf");

fn main() {
    let _ = BadUrdf::NAME;
}
