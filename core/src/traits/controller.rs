//! `Controller`: the machine's low-level joint controllers, from the active target to commands
//! (proposal Fig. 2 and 20).

use super::{BuildContext, CommandKind};
use crate::error::BuildError;
use crate::model::MachineState;

/// A low-level controller.
pub trait Controller: Send {
    /// The kind of command it sends to the actuator model.
    fn command_kind(&self) -> CommandKind;

    /// Resets internal state for a new rollout.
    fn reset(&mut self);

    /// Writes one command per joint into `out` for the active `target` (SI) and the state.
    fn command(&mut self, target: &[f64], state: &MachineState, dt: f64, out: &mut [f64]);
}

/// Scenario configuration of a controller (`[machine.controller]`).
#[typetag::serde(tag = "type")]
pub trait ControllerConfig: std::fmt::Debug + Send + Sync {
    /// Checks the values and builds the controller.
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Controller>, BuildError>;
}
