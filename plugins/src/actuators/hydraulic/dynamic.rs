//! The dynamic mode: the pump nodes' and every chamber's pressure as states (proposal Eq. 2,
//! ṗ = β/V·(Q_in − Q_out − V̇)), coupled to the linkage's rigid-body dynamics at every sub-step
//! through the cylinder forces (proposal Eq. 3–5).
//!
//! The oil volumes are stiff: a chamber of a litre behind an orifice near zero pressure drop
//! relaxes in tens of microseconds, while the machine moves over seconds. Each pressure is
//! therefore advanced by a linearly implicit Euler step, p ← p + h·f/(1 − h·∂f/∂p), with the
//! derivative of its own net inflow taken analytically (orifices, reliefs, make-up valves): stable
//! for the stiff self-coupling at any step, explicit in the weak coupling between volumes. The
//! mechanics take semi-implicit Euler steps with the new pressures. Sub-steps of 0.1 ms keep the
//! hydraulic-mechanical oscillations (tens of rad/s) and the end stops well resolved.

use hexopt_core::MachineState;
use hexopt_core::error::SimulationError;
use hexopt_core::traits::{
    ActuatorChannels, ActuatorModel, ActuatorOutput, ActuatorStep, CommandKind, LinkageModel, StepResult,
};
use nalgebra::DVector;

use super::{Circuits, Drive, Function, JOINT_OF_FUNCTION, Oil, SteadyState};

/// Each function's pump, in circuit order (boom, bucket, stick, swing).
const PUMP_OF_FUNCTION: [usize; 4] = [0, 0, 1, 1];

/// Constants of the dynamic mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicParameters {
    /// Effective bulk modulus of oil, hoses and cylinder walls, Pa.
    pub bulk_modulus: f64,
    /// Oil volume of each pump node (pump, hoses), m³.
    pub pump_volume: f64,
    /// Dead volume of each chamber or motor port (hoses, fittings), m³.
    pub dead_volume: f64,
    /// Viscous friction of a cylinder, N·s/m.
    pub friction: f64,
    /// Coulomb friction of a cylinder as a fraction of its chambers' pressure forces (seals
    /// pressed harder at higher pressure), smoothed over `coulomb_speed`.
    pub coulomb: f64,
    /// Speed over which Coulomb friction builds up, m/s.
    pub coulomb_speed: f64,
    /// Young's modulus of the cylinders' steel, Pa. A cylinder at a stroke end is held by its
    /// rod in compression or tension: an end stop of the rods' axial stiffness E·A/L, with A the
    /// rods' section and L the cylinder's closed length.
    pub steel_modulus: f64,
    /// Damping of a cylinder against its end stop, N·s/m.
    pub end_stop_damping: f64,
    /// Length of each cylinder's end cushions, m: over its last `cushion_length` of travel
    /// towards either end, the oil trapped between the piston and that end leaves through the
    /// cushion's groove, which narrows to the end.
    pub cushion_length: f64,
    /// The piston speed a cushion's groove passes at the end of its travel with the line
    /// relief's pressure behind it, m/s: what sizes the groove.
    pub cushion_speed: f64,
    /// Largest sub-step, s.
    pub sub_step: f64,
    /// Area of the swing motor's rebound damping (anti-reaction) valve, m²: with the swing spool in
    /// neutral it joins the motor's ports while their pressure drives the motor (the oil a brake
    /// trapped springing the upper structure back), and stays shut while they brake it.
    pub rebound_damping: f64,
    /// The swing motor's leakage from each port to its case drain, m³/s per Pa: what bleeds away
    /// the oil its closed ports trap after a brake.
    pub swing_leakage: f64,
}

impl Default for DynamicParameters {
    fn default() -> Self {
        DynamicParameters {
            bulk_modulus: 1.0e9,
            pump_volume: 0.005,
            dead_volume: 0.002,
            friction: 5.0e3,
            coulomb: 0.01,
            coulomb_speed: 0.005,
            steel_modulus: 2.1e11,
            end_stop_damping: 5.0e5,
            cushion_length: 0.03,
            cushion_speed: 0.05,
            sub_step: 1.0e-4,
            rebound_damping: 1.0e-5,
            // 5 % of a pump's full flow at the 29.4 MPa swing relief: volumetric efficiency 0.95.
            swing_leakage: 6.0e-12,
        }
    }
}

/// d/dΔp of the regularized orifice flow.
fn orifice_slope(oil: &Oil, area: f64, dp: f64) -> f64 {
    let pt2 = oil.transition * oil.transition;
    oil.discharge * area * (2.0 / oil.density).sqrt() * (0.5 * dp * dp + pt2) / (dp * dp + pt2).powf(1.25)
}

/// A relief or make-up valve opening past `crack`, passing `gain` m³/s per Pa beyond it: its
/// flow and slope.
fn valve(p: f64, crack: f64, gain: f64) -> (f64, f64) {
    if p > crack { (gain * (p - crack), gain) } else { (0.0, 0.0) }
}

/// The hydraulic model in dynamic mode, at run time.
pub struct DynamicHydraulic {
    circuits: Circuits,
    /// The circuits' four functions in circuit order, kept flat for the sub-step loop.
    functions: [Function; 4],
    params: DynamicParameters,
    gear_ratio: f64,
    /// Whether the chambers have been set to hold the first step's loads.
    initialized: bool,
    /// Pump node pressures, Pa.
    pump: [f64; 2],
    /// Chamber pressures per function (A = cap or motor port A, B = annulus or port B), Pa.
    chambers: [[f64; 2]; 4],
    /// Net oil volume each volume has taken in since the reset, m³ (pump nodes, then chambers),
    /// counting the displacement of pistons and motors as oil leaving.
    taken_in: [f64; 10],
    /// Oil the pumps delivered since the reset, m³.
    pumped: f64,
    /// Oil returned to tank since the reset (bypass, reliefs, meter-out, less make-up), m³.
    to_tank: f64,
    length: Vec<f64>,
    dlength: Vec<f64>,
    last: SteadyState,
    actuator_power: f64,
    /// The fastest each function can move (`Circuits::speed_envelope`).
    envelope: Vec<f64>,
    /// Each cylinder's closed length and stroke in circuit order (boom, bucket, stick), m: the
    /// linkage's actuator travel.
    cylinders: [[f64; 2]; 3],
    /// Each cylinder's end-stop stiffness in circuit order, N/m: its rods' axial stiffness.
    stop_stiffness: [f64; 3],
    /// The sign of each joint's ∂C/∂θ over its range (taken at the first step): a joint whose
    /// sign turns has gone over centre.
    range_sign: [f64; 4],
}

impl DynamicHydraulic {
    /// A dynamic model of `circuits` for an excavator's four joints (two functions per pump),
    /// with the swing's gear ratio and each cylinder's closed length and stroke in circuit order
    /// (boom, bucket, stick), m.
    pub fn new(circuits: Circuits, params: DynamicParameters, gear_ratio: f64, cylinders: [[f64; 2]; 3]) -> Self {
        let [boom, bucket] = [circuits.pumps[0][0], circuits.pumps[0][1]];
        let [stick, swing] = [circuits.pumps[1][0], circuits.pumps[1][1]];
        // A cylinder's rods (their section is its cap less its annulus) over its closed length.
        let rods = |function: Function, [closed, _]: [f64; 2]| match function.drive {
            Drive::Cylinder { cap, annulus } => (cap - annulus) * params.steel_modulus / closed,
            Drive::Motor { .. } => 0.0,
        };
        let stop_stiffness = [rods(boom, cylinders[0]), rods(bucket, cylinders[1]), rods(stick, cylinders[2])];
        DynamicHydraulic {
            stop_stiffness,
            range_sign: [0.0; 4],
            functions: [boom, bucket, stick, swing],
            envelope: circuits.speed_envelope(),
            cylinders,
            circuits,
            params,
            gear_ratio,
            initialized: false,
            pump: [0.0; 2],
            chambers: [[0.0; 2]; 4],
            taken_in: [0.0; 10],
            pumped: 0.0,
            to_tank: 0.0,
            length: vec![0.0; 4],
            dlength: vec![0.0; 4],
            last: SteadyState::default(),
            actuator_power: 0.0,
        }
    }

    /// Pump node pressures and chamber pressures, Pa.
    pub fn pressures(&self) -> ([f64; 2], [[f64; 2]; 4]) {
        (self.pump, self.chambers)
    }

    /// Oil volume each volume has taken in since the reset, m³: the pump nodes, then each
    /// function's chambers A and B (piston and motor displacement counted as oil leaving).
    pub fn oil_taken_in(&self) -> [f64; 10] {
        self.taken_in
    }

    /// Oil the pumps delivered and oil returned to tank since the reset, m³.
    pub fn oil_through(&self) -> (f64, f64) {
        (self.pumped, self.to_tank)
    }

    /// Each volume's size, m³, at cylinder extensions `x` (from closed).
    pub fn volumes(&self, x: &[f64; 4]) -> [f64; 10] {
        let mut v = [self.params.pump_volume, self.params.pump_volume, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        for (f, function) in self.functions.iter().enumerate() {
            let (a, b) = match function.drive {
                Drive::Cylinder { cap, annulus } => {
                    let stroke = self.cylinders[f.min(2)][1];
                    let x = x[f].clamp(0.0, stroke);
                    (cap * x, annulus * (stroke - x))
                }
                Drive::Motor { .. } => (0.0, 0.0),
            };
            v[2 + 2 * f] = self.params.dead_volume + a;
            v[3 + 2 * f] = self.params.dead_volume + b;
        }
        v
    }

    /// One sub-step of the pressures, for valve-frame spools, cylinder extensions and rates
    /// (cylinder m/s; the motor, rad/s).
    fn step_pressures(&mut self, spools: &[f64; 4], x: &[f64; 4], rates: &[f64; 4], h: f64) {
        let oil = self.circuits.oil;
        let power = self.circuits.power;
        let functions = self.functions;
        let volumes = self.volumes(x);
        let beta = self.params.bulk_modulus;
        let line = |p: f64| valve(p, self.circuits.line_relief, power.max_flow / power.relief_override);
        let make_up = |p: f64| valve(-p, 0.0, power.max_flow / 1.0e5);
        let mut flow = [0.0f64; 10];
        let mut slope = [0.0f64; 10];
        // Pumps, bypasses, main reliefs.
        for k in 0..2 {
            let on_k = || (0..4).filter(move |&f| PUMP_OF_FUNCTION[f] == k);
            let demand = on_k().map(|f| functions[f].valve.opening(spools[f])).fold(0.0, f64::max);
            let supply = power.limited_flow(power.demanded_flow(demand), self.pump[0], self.pump[1]);
            let bypass = super::components::series_area(on_k().map(|f| functions[f].valve.bypass_area(spools[f])));
            let (relief, relief_slope) = valve(self.pump[k], power.relief, power.max_flow / power.relief_override);
            flow[k] += supply - oil.orifice(bypass, self.pump[k]) - relief;
            slope[k] -= orifice_slope(&oil, bypass, self.pump[k]) + relief_slope;
            self.last.pump_flow[k] = supply;
            self.pumped += h * supply;
            self.to_tank += h * (oil.orifice(bypass, self.pump[k]) + relief);
            self.last.bypass_flow[k] = oil.orifice(bypass, self.pump[k]);
            self.last.relief_flow[k] = relief;
        }
        // The engine's load at the pressures the power limit saw.
        self.last.engine_power =
            (self.pump[0] * self.last.pump_flow[0] + self.pump[1] * self.last.pump_flow[1]) / power.efficiency;
        // Valves, chambers, motor.
        for (f, function) in functions.iter().enumerate() {
            let k = PUMP_OF_FUNCTION[f];
            let (a_in, a_out) = function.valve.metering(spools[f]);
            let (ia, ib) = (2 + 2 * f, 3 + 2 * f);
            let [pa, pb] = self.chambers[f];
            // Which chamber is supplied and which drains, by the spool's sign.
            let (supplied, drained) = if spools[f] > 0.0 { (ia, ib) } else { (ib, ia) };
            if a_in > 0.0 {
                let p_sup = if supplied == ia { pa } else { pb };
                let dp = self.pump[k] - p_sup;
                // The load check valve: flow only from the pump into the chamber.
                if oil.orifice(a_in, dp) > 0.0 {
                    let q = oil.orifice(a_in, dp);
                    let s = orifice_slope(&oil, a_in, dp);
                    flow[k] -= q;
                    slope[k] -= s;
                    flow[supplied] += q;
                    slope[supplied] -= s;
                }
                let p_drain = if drained == ia { pa } else { pb };
                flow[drained] -= oil.orifice(a_out, p_drain);
                self.to_tank += h * oil.orifice(a_out, p_drain);
                slope[drained] -= orifice_slope(&oil, a_out, p_drain);
            }
            // Displacement: the cylinder's piston or the motor's rotation.
            match function.drive {
                Drive::Cylinder { cap, annulus } => {
                    flow[ia] -= cap * rates[f];
                    flow[ib] += annulus * rates[f];
                }
                Drive::Motor { displacement, relief } => {
                    flow[ia] -= displacement * rates[f];
                    flow[ib] += displacement * rates[f];
                    // Port reliefs, from each port to the return line (the make-up valves
                    // refill the other port from tank), and leakage past the pistons to the
                    // motor's case drain.
                    let gain = power.max_flow / power.relief_override;
                    let leak = self.params.swing_leakage;
                    for (i, p) in [(ia, pa), (ib, pb)] {
                        let (q, s) = valve(p, relief, gain);
                        flow[i] -= q;
                        slope[i] -= s;
                        flow[i] -= leak * p;
                        slope[i] -= leak;
                        self.to_tank += h * q + h * leak * p;
                    }
                    // The rebound damping valve: ports blocked and the motor driven by its own
                    // trapped oil (the torque along the turning), the ports are joined.
                    let area = self.params.rebound_damping;
                    if a_in <= 0.0 && (pa - pb) * rates[f] > 0.0 && area > 0.0 {
                        let q = oil.orifice(area, pa - pb);
                        let s = orifice_slope(&oil, area, pa - pb);
                        flow[ia] -= q;
                        slope[ia] -= s;
                        flow[ib] += q;
                        slope[ib] -= s;
                    }
                }
            }
            for (i, p) in [(ia, pa), (ib, pb)] {
                let (q_line, s_line) = line(p);
                let (q_up, s_up) = make_up(p);
                flow[i] += q_up - q_line;
                self.to_tank += h * (q_line - q_up);
                slope[i] -= s_line + s_up;
            }
        }
        // Linearly implicit Euler on each pressure.
        let mut pressures = [self.pump[0], self.pump[1], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        for f in 0..4 {
            pressures[2 + 2 * f] = self.chambers[f][0];
            pressures[3 + 2 * f] = self.chambers[f][1];
        }
        for i in 0..10 {
            let rate = beta / volumes[i] * flow[i];
            let stiffness = beta / volumes[i] * slope[i];
            pressures[i] += h * rate / (1.0 - h * stiffness);
            self.taken_in[i] += h * flow[i];
        }
        self.pump = [pressures[0], pressures[1]];
        for f in 0..4 {
            self.chambers[f] = [pressures[2 + 2 * f], pressures[3 + 2 * f]];
        }
        self.last.pump_pressure = self.pump;
    }

    /// Cylinder or motor forces from the pressures, with friction and cushions, and the end
    /// stops' with `stops`; joint torques.
    fn torques(&self, x: &[f64; 4], rates: &[f64; 4], stops: bool) -> [f64; 4] {
        let mut tau = [0.0; 4];
        let c_stop = self.params.end_stop_damping;
        for (f, function) in self.functions.iter().enumerate() {
            let j = JOINT_OF_FUNCTION[f];
            let [pa, pb] = self.chambers[f];
            tau[j] = match function.drive {
                Drive::Cylinder { cap, annulus } => {
                    let stroke = self.cylinders[f.min(2)][1];
                    let k_stop = self.stop_stiffness[f.min(2)];
                    let seal = self.params.coulomb
                        * (pa.abs() * cap + pb.abs() * annulus)
                        * (rates[f] / self.params.coulomb_speed).tanh();
                    let mut force = pa * cap - pb * annulus - self.params.friction * rates[f] - seal
                        + self.cushion_force(f, x[f], rates[f]);
                    if stops && x[f] < 0.0 {
                        force += k_stop * -x[f] - c_stop * rates[f].min(0.0);
                    } else if stops && x[f] > stroke {
                        force -= k_stop * (x[f] - stroke) + c_stop * rates[f].max(0.0);
                    }
                    force * self.dlength[j]
                }
                Drive::Motor { displacement, .. } => self.gear_ratio * displacement * (pa - pb),
            };
        }
        tau
    }

    /// Valve-frame spools, cylinder extensions and rates at the state.
    fn kinematics(
        &mut self,
        linkage: &dyn LinkageModel,
        commands: &[f64],
        state: &MachineState,
    ) -> ([f64; 4], [f64; 4], [f64; 4]) {
        linkage.actuator_geometry(&state.q, &mut self.length, &mut self.dlength);
        let (mut spools, mut x, mut rates) = ([0.0; 4], [0.0; 4], [0.0; 4]);
        for f in 0..4 {
            let j = JOINT_OF_FUNCTION[f];
            spools[f] = commands[j] * self.dlength[j].signum();
            rates[f] = self.dlength[j] * state.qd[j];
            x[f] = if f < 3 { self.length[j] - self.cylinders[f][0] } else { 0.0 };
        }
        (spools, x, rates)
    }
}

impl ActuatorModel for DynamicHydraulic {
    hydraulic_reports!();

    /// The cylinders' oil as this mode steps it.
    fn oil_columns(&self) -> Option<Vec<Option<hexopt_core::traits::OilColumn>>> {
        Some(super::oil_columns(&self.circuits, &self.params))
    }

    /// The swing motor's oil as this mode steps it.
    fn motor_oils(&self) -> Option<Vec<Option<hexopt_core::traits::MotorOil>>> {
        Some(super::motor_oils(&self.circuits, &self.params))
    }

    /// Starts with the pump nodes at rest; the chambers are set at the first step to the
    /// pressures that hold the loads there (the oil trapped behind closed spools).
    fn reset(&mut self, _state: &MachineState) {
        self.initialized = false;
        self.pump = [0.0; 2];
        self.chambers = [[0.0; 2]; 4];
        self.taken_in = [0.0; 10];
        self.pumped = 0.0;
        self.to_tank = 0.0;
        self.last = SteadyState::default();
        self.actuator_power = 0.0;
    }

    fn step(&mut self, input: &ActuatorStep<'_>, state: &mut MachineState, out: &mut ActuatorOutput<'_>) -> StepResult {
        let fail = |t: f64, reason: String| SimulationError::Diverged { t, reason };
        if !self.initialized {
            self.hold(input, state);
        }
        let n = (input.dt / self.params.sub_step).ceil().max(1.0) as usize;
        let h = input.dt / n as f64;
        for _ in 0..n {
            let (spools, x, rates) = self.kinematics(input.linkage, input.commands, state);
            self.step_pressures(&spools, &x, &rates, h);
            let tau = self.torques(&x, &rates, true);
            let dynamics = input
                .linkage
                .dynamics(&state.q, &state.qd)
                .ok_or_else(|| fail(state.t, "the linkage has no dynamics".into()))?;
            let rhs = DVector::from_row_slice(&tau) - &dynamics.bias;
            let qdd = dynamics
                .mass
                .cholesky()
                .ok_or_else(|| fail(state.t, "the mass matrix is not positive definite".into()))?
                .solve(&rhs);
            for j in 0..4 {
                state.qd[j] += h * qdd[j];
                state.q[j] += h * state.qd[j];
            }
            if !self.pump.iter().chain(self.chambers.iter().flatten()).all(|p| p.is_finite()) {
                return Err(fail(state.t, "a pressure became non-finite".into()));
            }
        }
        let (_, x, rates) = self.kinematics(input.linkage, input.commands, state);
        super::model::check_envelope(&self.envelope, &self.dlength, &state.qd, state.t)?;
        self.check_over_centre(state)?;
        // The actuators' own forces: the end stops are the cylinders' structure.
        let tau = self.torques(&x, &rates, false);
        self.actuator_power = (0..4).map(|j| tau[j] * state.qd[j]).sum();
        // Each actuator's own pair: cylinder force with cylinder length, motor torque with
        // motor angle.
        for (j, torque) in tau.iter().enumerate() {
            out.force[j] = torque / self.dlength[j];
        }
        out.displacement.copy_from_slice(&self.length);
        Ok(())
    }
}

impl DynamicHydraulic {
    /// The area of each cushion's groove of function `f` (at chamber A's end and at B's) at
    /// extension `x`, m²: over the last `cushion_length` of travel towards that end it narrows
    /// from unbounded to the groove's own area at the end; unbounded elsewhere and for the motor.
    fn cushions(&self, f: usize, x: f64) -> [f64; 2] {
        let Drive::Cylinder { cap, annulus } = self.functions[f].drive else {
            return [f64::INFINITY; 2];
        };
        let oil = self.circuits.oil;
        let length = self.params.cushion_length;
        let stroke = self.cylinders[f.min(2)][1];
        // The groove's area at the end: the cushion speed's flow at the line relief's drop.
        let groove = |area: f64| {
            self.params.cushion_speed * area / (oil.discharge * (2.0 * self.circuits.line_relief / oil.density).sqrt())
        };
        let narrowing = |area: f64, left: f64| {
            if length > 0.0 && left < length { groove(area) / (1.0 - left.max(0.0) / length) } else { f64::INFINITY }
        };
        [narrowing(cap, x), narrowing(annulus, stroke - x)]
    }

    /// The force of function `f`'s cushions on its piston at extension `x` and rate `rate`, N:
    /// the oil a cushion traps between the piston and the cylinder's end is all but
    /// incompressible, so the piston moving towards that end drives it out through the groove,
    /// and the drop across the groove pushes back on the end's piston area.
    fn cushion_force(&self, f: usize, x: f64, rate: f64) -> f64 {
        let Drive::Cylinder { cap, annulus } = self.functions[f].drive else { return 0.0 };
        let [at_cap, at_annulus] = self.cushions(f, x);
        let oil = self.circuits.oil;
        let drop = |area: f64, groove: f64| oil.pressure_drop(groove, area * rate.abs());
        if rate < 0.0 && at_cap.is_finite() {
            cap * drop(cap, at_cap)
        } else if rate > 0.0 && at_annulus.is_finite() {
            -annulus * drop(annulus, at_annulus)
        } else {
            0.0
        }
    }

    /// Fails when a joint's ∂C/∂θ has turned from its sign over the joint's range: the linkage
    /// (the bucket's four-bar) has gone over centre, which its cylinder's stroke end forbids.
    fn check_over_centre(&self, state: &MachineState) -> StepResult {
        for (j, name) in [(1, "boom"), (2, "stick"), (3, "bucket")] {
            if self.dlength[j] * self.range_sign[j] < 0.0 {
                return Err(SimulationError::Diverged {
                    t: state.t,
                    reason: format!(
                        "the {name}'s linkage went over centre at {:.1} deg: its cylinder was driven past its stroke end \
                         and the model has left its physical envelope",
                        state.q[j].to_degrees()
                    ),
                });
            }
        }
        Ok(())
    }

    /// Sets each cylinder's chambers to hold its load with 1 MPa on the lighter side, and takes
    /// the sign of each joint's ∂C/∂θ over its range.
    fn hold(&mut self, input: &ActuatorStep<'_>, state: &MachineState) {
        self.initialized = true;
        input.linkage.actuator_geometry(&state.q, &mut self.length, &mut self.dlength);
        self.range_sign = [0, 1, 2, 3].map(|j| self.dlength[j].signum());
        let Some(loads) = input.loads else { return };
        let back = 1.0e6;
        let drives = self.functions.map(|f| f.drive);
        for (f, drive) in drives.into_iter().enumerate() {
            if let Drive::Cylinder { cap, annulus } = drive {
                let load = loads[JOINT_OF_FUNCTION[f]];
                self.chambers[f] = if load >= 0.0 {
                    [(load + back * annulus) / cap, back]
                } else {
                    [back, (back * cap - load) / annulus]
                };
            }
        }
    }
}
