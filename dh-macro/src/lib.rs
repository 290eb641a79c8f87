//! The `robot!` proc macro: closed-form, unrolled robot dynamics generated at compile time
//! from a YAML robot description.
//!
//! Use it through the `robot-dynamics` crate, which re-exports it with the trait and types the
//! generated code needs (one dependency). This crate is a shim: parsing, validation,
//! derivation and code generation live in `robot-emit`, where they are tested as ordinary
//! functions; see that crate for the generated API. Every error becomes a `compile_error!`
//! at the macro call naming the YAML file, line, column and key path.
#![deny(missing_docs)]

use proc_macro::TokenStream;

/// Generates the robot type described by the YAML file at the given path (relative to the
/// calling crate's `CARGO_MANIFEST_DIR`): a unit struct named after the robot's `name` in
/// UpperCamelCase, with fixed-size-array dynamics functions and an implementation of
/// `RobotDynamics`. Called directly, the generated code names `::robot_core` (the caller
/// depends on `robot-core`); through `robot_dynamics::robot!` it names `robot_dynamics`.
#[proc_macro]
pub fn robot(input: TokenStream) -> TokenStream {
    let dir = robot_emit::manifest_dir();
    robot_emit::expand(input.into(), dir.as_deref()).into()
}
