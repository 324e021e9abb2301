//! Template of an `ActuatorModel`: each joint moves toward its position target at up to
//! `max_speed`, never past it.

use hexopt::core::model::MachineState;
use hexopt::core::traits::{
    ActuatorConfig, ActuatorModel, ActuatorOutput, ActuatorStep, BuildContext, CommandKind, StepResult,
};
use hexopt::core::{BuildError, SimulationError};
use serde::{Deserialize, Serialize};

/// REQUIRED: the configuration.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedLimitedConfig {
    /// YOURS: the top speed of every joint, SI units per second (m/s, rad/s).
    #[serde(default = "default_max_speed")]
    pub max_speed: f64,
}

fn default_max_speed() -> f64 {
    0.5
}

hexopt::core::plugin! {
    name: "speed_limited",
    summary: "Template: each joint moves toward its position target at up to max_speed",
    example: r#"type = "speed_limited"
max_speed = 0.5   # SI units per second (m/s for sliders, rad/s for revolute joints)
"#,
    impl ActuatorConfig for SpeedLimitedConfig {
        // REQUIRED: check the values against the linkage (`ctx`) and build the model.
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn ActuatorModel>, BuildError> {
            BuildError::check_range("max_speed", self.max_speed, 1e-6, 1e3)?;
            Ok(Box::new(SpeedLimited { max_speed: self.max_speed, joints: ctx.linkage.joints().len() }))
        }
    }
}

/// The run-time model.
pub struct SpeedLimited {
    max_speed: f64,
    joints: usize,
}

impl ActuatorModel for SpeedLimited {
    // REQUIRED: the kind of command it takes (a controller must send the same kind).
    fn command_kind(&self) -> CommandKind {
        CommandKind::PositionTarget
    }

    // REQUIRED: clear any state a rollout left (this model has none).
    fn reset(&mut self, _state: &MachineState) {}

    // REQUIRED: advance the state by one step; an `Err` fails the evaluation with its reason.
    fn step(&mut self, input: &ActuatorStep<'_>, state: &mut MachineState, _: &mut ActuatorOutput<'_>) -> StepResult {
        if input.commands.len() != self.joints {
            return Err(SimulationError::Diverged { t: state.t, reason: "wrong number of commands".into() });
        }
        let reach = self.max_speed * input.dt;
        for j in 0..self.joints {
            let step = (input.commands[j] - state.q[j]).clamp(-reach, reach);
            state.q[j] += step;
            state.qd[j] = step / input.dt;
        }
        Ok(())
    }
}
