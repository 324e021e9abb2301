//! Results: running a scenario's optimization, `result.json`, and trajectory CSV files.

mod run;
mod trajectory_csv;

pub use run::{LimitBracket, RunOptions, RunOutput, RunResult, optimize};
pub use trajectory_csv::{trajectory_csv, write_text};
