//! The task: where the machine starts, where it must go (in one move or through segments), and
//! how close counts as there.

use super::{Joint, Obstacle};

/// A point-to-point task in joint space, in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    /// Start joint positions; the machine starts at rest.
    pub start: Vec<f64>,
    /// Goal joint positions.
    pub goal: Vec<f64>,
    /// Per joint: the machine is at the goal when every joint is within its tolerance of it (and
    /// the final target is active).
    pub goal_tolerance: Vec<f64>,
    /// Per joint: ... and moves no faster than this (SI per second): at rest there.
    pub velocity_tolerance: Vec<f64>,
    /// The task is done once the machine has stayed at rest at the goal this long, s; the time
    /// to goal is when that stay began.
    pub settle_time: f64,
    /// Simulated time after which a rollout that has not reached the goal stops, s.
    pub horizon: f64,
    /// Fixed obstacles in the workspace.
    pub obstacles: Vec<Obstacle>,
    /// The task's segments in order, the last ending at `goal`; empty for a point-to-point task
    /// (one segment, loaded as the linkage is).
    pub segments: Vec<Segment>,
    /// The skilled operator's strategy the optimized motion is measured against, if given (for
    /// a multi-segment task, each segment's own or this one).
    pub operator: Option<OperatorStrategy>,
}

/// One segment of a multi-segment task (the loading cycle's move to the truck, the dump, the
/// return): its goal, how close the machine must come to it before the next segment starts, and
/// whether the bucket carries the load during it.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Its name, for coordinate names and reports.
    pub name: String,
    /// Its goal joint positions, SI.
    pub goal: Vec<f64>,
    /// Per joint: the next segment starts once every joint is this close to the goal (SI), at any
    /// speed, so that segments overlap; the last segment's goal is reached at rest within the
    /// task's goal tolerance instead.
    pub pass_tolerance: Vec<f64>,
    /// Whether the bucket carries the load (the linkage's payload) during the segment.
    pub loaded: bool,
    /// Whether the segment is a fixed manoeuvre (its goal commanded at once, no search
    /// coordinates) rather than searched.
    pub fixed: bool,
    /// The operator's strategy in this segment, where it differs from the task's.
    pub operator: Option<OperatorStrategy>,
}

/// The rules of a skilled operator's motion (the proposal's "expert" benchmark): the levers go
/// in stages, the first stage's joints at once, each later stage's once every joint of the stage
/// before has covered `follow_at` of its travel; a joint in no stage goes with the first.
#[derive(Debug, Clone, PartialEq)]
pub struct OperatorStrategy {
    /// The joints of each stage, by index.
    pub stages: Vec<Vec<usize>>,
    /// The share of a stage's travel after which the next stage's levers go, 0 to 1.
    pub follow_at: f64,
}

impl Task {
    /// A task from `start` to `goal` (SI) that is reached on position alone: every joint within
    /// `tolerance` (SI) of the goal, at any speed, with no hold and no obstacles. For tasks built
    /// in code (tests, tools); a scenario's task comes from its `[task]` table.
    pub fn positional(start: Vec<f64>, goal: Vec<f64>, tolerance: f64, horizon: f64) -> Task {
        let n = goal.len();
        Task {
            start,
            goal,
            goal_tolerance: vec![tolerance; n],
            velocity_tolerance: vec![f64::INFINITY; n],
            settle_time: 0.0,
            horizon,
            obstacles: Vec::new(),
            segments: Vec::new(),
            operator: None,
        }
    }

    /// Whether the bucket carries the load in segment `segment` (always, for a point-to-point
    /// task).
    pub fn loaded_in(&self, segment: usize) -> bool {
        self.segments.get(segment).is_none_or(|s| s.loaded)
    }

    /// Whether any segment runs with the bucket empty, so that the machine needs its linkage
    /// without the payload.
    pub fn has_unloaded_segment(&self) -> bool {
        self.segments.iter().any(|s| !s.loaded)
    }

    /// The largest joint error or speed relative to its tolerance: `<= 1` means every joint is
    /// within tolerance of the goal and at rest there.
    pub fn settle_ratio(&self, q: &[f64], qd: &[f64]) -> f64 {
        let position = q.iter().zip(&self.goal).zip(&self.goal_tolerance).map(|((q, g), tol)| (q - g).abs() / tol);
        let speed = qd.iter().zip(&self.velocity_tolerance).map(|(v, tol)| v.abs() / tol);
        position.chain(speed).fold(0.0, f64::max)
    }

    /// How far the worst joint is outside its goal tolerance, in display units (0 when inside).
    pub fn goal_excess_display(&self, joints: &[Joint], q: &[f64]) -> f64 {
        joints
            .iter()
            .zip(q)
            .zip(self.goal.iter().zip(&self.goal_tolerance))
            .map(|((j, q), (g, tol))| j.to_display(((q - g).abs() - tol).max(0.0)))
            .fold(0.0, f64::max)
    }
}
