//! Bounds on the work one command may do, so that a typing error (60 000 durations, a
//! simulation of 10^4 s, a step of 1e-9 s, `/dev/zero` as a mesh) is a clear error rather
//! than hours of silence or an exhausted memory. Each cap names itself in its error, and the
//! command line has an option to raise the ones a real study may need to exceed.

use std::path::Path;

/// Most durations one `sweep` evaluates (raise with `--max-points`).
pub const MAX_SWEEP_POINTS: usize = 10_000;

/// Most integration steps of one simulation (raise with `--max-steps`). At the default step
/// of the shipped robots (about 20 us) this is 200 s of motion, a few minutes of computing.
pub const MAX_SIM_STEPS: u64 = 10_000_000;

/// Most samples a simulation trace keeps (`--decimate` too small for a long simulation).
pub const MAX_TRACE_SAMPLES: u64 = 1_000_000;

/// Largest mesh file `mass-properties` reads, bytes (raise with `--max-size`). A binary STL
/// of this size holds 5.6 million triangles.
pub const MAX_MESH_BYTES: u64 = 256 << 20;

/// A count above its cap: the message names the cap, the value, and how to raise it.
pub fn check_count(what: &str, value: u64, cap: u64, raise: Option<&str>) -> Result<(), String> {
    if value <= cap {
        return Ok(());
    }
    let how = match raise {
        Some(opt) => format!("; raise the cap with {opt} if this is intended"),
        None => String::new(),
    };
    Err(format!("{what}: {value} exceeds the cap of {cap}{how}"))
}

/// What kind of file system object `m` is, for messages.
fn kind(m: &std::fs::Metadata) -> &'static str {
    let t = m.file_type();
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_socket() {
            return "a socket";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
    }
    "not a regular file"
}

/// Checks that `path` (an input `what`, e.g. "robot description") is a regular file (after
/// following symbolic links) of at most `max_bytes`, and returns its size. Reading a FIFO
/// with no writer blocks forever and a device such as `/dev/zero` never ends, so neither is
/// opened.
pub fn check_input_file(
    path: &Path,
    what: &str,
    max_bytes: u64,
    raise: Option<&str>,
) -> Result<u64, String> {
    let shown = crate::text::escape(&path.display().to_string()).into_owned();
    let m = std::fs::metadata(path).map_err(|e| format!("cannot read {shown}: {e}"))?;
    if !m.is_file() {
        return Err(format!(
            "{what} {shown} is {}; give a regular file",
            kind(&m)
        ));
    }
    check_count(
        &format!("{what} {shown}: size in bytes"),
        m.len(),
        max_bytes,
        raise,
    )?;
    Ok(m.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_name_the_cap_and_the_option() {
        assert!(check_count("durations", 10, 10, None).is_ok());
        let e = check_count(
            "--durations: number of values",
            11,
            10,
            Some("--max-points"),
        )
        .unwrap_err();
        assert_eq!(
            e,
            "--durations: number of values: 11 exceeds the cap of 10; raise the cap with \
             --max-points if this is intended"
        );
    }

    #[cfg(unix)]
    #[test]
    fn devices_and_directories_are_refused() {
        let e = check_input_file(Path::new("/dev/zero"), "mesh", 1 << 20, None).unwrap_err();
        assert!(e.contains("a character device"), "{e}");
        let e = check_input_file(Path::new("/"), "mesh", 1 << 20, None).unwrap_err();
        assert!(e.contains("a directory"), "{e}");
        let e = check_input_file(Path::new("/nonexistent/x"), "mesh", 1, None).unwrap_err();
        assert!(e.contains("cannot read /nonexistent/x"), "{e}");
    }
}
