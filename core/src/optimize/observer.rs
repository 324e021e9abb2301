//! Observers see every optimizer step; the progress bar and the history behind the proposal's
//! Fig. 28–30 are two of them.

use serde::{Deserialize, Serialize};

use crate::traits::{StepReport, Termination};

/// One optimizer step as the history records it (one row of `result.json`'s `history`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepRecord {
    /// Step number, from 1.
    pub step: usize,
    /// Restart number, from 0.
    pub run: usize,
    /// Cost of the current point.
    pub current: f64,
    /// Best cost ever seen (over all restarts).
    pub best: f64,
    /// Moves accepted in the step.
    pub accepted: usize,
    /// Cost evaluations in the step.
    pub evaluations: usize,
    /// Cost evaluations so far.
    pub total_evaluations: usize,
    /// The optimizer's own metrics of the step, where it has any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub metrics: Option<serde_json::Value>,
}

impl StepRecord {
    /// The optimizer's own metric `name` of the step (annealing: `temperature`), where it has
    /// one and it is a number.
    pub fn metric(&self, name: &str) -> Option<f64> {
        self.metrics.as_ref()?.get(name)?.as_f64()
    }

    /// Builds the record of step `step` from the optimizer's report and metrics.
    pub fn from_report(
        step: usize,
        report: &StepReport,
        metrics: Option<&dyn erased_serde::Serialize>,
        best: f64,
        evaluations: usize,
        total: usize,
    ) -> Self {
        StepRecord {
            step,
            run: report.run,
            current: report.current,
            best,
            accepted: report.accepted,
            evaluations,
            total_evaluations: total,
            // Metrics are plain numbers and names; one that cannot be serialized is left out.
            metrics: metrics.and_then(|m| serde_json::to_value(m).ok()),
        }
    }
}

/// Something that watches an optimization.
pub trait Observer {
    /// Called once before the first step, with the budget.
    fn on_start(&mut self, _budget: usize) {}
    /// Called after every step.
    fn on_step(&mut self, _record: &StepRecord) {}
    /// Called once at the end.
    fn on_end(&mut self, _termination: &Termination) {}
}

/// Keeps every step record.
#[derive(Debug, Default, Clone)]
pub struct History {
    /// The records, in order.
    pub records: Vec<StepRecord>,
}

impl Observer for History {
    fn on_step(&mut self, record: &StepRecord) {
        self.records.push(record.clone());
    }
}

/// Several observers as one.
pub struct Observers<'a>(pub Vec<&'a mut dyn Observer>);

impl Observer for Observers<'_> {
    fn on_start(&mut self, budget: usize) {
        self.0.iter_mut().for_each(|o| o.on_start(budget));
    }
    fn on_step(&mut self, record: &StepRecord) {
        self.0.iter_mut().for_each(|o| o.on_step(record));
    }
    fn on_end(&mut self, termination: &Termination) {
        self.0.iter_mut().for_each(|o| o.on_end(termination));
    }
}
