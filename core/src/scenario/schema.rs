//! The scenario file's schema. Every field has its default here, in one place; the resolved
//! scenario written beside each result spells every one of them out.

use serde::{Deserialize, Serialize};

use crate::model::Obstacle;

use crate::traits::{
    ActuatorConfig, ControllerConfig, LinkageConfig, OptimizerConfig, SearchSpaceConfig, WeightedTerm,
};

/// A whole scenario file.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Name of the scenario; results go to `results/<name>` by default. Default: the file stem.
    #[serde(default)]
    pub name: String,
    /// One paragraph on what the scenario shows.
    #[serde(default)]
    pub description: String,
    /// Seed of the optimizer's random number generator.
    #[serde(default)]
    pub seed: u64,
    /// Cost evaluations the optimizer may spend.
    #[serde(default = "default_budget")]
    pub budget: usize,
    /// Cost given to an evaluation whose simulation failed (NaN, divergence, rejected vector).
    #[serde(default = "default_failure_cost")]
    pub failure_cost: f64,
    /// The folder the files the scenario names (such as the learned model's `tables`) are found
    /// from, itself relative to the scenario file's folder. Default: that folder. `hexopt run`
    /// writes the scenario's own folder here in the `scenario.resolved.toml` of a result, so that
    /// the copy (for `hexopt report` and `--resume`) finds the same files.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub files_relative_to: Option<std::path::PathBuf>,
    /// The machine model.
    pub machine: MachineSection,
    /// Start, goal and horizon.
    pub task: TaskSection,
    /// How a search vector becomes commands.
    pub search: Box<dyn SearchSpaceConfig>,
    /// The cost terms, summed with their weights.
    pub costs: Vec<WeightedTerm>,
    /// The optimizer.
    pub optimizer: Box<dyn OptimizerConfig>,
}

/// `[machine]`: the closed-loop machine model.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MachineSection {
    /// Simulation step, s.
    #[serde(default = "default_time_step")]
    pub time_step: f64,
    /// The links.
    pub linkage: Box<dyn LinkageConfig>,
    /// The actuators.
    pub actuator: Box<dyn ActuatorConfig>,
    /// The low-level controllers.
    pub controller: Box<dyn ControllerConfig>,
}

/// `[task]`: where to start and where to go, in display units (degrees for revolute joints).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskSection {
    /// Start position of each joint, display units; the machine starts at rest.
    pub start: Vec<f64>,
    /// Goal position of each joint, display units (with `[[task.segments]]`, the last
    /// segment's goal instead).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub goal: Vec<f64>,
    /// The machine is at the goal when every joint is within this distance of it (display
    /// units) and the final target is active.
    #[serde(default = "default_goal_tolerance")]
    pub goal_tolerance: f64,
    /// ... and at rest there: every joint moves no faster than this, display units per second.
    #[serde(default = "default_velocity_tolerance")]
    pub velocity_tolerance: f64,
    /// The goal is reached once the machine has stayed at rest at the goal this long, s; the
    /// time to goal is when that stay began.
    #[serde(default = "default_settle_time")]
    pub settle_time: f64,
    /// Simulated time after which a rollout stops, s.
    #[serde(default = "default_horizon")]
    pub horizon: f64,
    /// Fixed obstacles (`[[task.obstacles]]` with `shape = "box"` or `"sphere"`), m.
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// The segments of a multi-segment task (`[[task.segments]]`), in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub segments: Vec<SegmentSection>,
    /// A skilled operator's strategy to measure the optimized motion against (`[task.operator]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub operator: Option<OperatorSection>,
}

/// `[[task.segments]]`: one segment of a multi-segment task, in display units.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentSection {
    /// Its name (letters, digits, `_`), unique in the task.
    pub name: String,
    /// Its goal position of each joint, display units.
    pub goal: Vec<f64>,
    /// The next segment starts once every joint is this close to the goal, display units, at any
    /// speed (unused for the last segment, which ends at rest within `task.goal_tolerance`).
    #[serde(default = "default_pass_tolerance")]
    pub pass_tolerance: f64,
    /// Whether the bucket carries the load (the linkage's payload) during the segment.
    #[serde(default)]
    pub loaded: bool,
    /// A fixed manoeuvre: its goal commanded at once, with no search coordinates.
    #[serde(default)]
    pub fixed: bool,
    /// The operator's strategy in this segment, where it differs from `[task.operator]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub operator: Option<OperatorSection>,
}

/// `[task.operator]`: the rules of a skilled operator's motion.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatorSection {
    /// The joints whose levers go together, stage by stage, by name (`[["boom"], ["swing",
    /// "stick"], ["bucket"]]`); a joint in no stage goes with the first.
    pub stages: Vec<Vec<String>>,
    /// Each stage's levers go once every joint of the stage before has covered this share of its
    /// travel.
    pub follow_at: f64,
}

fn default_budget() -> usize {
    10_000
}
fn default_failure_cost() -> f64 {
    1000.0
}
fn default_time_step() -> f64 {
    0.01
}
fn default_pass_tolerance() -> f64 {
    10.0
}
fn default_goal_tolerance() -> f64 {
    2.0
}
fn default_velocity_tolerance() -> f64 {
    5.0
}
fn default_settle_time() -> f64 {
    0.5
}
fn default_horizon() -> f64 {
    20.0
}
