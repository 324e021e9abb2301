//! The progress bar: an observer of the optimization that draws on stderr.

use hexopt_core::optimize::{Observer, StepRecord};
use hexopt_core::traits::Termination;
use indicatif::{ProgressBar, ProgressStyle};

/// Shows evaluations spent against the budget and the best cost so far.
pub struct ProgressObserver {
    bar: ProgressBar,
}

impl ProgressObserver {
    /// A bar for an optimization of `label`.
    pub fn new(label: &str) -> Self {
        let bar = ProgressBar::new(1);
        let style = ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} evaluations  {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
        bar.set_style(style);
        bar.set_prefix(label.to_string());
        ProgressObserver { bar }
    }
}

impl Observer for ProgressObserver {
    fn on_start(&mut self, budget: usize) {
        self.bar.set_length(budget as u64);
    }

    fn on_step(&mut self, record: &StepRecord) {
        self.bar.set_position(record.total_evaluations as u64);
        let temperature = record.metric("temperature").map(|t| format!("  T {t:.3e}")).unwrap_or_default();
        self.bar.set_message(format!("best {:.4}  run {}{temperature}", record.best, record.run + 1));
    }

    fn on_end(&mut self, _termination: &Termination) {
        self.bar.finish_and_clear();
    }
}
