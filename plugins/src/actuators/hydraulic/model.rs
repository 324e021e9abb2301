//! The hydraulic actuator model at run time, in steady-state mode: the proposal's serial scheme
//! (Sec 6.2.2) with the analytic steady state in place of the learned tables. Each step takes
//! the actuator loads from the linkage (Step #1), solves both circuits for the spool commands and
//! those loads (Step #2), and integrates (Step #3): the cylinders' steady velocities directly, the
//! swing through the motor's torque and the swing's own inertia, since the swing is dominated by
//! its acceleration (proposal Sec 6.2.1).

use hexopt_core::error::SimulationError;
use hexopt_core::traits::{ActuatorChannels, ActuatorModel, ActuatorOutput, ActuatorStep, CommandKind, StepResult};
use hexopt_core::{Joint, MachineState};

use serde::{Deserialize, Serialize};

use super::{Circuits, FUNCTION_OF_JOINT, FunctionInput, SteadyState};
use crate::actuators::line_relief::over_line_relief;

/// How a cylinder comes up to its steady speed in the steady-state mode (Step #3), its link's
/// inertia taking it there by backward Euler.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TakeUp {
    /// Pushed at the steady state's own pump pressure: the force that holds the steady speed
    /// is all that accelerates the link, so a heavy link creeps up to its speed.
    #[default]
    SteadyPressure,
    /// Pushed by its pump's pressure rising with the flow the cylinder does not yet take, up to
    /// the pressure the pump stands at with the cylinder still (stiff oil): a link comes up to
    /// the flow it is fed as fast as that pressure moves it.
    StalledPressure,
}

/// The hydraulic model at run time.
pub struct Hydraulic {
    /// The circuits.
    pub circuits: Circuits,
    /// Swing gear ratio (motor turns per swing turn).
    pub gear_ratio: f64,
    /// How a cylinder comes up to speed.
    pub take_up: TakeUp,
    joints: Vec<Joint>,
    inputs: Vec<FunctionInput>,
    length: Vec<f64>,
    dlength: Vec<f64>,
    last: SteadyState,
    /// The steady states on either side of the swing speed's bracket (see `swing_speed`).
    bracket: [SteadyState; 2],
    /// The fastest each function can move (`Circuits::speed_envelope`).
    envelope: Vec<f64>,
    /// Each joint's actuator force limits (`Circuits::force_limits`), joint order.
    force_limits: Vec<[f64; 2]>,
    /// Mechanical power the actuators deliver to the linkage in the last step, W.
    actuator_power: f64,
}

impl Hydraulic {
    /// A model of `circuits` for an excavator's four joints, its cylinders taken up to speed as
    /// `take_up` says.
    pub fn new(circuits: Circuits, gear_ratio: f64, joints: &[Joint], take_up: TakeUp) -> Self {
        let limits = circuits.force_limits();
        Hydraulic {
            envelope: circuits.speed_envelope(),
            force_limits: FUNCTION_OF_JOINT.iter().map(|&f| limits[f]).collect(),
            circuits,
            gear_ratio,
            take_up,
            joints: joints.to_vec(),
            inputs: vec![FunctionInput::default(); 4],
            length: vec![0.0; 4],
            dlength: vec![0.0; 4],
            last: SteadyState::default(),
            bracket: Default::default(),
            actuator_power: 0.0,
        }
    }

    /// The last step's steady state.
    pub fn last(&self) -> &SteadyState {
        &self.last
    }

    /// The swing joint torque of the circuits' steady state at swing speed `speed` (rad/s),
    /// which is left in `self.last`.
    fn swing_torque_at(&mut self, speed: f64) -> f64 {
        let swing = FUNCTION_OF_JOINT[0];
        self.inputs[swing].speed = self.gear_ratio * speed;
        self.last = self.circuits.steady_state(&self.inputs);
        self.gear_ratio * self.last.functions[swing].torque
    }

    /// The swing speed at the end of a step of `dt` from `speed`, by backward Euler on
    /// `mass`·ω̇ = τ(ω) − `bias`, leaving the circuits' steady state at that speed in `self.last`.
    ///
    /// Where the motor comes to swallow all the flow its pump can give, its torque falls from
    /// the relief's to below nothing within a hair of speed: in the steady state (no oil
    /// compressibility) it jumps. A forward step there overshoots that speed and chatters between
    /// the relief and tank pressure every few steps; the backward step settles on the speed the
    /// flow allows. τ falls with ω, so the residual g(ω) = ω − speed − dt·(τ(ω) − bias)/mass
    /// rises, and its root lies between the start speed and the forward step's: regula falsi
    /// (Illinois) between them finds it, or the jump. At the jump the motor takes just the pump's
    /// flow and its pressure is whatever gives the torque the step needs: the state between the
    /// jump's two sides that gives that torque.
    fn swing_speed(&mut self, speed: f64, mass: f64, bias: f64, dt: f64) -> f64 {
        let tolerance = 1e-5; // rad/s
        let residual = |w: f64, tau: f64| (w - speed) - dt * (tau - bias) / mass;
        let t0 = self.swing_torque_at(speed);
        let forward = speed + dt * (t0 - bias) / mass;
        if (forward - speed).abs() <= tolerance {
            return forward;
        }
        self.bracket[0].clone_from(&self.last);
        let (mut a, mut fa, mut ta) = (speed, residual(speed, t0), t0);
        let tf = self.swing_torque_at(forward);
        let (mut b, mut fb, mut tb) = (forward, residual(forward, tf), tf);
        if fb.abs() <= tolerance || fa.signum() == fb.signum() {
            return forward;
        }
        self.bracket[1].clone_from(&self.last);
        let mut side = 0;
        for _ in 0..60 {
            let c = (a * fb - b * fa) / (fb - fa);
            let tc = self.swing_torque_at(c);
            let fc = residual(c, tc);
            if fc.abs() <= tolerance {
                return c;
            }
            if fc.signum() == fa.signum() {
                (a, fa, ta) = (c, fc, tc);
                self.bracket[0].clone_from(&self.last);
                if side == 1 {
                    fb *= 0.5;
                }
                side = 1;
            } else {
                (b, fb, tb) = (c, fc, tc);
                self.bracket[1].clone_from(&self.last);
                if side == -1 {
                    fa *= 0.5;
                }
                side = -1;
            }
            if (b - a).abs() <= tolerance {
                break;
            }
        }
        let w = 0.5 * (a + b);
        let needed = bias + mass * (w - speed) / dt;
        let span = ta - tb;
        let share = if span == 0.0 { 0.5 } else { ((needed - tb) / span).clamp(0.0, 1.0) };
        self.last.interpolate(&self.bracket[0], &self.bracket[1], share);
        w
    }
}

impl ActuatorModel for Hydraulic {
    hydraulic_reports!();

    /// The cylinders' oil as the dynamic mode steps it, which the steady state takes as stiff.
    fn oil_columns(&self) -> Option<Vec<Option<hexopt_core::traits::OilColumn>>> {
        Some(super::oil_columns(&self.circuits, &super::DynamicParameters::default()))
    }

    /// The swing motor's oil as the dynamic mode steps it, which the steady state takes as stiff.
    fn motor_oils(&self) -> Option<Vec<Option<hexopt_core::traits::MotorOil>>> {
        Some(super::motor_oils(&self.circuits, &super::DynamicParameters::default()))
    }

    /// The cylinders' line reliefs and the swing motor's crossover reliefs.
    fn force_limits(&self) -> Option<Vec<[f64; 2]>> {
        Some(self.force_limits.clone())
    }

    fn reset(&mut self, _state: &MachineState) {
        self.last = SteadyState::default();
        self.actuator_power = 0.0;
    }

    /// Spool commands are in joint terms (positive moves the joint positively); the valve's own
    /// sign follows the cylinder's ∂C/∂θ.
    fn step(&mut self, input: &ActuatorStep<'_>, state: &mut MachineState, out: &mut ActuatorOutput<'_>) -> StepResult {
        let fail = |reason: String| SimulationError::Diverged { t: state.t, reason };
        if !input.linkage.actuator_geometry(&state.q, &mut self.length, &mut self.dlength) {
            return Err(fail("the linkage has no actuator map".to_string()));
        }
        let loads = input.loads.ok_or_else(|| fail("the linkage gives no actuator loads".to_string()))?;
        for (j, joint) in self.joints.iter().enumerate() {
            let c = FUNCTION_OF_JOINT[j];
            let spool = input.commands[j] * self.dlength[j].signum();
            let toward_max = input.commands[j] > 0.0;
            let at_stop = (toward_max && state.q[j] >= joint.max) || (!toward_max && state.q[j] <= joint.min);
            self.inputs[c] = FunctionInput {
                spool,
                load: loads[j],
                speed: self.gear_ratio * state.qd[0],
                blocked: j > 0 && at_stop,
            };
        }
        let dynamics =
            input.linkage.dynamics(&state.q, &state.qd).ok_or_else(|| fail("the linkage has no dynamics".into()))?;
        // The swing's speed is implicit: the circuits are solved at the speed the step ends with,
        // which also gives every other function its flow at that speed.
        state.qd[0] = self.swing_speed(state.qd[0], dynamics.mass[(0, 0)], dynamics.bias[0], input.dt);
        for j in 0..4 {
            let function = &self.last.functions[FUNCTION_OF_JOINT[j]];
            if j == 0 {
                if (state.q[0] >= self.joints[0].max && state.qd[0] > 0.0)
                    || (state.q[0] <= self.joints[0].min && state.qd[0] < 0.0)
                {
                    state.qd[0] = 0.0;
                }
                // The motor's own torque, paired with the motor angle.
                out.force[0] = function.torque;
            } else {
                let mass = dynamics.mass[(j, j)] / (self.dlength[j] * self.dlength[j]);
                let start = self.dlength[j] * state.qd[j];
                let velocity = match self.take_up {
                    TakeUp::SteadyPressure => with_inertia(function, start, mass, input.dt),
                    TakeUp::StalledPressure if function.velocity == 0.0 => 0.0,
                    TakeUp::StalledPressure => {
                        let c = FUNCTION_OF_JOINT[j];
                        let pump = self.circuits.pump_of(c);
                        let other = self.last.pump_pressure[1 - pump];
                        let pressures =
                            [self.last.pump_pressure[pump], self.circuits.stalled_pressure(&self.inputs, c, other)];
                        with_rising_pressure(function, start, mass, input.dt, pressures)
                    }
                };
                // A load beyond what the trapped oil holds opens the line relief it presses.
                let (force, velocity) = over_line_relief(loads[j], self.force_limits[j], start, mass, input.dt)
                    .unwrap_or((loads[j], velocity));
                state.qd[j] = velocity / self.dlength[j];
                out.force[j] = force;
            }
            state.q[j] = self.joints[j].clamp(state.q[j] + state.qd[j] * input.dt);
        }
        check_envelope(&self.envelope, &self.dlength, &state.qd, state.t)?;
        // Displacements at the new state, so that each sample's force and displacement pair up
        // with its joint positions; the power is Σ F·ẋ = Σ τ·q̇ there.
        input.linkage.actuator_geometry(&state.q, &mut self.length, &mut self.dlength);
        out.displacement.copy_from_slice(&self.length);
        self.actuator_power = (0..4).map(|j| out.force[j] * self.dlength[j] * state.qd[j]).sum();
        Ok(())
    }
}

/// A cylinder's velocity at the end of a step of `dt` from `velocity` (m/s), with its link's
/// inertia `mass` (kg, in cylinder terms): backward Euler on m·v̇ = push − resistance·v|v| along
/// the steady state's direction, so that a load released by the valve (an overrunning load on
/// the meter-out, refilled by the make-up valve) speeds up as its inertia allows rather than
/// jumping to its steady speed, and reaches that speed when it is steady. A cylinder the circuit
/// holds (check valve, closed spool, end stop) stops: the trapped oil is stiff.
fn with_inertia(out: &super::FunctionOutput, velocity: f64, mass: f64, dt: f64) -> f64 {
    if out.velocity == 0.0 || out.resistance <= 0.0 || mass.is_nan() || mass <= 0.0 {
        return out.velocity;
    }
    let direction = out.velocity.signum();
    let c = mass / dt;
    direction * implicit_speed(c, out.resistance, c * velocity * direction + out.push)
}

/// As [`with_inertia`], the cylinder pushed by its pump's pressure rising with the flow it does
/// not yet take (`TakeUp::StalledPressure`), the oil taken as stiff:
///
/// - a cylinder its load drives faster than the pump feeds it draws its supply chamber down to
///   tank pressure (the make-up valve refills it) and moves under its load against the
///   meter-out alone, speeding up as its inertia allows: an overrunning load released by the
///   valve, or a lifted load coasting on after its spool closes part way;
/// - a cylinder slower than the flow its pump feeds it is pushed by that flow: the oil it does
///   not take raises the pump's pressure, from the steady state's `pressures[0]` at the fed
///   speed to `pressures[1]` with the cylinder still (the bypass, the relief and the other
///   functions then take the whole flow), taken linear in the speed between; the cylinder
///   comes up to the fed speed as fast as that pressure, less the orifices' drops and its load,
///   moves its link.
pub(super) fn with_rising_pressure(
    out: &super::FunctionOutput,
    velocity: f64,
    mass: f64,
    dt: f64,
    pressures: [f64; 2],
) -> f64 {
    if mass.is_nan() || mass <= 0.0 {
        return out.velocity;
    }
    let [fed, stalled] = pressures;
    let f = &out.forces;
    let direction = out.velocity.signum();
    let c = mass / dt;
    let momentum = c * velocity * direction;
    let coasting = implicit_speed(c, f.back, momentum + f.load);
    if coasting >= f.fed_speed || f.fed_speed <= 0.0 {
        return direction * coasting;
    }
    // The supply's force A·p(v) = A·stalled − A·(stalled − fed)·v / fed_speed: its part in v
    // acts as damping.
    let damping = f.supply_area * (stalled - fed).max(0.0) / f.fed_speed;
    let pushed = implicit_speed(c + damping, f.back + f.feed, momentum + f.load + f.supply_area * stalled);
    direction * pushed.min(f.fed_speed)
}

/// The root v of c·v + r·v|v| = b (c > 0, r ≥ 0): one, of the sign of b.
fn implicit_speed(c: f64, r: f64, b: f64) -> f64 {
    2.0 * b / (c + (c * c + 4.0 * r * b.abs()).sqrt())
}

/// Fails when an actuator moves faster than its oil can pass (`envelope`, in circuit order),
/// given each joint's ∂C/∂θ.
pub(super) fn check_envelope(envelope: &[f64], dlength: &[f64], qd: &[f64], t: f64) -> Result<(), SimulationError> {
    for (j, name) in ["swing motor", "boom cylinders", "stick cylinder", "bucket cylinder"].into_iter().enumerate() {
        let speed = (dlength[j] * qd[j]).abs();
        let limit = envelope[FUNCTION_OF_JOINT[j]];
        if speed.is_nan() || speed > limit {
            return Err(SimulationError::Diverged {
                t,
                reason: format!(
                    "the {name} moved at {speed:.3e} {}, beyond the {limit:.3} its meter-out can pass at 1.5 times the \
                     main relief: the model has left its physical envelope",
                    if j == 0 { "rad/s" } else { "m/s" }
                ),
            });
        }
    }
    Ok(())
}

/// The extra channels both modes report.
pub(super) fn extra_channel_names() -> Vec<String> {
    [
        "pump1_pressure_MPa",
        "pump2_pressure_MPa",
        "pump1_flow_Lmin",
        "pump2_flow_Lmin",
        "bypass1_flow_Lmin",
        "bypass2_flow_Lmin",
        "actuator_power_kW",
        "hydraulic_losses_kW",
    ]
    .map(String::from)
    .into()
}

/// Their values from a state of the circuits and the actuators' mechanical power (W).
pub(super) fn write_extras(s: &SteadyState, actuator_power: f64, out: &mut [f64]) {
    let lmin = 60_000.0;
    out.copy_from_slice(&[
        s.pump_pressure[0] / 1e6,
        s.pump_pressure[1] / 1e6,
        s.pump_flow[0] * lmin,
        s.pump_flow[1] * lmin,
        s.bypass_flow[0] * lmin,
        s.bypass_flow[1] * lmin,
        actuator_power / 1e3,
        (s.engine_power - actuator_power) / 1e3,
    ]);
}
