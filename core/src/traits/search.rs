//! `SearchSpace`: how a point of the unit box becomes a command program (proposal Sec 7.1).

use std::path::Path;

use crate::error::{BuildError, SimulationError};
use crate::model::{Joint, MachineState, Task};
use crate::traits::{ActuatorChannels, CommandKind, LinkageModel};

/// What a plugin's `build` step may look at. More may be added: build one with
/// [`BuildContext::new`].
#[non_exhaustive]
pub struct BuildContext<'a> {
    /// The task, in SI units.
    pub task: &'a Task,
    /// The linkage (and through it the joint table).
    pub linkage: &'a dyn LinkageModel,
    /// The linkage's plugin name, for messages.
    pub linkage_name: &'a str,
    /// The actuator model's name and channels; `None` while the actuator itself is built.
    pub actuator: Option<&'a ActuatorInfo>,
    /// The simulation step, s.
    pub time_step: f64,
    /// The directory of the scenario file: data files a plugin reads (learned tables, command
    /// files) are found relative to it.
    pub scenario_dir: &'a Path,
}

impl<'a> BuildContext<'a> {
    /// The context for `linkage` and `task` of a scenario simulated at `time_step` (s) in
    /// `scenario_dir`, before the actuator model is built; the linkage is called `linkage_name`
    /// in messages.
    pub fn new(
        linkage: &'a dyn LinkageModel,
        linkage_name: &'a str,
        task: &'a Task,
        time_step: f64,
        scenario_dir: &'a Path,
    ) -> Self {
        BuildContext { task, linkage, linkage_name, actuator: None, time_step, scenario_dir }
    }

    /// The same context once the actuator model is known.
    pub fn with_actuator(&self, actuator: &'a ActuatorInfo) -> Self {
        BuildContext { actuator: Some(actuator), ..*self }
    }
}

/// What other plugins may know of the actuator model.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorInfo {
    /// Its plugin name.
    pub name: String,
    /// Which quantities it reports.
    pub channels: ActuatorChannels,
    /// The kind of command it takes.
    pub command_kind: CommandKind,
}

/// A stream of position targets, advanced by the simulation loop at every step.
pub trait CommandProgram {
    /// Writes the active target of each joint (SI) for `state` into `target`, advancing through
    /// the program as the state allows. Returns `true` once the final target is active for
    /// every joint.
    fn update(&mut self, state: &MachineState, linkage: &dyn LinkageModel, target: &mut [f64]) -> bool;

    /// The program's own figures at the end of a rollout that ended at `state`, each pushed
    /// onto `out` by name; they reach the cost terms as [`Rollout::program_metric`]
    /// (crate::simulate::Rollout::program_metric). Names the shipped plugins share are in
    /// [`program_metrics`].
    fn metrics(&self, _state: &MachineState, _joints: &[Joint], _out: &mut Vec<(&'static str, f64)>) {}

    /// The task segment the program is in (0 for a point-to-point task): it sets whether the
    /// bucket carries the load.
    fn segment(&self) -> usize {
        0
    }
}

/// Names of the program metrics that search spaces report and cost terms read.
pub mod program_metrics {
    /// How far the machine still has to go through the program's remaining targets to the goal
    /// (display units summed over joints; 0 once the final target is active): what the `time`
    /// term adds for a rollout that runs out of time before its last knot.
    pub const REMAINING: &str = "remaining";
    /// How far the program's requested knots lay outside the workspace (m summed over knots).
    /// Such knots are replaced by the nearest reachable point, and the `kinematic_limit` term
    /// scores the distance (proposal Eq. 9).
    pub const INFEASIBILITY: &str = "infeasibility";
}

/// A search space over the unit box `[0, 1]^d`.
///
/// # Example
///
/// A one-coordinate search space whose point is the goal of a one-joint machine, commanded at
/// once.
///
/// ```
/// use hexopt_core::error::SimulationError;
/// use hexopt_core::simulate::GoalProgram;
/// use hexopt_core::traits::{CommandProgram, LinkageModel, SearchSpace};
///
/// struct Goal;
///
/// impl SearchSpace for Goal {
///     fn dimension(&self) -> usize {
///         1
///     }
///     fn coordinate_names(&self) -> Vec<String> {
///         vec!["goal".into()]
///     }
///     fn initial_point(&self) -> Vec<f64> {
///         vec![0.5]
///     }
///     fn decode(&self, v: &[f64], _linkage: &dyn LinkageModel) -> Result<Box<dyn CommandProgram>, SimulationError> {
///         Ok(Box::new(GoalProgram::new(&[v[0]])))
///     }
/// }
/// assert_eq!(Goal.initial_point().len(), Goal.dimension());
/// ```
pub trait SearchSpace: Send + Sync {
    /// The number of coordinates, d.
    fn dimension(&self) -> usize;

    /// A short name for each coordinate (`knot1.swing`), for tables and CSV headers.
    fn coordinate_names(&self) -> Vec<String>;

    /// The unoptimized starting point of the search.
    fn initial_point(&self) -> Vec<f64>;

    /// The command program that a point of the unit box stands for, on `linkage` (the one the
    /// space was built for; spatial spaces need its inverse kinematics).
    fn decode(&self, v: &[f64], linkage: &dyn LinkageModel) -> Result<Box<dyn CommandProgram>, SimulationError>;
}

/// Scenario configuration of a search space (`[search]`).
#[typetag::serde(tag = "type")]
pub trait SearchSpaceConfig: std::fmt::Debug + Send + Sync {
    /// The plugin's `type` name; [`plugin!`](crate::plugin) writes it from the registered name.
    fn name(&self) -> &'static str;

    /// Checks the values against the linkage and task, and builds the search space.
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn SearchSpace>, BuildError>;
}
