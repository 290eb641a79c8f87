//! Compile-fail tests of the `robot!` macro boundary: every error is a `compile_error!` at
//! the call, naming the YAML file, line, column and key path.

// Ignored in `cargo test --workspace`: trybuild builds the macro's whole dependency tree a
// second time in its own target directory (about six minutes of a loaded 2-core machine), more
// than every other test of the workspace together. CI runs it (`.ci/run`):
// `cargo test -p dh-macro --test ui -- --ignored`.
#[test]
#[ignore = "builds its own copy of the dependencies; run with -- --ignored (CI does)"]
fn ui() {
    // trybuild builds these in a scratch crate; the macro resolves the YAML paths against
    // this crate's directory through the override (see `robot_emit::manifest_dir`).
    // SAFETY: set before any thread of this test process reads the environment.
    unsafe { std::env::set_var("DH_MACRO_MANIFEST_DIR", env!("CARGO_MANIFEST_DIR")) };
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
