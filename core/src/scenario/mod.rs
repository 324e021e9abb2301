//! Scenario files: the schema (plain serde data, unknown keys rejected), loading with errors that
//! name the file and the key, building the run-time parts, and the resolved file written beside
//! every result.

mod build;
mod load;
mod overrides;
mod schema;

pub use build::Scenario;
pub use overrides::Override;
pub use schema::{MachineSection, ScenarioFile, TaskSection};
