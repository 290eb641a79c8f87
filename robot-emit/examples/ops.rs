//! Operation counts of the code `robot!` generates for a robot description, before and after
//! common-subexpression elimination, and optionally the generated source.
//!
//! ```text
//! cargo run -p robot-emit --release --example ops -- generated/robots/kr5_arc.yaml [--dump out.rs]
//! ```

use std::process::ExitCode;
use std::time::Instant;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: ops <robot.yaml> [--dump <file.rs>]");
        return ExitCode::FAILURE;
    };
    let dump = match args.get(1).map(String::as_str) {
        Some("--dump") => match args.get(2) {
            Some(f) => Some(f.clone()),
            None => {
                eprintln!("--dump needs a file name");
                return ExitCode::FAILURE;
            }
        },
        Some(other) => {
            eprintln!("unknown argument `{other}`");
            return ExitCode::FAILURE;
        }
        None => None,
    };
    let robot = match robot_spec::load(std::path::Path::new(path)) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    };
    let t0 = Instant::now();
    let dy = robot_spec::derive::derive(&robot);
    let t_derive = t0.elapsed();
    let t1 = Instant::now();
    let tokens = robot_emit::robot_tokens_from(&robot, &dy, None);
    let t_emit = t1.elapsed();
    print!("{}", dy.ops_table(&robot.name));
    println!(
        "arena: {} nodes; derive {:.1} ms, emit {:.1} ms, {} bytes of tokens",
        dy.arena.len(),
        t_derive.as_secs_f64() * 1e3,
        t_emit.as_secs_f64() * 1e3,
        tokens.to_string().len()
    );
    if let Some(f) = dump {
        if let Err(e) = std::fs::write(&f, tokens.to_string()) {
            eprintln!("cannot write `{f}`: {e}");
            return ExitCode::FAILURE;
        }
        println!("generated source written to {f} (unformatted; run rustfmt on it to read)");
    }
    ExitCode::SUCCESS
}
