//! Results: running a scenario's optimization, `result.json`, and trajectory CSV files.

mod checkpoint;
mod run;
mod trajectory_csv;

pub use checkpoint::EvaluationLog;
pub use run::{LimitBracket, RunControl, RunOptions, RunOutput, RunResult, optimize, optimize_with};
pub use trajectory_csv::{trajectory_csv, write_text};
