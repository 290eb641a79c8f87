dh_macro::robot!("tests/ui/unknown_field.yaml");

fn main() {
    // The skeleton type still exists, so this line adds no error of its own.
    let _ = UiArm;
}
