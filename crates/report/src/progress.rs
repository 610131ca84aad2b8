//! The study's progress on a terminal: indicatif behind [`sfc_study::Progress`], one bar per
//! stage. Where standard error is not a terminal (CI logs, a pipe), indicatif draws nothing and
//! each stage is said on one plain line instead, or not at all ([`Bar::quiet`]).

use indicatif::{ProgressBar, ProgressStyle};
use std::time::Instant;

/// A progress bar on standard error.
pub struct Bar {
    bar: ProgressBar,
    started: Instant,
    /// Say each stage on a line where no bar is drawn.
    lines: bool,
}

impl Bar {
    /// A bar on standard error; where it is not a terminal, each stage on one line.
    pub fn new() -> Bar {
        Bar::with(ProgressBar::new(0), true)
    }

    /// A bar on standard error where it is a terminal, and nothing otherwise.
    pub fn quiet() -> Bar {
        Bar::with(ProgressBar::new(0), false)
    }

    /// Draws nothing, anywhere.
    pub fn hidden() -> Bar {
        Bar::with(ProgressBar::hidden(), false)
    }

    fn with(bar: ProgressBar, lines: bool) -> Bar {
        if let Ok(style) = ProgressStyle::with_template(
            "{msg:32} [{elapsed_precise}] {wide_bar} {pos}/{len} (eta {eta})",
        ) {
            bar.set_style(style);
        }
        Bar {
            bar,
            started: Instant::now(),
            lines,
        }
    }

    /// Since the bar was made.
    pub fn elapsed(&self) -> std::time::Duration {
        self.started.elapsed()
    }

    /// Clears the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Default for Bar {
    fn default() -> Self {
        Bar::new()
    }
}

impl sfc_study::Progress for Bar {
    fn stage(&self, name: &str, total: u64) {
        let line = format!(
            "[{:>6.1} s] {name}: {total} steps",
            self.started.elapsed().as_secs_f64()
        );
        if !self.bar.is_hidden() {
            self.bar.println(line);
        } else if self.lines {
            eprintln!("{line}");
        }
        self.bar.set_length(total);
        self.bar.set_position(0);
        self.bar.set_message(name.to_string());
    }
    fn tick(&self) {
        self.bar.inc(1);
    }
}
