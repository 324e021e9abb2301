//! The record of one rollout, stored column-wise so the simulator reuses its buffers.

use nalgebra::Point3;

use crate::model::{Collision, Joint};
use crate::traits::ActuatorChannels;

/// Everything a rollout recorded, sample by sample. Per-joint series are flat, sample-major:
/// the value of joint `j` at sample `k` is at `k * joints + j`.
#[derive(Debug, Clone, Default)]
pub struct Rollout {
    /// Number of joints.
    pub joints: usize,
    /// Sample times, s.
    pub t: Vec<f64>,
    /// Joint positions (SI).
    pub q: Vec<f64>,
    /// Joint velocities (SI).
    pub qd: Vec<f64>,
    /// Active position targets (SI).
    pub target: Vec<f64>,
    /// Controller outputs (position targets or spool positions, SI).
    pub command: Vec<f64>,
    /// The task segment active at each sample (0 throughout for a point-to-point task).
    pub segment: Vec<usize>,
    /// Whether the bucket held the linkage's payload at each sample (for the step from it): false
    /// between a loading cycle's dump and its next dig.
    pub loaded: Vec<bool>,
    /// Actuator forces where `channels.force`: each actuator's own (cylinder N, motor N·m),
    /// paired with `displacement`.
    pub force: Vec<f64>,
    /// Actuator displacements (m or rad) where `channels.displacement`.
    pub displacement: Vec<f64>,
    /// Engine power, W, where `channels.power`.
    pub power: Vec<f64>,
    /// Names of the actuator model's extra channels.
    pub extra_names: Vec<String>,
    /// Their values, sample-major (`extra_names.len()` per sample).
    pub extras: Vec<f64>,
    /// Tip positions, m.
    pub tip: Vec<Point3<f64>>,
    /// The linkage's link points at every sample, `link_count` per sample, where the task has
    /// obstacles (the collision check computes them; cost terms may reuse them).
    pub links: Vec<Point3<f64>>,
    /// Link points per sample in `links`.
    pub link_count: usize,
    /// Which actuator series were recorded.
    pub channels: ActuatorChannels,
    /// Whether the goal was reached within the horizon, at rest and without a collision.
    pub reached: bool,
    /// The first contact with one of the task's obstacles, if any link entered one.
    pub collision: Option<Collision>,
    /// Time to goal, interpolated inside the step in which it was reached, s.
    pub time_to_goal: Option<f64>,
    /// How far the worst joint ended outside its goal tolerance, display units.
    pub final_goal_excess: f64,
    /// The task's horizon, s.
    pub horizon: f64,
    /// The command program's own figures at the end of the rollout, by name (see
    /// `CommandProgram::metrics`).
    pub program_metrics: Vec<(&'static str, f64)>,
}

impl Rollout {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True before the first sample.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The link points at sample `k`, where they were recorded.
    pub fn links_at(&self, k: usize) -> &[Point3<f64>] {
        &self.links[k * self.link_count..(k + 1) * self.link_count]
    }

    /// Joint positions at sample `k`.
    pub fn q_at(&self, k: usize) -> &[f64] {
        &self.q[k * self.joints..(k + 1) * self.joints]
    }

    /// One joint's series out of a flat per-joint buffer.
    pub fn series<'a>(&self, flat: &'a [f64], joint: usize) -> impl Iterator<Item = f64> + 'a {
        flat.iter().skip(joint).step_by(self.joints.max(1)).copied()
    }

    /// Empties the record for a new rollout, keeping the buffers.
    pub fn clear(&mut self, joints: &[Joint], channels: ActuatorChannels, horizon: f64) {
        self.joints = joints.len();
        self.channels = channels;
        self.horizon = horizon;
        for v in [
            &mut self.t,
            &mut self.q,
            &mut self.qd,
            &mut self.target,
            &mut self.command,
            &mut self.force,
            &mut self.displacement,
        ] {
            v.clear();
        }
        self.segment.clear();
        self.loaded.clear();
        self.tip.clear();
        self.links.clear();
        self.link_count = 0;
        self.power.clear();
        self.extras.clear();
        self.reached = false;
        self.collision = None;
        self.time_to_goal = None;
        self.final_goal_excess = 0.0;
        self.program_metrics.clear();
    }

    /// The command program's metric `name` at the end of the rollout; 0 when the program does
    /// not report it.
    pub fn program_metric(&self, name: &str) -> f64 {
        self.program_metrics.iter().find(|(n, _)| *n == name).map_or(0.0, |(_, v)| *v)
    }
}
