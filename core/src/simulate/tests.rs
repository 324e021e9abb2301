//! The simulation loop and the evaluator on a one-joint machine whose motion is known exactly.

use std::sync::Arc;

use nalgebra::Point3;

use crate::error::SimulationError;
use crate::evaluate::{CostFunction, Evaluator, Weighted};
use crate::model::{Joint, JointKind, MachineState, Task};
use crate::simulate::{GoalProgram, Machine, Simulator};
use crate::traits::{
    ActuatorModel, ActuatorOutput, ActuatorStep, CommandKind, CommandProgram, Controller, CostContext, CostTerm,
    LinkageModel, SearchSpace, StepResult,
};

struct Slider(Vec<Joint>);
impl LinkageModel for Slider {
    fn joints(&self) -> &[Joint] {
        &self.0
    }
    fn tip(&self, q: &[f64]) -> Point3<f64> {
        Point3::new(q[0], 0.0, 0.0)
    }
    fn link_points(&self, q: &[f64], out: &mut Vec<Point3<f64>>) {
        out.clear();
        out.push(Point3::origin());
        out.push(self.tip(q));
    }
}

/// Moves toward its target at `speed`; or, when `speed` is NaN, breaks.
struct ConstantSpeed {
    speed: f64,
}
impl ActuatorModel for ConstantSpeed {
    fn command_kind(&self) -> CommandKind {
        CommandKind::PositionTarget
    }
    fn reset(&mut self, _state: &MachineState) {}
    fn step(&mut self, input: &ActuatorStep<'_>, state: &mut MachineState, _: &mut ActuatorOutput<'_>) -> StepResult {
        if self.speed.is_nan() {
            state.q[0] = f64::NAN;
            return Ok(());
        }
        let step = (input.commands[0] - state.q[0]).clamp(-self.speed * input.dt, self.speed * input.dt);
        state.q[0] += step;
        state.qd[0] = step / input.dt;
        Ok(())
    }
}

struct PassThrough;
impl Controller for PassThrough {
    fn command_kind(&self) -> CommandKind {
        CommandKind::PositionTarget
    }
    fn reset(&mut self) {}
    fn command(&mut self, target: &[f64], _state: &MachineState, _dt: f64, out: &mut [f64]) {
        out.copy_from_slice(target);
    }
}

struct NoSearch;
impl SearchSpace for NoSearch {
    fn dimension(&self) -> usize {
        0
    }
    fn coordinate_names(&self) -> Vec<String> {
        Vec::new()
    }
    fn initial_point(&self) -> Vec<f64> {
        Vec::new()
    }
    fn decode(&self, _v: &[f64], _linkage: &dyn LinkageModel) -> Result<Box<dyn CommandProgram>, SimulationError> {
        Ok(Box::new(GoalProgram::new(&[1.0])))
    }
}

struct TimeTerm;
impl CostTerm for TimeTerm {
    fn evaluate(&self, rollout: &crate::simulate::Rollout, _ctx: &CostContext<'_>) -> f64 {
        rollout.time_to_goal.unwrap_or(rollout.horizon)
    }
}

fn machine(speed: f64) -> Machine {
    let joint = Joint { name: "x".into(), kind: JointKind::Prismatic, min: -5.0, max: 5.0 };
    Machine::new(Arc::new(Slider(vec![joint])), Box::new(ConstantSpeed { speed }), Box::new(PassThrough)).unwrap()
}

/// Reached as soon as the slider is within 0.1 m of 1 m, at any speed, with no hold.
fn task() -> Task {
    Task {
        start: vec![0.0],
        goal: vec![1.0],
        goal_tolerance: vec![0.1],
        velocity_tolerance: vec![f64::INFINITY],
        settle_time: 0.0,
        horizon: 5.0,
        obstacles: Vec::new(),
        segments: Vec::new(),
        operator: None,
    }
}

/// A mass on a spring and damper pulled toward its target: q̈ = ω²(target − q) − 2ζω·q̇,
/// underdamped, so it flies through the goal before it settles (semi-implicit Euler).
struct Spring {
    omega: f64,
    zeta: f64,
}
impl ActuatorModel for Spring {
    fn command_kind(&self) -> CommandKind {
        CommandKind::PositionTarget
    }
    fn reset(&mut self, _state: &MachineState) {}
    fn step(&mut self, input: &ActuatorStep<'_>, state: &mut MachineState, _: &mut ActuatorOutput<'_>) -> StepResult {
        let accel = self.omega.powi(2) * (input.commands[0] - state.q[0]) - 2.0 * self.zeta * self.omega * state.qd[0];
        state.qd[0] += accel * input.dt;
        state.q[0] += state.qd[0] * input.dt;
        Ok(())
    }
}

proptest::proptest! {
    #[test]
    fn reached_means_at_rest_at_the_goal_for_the_settle_time(
        zeta in 0.05f64..0.9, omega in 2.0f64..8.0, dt in 0.002f64..0.02, hold in 0.0f64..0.8,
    ) {
        let joint = Joint { name: "x".into(), kind: JointKind::Prismatic, min: -5.0, max: 5.0 };
        let mut machine =
            Machine::new(Arc::new(Slider(vec![joint])), Box::new(Spring { omega, zeta }), Box::new(PassThrough)).unwrap();
        // Long enough for the slowest of them to ring down below the velocity tolerance: the
        // envelope ω·e^(−ζωt) falls to 0.05 after ln(ω/0.05)/(ζω) (37 s for ζ = 0.05, ω = 2).
        let horizon = 10.0 + 2.0 * (omega / 0.05).ln() / (zeta * omega);
        let task = Task { velocity_tolerance: vec![0.05], settle_time: hold, horizon, ..task() };
        let mut sim = Simulator::new(1, dt);
        let r = sim.run(&mut machine, &mut GoalProgram::new(&[1.0]), &task).unwrap();
        proptest::prop_assert!(r.reached);
        let t0 = r.time_to_goal.unwrap();
        let inside = |k: usize| (r.q[k] - 1.0).abs() <= 0.1 && r.qd[k].abs() <= 0.05;
        // Every sample from the time to goal on is at rest at the goal, for at least the hold ...
        let first = r.t.iter().position(|&t| t >= t0).unwrap();
        proptest::prop_assert!((first..r.len()).all(inside), "left the goal after {t0} s");
        proptest::prop_assert!(r.t[r.len() - 1] - t0 >= hold - 1e-9);
        // ... and the sample before it was not (the time to goal is where it settled).
        proptest::prop_assert!(first == 0 || !inside(first - 1));
        proptest::prop_assert!(first == 0 || t0 > r.t[first - 1] - 1e-12);
    }
}

#[test]
fn a_machine_flying_through_the_goal_has_not_reached_it() {
    let joint = Joint { name: "x".into(), kind: JointKind::Prismatic, min: -5.0, max: 5.0 };
    let spring = Spring { omega: 4.0, zeta: 0.1 };
    let mut machine = Machine::new(Arc::new(Slider(vec![joint])), Box::new(spring), Box::new(PassThrough)).unwrap();
    let at_rest = Task { velocity_tolerance: vec![0.05], settle_time: 0.5, horizon: 30.0, ..task() };
    let mut sim = Simulator::new(1, 0.005);
    let r = sim.run(&mut machine, &mut GoalProgram::new(&[1.0]), &at_rest).unwrap();
    let first_pass = r.q.iter().position(|&q| q >= 0.9).unwrap();
    let t = r.time_to_goal.unwrap();
    assert!(t > r.t[first_pass] + 1.0, "settled at {t} s, first passed at {} s", r.t[first_pass]);
    assert!(r.q.iter().any(|&q| q > 1.1), "it overshoots the tolerance");
}

#[test]
fn the_time_to_goal_is_interpolated_inside_the_last_step() {
    // At 1 m/s the tolerance (0.1 m) is crossed at t = 0.9 s exactly, between samples.
    for dt in [0.25, 0.07, 0.01] {
        let mut sim = Simulator::new(1, dt);
        let rollout = sim.run(&mut machine(1.0), &mut GoalProgram::new(&[1.0]), &task()).unwrap();
        assert!(rollout.reached);
        let t = rollout.time_to_goal.unwrap();
        assert!((t - 0.9).abs() < 1e-9, "dt {dt}: {t}");
        assert_eq!(rollout.t.len(), rollout.q.len());
    }
}

#[test]
fn a_rollout_that_does_not_reach_the_goal_stops_at_the_horizon() {
    let mut sim = Simulator::new(1, 0.01);
    let rollout = sim.run(&mut machine(0.1), &mut GoalProgram::new(&[1.0]), &task()).unwrap();
    assert!(!rollout.reached && rollout.time_to_goal.is_none());
    assert!((rollout.t.last().unwrap() - 5.0).abs() < 1e-9);
    // Ends at 0.5 m, 0.4 m outside the tolerance.
    assert!((rollout.final_goal_excess - 0.4).abs() < 1e-9, "{}", rollout.final_goal_excess);
}

#[test]
fn a_non_finite_state_stops_the_rollout_with_a_reason() {
    let mut sim = Simulator::new(1, 0.01);
    let error = sim.run(&mut machine(f64::NAN), &mut GoalProgram::new(&[1.0]), &task()).err().unwrap();
    assert!(matches!(error, SimulationError::NonFinite { quantity: "position", .. }), "{error}");
    assert!(error.to_string().contains("joint `x`"));
}

/// Moves at 1 m/s, reporting a force that grows 1 kN each step, and states that it can exert at
/// most `most` N either way.
struct Pushing {
    most: f64,
    pushed: f64,
}
impl ActuatorModel for Pushing {
    fn command_kind(&self) -> CommandKind {
        CommandKind::PositionTarget
    }
    fn channels(&self) -> crate::traits::ActuatorChannels {
        crate::traits::ActuatorChannels { force: true, ..Default::default() }
    }
    fn force_limits(&self) -> Option<Vec<[f64; 2]>> {
        Some(vec![[-self.most, self.most]])
    }
    fn reset(&mut self, _state: &MachineState) {
        self.pushed = 0.0;
    }
    fn step(&mut self, input: &ActuatorStep<'_>, state: &mut MachineState, out: &mut ActuatorOutput<'_>) -> StepResult {
        self.pushed += 1.0e3;
        out.force[0] = self.pushed;
        state.qd[0] = 1.0;
        state.q[0] += input.dt;
        Ok(())
    }
}

#[test]
fn a_force_beyond_what_the_model_says_its_actuator_exerts_fails_the_rollout_with_a_reason() {
    let joint = Joint { name: "x".into(), kind: JointKind::Prismatic, min: -5.0, max: 5.0 };
    let run = |most: f64| {
        let model = Pushing { most, pushed: 0.0 };
        let mut machine = Machine::new(Arc::new(Slider(vec![joint.clone()])), Box::new(model), Box::new(PassThrough));
        Simulator::new(1, 0.01).run(machine.as_mut().unwrap(), &mut GoalProgram::new(&[1.0]), &task()).cloned()
    };
    // 0.9 s to the goal, 90 steps, 90 kN at most: within 100 kN the rollout reaches it ...
    assert!(run(1.0e5).unwrap().reached);
    // ... within 50 kN it fails at the 51st step, naming the joint and the limits.
    let error = run(5.0e4).err().unwrap();
    assert!(matches!(error, SimulationError::ForceBeyondLimits { t, .. } if (t - 0.51).abs() < 1e-9), "{error}");
    assert!(error.to_string().contains("the x actuator's force 5.1000e4"), "{error}");
}

#[test]
fn a_failed_evaluation_costs_the_failure_cost_and_is_counted() {
    let costs = CostFunction::new(vec![Weighted { name: "time", weight: 1.0, term: Box::new(TimeTerm) }]);
    let mut evaluator = Evaluator::new(machine(f64::NAN), Arc::new(NoSearch), costs, task(), 0.01, 123.0);
    assert_eq!(evaluator.cost(&[]), 123.0);
    let e = evaluator.evaluate(&[]);
    assert_eq!(e.cost, 123.0);
    assert!(e.failure.unwrap().contains("non-finite position"));
    assert_eq!(evaluator.failures().0, 2);
    let costs = CostFunction::new(vec![Weighted { name: "time", weight: 2.0, term: Box::new(TimeTerm) }]);
    let mut healthy = Evaluator::new(machine(1.0), Arc::new(NoSearch), costs, task(), 0.01, 123.0);
    assert!((healthy.cost(&[]) - 1.8).abs() < 1e-9, "weights multiply the terms");
}

#[test]
fn a_controller_and_actuator_of_different_command_kinds_are_refused() {
    struct SpoolController;
    impl Controller for SpoolController {
        fn command_kind(&self) -> CommandKind {
            CommandKind::Spool
        }
        fn reset(&mut self) {}
        fn command(&mut self, _t: &[f64], _s: &MachineState, _dt: f64, _out: &mut [f64]) {}
    }
    let joint = Joint { name: "x".into(), kind: JointKind::Prismatic, min: -5.0, max: 5.0 };
    let error =
        Machine::new(Arc::new(Slider(vec![joint])), Box::new(ConstantSpeed { speed: 1.0 }), Box::new(SpoolController))
            .err()
            .unwrap();
    assert_eq!(error.key, "machine.controller");
    assert!(error.message.contains("Spool commands") && error.message.contains("PositionTarget"), "{}", error.message);
}
