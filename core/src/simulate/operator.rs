//! The skilled operator's motion, by rule (the proposal measures its optimal motions against an
//! expert operator): in each segment the levers go in stages, each stage once the one before has
//! covered a share of its travel, so that they overlap as an operator's hands do. For the loading
//! cycle: the boom lifts the bucket out of the trench, then the swing and stick go, then the bucket
//! opens to level over the truck; back from the dump, the swing clears the truck before the boom
//! lowers.

use crate::model::{MachineState, OperatorStrategy, Task};
use crate::simulate::SegmentedProgram;
use crate::simulate::segments::SegmentedSpace;
use crate::traits::{CommandProgram, LinkageModel};

/// One segment of the operator's motion, from `start` to `goal`.
pub struct OperatorProgram {
    start: Vec<f64>,
    goal: Vec<f64>,
    /// Each joint's stage (a joint in no stage goes with the first).
    stage_of: Vec<usize>,
    strategy: OperatorStrategy,
    /// Where each joint was when the segment began: a lever not yet moved leaves it there.
    held: Option<Vec<f64>>,
    /// The stages whose levers have gone.
    released: usize,
}

impl OperatorProgram {
    /// The operator's motion from `start` to `goal` by `strategy`.
    pub fn new(start: &[f64], goal: &[f64], strategy: &OperatorStrategy) -> Self {
        let stage_of =
            (0..goal.len()).map(|j| strategy.stages.iter().position(|s| s.contains(&j)).unwrap_or(0)).collect();
        OperatorProgram {
            start: start.to_vec(),
            goal: goal.to_vec(),
            stage_of,
            strategy: strategy.clone(),
            held: None,
            released: 1,
        }
    }

    /// The least share of its travel a joint of `stage` has covered (1 for a joint with none).
    fn progress(&self, stage: usize, q: &[f64]) -> f64 {
        (0..self.goal.len())
            .filter(|&j| self.stage_of[j] == stage)
            .map(|j| {
                let travel = self.goal[j] - self.start[j];
                if travel.abs() < 1e-9 { 1.0 } else { ((q[j] - self.start[j]) / travel).clamp(0.0, 1.0) }
            })
            .fold(1.0, f64::min)
    }
}

impl CommandProgram for OperatorProgram {
    fn update(&mut self, state: &MachineState, _linkage: &dyn LinkageModel, target: &mut [f64]) -> bool {
        let stages = self.strategy.stages.len();
        while self.released < stages && self.progress(self.released - 1, &state.q) >= self.strategy.follow_at {
            self.released += 1;
        }
        let held = self.held.get_or_insert_with(|| state.q.clone());
        for (j, t) in target.iter_mut().enumerate() {
            *t = if self.stage_of[j] < self.released { self.goal[j] } else { held[j] };
        }
        self.released == stages
    }
}

/// The operator's motion for the whole of `task` (`None` where a segment, or the task, has no
/// strategy): one [`OperatorProgram`] per segment, by the segment's strategy or the task's.
pub fn operator_program(task: &Task) -> Option<Box<dyn CommandProgram>> {
    if task.segments.is_empty() {
        let strategy = task.operator.as_ref()?;
        return Some(Box::new(OperatorProgram::new(&task.start, &task.goal, strategy)));
    }
    let mut programs: Vec<Box<dyn CommandProgram>> = Vec::with_capacity(task.segments.len());
    for (i, segment) in task.segments.iter().enumerate() {
        let strategy = segment.operator.as_ref().or(task.operator.as_ref())?;
        let sub = SegmentedSpace::segment_task(task, i);
        programs.push(Box::new(OperatorProgram::new(&sub.start, &sub.goal, strategy)));
    }
    Some(Box::new(SegmentedProgram::new(task, programs)))
}
