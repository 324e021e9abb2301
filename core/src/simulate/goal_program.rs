//! The baseline command program: command the goal at once.

use crate::model::MachineState;
use crate::traits::{CommandProgram, LinkageModel};

/// Commands the goal from the first step: what an operator's straight command does, and the
/// `direct` record of every result.
pub struct GoalProgram {
    goal: Vec<f64>,
}

impl GoalProgram {
    /// A program that commands `goal` (SI).
    pub fn new(goal: &[f64]) -> Self {
        GoalProgram { goal: goal.to_vec() }
    }
}

impl CommandProgram for GoalProgram {
    fn update(&mut self, _state: &MachineState, _linkage: &dyn LinkageModel, target: &mut [f64]) -> bool {
        target.copy_from_slice(&self.goal);
        true
    }
}
