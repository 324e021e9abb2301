//! `ActuatorModel`: from commands and actuator loads to motion. The toy first-order model, the
//! analytic hydraulic model and the learned (LWR) model all sit behind it.

use serde::{Deserialize, Serialize};

use super::LinkageModel;
use crate::error::{BuildError, SimulationError};
use crate::model::MachineState;
use crate::traits::BuildContext;

/// What a controller sends and an actuator model takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CommandKind {
    /// Joint position targets (SI), for models that include their closed loop (the toy model).
    PositionTarget,
    /// Valve spool positions, m (shown in mm).
    Spool,
}

/// Which per-joint quantities an actuator model reports each step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ActuatorChannels {
    /// Actuator forces (N) or motor torques (N·m).
    pub force: bool,
    /// Actuator displacements (cylinder lengths, m, or motor angles, rad).
    pub displacement: bool,
    /// The power the machine's engine delivers, W.
    pub power: bool,
}

/// The inputs of one actuator step.
pub struct ActuatorStep<'a> {
    /// One command per joint, of the model's `CommandKind`.
    pub commands: &'a [f64],
    /// Actuator loads from the linkage dynamics (Step #1 of the proposal's scheme), when it has them.
    pub loads: Option<&'a [f64]>,
    /// The linkage, for models that couple to its dynamics themselves.
    pub linkage: &'a dyn LinkageModel,
    /// Step length, s.
    pub dt: f64,
}

/// What one actuator step writes, per joint, where the model's `channels` say it reports them:
/// each actuator's own force and displacement, paired (cylinder N with length m, motor N·m
/// with angle rad).
pub struct ActuatorOutput<'a> {
    /// Actuator forces (N) or motor torques (N·m).
    pub force: &'a mut [f64],
    /// Actuator displacements (cylinder lengths, m, or motor angles, rad).
    pub displacement: &'a mut [f64],
}

/// An actuator model. It may keep internal state (pressures) and may sub-step; `step` advances
/// the machine state by `input.dt`.
///
/// # Example
///
/// A minimal actuator model: each joint moves toward its position target at a fixed speed.
///
/// ```
/// use hexopt_core::MachineState;
/// use hexopt_core::error::SimulationError;
/// use hexopt_core::traits::{ActuatorModel, ActuatorOutput, ActuatorStep, CommandKind};
///
/// struct ConstantSpeed(f64);
///
/// impl ActuatorModel for ConstantSpeed {
///     fn name(&self) -> &str {
///         "constant_speed"
///     }
///     fn command_kind(&self) -> CommandKind {
///         CommandKind::PositionTarget
///     }
///     fn reset(&mut self, _state: &MachineState) {}
///     fn step(
///         &mut self,
///         input: &ActuatorStep<'_>,
///         state: &mut MachineState,
///         _out: &mut ActuatorOutput<'_>,
///     ) -> Result<(), SimulationError> {
///         for j in 0..state.q.len() {
///             let step = (input.commands[j] - state.q[j]).clamp(-self.0 * input.dt, self.0 * input.dt);
///             state.q[j] += step;
///             state.qd[j] = step / input.dt;
///         }
///         Ok(())
///     }
/// }
///
/// let model = ConstantSpeed(1.0);
/// assert!(!model.channels().force, "no forces unless it reports them");
/// ```
pub trait ActuatorModel: Send {
    /// The plugin name, for messages.
    fn name(&self) -> &str;

    /// The kind of command this model takes.
    fn command_kind(&self) -> CommandKind;

    /// The quantities it writes into `force` and `displacement` in `step`.
    fn channels(&self) -> ActuatorChannels {
        ActuatorChannels::default()
    }

    /// Names (with units) of further quantities the model reports each step, such as pump
    /// pressures; they follow the standard columns in trajectory CSV files.
    fn extra_channels(&self) -> Vec<String> {
        Vec::new()
    }

    /// The last step's values of `extra_channels`, written into `out`.
    fn extras(&self, _out: &mut [f64]) {}

    /// The engine power of the last step, W, where `channels().power`.
    fn power(&self) -> f64 {
        0.0
    }

    /// Resets internal state for a new rollout starting at `state`.
    fn reset(&mut self, state: &MachineState);

    /// Advances `state` by `input.dt`, writing forces and displacements into `out` where
    /// `channels` says so.
    fn step(
        &mut self,
        input: &ActuatorStep<'_>,
        state: &mut MachineState,
        out: &mut ActuatorOutput<'_>,
    ) -> Result<(), SimulationError>;
}

/// The least time in which any command program could do a task, for models simple enough to
/// solve (the toy model), bracketed by methods independent of the search: a proven lower bound,
/// a command program that achieves a time (an upper bound), and an estimate between them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeOptimalLimit {
    /// No command program, simulated at the scenario's time step, reaches the goal sooner, s.
    pub lower_bound_s: f64,
    /// The same bound for the model in continuous time, s.
    pub continuous_lower_bound_s: f64,
    /// How the bound is proved.
    pub lower_bound_method: String,
    /// A command program that reaches the goal in this time when simulated, s: an upper bound
    /// on the least time.
    pub achieved_s: f64,
    /// How that program was found.
    pub achieved_method: String,
    /// Its commands, held for `achieved_interval_s` each, then the goal: rows of each joint's
    /// command (display units).
    pub achieved_commands: Vec<Vec<f64>>,
    /// How long each of those commands is held, s.
    pub achieved_interval_s: f64,
    /// An estimate of the least time, s (neither bound).
    pub estimate_s: f64,
    /// The estimate's optimal feedback simulated, s.
    pub policy_time_s: f64,
    /// How the estimate was computed.
    pub estimate_method: String,
    /// Grid spacing of the estimate, display units.
    pub resolution: f64,
    /// The estimate's optimal motion: rows of t (s) and each joint (display units).
    pub path: Vec<Vec<f64>>,
}

/// Scenario configuration of an actuator model (`[machine.actuator]`).
#[typetag::serde(tag = "type")]
pub trait ActuatorConfig: std::fmt::Debug + Send + Sync {
    /// Checks the values against the linkage and task, and builds the model.
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn ActuatorModel>, BuildError>;

    /// The task's time-optimal limit at grid spacing `resolution` (display units), where this
    /// model can compute one; `None` where it cannot.
    fn time_optimal_limit(
        &self,
        _ctx: &BuildContext<'_>,
        _resolution: f64,
    ) -> Option<Result<TimeOptimalLimit, BuildError>> {
        None
    }
}
