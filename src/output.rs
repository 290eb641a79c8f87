//! Output files that are whole or absent: each file is written to a temporary file in its
//! destination directory and renamed into place only after every file of the run has been
//! written, so a run that fails midway (disk full, a file-size limit, a read-only directory)
//! leaves the files of an earlier run as they were. Files the run reads (the robot
//! description, a mesh) are never overwritten, and the caller is told which files replaced
//! existing ones.
//!
//! ```
//! # use robot_energy::output::OutputSet;
//! let dir = std::env::temp_dir().join(format!("robot-energy-doc-{}", std::process::id()));
//! let mut out = OutputSet::in_dir(&dir).unwrap();
//! out.write("a.csv", b"x,y\n").unwrap();
//! let written = out.commit().unwrap();
//! assert_eq!(written[0].path, dir.join("a.csv"));
//! # std::fs::remove_dir_all(&dir).unwrap();
//! ```

use std::io::Write as _;
use std::path::{Path, PathBuf};

/// Why output could not be written. The message names the file and says that no existing
/// file was changed (or which were, when a rename failed after others succeeded).
#[derive(Debug)]
pub struct OutputError {
    message: String,
}

impl OutputError {
    fn new(message: String) -> Self {
        OutputError { message }
    }
}

impl core::fmt::Display for OutputError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for OutputError {}

/// Whether an output error is the caller's mistake (an output path that is an input, a
/// directory that is a file) rather than a failing file system.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputErrorKind {
    /// The request cannot be honoured (e.g. it would overwrite an input file).
    Refused,
    /// Writing failed (disk full, permission, file-size limit).
    Io,
}

/// One file a committed [`OutputSet`] put in place.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Written {
    /// Where it is.
    pub path: PathBuf,
    /// True when it replaced a file that existed before.
    pub replaced: bool,
}

struct Staged {
    tmp: PathBuf,
    dest: PathBuf,
}

/// A set of output files written together (module docs).
pub struct OutputSet {
    dir: PathBuf,
    inputs: Vec<PathBuf>,
    staged: Vec<Staged>,
    /// Set by a refusal, so the caller can choose the exit code.
    refused: bool,
}

/// The identity of an existing file: its canonical path and, on Unix, device and inode (so
/// a hard link to an input is recognised too).
fn identity(p: &Path) -> Option<(PathBuf, Option<(u64, u64)>)> {
    let canon = std::fs::canonicalize(p).ok()?;
    #[cfg(unix)]
    let id = {
        use std::os::unix::fs::MetadataExt as _;
        std::fs::metadata(p).ok().map(|m| (m.dev(), m.ino()))
    };
    #[cfg(not(unix))]
    let id = None;
    Some((canon, id))
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (identity(a), identity(b)) {
        (Some((ca, ia)), Some((cb, ib))) => ca == cb || (ia.is_some() && ia == ib),
        _ => false,
    }
}

impl OutputSet {
    /// Output into directory `dir`, created (with its parents) when missing.
    pub fn in_dir(dir: &Path) -> Result<OutputSet, OutputError> {
        if dir.exists() && !dir.is_dir() {
            return Err(OutputError::new(format!(
                "error: cannot write into {}: it exists and is not a directory",
                dir.display()
            )));
        }
        std::fs::create_dir_all(dir).map_err(|e| {
            OutputError::new(format!(
                "error: cannot create the output directory {}: {e}",
                dir.display()
            ))
        })?;
        Ok(OutputSet {
            dir: dir.to_path_buf(),
            inputs: Vec::new(),
            staged: Vec::new(),
            refused: false,
        })
    }

    /// Output of a single file `path` (its directory must exist: a file name given by the
    /// user is not a request to create directories).
    pub fn for_file(path: &Path) -> Result<(OutputSet, String), OutputError> {
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .filter(|n| !n.is_empty())
            .ok_or_else(|| {
                OutputError::new(format!(
                    "error: cannot write to {}: not a file name",
                    path.display()
                ))
            })?
            .to_owned();
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if !dir.is_dir() {
            return Err(OutputError::new(format!(
                "error: cannot write {}: the directory {} does not exist",
                path.display(),
                dir.display()
            )));
        }
        if path.is_dir() {
            return Err(OutputError::new(format!(
                "error: cannot write {}: it is a directory",
                path.display()
            )));
        }
        Ok((
            OutputSet {
                dir,
                inputs: Vec::new(),
                staged: Vec::new(),
                refused: false,
            },
            name,
        ))
    }

    /// Marks `input` as a file this run reads: writing over it is refused.
    pub fn protect(&mut self, input: &Path) {
        self.inputs.push(input.to_path_buf());
    }

    /// The directory the files go to.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// What went wrong last: a refusal (the caller's request) or a failing write.
    pub fn error_kind(&self) -> OutputErrorKind {
        if self.refused {
            OutputErrorKind::Refused
        } else {
            OutputErrorKind::Io
        }
    }

    fn dest(&mut self, name: &str) -> Result<PathBuf, OutputError> {
        let dest = self.dir.join(name);
        if let Some(input) = self.inputs.iter().find(|i| same_file(i, &dest)) {
            self.refused = true;
            return Err(OutputError::new(format!(
                "error: refusing to write {}: it is an input of this command ({}); choose \
                 another output name",
                dest.display(),
                input.display()
            )));
        }
        if self.staged.iter().any(|s| s.dest == dest) {
            self.refused = true;
            return Err(OutputError::new(format!(
                "error: {} is written twice by one command",
                dest.display()
            )));
        }
        if dest.is_dir() {
            self.refused = true;
            return Err(OutputError::new(format!(
                "error: cannot write {}: a directory of that name exists",
                dest.display()
            )));
        }
        Ok(dest)
    }

    /// A temporary name beside `name` that keeps its extension (plotters picks the image
    /// format by extension) and is unique per process, so two runs into one directory do
    /// not write into each other's files.
    fn tmp_path(&self, name: &str) -> PathBuf {
        let p = Path::new(name);
        let stem = p.file_stem().and_then(|s| s.to_str()).unwrap_or("out");
        let tag = format!(".{stem}.tmp-{}-{}", std::process::id(), self.staged.len());
        let file = match p.extension().and_then(|e| e.to_str()) {
            Some(ext) => format!("{tag}.{ext}"),
            None => tag,
        };
        self.dir.join(file)
    }

    fn fail(&self, dest: &Path, e: impl core::fmt::Display) -> OutputError {
        OutputError::new(format!(
            "error: cannot write {}: {e}; no file in {} was changed",
            dest.display(),
            self.dir.display()
        ))
    }

    /// Stages `bytes` as file `name` of the set.
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<(), OutputError> {
        self.write_with(name, |tmp| {
            let mut f = std::fs::File::create(tmp).map_err(|e| e.to_string())?;
            f.write_all(bytes).map_err(|e| e.to_string())?;
            Ok(())
        })
    }

    /// Stages file `name`, produced by `produce` at the temporary path it is given (for
    /// writers that open a path themselves, such as the plot backends).
    pub fn write_with(
        &mut self,
        name: &str,
        produce: impl FnOnce(&Path) -> Result<(), String>,
    ) -> Result<(), OutputError> {
        let dest = self.dest(name)?;
        let tmp = self.tmp_path(name);
        // Registered before producing, so a failure removes what was written of it.
        self.staged.push(Staged {
            tmp: tmp.clone(),
            dest: dest.clone(),
        });
        produce(&tmp).map_err(|e| self.fail(&dest, e))?;
        // The data must be on disk before the rename makes it the file of record.
        std::fs::File::open(&tmp)
            .and_then(|f| f.sync_all())
            .map_err(|e| self.fail(&dest, e))?;
        Ok(())
    }

    /// Renames every staged file into place, in the order written, and says which replaced
    /// an existing file.
    pub fn commit(mut self) -> Result<Vec<Written>, OutputError> {
        let staged = std::mem::take(&mut self.staged);
        let mut done = Vec::with_capacity(staged.len());
        for (k, s) in staged.iter().enumerate() {
            let replaced = s.dest.exists();
            if let Err(e) = std::fs::rename(&s.tmp, &s.dest) {
                for rest in &staged[k..] {
                    let _ = std::fs::remove_file(&rest.tmp);
                }
                let moved: Vec<String> = done
                    .iter()
                    .map(|w: &Written| w.path.display().to_string())
                    .collect();
                return Err(OutputError::new(format!(
                    "error: cannot move {} into place: {e}; {}",
                    s.dest.display(),
                    if moved.is_empty() {
                        "no file was changed".to_string()
                    } else {
                        format!("already replaced: {}", moved.join(", "))
                    }
                )));
            }
            done.push(Written {
                path: s.dest.clone(),
                replaced,
            });
        }
        // The renames are durable once the directory entry is.
        if let Ok(d) = std::fs::File::open(&self.dir) {
            let _ = d.sync_all();
        }
        Ok(done)
    }
}

impl Drop for OutputSet {
    /// An uncommitted set (an error on the way) leaves no temporary file behind.
    fn drop(&mut self) {
        for s in &self.staged {
            let _ = std::fs::remove_file(&s.tmp);
        }
    }
}

/// One line for stderr naming the files that replaced existing ones, or `None`.
pub fn replaced_note(written: &[Written]) -> Option<String> {
    let r: Vec<String> = written
        .iter()
        .filter(|w| w.replaced)
        .map(|w| w.path.display().to_string())
        .collect();
    if r.is_empty() {
        None
    } else {
        Some(format!(
            "replaced {} existing file(s): {}",
            r.len(),
            r.join(", ")
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("robot-energy-out-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    fn entries(d: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn commits_and_reports_replacements() {
        let d = tmp_dir("commit");
        let mut o = OutputSet::in_dir(&d).unwrap();
        o.write("a.txt", b"one").unwrap();
        let w = o.commit().unwrap();
        assert!(!w[0].replaced);
        let mut o = OutputSet::in_dir(&d).unwrap();
        o.write("a.txt", b"two").unwrap();
        o.write("b.txt", b"three").unwrap();
        let w = o.commit().unwrap();
        assert!(w[0].replaced && !w[1].replaced);
        assert_eq!(std::fs::read(d.join("a.txt")).unwrap(), b"two");
        assert_eq!(
            replaced_note(&w).unwrap(),
            format!("replaced 1 existing file(s): {}", d.join("a.txt").display())
        );
        assert_eq!(entries(&d), ["a.txt", "b.txt"]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_failure_midway_changes_nothing() {
        let d = tmp_dir("fail");
        let mut o = OutputSet::in_dir(&d).unwrap();
        o.write("a.txt", b"old").unwrap();
        o.commit().unwrap();
        let mut o = OutputSet::in_dir(&d).unwrap();
        o.write("a.txt", b"new").unwrap();
        let e = o
            .write_with("b.png", |p| {
                std::fs::write(p, b"half").unwrap();
                Err("disk full".into())
            })
            .unwrap_err();
        assert!(
            e.to_string().contains("b.png: disk full; no file in"),
            "{e}"
        );
        drop(o);
        assert_eq!(std::fs::read(d.join("a.txt")).unwrap(), b"old");
        assert_eq!(entries(&d), ["a.txt"]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn inputs_are_never_overwritten() {
        let d = tmp_dir("input");
        std::fs::create_dir_all(&d).unwrap();
        let input = d.join("arm.yaml");
        std::fs::write(&input, b"name: arm\n").unwrap();
        let (mut o, name) = OutputSet::for_file(&input).unwrap();
        o.protect(&input);
        let e = o.write(&name, b"tokens").unwrap_err();
        assert!(e.to_string().contains("refusing to write"), "{e}");
        assert_eq!(o.error_kind(), OutputErrorKind::Refused);
        // Also through another spelling of the same path.
        let (mut o, name) = OutputSet::for_file(&d.join(".").join("arm.yaml")).unwrap();
        o.protect(&input);
        assert!(o.write(&name, b"tokens").is_err());
        assert_eq!(std::fs::read(&input).unwrap(), b"name: arm\n");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_file_where_the_directory_should_be_is_an_error() {
        let d = tmp_dir("notdir");
        std::fs::create_dir_all(&d).unwrap();
        let f = d.join("file");
        std::fs::write(&f, b"x").unwrap();
        assert!(OutputSet::in_dir(&f).is_err());
        assert!(OutputSet::for_file(&d.join("missing").join("x.rs")).is_err());
        std::fs::remove_dir_all(&d).unwrap();
    }
}
