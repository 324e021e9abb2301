//! Multi-segment tasks (the loading cycle: to the truck, the dump, the return): one command
//! program per segment, run in turn as one program, and the search space that is the segments'
//! spaces side by side.

use std::sync::Arc;

use crate::error::SimulationError;
use crate::model::{Joint, MachineState, Task};
use crate::simulate::GoalProgram;
use crate::traits::{CommandProgram, LinkageModel, SearchSpace};

/// The segments' programs run in turn: segment `i + 1` starts once segment `i`'s final target is
/// active and every joint is within the segment's pass tolerance of its goal, at any speed, so
/// that segments overlap (the return swing starts while the bucket still opens). The final target
/// is active once the last segment's is.
pub struct SegmentedProgram {
    programs: Vec<Box<dyn CommandProgram>>,
    goals: Vec<Vec<f64>>,
    pass_tolerance: Vec<Vec<f64>>,
    active: usize,
}

impl SegmentedProgram {
    /// The program of `task`'s segments, `programs` one per segment in order.
    pub fn new(task: &Task, programs: Vec<Box<dyn CommandProgram>>) -> Self {
        debug_assert_eq!(programs.len(), task.segments.len());
        SegmentedProgram {
            programs,
            goals: task.segments.iter().map(|s| s.goal.clone()).collect(),
            pass_tolerance: task.segments.iter().map(|s| s.pass_tolerance.clone()).collect(),
            active: 0,
        }
    }
}

impl CommandProgram for SegmentedProgram {
    fn update(&mut self, state: &MachineState, linkage: &dyn LinkageModel, target: &mut [f64]) -> bool {
        loop {
            let last = self.active + 1 == self.programs.len();
            let final_here = self.programs[self.active].update(state, linkage, target);
            if last {
                return final_here;
            }
            let near = state
                .q
                .iter()
                .zip(&self.goals[self.active])
                .zip(&self.pass_tolerance[self.active])
                .all(|((q, g), tol)| (q - g).abs() <= *tol);
            if !(final_here && near) {
                return false;
            }
            self.active += 1;
        }
    }

    fn metrics(&self, state: &MachineState, joints: &[Joint], out: &mut Vec<(&'static str, f64)>) {
        // The active segment's figures, with what the segments still ahead add to the distance
        // left (display units summed over joints, from each goal to the next).
        let mut own = Vec::new();
        self.programs[self.active].metrics(state, joints, &mut own);
        let ahead: f64 = self.goals[self.active..]
            .windows(2)
            .map(|w| w[0].iter().zip(&w[1]).zip(joints).map(|((a, b), j)| j.to_display((b - a).abs())).sum::<f64>())
            .sum();
        let remaining = crate::traits::program_metrics::REMAINING;
        if ahead > 0.0 && !own.iter().any(|(n, _)| *n == remaining) {
            own.push((remaining, 0.0));
        }
        for (name, value) in own {
            out.push((name, if name == remaining { value + ahead } else { value }));
        }
    }

    fn segment(&self) -> usize {
        self.active
    }
}

/// The search space of a multi-segment task: the searched segments' spaces side by side (a fixed
/// segment, such as the dump, adds no coordinates and commands its goal at once).
pub struct SegmentedSpace {
    task: Task,
    /// Per segment, its space (`None` for a fixed segment).
    spaces: Vec<Option<Arc<dyn SearchSpace>>>,
}

impl SegmentedSpace {
    /// The space of `task`'s segments, `spaces` one per segment in order.
    pub fn new(task: &Task, spaces: Vec<Option<Arc<dyn SearchSpace>>>) -> Self {
        SegmentedSpace { task: task.clone(), spaces }
    }

    /// The sub-task of segment `i` of `task`: from the previous segment's goal (or the start) to
    /// its goal, passed within its pass tolerance; what a segment's search space is built for.
    pub fn segment_task(task: &Task, i: usize) -> Task {
        let segment = &task.segments[i];
        let start = if i == 0 { task.start.clone() } else { task.segments[i - 1].goal.clone() };
        let last = i + 1 == task.segments.len();
        Task {
            start,
            goal: segment.goal.clone(),
            goal_tolerance: if last { task.goal_tolerance.clone() } else { segment.pass_tolerance.clone() },
            segments: Vec::new(),
            operator: None,
            ..task.clone()
        }
    }
}

impl SearchSpace for SegmentedSpace {
    fn dimension(&self) -> usize {
        self.spaces.iter().flatten().map(|s| s.dimension()).sum()
    }

    fn coordinate_names(&self) -> Vec<String> {
        self.spaces
            .iter()
            .zip(&self.task.segments)
            .filter_map(|(space, segment)| space.as_ref().map(|s| (s, segment)))
            .flat_map(|(s, segment)| s.coordinate_names().into_iter().map(move |n| format!("{}.{n}", segment.name)))
            .collect()
    }

    fn initial_point(&self) -> Vec<f64> {
        self.spaces.iter().flatten().flat_map(|s| s.initial_point()).collect()
    }

    fn decode(&self, v: &[f64], linkage: &dyn LinkageModel) -> Result<Box<dyn CommandProgram>, SimulationError> {
        let mut programs: Vec<Box<dyn CommandProgram>> = Vec::with_capacity(self.spaces.len());
        let mut offset = 0;
        for (space, segment) in self.spaces.iter().zip(&self.task.segments) {
            programs.push(match space {
                Some(s) => {
                    let d = s.dimension();
                    let program = s.decode(&v[offset..offset + d], linkage)?;
                    offset += d;
                    program
                }
                None => Box::new(GoalProgram::new(&segment.goal)),
            });
        }
        Ok(Box::new(SegmentedProgram::new(&self.task, programs)))
    }
}
