//! Running a scenario's optimization: the run with its checkpoint log, and `result.json`.

mod checkpoint;
mod objective;
mod optimization;

pub use checkpoint::EvaluationLog;
pub use optimization::{RunControl, RunOptions, RunOutput, RunResult, optimize, optimize_with};
