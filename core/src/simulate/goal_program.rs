//! The baseline command program: command the goal at once.

use crate::model::{MachineState, Task};
use crate::simulate::SegmentedProgram;
use crate::traits::{CommandProgram, LinkageModel};

/// The direct command of `task`: its goal commanded at once, or each segment's goal at once in
/// turn.
pub fn direct_program(task: &Task) -> Box<dyn CommandProgram> {
    if task.segments.is_empty() {
        return Box::new(GoalProgram::new(&task.goal));
    }
    let programs =
        task.segments.iter().map(|s| Box::new(GoalProgram::new(&s.goal)) as Box<dyn CommandProgram>).collect();
    Box::new(SegmentedProgram::new(task, programs))
}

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
