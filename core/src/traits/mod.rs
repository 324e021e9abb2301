//! The six plugin traits, each with its configuration trait.
//!
//! A configuration (`...Config`) is plain serde data chosen in a scenario file by
//! `type = "..."` (through typetag); its `build` step checks the values and returns the run-time
//! object, which owns its buffers. Run-time objects never see TOML.

mod actuator;
mod controller;
mod cost;
mod linkage;
mod optimizer;
mod search;

pub use actuator::{
    ActuatorChannels, ActuatorConfig, ActuatorModel, ActuatorOutput, ActuatorStep, CommandColumn, CommandKind,
    LimitBracket, MotorOil, OilColumn, StepResult, TimeLimit,
};
pub use controller::{Controller, ControllerConfig};
pub use cost::{CostContext, CostTerm, CostTermConfig, WeightedTerm};
pub use linkage::{IkSolution, KinematicsError, LinkageConfig, LinkageDynamics, LinkageModel, TipAxis};
pub use optimizer::{Optimizer, OptimizerConfig, StepReport, Termination};
pub use search::{ActuatorInfo, BuildContext, CommandProgram, SearchSpace, SearchSpaceConfig, program_metrics};
