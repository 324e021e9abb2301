//! The simulation loop: the proposal's serial scheme (Sec 6.2.2) around a command program.

mod goal_program;
mod machine;
mod operator;
mod rollout;
mod segments;
mod simulator;

pub use goal_program::{GoalProgram, direct_program};
pub use machine::Machine;
pub use operator::{OperatorProgram, operator_program};
pub use rollout::Rollout;
pub use segments::{SegmentedProgram, SegmentedSpace};
pub use simulator::Simulator;

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "the tests compare results bit for bit")]
mod tests;
