//! The steady-state solution of the two open-centre circuits (proposal Sec 6.2.1, Fig. 8): for given
//! spool positions and actuator loads, the pump pressures, the flow split between the functions,
//! the bypass and the relief, and the resulting cylinder velocities and swing motor torque. These
//! are the quantities the proposal's learned tables map.
//!
//! Each pump feeds its valves in parallel from one pump node, with a load check valve on every
//! meter-in path, and its centre passages in series to tank. At steady state a cylinder's
//! velocity follows from its force balance and the two orifices it meters through; the pump node
//! pressure balances the pump flow against the bypass, the relief and the functions' flows. That
//! balance is monotone in the pressure (more pressure: less pump flow under the power limit, more
//! of everything else), so bisection finds it; the two pumps couple only through the total-power
//! limit and are solved in turn until both pressures settle.

use serde::{Deserialize, Serialize};

use super::components::{Oil, PowerUnit, ValveSection, series_area};

/// Pump pressures are solved to this, Pa.
const PRESSURE_TOLERANCE: f64 = 1.0;

/// What a valve section drives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Drive {
    /// Double-acting cylinder(s): cap-side and rod-side (annulus) areas, m² (summed over
    /// cylinders in parallel).
    Cylinder {
        /// Cap-side piston area, m².
        cap: f64,
        /// Rod-side annulus area, m².
        annulus: f64,
    },
    /// A hydraulic motor of `displacement` m³ per radian, with crossover reliefs at `relief` Pa.
    Motor {
        /// Displacement, m³/rad.
        displacement: f64,
        /// Crossover (swing) relief, Pa.
        relief: f64,
    },
}

/// One function: its valve section and what it drives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Function {
    /// The valve section.
    pub valve: ValveSection,
    /// The cylinder or motor.
    pub drive: Drive,
}

/// The operating point of one function.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FunctionInput {
    /// Spool position, m (positive extends the cylinder or turns the motor positively).
    pub spool: f64,
    /// Cylinder: the force it must push against, N (positive resists extension). Motor: unused.
    pub load: f64,
    /// Motor: its speed, rad/s. Cylinder: unused.
    pub speed: f64,
    /// The cylinder is against its end stop in the spool's direction: no flow.
    pub blocked: bool,
}

/// What one function does at the operating point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FunctionOutput {
    /// Cylinder velocity, m/s (0 for a motor).
    pub velocity: f64,
    /// Motor torque, N·m (0 for a cylinder).
    pub torque: f64,
    /// Flow drawn from the pump node, m³/s.
    pub flow: f64,
    /// Pressure in the supplied chamber or port, Pa.
    pub supply_pressure: f64,
    /// A moving cylinder: the force that drives it along its velocity at the steady state's
    /// pump pressure, N, against the orifices' resistance ...
    pub push: f64,
    /// ... `resistance`·v², N·s²/m²: at steady state `push` = `resistance`·v².
    pub resistance: f64,
    /// A moving cylinder's forces apart, for the take-up with its pump's pressure rising
    /// (`TakeUp::StalledPressure`).
    pub forces: CylinderForces,
}

/// The forces on a cylinder moving along its spool's direction at speed v (m/s), from which its
/// link's inertia finds the speed between steady states while its pump's pressure rises above the
/// steady state's (the steady-state mode's Step #3 under `TakeUp::StalledPressure`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CylinderForces {
    /// The load's force along the motion, N: positive where it drives the cylinder (an
    /// overrunning load), negative where the cylinder lifts or pushes it.
    pub load: f64,
    /// The meter-out's back force, `back`·v², N·s²/m².
    pub back: f64,
    /// The meter-in's drop on the supplied chamber, `feed`·v² over its area, N·s²/m².
    pub feed: f64,
    /// The supplied chamber's area, m².
    pub supply_area: f64,
    /// The speed the pump's flow through the meter-in sustains, m/s: the steady speed, or
    /// less where an overrunning load outruns the pump.
    pub fed_speed: f64,
}

impl CylinderForces {
    fn mix(&self, other: &CylinderForces, share: f64) -> CylinderForces {
        let mix = |x: f64, y: f64| share * x + (1.0 - share) * y;
        CylinderForces {
            load: mix(self.load, other.load),
            back: mix(self.back, other.back),
            feed: mix(self.feed, other.feed),
            supply_area: mix(self.supply_area, other.supply_area),
            fed_speed: mix(self.fed_speed, other.fed_speed),
        }
    }
}

/// The whole machine's steady state.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SteadyState {
    /// Pump pressures, Pa.
    pub pump_pressure: [f64; 2],
    /// Each pump's flow, m³/s.
    pub pump_flow: [f64; 2],
    /// Flow through each circuit's centre passages to tank, m³/s.
    pub bypass_flow: [f64; 2],
    /// Flow through each main relief, m³/s.
    pub relief_flow: [f64; 2],
    /// Each function's output, in circuit order (pump 1's, then pump 2's).
    pub functions: Vec<FunctionOutput>,
    /// Engine power drawn, W.
    pub engine_power: f64,
}

impl SteadyState {
    /// Sets every quantity to `share`·`a` + (1 − `share`)·`b`, reusing the buffers.
    pub fn interpolate(&mut self, a: &SteadyState, b: &SteadyState, share: f64) {
        let mix = |x: f64, y: f64| share * x + (1.0 - share) * y;
        for k in 0..2 {
            self.pump_pressure[k] = mix(a.pump_pressure[k], b.pump_pressure[k]);
            self.pump_flow[k] = mix(a.pump_flow[k], b.pump_flow[k]);
            self.bypass_flow[k] = mix(a.bypass_flow[k], b.bypass_flow[k]);
            self.relief_flow[k] = mix(a.relief_flow[k], b.relief_flow[k]);
        }
        self.functions.clear();
        self.functions.extend(a.functions.iter().zip(&b.functions).map(|(x, y)| FunctionOutput {
            velocity: mix(x.velocity, y.velocity),
            torque: mix(x.torque, y.torque),
            flow: mix(x.flow, y.flow),
            supply_pressure: mix(x.supply_pressure, y.supply_pressure),
            push: mix(x.push, y.push),
            resistance: mix(x.resistance, y.resistance),
            forces: x.forces.mix(&y.forces, share),
        }));
        self.engine_power = mix(a.engine_power, b.engine_power);
    }
}

/// The two circuits.
#[derive(Debug, Clone, PartialEq)]
pub struct Circuits {
    /// Oil and orifice constants.
    pub oil: Oil,
    /// Engine and pumps.
    pub power: PowerUnit,
    /// The functions on pump 1 and on pump 2.
    pub pumps: [Vec<Function>; 2],
    /// The line reliefs on every cylinder port, Pa: the most a cylinder's trapped oil holds.
    pub line_relief: f64,
}

impl Function {
    /// The function's output at pump pressure `p` (tank at 0).
    fn at(&self, oil: &Oil, p: f64, input: &FunctionInput) -> FunctionOutput {
        let (a_in, a_out) = self.valve.metering(input.spool);
        let direction = input.spool.signum();
        if a_in <= 0.0 {
            return match self.drive {
                Drive::Motor { displacement, relief } => {
                    // Ports blocked: a turning motor pumps against its port relief.
                    FunctionOutput {
                        torque: -displacement * relief * (input.speed / MOTOR_SMOOTHING_SPEED).tanh(),
                        ..Default::default()
                    }
                }
                Drive::Cylinder { .. } => FunctionOutput::default(),
            };
        }
        let k = |a: f64| oil.density / 2.0 / (oil.discharge * a).powi(2);
        match self.drive {
            Drive::Cylinder { cap, annulus } => {
                if input.blocked {
                    return FunctionOutput { supply_pressure: p, ..Default::default() };
                }
                // Extending: in to the cap side, out of the annulus; retracting the reverse.
                let (a_sup, a_ret, drive_force) =
                    if direction > 0.0 { (cap, annulus, -input.load) } else { (annulus, cap, input.load) };
                let push = a_sup * p + drive_force;
                if push <= 0.0 {
                    // The load check valve holds.
                    return FunctionOutput { supply_pressure: p, ..Default::default() };
                }
                let (feed, back) = (a_sup.powi(3) * k(a_in), a_ret.powi(3) * k(a_out));
                let resistance = feed + back;
                let speed = (push / resistance).sqrt();
                let flow = a_sup * speed;
                let supply_pressure = p - k(a_in) * flow * flow;
                let forces =
                    |fed_speed: f64| CylinderForces { load: drive_force, back, feed, supply_area: a_sup, fed_speed };
                if supply_pressure >= 0.0 {
                    return FunctionOutput {
                        velocity: direction * speed,
                        flow,
                        supply_pressure,
                        push,
                        resistance,
                        forces: forces(speed),
                        torque: 0.0,
                    };
                }
                // An overrunning load outruns the pump: the supply chamber falls to tank pressure
                // and refills through its make-up valve; the meter-out alone sets the speed, and
                // the pump supplies what the meter-in passes.
                let speed = (drive_force / back).sqrt();
                let flow = (p.max(0.0) / k(a_in)).sqrt().min(a_sup * speed);
                FunctionOutput {
                    velocity: direction * speed,
                    flow,
                    supply_pressure: 0.0,
                    push: drive_force,
                    resistance: back,
                    forces: forces(flow / a_sup),
                    torque: 0.0,
                }
            }
            Drive::Motor { displacement, relief } => {
                motor_at(p, k(a_in), k(a_out), direction, displacement, relief, input.speed)
            }
        }
    }
}

/// Speed over which a motor driven against its spool builds its port up to the relief, rad/s
/// (the same smoothing as the blocked motor's).
const MOTOR_SMOOTHING_SPEED: f64 = 0.05;

/// The swing motor's steady state at pump pressure `p`, with meter-in and meter-out constants
/// `k_in`, `k_out` (Δp = k·Q²), spool direction ±1 and motor speed `speed` (rad/s). The port
/// reliefs open from the supplied port to the return line at `relief`, so while the motor turns
/// slower than the flow it is given the surplus goes over the relief, and the pump sits at the
/// relief plus the meter-in's drop.
fn motor_at(
    p: f64,
    k_in: f64,
    k_out: f64,
    direction: f64,
    displacement: f64,
    relief: f64,
    speed: f64,
) -> FunctionOutput {
    let turning_our_way = speed * direction;
    let output = |torque_dp: f64, flow: f64, supply_pressure: f64| FunctionOutput {
        torque: direction * displacement * torque_dp,
        flow,
        supply_pressure,
        ..Default::default()
    };
    if turning_our_way >= 0.0 {
        let swallowed = displacement * turning_our_way;
        let port_out = (k_out * swallowed * swallowed).min(relief);
        let port_in = p - k_in * swallowed * swallowed;
        if port_in > relief {
            // The relief holds port A: the meter-in passes what the drop to it allows, the motor
            // takes what it swallows and the rest returns to tank over the relief.
            let flow = ((p - relief) / k_in).sqrt();
            return output(relief - port_out, flow, relief);
        }
        if port_in >= 0.0 {
            return output(port_in - port_out, swallowed, port_in);
        }
        // The pump cannot keep up: port A falls to tank pressure and refills through its
        // make-up valve; the meter-in passes what the pump pressure pushes through it.
        let flow = (p.max(0.0) / k_in).sqrt();
        return output(-port_out, flow, 0.0);
    }
    // Turned against the spool (braking by counter-lever): the motor pumps into port A, whose only
    // way out is its relief; port B refills from tank. The meter-in feeds A while the pump is
    // above it.
    let at_rest = p.clamp(0.0, relief);
    let port_in = at_rest + (relief - at_rest) * (-turning_our_way / MOTOR_SMOOTHING_SPEED).tanh();
    let flow = ((p - port_in).max(0.0) / k_in).sqrt();
    output(port_in, flow, port_in)
}

impl Circuits {
    /// The largest spool opening of a circuit: what its pump's displacement control follows.
    fn demand(&self, pump: usize, inputs: &[FunctionInput]) -> f64 {
        self.pumps[pump].iter().zip(inputs).map(|(f, i)| f.valve.opening(i.spool)).fold(0.0, f64::max)
    }

    fn bypass_area(&self, pump: usize, inputs: &[FunctionInput]) -> f64 {
        series_area(self.pumps[pump].iter().zip(inputs).map(|(f, i)| f.valve.bypass_area(i.spool)))
    }

    /// The pressure of one pump node, given the other pump's pressure.
    fn solve_pump(&self, pump: usize, inputs: &[FunctionInput], other: f64) -> f64 {
        let demanded = self.power.demanded_flow(self.demand(pump, inputs));
        let bypass = self.bypass_area(pump, inputs);
        let residual = |p: f64| {
            let supply = self.power.limited_flow(demanded, p, other);
            let used: f64 = self.pumps[pump].iter().zip(inputs).map(|(f, i)| f.at(&self.oil, p, i).flow).sum();
            supply - used - self.oil.orifice(bypass, p) - self.power.relief_flow(p)
        };
        // Regula falsi with the Illinois modification on a bracket where the residual changes
        // sign: superlinear, and never leaves the bracket.
        let (mut a, mut b) = (0.0, self.power.relief + 3.0 * self.power.relief_override);
        let (mut fa, mut fb) = (residual(a), residual(b));
        if fa <= 0.0 {
            return a;
        }
        let mut side = 0;
        for _ in 0..200 {
            let c = (a * fb - b * fa) / (fb - fa);
            let fc = residual(c);
            if fc > 0.0 {
                (a, fa) = (c, fc);
                if side == 1 {
                    fb *= 0.5;
                }
                side = 1;
            } else {
                (b, fb) = (c, fc);
                if side == -1 {
                    fa *= 0.5;
                }
                side = -1;
            }
            // A function's flow rises like a square root where its check valve opens, so the
            // bracket is closed far below the outer tolerance to keep the flows balanced.
            if b - a < 1e-3 * PRESSURE_TOLERANCE || fc.abs() < 1e-12 {
                break;
            }
        }
        if fa.abs() < fb.abs() { a } else { b }
    }

    /// The fastest each function can move, in circuit order (cylinders m/s, motors rad/s): its
    /// return oil through the meter-out at full stroke with 1.5 times the main relief behind
    /// it, in its faster direction. Beyond it the model has left its physical envelope.
    pub fn speed_envelope(&self) -> Vec<f64> {
        let p = 1.5 * self.power.relief;
        self.pumps
            .iter()
            .flatten()
            .map(|f| {
                let k = self.oil.density / 2.0 / (self.oil.discharge * f.valve.meter_out).powi(2);
                let flow = (p / k).sqrt();
                match f.drive {
                    Drive::Cylinder { cap, annulus } => flow / cap.min(annulus),
                    Drive::Motor { displacement, .. } => flow / displacement,
                }
            })
            .collect()
    }

    /// The pressure function `function`'s pump (circuit order over both pumps) would stand at
    /// with that function taking no flow, the other functions as in `inputs` and the other pump
    /// at `other` Pa: the pressure that pushes a cylinder still slower than its flow.
    pub fn stalled_pressure(&self, inputs: &[FunctionInput], function: usize, other: f64) -> f64 {
        let pump = self.pump_of(function);
        let first = if pump == 0 { 0 } else { self.pumps[0].len() };
        let mut own: Vec<FunctionInput> = inputs[first..first + self.pumps[pump].len()].to_vec();
        own[function - first].blocked = true;
        self.solve_pump(pump, &own, other)
    }

    /// The least and the greatest force of each function's actuator (circuit order over both
    /// pumps): a cylinder's, N, with one chamber at the line relief and the other at tank,
    /// `[−annulus, cap]`·`line_relief` (positive pushes it out); the motor's, N·m, at its
    /// crossover reliefs, ±`displacement`·`relief`.
    pub fn force_limits(&self) -> Vec<[f64; 2]> {
        self.pumps
            .iter()
            .flatten()
            .map(|f| match f.drive {
                Drive::Cylinder { cap, annulus } => [-annulus * self.line_relief, cap * self.line_relief],
                Drive::Motor { displacement, relief } => [-displacement * relief, displacement * relief],
            })
            .collect()
    }

    /// The pump (0 or 1) that feeds `function` (circuit order over both pumps).
    pub fn pump_of(&self, function: usize) -> usize {
        usize::from(function >= self.pumps[0].len())
    }

    /// The steady state for `inputs`, one per function, pump 1's first.
    pub fn steady_state(&self, inputs: &[FunctionInput]) -> SteadyState {
        let n1 = self.pumps[0].len();
        let (first, second) = inputs.split_at(n1);
        let mut p = [0.0, 0.0];
        for _ in 0..50 {
            let before = p;
            p[0] = self.solve_pump(0, first, p[1]);
            p[1] = self.solve_pump(1, second, p[0]);
            if (p[0] - before[0]).abs() < PRESSURE_TOLERANCE && (p[1] - before[1]).abs() < PRESSURE_TOLERANCE {
                break;
            }
        }
        let split = [first, second];
        let flow = |k: usize| self.power.limited_flow(self.power.demanded_flow(self.demand(k, split[k])), p[0], p[1]);
        let pump_flow = [flow(0), flow(1)];
        let functions = (0..2)
            .flat_map(|k| self.pumps[k].iter().zip(split[k]).map(move |(f, i)| f.at(&self.oil, p[k], i)))
            .collect();
        SteadyState {
            pump_pressure: p,
            pump_flow,
            bypass_flow: [0, 1].map(|k| self.oil.orifice(self.bypass_area(k, split[k]), p[k])),
            relief_flow: [0, 1].map(|k| self.power.relief_flow(p[k])),
            functions,
            engine_power: (p[0] * pump_flow[0] + p[1] * pump_flow[1]) / self.power.efficiency,
        }
    }
}
