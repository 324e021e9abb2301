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

/// How a command that is not the position target itself is written in trajectory files.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandColumn {
    /// The column is `<joint>_<suffix>`.
    pub suffix: &'static str,
    /// The unit it is shown in.
    pub unit: &'static str,
    /// Display value per SI value.
    pub scale: f64,
}

impl CommandKind {
    /// The command's own trajectory column; `None` when the command is the position target
    /// (already written as `<joint>_cmd`).
    pub fn column(self) -> Option<CommandColumn> {
        match self {
            CommandKind::PositionTarget => None,
            CommandKind::Spool => Some(CommandColumn { suffix: "spool", unit: "mm", scale: 1000.0 }),
        }
    }
}

/// What an actuator step returns: `Err` when the model cannot go on.
pub type StepResult = Result<(), SimulationError>;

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
    /// Actuator loads from the linkage dynamics (Step #1 of the proposal's scheme), when it has
    /// them and the model [needs them](ActuatorModel::needs_loads) worked out for it.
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
/// use hexopt_core::traits::{ActuatorModel, ActuatorOutput, ActuatorStep, CommandKind, StepResult};
///
/// struct ConstantSpeed(f64);
///
/// impl ActuatorModel for ConstantSpeed {
///     fn command_kind(&self) -> CommandKind {
///         CommandKind::PositionTarget
///     }
///     fn reset(&mut self, _state: &MachineState) {}
///     fn step(&mut self, input: &ActuatorStep<'_>, state: &mut MachineState, _: &mut ActuatorOutput<'_>) -> StepResult {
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

    /// The least and the greatest force each actuator can exert, `[least, greatest]` per joint
    /// in the force channel's units, where the model bounds them (a cylinder's line reliefs
    /// on its two sides); every force `step` reports lies within them. `None` where the model
    /// states no such bound.
    fn force_limits(&self) -> Option<Vec<[f64; 2]>> {
        None
    }

    /// Each joint's hydraulic cylinder as an oil column, where the model drives the joint with
    /// one (`None` for the others and for a model without cylinders): what a model that steps the
    /// oil's compliance, or slows a piston in its end cushions, needs of the machine.
    fn oil_columns(&self) -> Option<Vec<Option<OilColumn>>> {
        None
    }

    /// Each joint's hydraulic motor's oil, where the model drives the joint with one (`None` for
    /// the others and for a model without motors): what a model that steps the oil in a motor's
    /// lines needs of the machine.
    fn motor_oils(&self) -> Option<Vec<Option<MotorOil>>> {
        None
    }

    /// Whether the simulator works out the linkage's actuator loads before each step
    /// ([`ActuatorStep::loads`]); a model that works them out itself, from the actuator geometry
    /// it keeps, says no and gets `None`.
    fn needs_loads(&self) -> bool {
        true
    }

    /// Resets internal state for a new rollout starting at `state`.
    fn reset(&mut self, state: &MachineState);

    /// The linkage the steps pass has changed within the rollout (the load was dumped): drops
    /// what the model kept from the old one.
    fn linkage_changed(&mut self) {}

    /// Advances `state` by `input.dt`, writing forces and displacements into `out` where
    /// `channels` says so.
    fn step(&mut self, input: &ActuatorStep<'_>, state: &mut MachineState, out: &mut ActuatorOutput<'_>) -> StepResult;
}

/// A hydraulic cylinder's oil as a spring between the flow its valve passes and its piston: the
/// chambers' areas and the oil's stiffness, with the friction that damps the piston, and the end
/// cushions whose oil slows the piston over the last of its travel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OilColumn {
    /// The cap side's area, m² (all the joint's cylinders together).
    pub cap_area: f64,
    /// The rod side's area, m².
    pub annulus_area: f64,
    /// Each chamber's volume beyond the piston's sweep (hoses, fittings), m³.
    pub dead_volume: f64,
    /// The effective bulk modulus of the oil, hoses and walls, Pa.
    pub bulk_modulus: f64,
    /// The piston's viscous friction, N·s/m.
    pub friction: f64,
    /// The length of the end cushions, m: over its last `cushion_length` of travel towards either
    /// end, the oil trapped between the piston and that end leaves through a groove that narrows
    /// to the end (0: no cushions).
    pub cushion_length: f64,
    /// The piston speed a cushion's groove passes at the end of its travel with the line relief's
    /// pressure behind it, m/s: what sizes the groove.
    pub cushion_speed: f64,
}

impl OilColumn {
    /// Its stiffness at a piston `extension` (m) of `stroke` (m): both chambers' springs
    /// (β·A²/V) side by side, N/m.
    pub fn stiffness(&self, extension: f64, stroke: f64) -> f64 {
        let [(cap_area, cap), (annulus_area, annulus)] = self.chambers(extension, stroke);
        self.bulk_modulus * (cap_area * cap_area / cap + annulus_area * annulus_area / annulus)
    }

    /// Its stiffness while its load overruns it, a force `force` (N, positive pushing the piston
    /// out) against its oil's flow: the chamber the oil fills runs at its make-up valve's floor,
    /// the tank's pressure, and no longer springs, so the column is the loaded chamber's spring
    /// alone, the cap side's where the force pushes and the rod side's where it pulls, N/m.
    pub fn overrun_stiffness(&self, extension: f64, stroke: f64, force: f64) -> f64 {
        let [cap, annulus] = self.chambers(extension, stroke);
        let (area, volume) = if force > 0.0 { cap } else { annulus };
        self.bulk_modulus * area * area / volume
    }

    /// The cap side's and the rod side's area (m²) and oil volume (m³) at a piston `extension`
    /// (m, held within its `stroke`): each chamber's swept part and its dead volume.
    fn chambers(&self, extension: f64, stroke: f64) -> [(f64, f64); 2] {
        let x = extension.clamp(0.0, stroke);
        [
            (self.cap_area, self.dead_volume + self.cap_area * x),
            (self.annulus_area, self.dead_volume + self.annulus_area * (stroke - x)),
        ]
    }

    /// The least and the greatest piston rate (m/s, positive extending) its cushions let through at
    /// a piston `extension` (m) of `stroke` (m): within `cushion_length` of an end, the speed the
    /// narrowing groove passes at the line relief's pressure, `cushion_speed / (1 − left / length)`
    /// with `left` the travel left to that end; unbounded elsewhere.
    pub fn cushioned_rates(&self, extension: f64, stroke: f64) -> [f64; 2] {
        let length = self.cushion_length;
        let limit = |left: f64| {
            if length > 0.0 && left < length {
                self.cushion_speed / (1.0 - left.max(0.0) / length)
            } else {
                f64::INFINITY
            }
        };
        [-limit(extension), limit(stroke - extension)]
    }
}

/// A hydraulic motor's oil as a torsional spring between the flow its valve passes and its shaft:
/// a turn of the shaft compresses one port's oil and lets the other's expand. With its spool open
/// the inlet port joins the pump's own oil, which the pump's flow must compress before the motor's
/// torque can build.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MotorOil {
    /// The motor's displacement, m³ per radian of its shaft.
    pub displacement: f64,
    /// Each port's oil volume (the motor's side of the valve and its lines), m³.
    pub port_volume: f64,
    /// The oil volume of the pump that feeds it (the pump and its hoses to the valve), m³.
    pub pump_volume: f64,
    /// The most flow that pump gives, m³/s.
    pub pump_flow: f64,
    /// The effective bulk modulus of the oil, hoses and walls, Pa.
    pub bulk_modulus: f64,
}

impl MotorOil {
    /// Its torsional stiffness at the shaft, both ports' springs side by side (2·β·D²/V), N·m/rad.
    pub fn stiffness(&self) -> f64 {
        2.0 * self.bulk_modulus * self.displacement * self.displacement / self.port_volume
    }

    /// The torsional stiffness at the shaft of the oil its pump's flow compresses to drive it,
    /// with the spool open: the inlet port's and the pump's volume together, β·D²/(V + V_pump),
    /// N·m/rad.
    pub fn inlet_stiffness(&self) -> f64 {
        self.bulk_modulus * self.displacement * self.displacement / (self.port_volume + self.pump_volume)
    }

    /// The shaft's speed at which the motor swallows its pump's whole flow, Q/D, rad/s.
    pub fn full_flow_speed(&self) -> f64 {
        self.pump_flow / self.displacement
    }
}

/// Where the least possible time to goal lies (`result.json`'s `time_optimal`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LimitBracket {
    /// No command program reaches the goal sooner, s (proven).
    pub lower_bound_s: f64,
    /// A command program found independently of the search reaches it in this time, s.
    pub achieved_s: f64,
    /// The dynamic program's estimate, s (neither bound).
    pub estimate_s: f64,
}

/// The least time in which any command program could do a task, for models simple enough to
/// solve (the toy model): the bracket the run reports, and the model's own account of it.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeLimit {
    /// The proven lower bound, a time a command program achieves, and an estimate between.
    pub bracket: LimitBracket,
    /// Everything the model computed, as `hexopt bound` prints it.
    pub report: serde_json::Value,
}

/// Scenario configuration of an actuator model (`[machine.actuator]`).
#[typetag::serde(tag = "type")]
pub trait ActuatorConfig: std::fmt::Debug + Send + Sync {
    /// The plugin's `type` name; [`plugin!`](crate::plugin) writes it from the registered name.
    fn name(&self) -> &'static str;

    /// Checks the values against the linkage and task, and builds the model.
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn ActuatorModel>, BuildError>;

    /// The task's time-optimal limit at grid spacing `resolution` (display units), where this
    /// model can compute one (an optional capability); `None` where it cannot.
    fn time_optimal_limit(&self, _ctx: &BuildContext<'_>, _resolution: f64) -> Option<Result<TimeLimit, BuildError>> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::OilColumn;
    use proptest::prelude::*;

    fn column(cushion_length: f64, cushion_speed: f64) -> OilColumn {
        OilColumn {
            cap_area: 0.02,
            annulus_area: 0.015,
            dead_volume: 0.002,
            bulk_modulus: 1e9,
            friction: 5e3,
            cushion_length,
            cushion_speed,
        }
    }

    proptest! {
        #[test]
        fn a_cushion_slows_the_piston_only_over_its_length_and_most_at_the_end(
            length in 0.001f64..0.1, speed in 0.01f64..0.5, stroke in 0.5f64..3.0, at in 0.0f64..1.0, nearer in 0.0f64..1.0,
        ) {
            let oil = column(length, speed);
            let extension = at * stroke;
            let [least, greatest] = oil.cushioned_rates(extension, stroke);
            prop_assert!(least < 0.0 && greatest > 0.0);
            // Unbounded beyond the cushion's length from either end, bounded within it.
            prop_assert_eq!(least.is_finite(), extension < length);
            prop_assert_eq!(greatest.is_finite(), stroke - extension < length);
            // At an end the groove passes its own speed; nearer the end, less.
            prop_assert!((oil.cushioned_rates(0.0, stroke)[0] + speed).abs() < 1e-12);
            prop_assert!((oil.cushioned_rates(stroke, stroke)[1] - speed).abs() < 1e-12);
            if least.is_finite() {
                prop_assert!(-least >= speed && oil.cushioned_rates(nearer * extension, stroke)[0] >= least);
            }
            // No cushion, no bound.
            let [least, greatest] = column(0.0, speed).cushioned_rates(extension, stroke);
            prop_assert!(least == f64::NEG_INFINITY && greatest == f64::INFINITY);
        }
    }
}
