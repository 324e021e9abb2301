//! `hydraulic`: the analytic hydraulic model (proposal Sec 6.1, Fig. 6–8, Eq. 1–3): an engine
//! driving two power-limited pumps, open-centre valve sections, cylinders and the swing motor.
//! It runs in steady-state mode (the quantities the proposal's learned tables map, solved
//! analytically at every step) or in dynamic mode (every pressure a state, sub-stepped with the
//! linkage dynamics).

/// The `ActuatorModel` methods both modes share: the same command and channels, reported
/// from a `last: SteadyState` and an `actuator_power: f64` (W) field.
macro_rules! hydraulic_reports {
    () => {
        fn command_kind(&self) -> CommandKind {
            CommandKind::Spool
        }

        fn channels(&self) -> ActuatorChannels {
            ActuatorChannels { force: true, displacement: true, power: true }
        }

        fn extra_channels(&self) -> Vec<String> {
            super::model::extra_channel_names()
        }

        fn extras(&self, out: &mut [f64]) {
            super::model::write_extras(&self.last, self.actuator_power, out);
        }

        fn power(&self) -> f64 {
            self.last.engine_power
        }
    };
}

pub mod circuit;
pub mod components;
pub mod dynamic;
mod model;

pub use circuit::{Circuits, Drive, Function, FunctionInput, FunctionOutput, SteadyState};
pub use components::{Oil, PowerUnit, ValveSection};
pub use dynamic::{DynamicHydraulic, DynamicParameters};
pub use model::{Hydraulic, TakeUp};

use hexopt_core::BuildError;
use hexopt_core::traits::{ActuatorConfig, ActuatorModel, BuildContext};
use serde::{Deserialize, Serialize};

/// How the model computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HydraulicMode {
    /// The steady state of the circuits at every step (fast; no pressure transients).
    SteadyState,
    /// Pressures as states, sub-stepped with the linkage dynamics (slow; the reference).
    Dynamic,
}

/// Configuration of the hydraulic model; the cylinders and the motor are the machine's
/// (`excavator_circuits`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HydraulicConfig {
    /// Steady-state or dynamic.
    pub mode: HydraulicMode,
    /// Steady-state mode: how a cylinder comes up to speed (`steady_pressure` unless given; the
    /// dynamic mode has its pressures as states and refuses it).
    pub take_up: Option<TakeUp>,
    /// Engine and pumps.
    pub power: PowerUnit,
    /// Every valve section.
    pub valve: ValveSection,
    /// Oil and orifices.
    pub oil: Oil,
}

impl HydraulicConfig {
    /// The machine's circuits (`excavator_circuits`) with this configuration's engine and pumps,
    /// valve sections and oil, the swing motor sized for the CAT 320's 74 kN·m at the 29.4 MPa
    /// swing relief through the linkage's `gear_ratio` (the swing's ∂C/∂θ).
    pub fn circuits(&self, gear_ratio: f64) -> Circuits {
        let mut circuits = excavator_circuits();
        circuits.power = self.power;
        circuits.oil = self.oil;
        for f in circuits.pumps.iter_mut().flatten() {
            f.valve = self.valve;
        }
        if let Some(Function { drive: Drive::Motor { displacement, .. }, .. }) = circuits.pumps[1].get_mut(1) {
            *displacement = 74.0e3 / gear_ratio / 29.4e6;
        }
        circuits
    }
}

impl Default for HydraulicConfig {
    fn default() -> Self {
        HydraulicConfig {
            mode: HydraulicMode::SteadyState,
            take_up: None,
            power: PowerUnit::default(),
            valve: ValveSection::default(),
            oil: Oil::default(),
        }
    }
}

hexopt_core::plugin! {
    name: "hydraulic",
    summary: "Analytic hydraulics: engine, two power-limited pumps, open-centre valves, cylinders, swing motor",
    example: r#"type = "hydraulic"
mode = "steady_state"      # "steady_state" (the proposal's learned tables' quantities) or "dynamic" (pressures as states)
take_up = "steady_pressure" # steady state: a cylinder pushed up to speed at the steady pump pressure, or "stalled_pressure" (the pump's pressure rising with the flow it does not yet take)

[machine.actuator.power]
engine_power = 125000.0    # W (CAT 325)
efficiency = 0.85
max_flow = 0.003575        # m3/s per pump (214.5 L/min)
idle_fraction = 0.15       # pump flow with every spool neutral
relief = 34300000.0        # Pa, main relief
relief_override = 1000000.0

[machine.actuator.valve]
stroke = 0.011             # m, spool stroke each way
dead_band = 0.001          # m
meter_in = 0.00012         # m2 at full stroke
meter_out = 0.00008        # m2: smaller, to hold back overrunning loads
bypass = 0.00025           # m2 at neutral, closing to 0 at full stroke

[machine.actuator.oil]
density = 870.0
discharge = 0.67
transition = 10000.0       # Pa: the orifice law turns linear below this drop
"#,
    impl ActuatorConfig for HydraulicConfig {
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn ActuatorModel>, BuildError> {
            super::require_excavator(ctx, "the hydraulic model")?;
            // Ranges a real machine of any size can have: engines of 1 kW to 10 MW, pumps up to
            // 6000 L/min, reliefs from 1 to 100 MPa, valves of up to a spool of 0.1 m and 0.01 m²
            // openings, mineral oils and water glycols (500–2000 kg/m³).
            let p = &self.power;
            BuildError::check_range("power.engine_power", p.engine_power, 1e3, 1e7)?;
            BuildError::check_range("power.efficiency", p.efficiency, 0.1, 1.0)?;
            BuildError::check_range("power.max_flow", p.max_flow, 1e-5, 0.1)?;
            BuildError::check_range("power.idle_fraction", p.idle_fraction, 0.0, 1.0)?;
            BuildError::check_range("power.relief", p.relief, 1e6, 1e8)?;
            BuildError::check_range("power.relief_override", p.relief_override, 1e4, 1e7)?;
            let v = &self.valve;
            BuildError::check_range("valve.stroke", v.stroke, 1e-4, 0.1)?;
            BuildError::check_range("valve.dead_band", v.dead_band, 0.0, 0.9 * v.stroke)?;
            BuildError::check_range("valve.meter_in", v.meter_in, 1e-7, 0.01)?;
            BuildError::check_range("valve.meter_out", v.meter_out, 1e-7, 0.01)?;
            BuildError::check_range("valve.bypass", v.bypass, 0.0, 0.01)?;
            BuildError::check_range("oil.density", self.oil.density, 500.0, 2000.0)?;
            BuildError::check_range("oil.discharge", self.oil.discharge, 0.1, 1.0)?;
            BuildError::check_range("oil.transition", self.oil.transition, 1.0, 1e6)?;
            // What the actuators need of the linkage comes through its actuator map: the swing's gear
            // ratio is its ∂C/∂θ, the cylinders' strokes its actuator travel.
            let (mut length, mut dlength) = (vec![0.0; 4], vec![0.0; 4]);
            let travel = ctx.linkage.actuator_travel();
            if !ctx.linkage.actuator_geometry(ctx.task.start.as_slice(), &mut length, &mut dlength) || travel.len() != 4 {
                return Err(BuildError::new(
                    "type",
                    format!("the hydraulic model needs the actuator map and travel of linkage `{}`", ctx.linkage_name),
                ));
            }
            let gear_ratio = dlength[0];
            let cylinder = |j: usize| -> Result<[f64; 2], BuildError> {
                travel[j].ok_or_else(|| {
                    BuildError::new(
                        "type",
                        format!("joint `{}` of the linkage has no cylinder travel", ctx.linkage.joints()[j].name),
                    )
                })
            };
            // Circuit order: boom, bucket, stick.
            let cylinders = [cylinder(1)?, cylinder(3)?, cylinder(2)?];
            let circuits = self.circuits(gear_ratio);
            if self.mode == HydraulicMode::Dynamic && self.take_up.is_some() {
                return Err(BuildError::new(
                    "take_up",
                    "applies to mode = \"steady_state\" only: the dynamic mode takes its cylinders up to speed through \
                     its pressures as states",
                ));
            }
            Ok(match self.mode {
                HydraulicMode::SteadyState => Box::new(Hydraulic::new(
                    circuits,
                    gear_ratio,
                    ctx.linkage.joints(),
                    self.take_up.unwrap_or_default(),
                )),
                HydraulicMode::Dynamic => {
                    Box::new(DynamicHydraulic::new(circuits, DynamicParameters::default(), gear_ratio, cylinders))
                }
            })
        }
    }
}

/// The joint each function of `excavator_circuits` drives, in circuit order (boom and bucket on
/// pump 1, stick and swing on pump 2); joints in the excavator's order (swing, boom, stick,
/// bucket).
pub(crate) const JOINT_OF_FUNCTION: [usize; 4] = [1, 3, 2, 0];

/// The function (circuit order) that drives each joint: the inverse of `JOINT_OF_FUNCTION`.
pub(crate) const FUNCTION_OF_JOINT: [usize; 4] = {
    let mut inverse = [0; 4];
    let mut f = 0;
    while f < 4 {
        inverse[JOINT_OF_FUNCTION[f]] = f;
        f += 1;
    }
    inverse
};

/// What `of` makes of each joint's drive, in joint order.
fn per_joint<T>(circuits: &Circuits, of: impl Fn(Drive) -> Option<T>) -> Vec<Option<T>> {
    let functions: Vec<&Function> = circuits.pumps.iter().flatten().collect();
    FUNCTION_OF_JOINT.iter().map(|&f| of(functions[f].drive)).collect()
}

/// Each joint's cylinder as an oil column (joint order; the swing motor's `None`): the circuits'
/// areas with the oil's stiffness, the hoses' volume, the pistons' friction and the end cushions
/// of `parameters`.
fn oil_columns(circuits: &Circuits, parameters: &DynamicParameters) -> Vec<Option<hexopt_core::traits::OilColumn>> {
    per_joint(circuits, |drive| match drive {
        Drive::Cylinder { cap, annulus } => Some(hexopt_core::traits::OilColumn {
            cap_area: cap,
            annulus_area: annulus,
            dead_volume: parameters.dead_volume,
            bulk_modulus: parameters.bulk_modulus,
            friction: parameters.friction,
            cushion_length: parameters.cushion_length,
            cushion_speed: parameters.cushion_speed,
        }),
        Drive::Motor { .. } => None,
    })
}

/// Each joint's motor's oil (joint order; the cylinders' `None`): the circuits' displacement and
/// pump flow with the oil's stiffness, the lines' and the pump node's volume of `parameters`, as
/// the dynamic mode steps each port and pump.
fn motor_oils(circuits: &Circuits, parameters: &DynamicParameters) -> Vec<Option<hexopt_core::traits::MotorOil>> {
    per_joint(circuits, |drive| match drive {
        Drive::Motor { displacement, .. } => Some(hexopt_core::traits::MotorOil {
            displacement,
            port_volume: parameters.dead_volume,
            pump_volume: parameters.pump_volume,
            pump_flow: circuits.power.max_flow,
            bulk_modulus: parameters.bulk_modulus,
        }),
        Drive::Cylinder { .. } => None,
    })
}

/// Piston area of a bore, m².
fn area(diameter: f64) -> f64 {
    std::f64::consts::PI / 4.0 * diameter * diameter
}

/// The 25 t machine's circuits from `book/src/reference/machine_data.md`: pump 1 feeds the boom (two
/// cylinders, bore 135 mm, rod 50 mm) and the bucket (95/50 mm); pump 2 the stick (145/50 mm) and
/// the swing motor. The motor's displacement gives the CAT 320's 74 kN·m swing torque at the
/// 29.4 MPa swing relief through the assumed 106:1 gear. Valve areas are assumptions sized so
/// that a full spool passes a pump's full flow at about 1 MPa.
pub fn excavator_circuits() -> Circuits {
    let cylinder = |bore: f64, rod: f64, count: f64| Drive::Cylinder {
        cap: count * area(bore),
        annulus: count * (area(bore) - area(rod)),
    };
    let valve = ValveSection::default();
    Circuits {
        oil: Oil::default(),
        power: PowerUnit::default(),
        pumps: [
            vec![
                Function { valve, drive: cylinder(0.135, 0.05, 2.0) },
                Function { valve, drive: cylinder(0.095, 0.05, 1.0) },
            ],
            vec![
                Function { valve, drive: cylinder(0.145, 0.05, 1.0) },
                Function { valve, drive: Drive::Motor { displacement: 74.0e3 / 106.0 / 29.4e6, relief: 29.4e6 } },
            ],
        ],
        line_relief: 37.0e6,
    }
}

#[cfg(test)]
mod tests;
