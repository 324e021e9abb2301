//! `Controller`: the machine's low-level joint controllers, from the active target to commands
//! (proposal Fig. 2 and 20).

use super::{BuildContext, CommandKind};
use crate::error::BuildError;
use crate::model::MachineState;

/// A low-level controller.
///
/// # Example
///
/// The simplest controller passes the active targets on as position commands.
///
/// ```
/// use hexopt_core::MachineState;
/// use hexopt_core::traits::{CommandKind, Controller};
///
/// struct PassThrough;
///
/// impl Controller for PassThrough {
///     fn command_kind(&self) -> CommandKind {
///         CommandKind::PositionTarget
///     }
///     fn reset(&mut self) {}
///     fn command(&mut self, target: &[f64], _state: &MachineState, _dt: f64, out: &mut [f64]) {
///         out.copy_from_slice(target);
///     }
/// }
///
/// let mut out = [0.0; 2];
/// PassThrough.command(&[0.5, 1.0], &MachineState::at_rest(&[0.0, 0.0]), 0.01, &mut out);
/// assert_eq!(out, [0.5, 1.0]);
/// ```
pub trait Controller: Send {
    /// The kind of command it sends to the actuator model.
    fn command_kind(&self) -> CommandKind;

    /// Resets internal state for a new rollout.
    fn reset(&mut self);

    /// Writes one command per joint into `out` for the active `target` (SI) and the state.
    fn command(&mut self, target: &[f64], state: &MachineState, dt: f64, out: &mut [f64]);

    /// Whether the bucket holds the linkage's payload at time `t` (s), where the controller's own
    /// commands say so (a replayed log's `loaded` column); `None` leaves it to the task's
    /// segments.
    fn carries_payload(&self, _t: f64) -> Option<bool> {
        None
    }

    /// Whether [`Controller::carries_payload`] ever says the bucket is empty, so that the machine
    /// needs its linkage without the payload.
    fn empties_bucket(&self) -> bool {
        false
    }
}

/// Scenario configuration of a controller (`[machine.controller]`).
#[typetag::serde(tag = "type")]
pub trait ControllerConfig: std::fmt::Debug + Send + Sync {
    /// The plugin's `type` name; [`plugin!`](crate::plugin) writes it from the registered name.
    fn name(&self) -> &'static str;

    /// Checks the values and builds the controller.
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Controller>, BuildError>;
}
