//! Progress of a long stage: an indicatif bar with ETA on a terminal, a plain line at
//! every tenth of the work otherwise (logs, CI), never both.

use std::io::IsTerminal;

/// Progress of one stage.
pub struct Progress {
    label: &'static str,
    bar: Option<indicatif::ProgressBar>,
    next_line: f64,
}

impl Progress {
    /// A stage named `label`, already `done` (0..1) of the way (a resumed run).
    pub fn new(label: &'static str, done: f64) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = indicatif::ProgressBar::new(1000);
            bar.set_style(
                indicatif::ProgressStyle::with_template(&format!(
                    "{label} [{{bar:40}}] {{msg}} eta {{eta}}"
                ))
                .expect("a valid template"),
            );
            bar
        });
        Self {
            label,
            bar,
            next_line: done + 0.1,
        }
    }

    /// Now `done` (0..1) of the way; `msg` says where (time, step, residual). It is
    /// called every step, so the message is made only when it is shown.
    pub fn update(&mut self, done: f64, msg: impl FnOnce() -> String) {
        match &self.bar {
            Some(bar) => {
                bar.set_position((1000.0 * done.clamp(0.0, 1.0)) as u64);
                bar.set_message(msg());
            }
            None if done >= self.next_line => {
                note!("{}: {}", self.label, msg());
                while self.next_line <= done {
                    self.next_line += 0.1;
                }
            }
            None => {}
        }
    }

    /// Clear the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
