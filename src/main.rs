//! The `robot-energy` command line.
//!
//! One subcommand per module under `src/cli/`. Exit codes: 0 on success, 2 for bad input (a
//! robot description with errors, an unknown robot, wrong arguments), 1 when the command
//! itself fails.

mod cli;

/// Declares the subcommands: one line per command, `Variant => module`, where
/// `cli::module` has `Args` (`#[derive(clap::Args)]`; its doc comment is the command's help)
/// and `run(Args) -> Result<(), cli::CliError>`; add `pub mod module;` to `src/cli/mod.rs`.
macro_rules! commands {
    ($($variant:ident => $module:ident),* $(,)?) => {
        /// Energy consumption of industrial arms with PMSM drives.
        #[derive(clap::Parser)]
        #[command(name = "robot-energy", version, propagate_version = true)]
        enum Cli {
            $(
                $variant(cli::$module::Args),
            )*
        }

        impl Cli {
            fn run(self) -> Result<(), cli::CliError> {
                match self {
                    $(Cli::$variant(args) => cli::$module::run(args),)*
                }
            }
        }
    };
}

commands! {
    Inspect => inspect,
    MassProperties => mass_properties,
    Ops => ops,
    Dynamics => dynamics,
    Fk => fk,
    Energy => energy,
    Sweep => sweep,
    Simulate => simulate,
    Program => program,
    Identify => identify,
    Excite => excite,
}

fn main() -> std::process::ExitCode {
    use clap::Parser as _;
    match Cli::try_parse() {
        Ok(cli) => cli::finish(cli.run()),
        Err(e) => match cli::argument_error(e) {
            Ok(e) => cli::finish(Err(e)),
            Err(e) => e.exit(),
        },
    }
}
