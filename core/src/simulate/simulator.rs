//! The simulation loop. One step is the proposal's serial scheme (Sec 6.2.2): the linkage gives the
//! actuator loads for the current state (Step #1), the actuator model turns commands and loads
//! into motion (Step #2) and advances the state (Step #3).

use crate::error::SimulationError;
use crate::model::{Collision, MachineState, Task, deepest_contact};
use crate::simulate::{Machine, Rollout};
use crate::traits::{ActuatorOutput, ActuatorStep, CommandProgram};

/// Runs rollouts, reusing its buffers: nothing is allocated per step once the buffers have
/// grown to the longest rollout.
pub struct Simulator {
    /// Step length, s.
    pub dt: f64,
    state: MachineState,
    target: Vec<f64>,
    command: Vec<f64>,
    loads: Vec<f64>,
    force: Vec<f64>,
    displacement: Vec<f64>,
    extras: Vec<f64>,
    points: Vec<nalgebra::Point3<f64>>,
    rollout: Rollout,
}

impl Simulator {
    /// A simulator for `joints` joints with step `dt` (s).
    pub fn new(joints: usize, dt: f64) -> Self {
        Simulator {
            dt,
            state: MachineState::at_rest(&vec![0.0; joints]),
            target: vec![0.0; joints],
            command: vec![0.0; joints],
            loads: vec![0.0; joints],
            force: vec![0.0; joints],
            displacement: vec![0.0; joints],
            extras: Vec::new(),
            points: Vec::new(),
            rollout: Rollout::default(),
        }
    }

    /// The last rollout.
    pub fn rollout(&self) -> &Rollout {
        &self.rollout
    }

    /// Simulates `program` on `machine` from the task's start until the machine has come to rest
    /// at the goal and stayed there for the task's settle time, or the horizon passes, and
    /// returns the record.
    pub fn run(
        &mut self,
        machine: &mut Machine,
        program: &mut dyn CommandProgram,
        task: &Task,
    ) -> Result<&Rollout, SimulationError> {
        // Whether the bucket holds the payload: the controller's own say (a replayed log's), else
        // the task's segment's.
        let carries = |controller: &dyn crate::traits::Controller, t: f64, segment: usize| {
            controller.carries_payload(t).unwrap_or_else(|| task.loaded_in(segment))
        };
        let mut loaded = carries(machine.controller.as_ref(), 0.0, 0);
        let mut linkage = machine.linkage_for(loaded).clone();
        let joints = machine.linkage.joints();
        let channels = machine.actuator.channels();
        let force_limits = if channels.force { machine.actuator.force_limits() } else { None };
        self.rollout.clear(joints, channels, task.horizon);
        if self.rollout.extra_names.is_empty() {
            self.rollout.extra_names = machine.actuator.extra_channels();
            self.extras.resize(self.rollout.extra_names.len(), 0.0);
        }
        self.state.reset_to(&task.start);
        machine.actuator.reset(&self.state);
        machine.controller.reset();
        // The first sample's actuator quantities come from the linkage at the start state (the
        // actuator model reports them only after a step).
        self.force.iter_mut().for_each(|f| *f = 0.0);
        self.displacement.iter_mut().for_each(|d| *d = 0.0);
        if channels.displacement {
            // `loads` is overwritten before its first use in the loop: a scratch buffer here.
            linkage.actuator_geometry(&self.state.q, &mut self.displacement, &mut self.loads);
        }
        if channels.force {
            linkage.actuator_loads(&self.state, &mut self.force);
        }

        // The rollout runs past the horizon by the settle time, so that a machine coming to
        // rest by the horizon can show it stays there.
        let max_steps = ((task.horizon + task.settle_time) / self.dt).ceil() as usize;
        let mut previous: Option<(f64, bool)> = None;
        let mut settled_since: Option<f64> = None;
        for k in 0..=max_steps {
            let final_active = program.update(&self.state, linkage.as_ref(), &mut self.target);
            if carries(machine.controller.as_ref(), self.state.t, program.segment()) != loaded {
                // The load is picked up or dumped: the steps go on with the other linkage.
                loaded = !loaded;
                linkage = machine.linkage_for(loaded).clone();
                machine.actuator.linkage_changed();
            }
            let ratio = task.settle_ratio(&self.state.q, &self.state.qd);
            let at_rest = final_active && ratio <= 1.0;
            if !at_rest {
                settled_since = None;
            } else if settled_since.is_none() {
                settled_since = Some(match previous {
                    // Interpolate the crossing into the settled set inside the last step, so that
                    // the time to goal is continuous in the search vector.
                    Some((r0, true)) if r0 > 1.0 => self.state.t - self.dt * (1.0 - (r0 - 1.0) / (r0 - ratio)),
                    _ => self.state.t,
                });
            }
            let reached = settled_since
                .is_some_and(|t0| t0 <= task.horizon && self.state.t - t0 >= task.settle_time - 1e-9 * self.dt);
            let stop = reached || k == max_steps;
            if !stop {
                machine.controller.command(&self.target, &self.state, self.dt, &mut self.command);
            }
            self.record(machine, program.segment(), loaded);
            if reached {
                self.rollout.reached = true;
                self.rollout.time_to_goal = settled_since;
                break;
            }
            if stop {
                break;
            }
            previous = Some((ratio, final_active));
            let has_loads = machine.actuator.needs_loads() && linkage.actuator_loads(&self.state, &mut self.loads);
            let input = ActuatorStep {
                commands: &self.command,
                loads: has_loads.then_some(self.loads.as_slice()),
                linkage: linkage.as_ref(),
                dt: self.dt,
            };
            let mut out = ActuatorOutput { force: &mut self.force, displacement: &mut self.displacement };
            machine.actuator.step(&input, &mut self.state, &mut out)?;
            self.state.t = (k + 1) as f64 * self.dt;
            check_finite(&self.state, joints)?;
            if let Some(limits) = &force_limits {
                check_force_limits(&self.force, limits, joints, self.state.t)?;
            }
        }
        if !task.obstacles.is_empty() {
            self.check_collisions(machine, task);
        }
        self.rollout.final_goal_excess = task.goal_excess_display(joints, &self.state.q);
        program.metrics(&self.state, joints, &mut self.rollout.program_metrics);
        Ok(&self.rollout)
    }

    fn record(&mut self, machine: &Machine, segment: usize, loaded: bool) {
        let r = &mut self.rollout;
        r.segment.push(segment);
        r.loaded.push(loaded);
        if r.channels.power {
            r.power.push(machine.actuator.power());
        }
        if !r.extra_names.is_empty() {
            machine.actuator.extras(&mut self.extras);
            r.extras.extend_from_slice(&self.extras);
        }
        r.t.push(self.state.t);
        r.q.extend_from_slice(&self.state.q);
        r.qd.extend_from_slice(&self.state.qd);
        r.target.extend_from_slice(&self.target);
        r.command.extend_from_slice(&self.command);
        if r.channels.force {
            r.force.extend_from_slice(&self.force);
        }
        if r.channels.displacement {
            r.displacement.extend_from_slice(&self.displacement);
        }
    }

    /// Checks every sample of the rollout against the task's obstacles: a rollout in which any
    /// link enters one has not done the task, whatever it reached.
    fn check_collisions(&mut self, machine: &Machine, task: &Task) {
        let r = &mut self.rollout;
        let mut first: Option<(f64, usize, usize)> = None;
        let mut deepest: f64 = 0.0;
        for k in 0..r.t.len() {
            machine.linkage.link_points(&r.q[k * r.joints..(k + 1) * r.joints], &mut self.points);
            r.link_count = self.points.len();
            r.links.extend_from_slice(&self.points);
            if let Some((depth, obstacle, link)) = deepest_contact(&self.points, &task.obstacles) {
                deepest = deepest.max(depth);
                first.get_or_insert((r.t[k], obstacle, link));
            }
        }
        if let Some((t, obstacle, link)) = first {
            r.collision =
                Some(Collision { t, obstacle: task.obstacles[obstacle].label().to_string(), link, depth: deepest });
            r.reached = false;
            r.time_to_goal = None;
        }
    }

    /// Fills in the tip path of the last rollout (kept out of the hot loop: only cost terms and
    /// outputs that need it ask for it).
    pub fn compute_tip_path(&mut self, machine: &Machine) {
        let r = &mut self.rollout;
        r.tip.clear();
        for k in 0..r.t.len() {
            let q = &r.q[k * r.joints..(k + 1) * r.joints];
            r.tip.push(machine.linkage.tip(q));
        }
    }
}

/// Fails where an actuator's force lies beyond the limits its model states.
fn check_force_limits(
    force: &[f64],
    limits: &[[f64; 2]],
    joints: &[crate::model::Joint],
    t: f64,
) -> Result<(), SimulationError> {
    for ((&f, &[least, greatest]), joint) in force.iter().zip(limits).zip(joints) {
        if !(least..=greatest).contains(&f) {
            return Err(SimulationError::ForceBeyondLimits { joint: joint.name.clone(), force: f, least, greatest, t });
        }
    }
    Ok(())
}

fn check_finite(state: &MachineState, joints: &[crate::model::Joint]) -> Result<(), SimulationError> {
    for (j, joint) in joints.iter().enumerate() {
        for (quantity, value) in [("position", state.q[j]), ("velocity", state.qd[j])] {
            if !value.is_finite() {
                return Err(SimulationError::NonFinite { quantity, joint: joint.name.clone(), t: state.t });
            }
        }
    }
    Ok(())
}
