//! Running a scenario's optimization: the run with its checkpoint log, and `result.json`.

mod checkpoint;
mod objective;
mod optimization;

pub use checkpoint::EvaluationLog;
pub use objective::{Workers, thread_pool};
pub use optimization::{
    Motions, RunControl, RunOptions, RunOutput, RunResult, evaluate_motions, optimize, optimize_with, replay_motions,
};
