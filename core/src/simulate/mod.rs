//! The simulation loop: the proposal's serial scheme (Sec 6.2.2) around a command program.

mod goal_program;
mod machine;
mod rollout;
mod simulator;

pub use goal_program::GoalProgram;
pub use machine::Machine;
pub use rollout::Rollout;
pub use simulator::Simulator;

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "the tests compare results bit for bit")]
mod tests;
