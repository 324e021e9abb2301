//! Template of a `Controller`: passes the active target on as the command, for actuator models
//! that close their own position loop.

use hexopt::core::BuildError;
use hexopt::core::model::MachineState;
use hexopt::core::traits::{BuildContext, CommandKind, Controller, ControllerConfig};
use serde::{Deserialize, Serialize};

/// REQUIRED: the configuration (this one has no keys).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetPassthroughConfig {}

hexopt::core::plugin! {
    name: "target_passthrough",
    summary: "Template: sends the active position target on as the command",
    example: r#"type = "target_passthrough"
"#,
    impl ControllerConfig for TargetPassthroughConfig {
        // REQUIRED: check the values and build the controller.
        fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn Controller>, BuildError> {
            Ok(Box::new(TargetPassthrough))
        }
    }
}

/// The run-time controller.
pub struct TargetPassthrough;

impl Controller for TargetPassthrough {
    // REQUIRED: the kind of command it sends.
    fn command_kind(&self) -> CommandKind {
        CommandKind::PositionTarget
    }

    // REQUIRED: clear any state a rollout left (this controller has none).
    fn reset(&mut self) {}

    // REQUIRED: one command per joint for the active target and the state.
    fn command(&mut self, target: &[f64], _state: &MachineState, _dt: f64, out: &mut [f64]) {
        out.copy_from_slice(target);
    }
}
