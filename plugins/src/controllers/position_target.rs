//! `position_target`: sends the active target as the command, for actuator models that include
//! their own closed loop (the toy first-order model is the closed-loop joint response).

use hexopt_core::MachineState;
use hexopt_core::error::BuildError;
use hexopt_core::traits::{BuildContext, CommandKind, Controller, ControllerConfig};
use serde::{Deserialize, Serialize};

/// Configuration: nothing to set.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PositionTargetConfig {}

hexopt_core::plugin! {
    name: "position_target",
    summary: "Passes the active position target through, for models that include the closed loop",
    example: r#"type = "position_target"
"#,
    impl ControllerConfig for PositionTargetConfig {
        fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn Controller>, BuildError> {
            Ok(Box::new(PositionTarget))
        }
    }
}

/// The pass-through controller.
pub struct PositionTarget;

impl Controller for PositionTarget {
    fn command_kind(&self) -> CommandKind {
        CommandKind::PositionTarget
    }

    fn reset(&mut self) {}

    fn command(&mut self, target: &[f64], _state: &MachineState, _dt: f64, out: &mut [f64]) {
        out.copy_from_slice(target);
    }
}
