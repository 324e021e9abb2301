//! The learned model at run time: the proposal's serial scheme over the tables (Sec 6.2.2).
//! Each step takes the actuator loads from the linkage (Step #1), looks up the cylinders' steady
//! velocities and the swing motor's torque (Step #2), and integrates them (Step #3).

use hexopt_core::error::SimulationError;
use hexopt_core::traits::{
    ActuatorChannels, ActuatorModel, ActuatorOutput, ActuatorStep, CommandKind, LinkageModel, StepResult,
};
use hexopt_core::{Joint, MachineState};

use super::lookup::TableLookup;
use super::oil_column::{Arm, Column, Flows, OilColumns};
use super::pump_cut::PumpCut;
use super::swing_oil::{STEADY_BAND, SwingOil, SwingStep};
use super::{Features, TableKind};
use crate::actuators::line_relief::over_line_relief;

/// The most times a step of the oil columns cuts its flows again to the power the pumps have left
/// at the forces the step ends with.
const MOST_POWER_CUTS: usize = 8;

/// What the tables say of each cylinder joint, in joint order (the swing's entries unused).
pub(super) struct CylinderSettings {
    /// Each cylinder joint is held within the speed its table's training stayed within, rad/s.
    pub speed_limit: [f64; 4],
    /// Each cylinder's first-order lag toward its table's steady velocity, s.
    pub response_time: [f64; 4],
    /// The lag with which the table sharing each cylinder's pump sees the cylinder's spool come
    /// up as the cylinder takes up its flow, s: the boom's and the bucket's their response times,
    /// the stick's the scenario's `stick_take_up_for_swing`.
    pub seen_time: [f64; 4],
    /// Within this spool of neutral a cylinder's steady velocity is 0: the closed spool holds
    /// it (`Table::closed_band`), m.
    pub closed_band: [f64; 4],
    /// The least and the greatest force each cylinder exerts, N (`Table::force_limits`; ±∞
    /// where its table holds none): beyond them it yields over its line relief.
    pub force_limits: [[f64; 2]; 4],
    /// Each cylinder's oil column and travel, whose end cushions bound its piston's speed near its
    /// stroke ends under the lag (`None` where its table holds no oil column, and through the oil
    /// columns, which push the piston with the cushions' oil).
    pub cushions: [Option<Column>; 4],
}

/// The learned model at run time.
pub struct Lwr {
    /// The tables, by the joint each moves.
    lookups: Vec<TableLookup>,
    /// The pumps' power control, for tables trained at the pumps' demanded flow.
    pumps: Option<PumpCut>,
    joints: Vec<Joint>,
    /// Beyond this swing speed the tables know nothing: 1.5 times the fastest in training, rad/s.
    swing_velocity_limit: f64,
    /// The cylinders' speed limits, lags, closed bands and force limits.
    cylinders: CylinderSettings,
    /// The actuator map at `at`: each actuator's displacement and ∂C/∂θ, and 1 / ∂C/∂θ (the
    /// steps divide by it often).
    length: [f64; 4],
    dlength: [f64; 4],
    inverse_dlength: [f64; 4],
    /// The loads that hold the linkage at `at`, without the links' reactions (N; the swing
    /// motor's torque in motor terms).
    holding: [f64; 4],
    /// The joint positions and velocities `length`, `dlength` and `holding` belong to: the state
    /// a step ended in, which the next one starts from.
    at: Option<[f64; 8]>,
    /// The share of the way to its steady velocity each cylinder covers in a step, the share of
    /// the way its partner's reading of its spool covers, and the step they are for (the step is
    /// the scenario's, so the exponentials are taken once).
    lag: Option<(f64, [[f64; 4]; 2])>,
    /// The mass matrix (its diagonal each joint's inertia with the others held) and the boom,
    /// stick and bucket angles it was computed at: it does not depend on the swing angle and
    /// changes by a fraction of a percent over 0.01 rad of the others, so it is recomputed only
    /// when one of them has moved that far.
    mass: Option<([[f64; 4]; 4], [f64; 3])>,
    /// Each cylinder's spool as the joint sharing its pump sees it: the command followed with
    /// the cylinder's `seen_time`, since a cylinder still taking up its flow draws less of the
    /// pump's than its spool's steady share, m.
    taking_up: [f64; 4],
    /// Each joint's acceleration over the last step, rad/s²: the other links' inertial reactions
    /// in this step's loads.
    acceleration: [f64; 4],
    /// The cylinders' oil columns, where they take up their flow through them
    /// (`take_up = "oil_column"`) instead of the first-order lag.
    oil: Option<OilColumns>,
    /// The swing motor's power over the last step, W: what the oil columns leave it of the
    /// pumps' power.
    swing_power: f64,
    /// The swing motor's line oil, where its torque builds through it (`take_up = "oil_column"`).
    swing_oil: Option<SwingOil>,
}

impl Lwr {
    /// The model of the tables in `lookups` (by the joint each moves) and the pumps' power
    /// control `pumps`, on a linkage of `joints`: the swing failed beyond `swing_velocity_limit`
    /// (rad/s), the cylinders as `cylinders` says; the cylinders taken up through their oil
    /// columns and the swing through its motor's oil, `oil`, where given.
    pub(super) fn new(
        lookups: Vec<TableLookup>,
        pumps: Option<PumpCut>,
        joints: &[Joint],
        swing_velocity_limit: f64,
        cylinders: CylinderSettings,
        oil: Option<(OilColumns, SwingOil)>,
    ) -> Lwr {
        let (oil, swing_oil) = oil.unzip();
        Lwr {
            lookups,
            pumps,
            joints: joints.to_vec(),
            swing_velocity_limit,
            cylinders,
            length: [0.0; 4],
            dlength: [0.0; 4],
            inverse_dlength: [0.0; 4],
            holding: [0.0; 4],
            at: None,
            lag: None,
            mass: None,
            taking_up: [0.0; 4],
            acceleration: [0.0; 4],
            oil,
            swing_power: 0.0,
            swing_oil,
        }
    }

    /// The share of the way to its table's steady velocity each cylinder joint covers in a step
    /// of `dt` under its first-order lag, and the share its partner's reading of its spool covers.
    fn lag_shares(&mut self, dt: f64) -> [[f64; 4]; 2] {
        match self.lag {
            Some((at, shares)) if at.to_bits() == dt.to_bits() => shares,
            _ => {
                let share = |times: [f64; 4]| times.map(|tau| if tau > 0.0 { 1.0 - (-dt / tau).exp() } else { 1.0 });
                let shares = [share(self.cylinders.response_time), share(self.cylinders.seen_time)];
                self.lag = Some((dt, shares));
                shares
            }
        }
    }

    /// The mass matrix at `q`, within 0.01 rad of the arm's angles.
    fn mass(&mut self, linkage: &dyn LinkageModel, q: &[f64]) -> Option<[[f64; 4]; 4]> {
        let arm = [q[1], q[2], q[3]];
        if let Some((mass, at)) = self.mass {
            if arm.iter().zip(&at).all(|(a, b)| (a - b).abs() < 0.01) {
                return Some(mass);
            }
        }
        let mut flat = [0.0; 16];
        if !linkage.mass_matrix(q, &mut flat) {
            return None;
        }
        let mass = std::array::from_fn(|j| std::array::from_fn(|k| flat[4 * j + k]));
        self.mass = Some((mass, arm));
        Some(mass)
    }

    /// Step #1: each actuator's load (cylinder force, N; the swing motor's torque in motor terms)
    /// at the state [`Lwr::geometry_and_holding`] last took: what holds the linkage there,
    /// V(q, q̇) + G(q), plus the reaction of the other links' accelerations over the last step,
    /// Σₖ≠ⱼ Mⱼₖ·q̈ₖ (from the mass matrix `mass`): a bucket snapped out to dump pulls on the stick
    /// that carries it. A joint's own inertia is not a load on its table (its lag stands for it).
    fn loads(&self, mass: &[[f64; 4]; 4]) -> [f64; 4] {
        std::array::from_fn(|j| {
            let reaction: f64 = (0..4).filter(|&k| k != j).map(|k| mass[j][k] * self.acceleration[k]).sum();
            self.holding[j] + reaction * self.inverse_dlength[j]
        })
    }

    /// The least and the greatest velocity each cylinder joint may take at `state`, rad/s (the
    /// swing's unbounded): none towards a stop it is against, and, under the lag, near a stroke
    /// end no more than the end's cushion lets its piston through (from the actuator map at
    /// `state`).
    fn velocity_bounds(&self, state: &MachineState) -> [[f64; 2]; 4] {
        let mut bounds = [[f64::NEG_INFINITY, f64::INFINITY]; 4];
        for kind in TableKind::CYLINDERS {
            let j = kind.joint();
            let bound = &mut bounds[j];
            if let Some(column) = &self.cylinders.cushions[j] {
                let [closed, stroke] = column.travel;
                let [least, greatest] = column.oil.cushioned_rates(self.length[j] - closed, stroke);
                // In joint terms, dividing only a bound that binds (outside the cushions the
                // rates are unbounded, and most steps are there).
                let dl = self.dlength[j];
                let joint_terms = |rate: f64| if rate.is_finite() { rate / dl } else { rate * dl.signum() };
                *bound = if dl > 0.0 {
                    [joint_terms(least), joint_terms(greatest)]
                } else {
                    [joint_terms(greatest), joint_terms(least)]
                };
            }
            let joint = &self.joints[j];
            if state.q[j] >= joint.max {
                bound[1] = 0.0;
            }
            if state.q[j] <= joint.min {
                bound[0] = 0.0;
            }
        }
        bounds
    }

    /// Table `kind`'s inputs at `features`, with the spool of the cylinder sharing its pump as
    /// that cylinder is taking it up.
    fn inputs_of(&self, kind: TableKind, features: &Features, x: &mut [f64; 4]) {
        kind.inputs_of(features, x);
        if let Some((input, joint)) = kind.partner_spool() {
            x[input] = self.taking_up[joint];
        }
    }

    /// The actuator map and the holding loads at `state`, in one linkage call (which shares the
    /// joints' trigonometry between them), unless they are already at hand for it: a step ends
    /// by taking them at its end state, where the next step starts.
    fn geometry_and_holding(&mut self, linkage: &dyn LinkageModel, state: &MachineState) -> bool {
        let at: [f64; 8] = std::array::from_fn(|i| if i < 4 { state.q[i] } else { state.qd[i - 4] });
        if self.at == Some(at) {
            return true;
        }
        let ok = linkage.actuator_geometry_and_loads(state, &mut self.length, &mut self.dlength, &mut self.holding);
        self.inverse_dlength = self.dlength.map(|d| 1.0 / d);
        self.at = ok.then_some(at);
        ok
    }
}

/// What a step gives the cylinders' update: the step, the tables' inputs, the pumps' flow
/// shares, the mass matrix, the loads of Step #1, the joints' velocities at its start and the
/// bounds their stops and cushions set.
struct CylinderStep<'a> {
    input: &'a ActuatorStep<'a>,
    features: &'a Features,
    flow_share: [f64; 2],
    mass: &'a [[f64; 4]; 4],
    loads: &'a [f64; 4],
    before: &'a [f64; 4],
    velocity_bounds: &'a [[f64; 2]; 4],
}

impl Lwr {
    /// Step #3 for the cylinders under the first-order lag: each follows its table's steady
    /// velocity at its load, covering `share` of the way in a step; a closed spool stops it at
    /// once, and a load beyond its line relief moves it. Each actuator's force goes into `force`.
    fn lagged(&self, step: &CylinderStep<'_>, share: [f64; 4], state: &mut MachineState, force: &mut [f64; 4]) {
        let mut x = [0.0; 4];
        for kind in TableKind::CYLINDERS {
            self.inputs_of(kind, step.features, &mut x);
            let j = kind.joint();
            state.qd[j] = if step.input.commands[j].abs() < self.cylinders.closed_band[j] {
                // The closed spool traps the cylinder's oil, which stops it at once, as in the
                // teacher (its lag is the time a cylinder takes to come to speed).
                0.0
            } else {
                let velocity = step.flow_share[usize::from(kind.is_swing_stick())] * self.lookups[j].value(&x);
                let limit = self.cylinders.speed_limit[j];
                let steady = (velocity * self.inverse_dlength[j]).clamp(-limit, limit);
                state.qd[j] + share[j] * (steady - state.qd[j])
            };
            // A load beyond what the trapped oil holds opens the line relief it presses, and the
            // link moves under the difference (its own inertia, in cylinder terms).
            let dl = self.dlength[j];
            let limits = self.cylinders.force_limits[j];
            if let Some((held, velocity)) =
                over_line_relief(step.loads[j], limits, dl * step.before[j], step.mass[j][j] / (dl * dl), step.input.dt)
            {
                state.qd[j] = velocity / dl;
                force[j] = held;
            }
            // Within its stops' and cushion's bounds (`max` and `min`, not `clamp`, which would
            // panic on the crossed bounds of a degenerate actuator map).
            let [least, greatest] = step.velocity_bounds[j];
            state.qd[j] = state.qd[j].max(least).min(greatest);
        }
    }

    /// Step #3 for the cylinders through their oil columns: each table gives the flow its valve
    /// passes at its column's force, and the columns, their cushions and the arm's links are
    /// stepped together ([`OilColumns::solve`]). Each column's force goes into `force` (what
    /// the line reliefs bound; a cushion's push, like a stop's, is the cylinder's own structure
    /// taking its piston's momentum); `None` where the arm's solve has none.
    fn through_oil_columns(
        &mut self,
        step: &CylinderStep<'_>,
        state: &mut MachineState,
        force: &mut [f64; 4],
    ) -> Option<()> {
        let mut x = [0.0; 4];
        let mut flows = Flows::default();
        // Every cylinder table reads the cylinders' loads as their columns bear them.
        let column_force = self.oil.as_ref()?.forces(&self.holding);
        let mut features = *step.features;
        for kind in TableKind::CYLINDERS {
            features.force[kind.joint()] = column_force[kind.joint()];
        }
        for kind in TableKind::CYLINDERS {
            let j = kind.joint();
            if step.input.commands[j].abs() < self.cylinders.closed_band[j] {
                // The closed spool passes no oil: the column holds what it traps.
                continue;
            }
            self.inputs_of(kind, &features, &mut x);
            let (velocity, slope) = self.lookups[j].value_and_slope(&x);
            let share = step.flow_share[usize::from(kind.is_swing_stick())];
            let limit = self.cylinders.speed_limit[j] * self.dlength[j].abs();
            flows.velocity[j] = (share * velocity).clamp(-limit, limit);
            flows.slope[j] = (share * slope).min(0.0);
        }
        // The pumps give the oil no more power than the engine has: where the columns would take
        // more at their forces than is left beside the swing's motor, every cylinder's flow is
        // cut alike (the pump tables know the pressures of held poses, not of links the columns
        // are accelerating).
        let left = self.pumps.as_ref().map(|pumps| (pumps.hydraulic_power() - self.swing_power.max(0.0)).max(0.0));
        if let Some(left) = left {
            let taken = flows.power_at(&column_force, &column_force);
            if taken > left {
                flows.cut(left / taken);
            }
        }
        let arm = Arm {
            mass: step.mass,
            length: &self.length,
            dlength: &self.dlength,
            holding: &self.holding,
            velocity: *step.before,
            swing_acceleration: self.acceleration[0],
            velocity_bounds: step.velocity_bounds,
            force_limits: &self.cylinders.force_limits,
        };
        let oil = self.oil.as_mut()?;
        let mut solved = oil.solve(&flows, &arm, step.input.dt)?;
        // The cut was taken at the columns' forces at the step's start, and a flow that rises as
        // its load falls draws more at the forces the step ends with: cut again to what those
        // draw, until they draw no more than is left (each cut leaves a fraction of the excess
        // before it; a few suffice).
        if let Some(left) = left {
            for _ in 0..MOST_POWER_CUTS {
                let drawn = flows.power_at(&column_force, &solved.force);
                if drawn <= left {
                    break;
                }
                flows.cut(left / drawn);
                solved = oil.solve(&flows, &arm, step.input.dt)?;
            }
        }
        oil.commit(solved.force);
        for kind in TableKind::CYLINDERS {
            let j = kind.joint();
            state.qd[j] = solved.velocity[j];
            force[j] = solved.force[j];
        }
        Some(())
    }
}

impl ActuatorModel for Lwr {
    fn command_kind(&self) -> CommandKind {
        CommandKind::Spool
    }

    fn channels(&self) -> ActuatorChannels {
        ActuatorChannels { force: true, displacement: true, power: false }
    }

    fn needs_loads(&self) -> bool {
        false
    }

    /// The cylinders' line reliefs where the tables hold them. The swing's is not stated: its
    /// torque is the swing table's, which stays within the torques of its samples (the regression
    /// holds each prediction to its neighbours' outputs, the grid interpolates between its nodes).
    fn force_limits(&self) -> Option<Vec<[f64; 2]>> {
        let limits = self.cylinders.force_limits;
        limits.iter().flatten().any(|f| f.is_finite()).then(|| limits.to_vec())
    }

    fn reset(&mut self, _state: &MachineState) {
        // A new rollout may start with another payload than the last one ended with (a loading
        // cycle ends empty at the dig and starts there full).
        self.mass = None;
        self.at = None;
        // The machine starts at rest, its spools closed.
        self.taking_up = [0.0; 4];
        self.acceleration = [0.0; 4];
        if let Some(oil) = self.oil.as_mut() {
            oil.reset();
        }
        self.swing_power = 0.0;
        if let Some(oil) = self.swing_oil.as_mut() {
            oil.reset();
        }
    }

    fn linkage_changed(&mut self) {
        // The inertias and the holding loads change with the payload.
        self.mass = None;
        self.at = None;
    }

    fn step(&mut self, input: &ActuatorStep<'_>, state: &mut MachineState, out: &mut ActuatorOutput<'_>) -> StepResult {
        let fail = |t: f64, reason: String| SimulationError::Diverged { t, reason };
        let mass = self
            .mass(input.linkage, &state.q)
            .ok_or_else(|| fail(state.t, "the linkage has no dynamics for the joints' inertias".into()))?;
        let inertia = mass[0][0];
        if !self.geometry_and_holding(input.linkage, state) {
            return Err(fail(state.t, "the linkage has no actuator map or loads".into()));
        }
        // Step #1, the loads. The model works them out itself (loads passed in hold no
        // accelerations), and keeps the holding loads, which the teacher's motions, made at held
        // poses, gave the tables that map a pump's pressure.
        let (loads, holding) = (self.loads(&mass), self.holding);
        let before: [f64; 4] = std::array::from_fn(|j| state.qd[j]);
        let features = Features {
            spool: std::array::from_fn(|j| input.commands[j]),
            force: std::array::from_fn(|j| loads[j]),
            swing_velocity: state.qd[0],
        };
        let held = Features { force: holding, ..features };
        let [share, seen] = self.lag_shares(input.dt);
        // The swing (0) takes up through its speed, which its table reads.
        for ((taking_up, command), share) in self.taking_up[1..].iter_mut().zip(&input.commands[1..]).zip(&seen[1..]) {
            *taking_up += share * (command - *taking_up);
        }
        // Where the engine cuts the pumps' flow to a share of what their spools ask for, each
        // function of a pump runs as at its demanded flow slowed by that share: the cylinders'
        // velocities scale with it, and the swing turning at ω draws what it would at ω / share.
        let flow_share = self.pumps.as_ref().map_or([1.0; 2], |p| p.flow_shares(&held));
        let features = Features { swing_velocity: features.swing_velocity / flow_share[1], ..features };
        let held = Features { swing_velocity: features.swing_velocity, ..held };
        let mut x = [0.0; 4];
        let mut force = loads;
        let velocity_bounds = self.velocity_bounds(state);
        let cylinders = CylinderStep {
            input,
            features: &features,
            flow_share,
            mass: &mass,
            loads: &loads,
            before: &before,
            velocity_bounds: &velocity_bounds,
        };
        if self.oil.is_some() {
            self.through_oil_columns(&cylinders, state, &mut force).ok_or_else(|| {
                fail(state.t, "the arm's oil columns have no solution: its mass matrix is singular".into())
            })?;
        } else {
            self.lagged(&cylinders, share, state, &mut force);
        }
        // The swing's torque follows pump 2's pressure, which the stick's holding load sets (the
        // stick's own table takes its load with the links' reactions, which move it). It falls
        // steeply where the pump's flow runs out: the step is a linearised backward Euler on the
        // table's own slope there, so it settles on the speed the flow allows instead of
        // chattering about it.
        self.inputs_of(TableKind::Swing, &held, &mut x);
        // Through the motor's lines' oil the table is read at the speed u of the flow its valve
        // passes at the oil's pressure, outside the band about neutral where the swing keeps its
        // steady torque.
        let through_oil = self.swing_oil.as_mut().filter(|_| input.commands[0].abs() >= STEADY_BAND);
        if let Some(oil) = &through_oil {
            x[3] = oil.table_speed(x[3]);
        }
        let (torque, torque_slope) = self.lookups[TableKind::Swing.joint()].value_and_slope(&x);
        let dt = input.dt;
        let speed = state.qd[0];
        let load = self.dlength[0] * loads[0];
        if let Some(oil) = through_oil {
            let mut step = SwingStep {
                torque,
                slope: torque_slope,
                load,
                inertia,
                ratio: self.dlength[0],
                flow_share: flow_share[1],
            };
            // The table's torque as far as the pump's flow has built it through the inlet's oil.
            step.torque = oil.built(torque, input.commands[0].signum(), &step, speed, dt);
            state.qd[0] = oil.step(&step, speed, x[3], dt);
        } else {
            if let Some(oil) = self.swing_oil.as_mut() {
                oil.release(torque);
            }
            let per_inertia = 1.0 / inertia;
            let acceleration = (torque - load) * per_inertia;
            let slope = torque_slope / flow_share[1] * per_inertia;
            let damping = if slope < 0.0 { 1.0 - dt * slope } else { 1.0 };
            state.qd[0] = speed + dt * acceleration / damping;
        }
        let alpha = (state.qd[0] - speed) / dt;
        if state.qd[0].abs() > self.swing_velocity_limit || !state.qd[0].is_finite() {
            return Err(fail(
                state.t,
                format!(
                    "the swing turned at {:.3} rad/s, beyond 1.5 times the fastest the tables were trained at: the learned \
                     model has left its envelope",
                    state.qd[0]
                ),
            ));
        }
        for j in 0..4 {
            let joint = &self.joints[j];
            if (state.q[j] >= joint.max && state.qd[j] > 0.0) || (state.q[j] <= joint.min && state.qd[j] < 0.0) {
                state.qd[j] = 0.0;
            }
            state.q[j] = joint.clamp(state.q[j] + state.qd[j] * dt);
        }
        // Each actuator's own force: the cylinders' loads; the swing motor's torque, its load
        // plus what accelerates the upper structure, in motor terms.
        out.force.copy_from_slice(&force);
        out.force[0] = loads[0] + inertia * alpha * self.inverse_dlength[0];
        self.swing_power = out.force[0] * self.dlength[0] * state.qd[0];
        // A joint that ends the step at rest was stopped at once, by its closed spool or at its
        // stop, and one held at its cushion's speed was slowed to it at once: idealisations whose
        // one-step deceleration, momentum over one step, would load its neighbours with an impulse
        // that grows as the step shrinks (the oil and the cushions' rising pressure spread a real
        // stop over a tenth of a second or so). Its stop is no load on them.
        for (j, ((a, v), v0)) in self.acceleration.iter_mut().zip(&state.qd).zip(before).enumerate() {
            let cushioned = velocity_bounds[j].iter().any(|bound| bound.is_finite() && bound.to_bits() == v.to_bits());
            *a = if *v == 0.0 || cushioned { 0.0 } else { (v - v0) / dt };
        }
        if !self.geometry_and_holding(input.linkage, state) {
            return Err(fail(state.t, "the linkage has no actuator map or loads".into()));
        }
        out.displacement.copy_from_slice(&self.length);
        Ok(())
    }
}
