//! The task: where the machine starts, where it must go, and how close counts as there.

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
        }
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
