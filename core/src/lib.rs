//! # hexopt-core
//!
//! The traits every hexopt plugin implements, the simulation loop (the proposal's serial scheme,
//! Sec 6.2.2), cost aggregation, the optimizer executor, the plugin registry, scenario loading and
//! result files. No concrete model, search space, cost term or optimizer lives here: those are
//! in `hexopt-plugins`.

pub mod error;
pub mod evaluate;
pub mod model;
pub mod optimize;
pub mod output;
pub mod registry;
pub mod rng;
pub mod run;
pub mod scenario;
pub mod simulate;
pub mod traits;

pub use error::{BuildError, HexoptError, SimulationError};
pub use evaluate::{Evaluation, Evaluator};
pub use model::{Joint, JointKind, MachineState, Task};
pub use registry::{PluginDescriptor, PluginKind};
pub use rng::Rng;
pub use scenario::{Scenario, ScenarioFile};
pub use simulate::{Machine, Rollout, Simulator};

/// Re-exported so plugins register themselves with the same `inventory` and `typetag` versions.
pub use inventory;
pub use typetag;
