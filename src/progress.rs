//! Progress of long computations on stderr: a bar redrawn in place when stderr is a
//! terminal, otherwise a plain line every few seconds (a log file gets no carriage returns).
//! Nothing is printed for work that ends within the first two seconds, so quick runs and
//! their tests see no progress output at all.

use std::io::{IsTerminal as _, Write as _};
use std::time::{Duration, Instant};

/// Work that finishes within this time prints no progress.
const QUIET: Duration = Duration::from_secs(2);
/// Redraw interval on a terminal.
const TERMINAL_EVERY: Duration = Duration::from_millis(200);
/// Line interval when stderr is not a terminal.
const LOG_EVERY: Duration = Duration::from_secs(10);

/// A progress report of `total` units of work.
pub struct Progress {
    label: String,
    total: u64,
    started: Instant,
    last: Option<Instant>,
    terminal: bool,
    drawn: bool,
}

impl Progress {
    /// Progress of `total` units of `label` (e.g. "simulating kr5_arc").
    pub fn new(label: impl Into<String>, total: u64) -> Progress {
        Progress {
            label: label.into(),
            total: total.max(1),
            started: Instant::now(),
            last: None,
            terminal: std::io::stderr().is_terminal(),
            drawn: false,
        }
    }

    /// The line for `done` units after `elapsed`: percentage, bar (terminal only) and the
    /// estimated time left.
    fn line(&self, done: u64, elapsed: Duration) -> String {
        let frac = (done as f64 / self.total as f64).clamp(0.0, 1.0);
        let left = if frac > 0.0 {
            elapsed.as_secs_f64() * (1.0 - frac) / frac
        } else {
            f64::NAN
        };
        let eta = if left.is_finite() {
            format!("about {} s left", left.round() as u64)
        } else {
            "estimating".into()
        };
        if self.terminal {
            const W: usize = 30;
            let filled = (frac * W as f64) as usize;
            format!(
                "\r{} [{}{}] {:>3}% {eta}\u{1b}[K",
                self.label,
                "#".repeat(filled),
                "-".repeat(W - filled),
                (frac * 100.0) as u32
            )
        } else {
            format!("{}: {:.0}% done, {eta}\n", self.label, frac * 100.0)
        }
    }

    /// Reports that `done` of the units are finished. Cheap when nothing is due.
    pub fn update(&mut self, done: u64) {
        let now = Instant::now();
        let elapsed = now - self.started;
        if elapsed < QUIET {
            return;
        }
        let every = if self.terminal {
            TERMINAL_EVERY
        } else {
            LOG_EVERY
        };
        if self.last.is_some_and(|t| now - t < every) {
            return;
        }
        self.last = Some(now);
        let line = self.line(done, elapsed);
        // Progress is a courtesy: a closed stderr must not fail the computation.
        let _ = std::io::stderr().lock().write_all(line.as_bytes());
        self.drawn = true;
    }

    /// Ends the report: clears the bar on a terminal; a line saying it took long elsewhere.
    pub fn finish(self) {
        if !self.drawn {
            return;
        }
        let took = self.started.elapsed().as_secs_f64();
        let mut e = std::io::stderr().lock();
        let _ = if self.terminal {
            writeln!(e, "\r{}: done in {took:.1} s\u{1b}[K", self.label)
        } else {
            writeln!(e, "{}: done in {took:.1} s", self.label)
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_show_fraction_and_time_left() {
        let mut p = Progress::new("work", 200);
        p.terminal = false;
        assert_eq!(
            p.line(50, Duration::from_secs(3)),
            "work: 25% done, about 9 s left\n"
        );
        assert_eq!(
            p.line(0, Duration::from_secs(3)),
            "work: 0% done, estimating\n"
        );
        p.terminal = true;
        let l = p.line(100, Duration::from_secs(4));
        assert!(
            l.starts_with("\rwork [###############---------------]  50% about 4 s left"),
            "{l:?}"
        );
    }
}
