//! From a search vector to a cost: decode, simulate, and sum the weighted cost terms
//! C = Σ λ·term (proposal Eq. 10). A failed simulation costs the scenario's `failure_cost` and is
//! counted with its reason; it never stops the optimization.

use std::collections::BTreeMap;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::error::SimulationError;
use crate::model::{Collision, Task};
use crate::simulate::{Machine, Rollout, Simulator, direct_program, operator_program};
use crate::traits::{CommandProgram, CostContext, CostTerm, SearchSpace};

/// One cost term as the cost function holds it: its name, its weight λ and the term.
pub struct Weighted {
    /// The term's plugin name, as `result.json` lists it.
    pub name: &'static str,
    /// The weight λ.
    pub weight: f64,
    /// The term.
    pub term: Box<dyn CostTerm>,
}

/// The weighted cost terms of a scenario.
pub struct CostFunction {
    terms: Vec<Weighted>,
}

impl CostFunction {
    /// Terms with their names and weights λ.
    pub fn new(terms: Vec<Weighted>) -> Self {
        CostFunction { terms }
    }

    /// Σ λ·term for a rollout.
    pub fn total(&self, rollout: &Rollout, ctx: &CostContext<'_>) -> f64 {
        self.terms.iter().map(|t| t.weight * t.term.evaluate(rollout, ctx)).sum()
    }

    /// Each term's unweighted value, by name; a name used twice gets `#2`, `#3`, … in order.
    pub fn terms(&self, rollout: &Rollout, ctx: &CostContext<'_>) -> BTreeMap<String, f64> {
        let mut values = BTreeMap::new();
        for t in &self.terms {
            let mut name = t.name.to_string();
            let mut k = 1;
            while values.contains_key(&name) {
                k += 1;
                name = format!("{}#{k}", t.name);
            }
            values.insert(name, t.term.evaluate(rollout, ctx));
        }
        values
    }
}

/// What one evaluation found, as `result.json` records it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// The total cost Σ λ·term.
    pub cost: f64,
    /// Time to goal, s (the horizon when the goal was not reached).
    pub time_s: f64,
    /// Whether the goal was reached.
    pub reached: bool,
    /// The search vector (unit box); empty for the direct command.
    pub vector: Vec<f64>,
    /// Unweighted value of each cost term.
    pub terms: BTreeMap<String, f64>,
    /// Why the simulation failed, when it did.
    pub failure: Option<String>,
    /// The first contact with an obstacle of the task, when a link entered one.
    pub collision: Option<Collision>,
    /// What the machine spent, where its actuator model reports it: `engine_energy_kJ` (the
    /// engine's power integrated up to the goal), `fuel_g` (at [`SPECIFIC_FUEL_CONSUMPTION`])
    /// and the peak of each pressure channel (`peak_<channel>`).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub machine: BTreeMap<String, f64>,
}

/// The diesel engine's specific fuel consumption the reports convert engine energy at, g/kWh (a
/// typical figure for a modern excavator engine near its rated point).
pub const SPECIFIC_FUEL_CONSUMPTION: f64 = 220.0;

/// The machine figures of `rollout` (see [`Evaluation::machine`]), up to the time to goal.
fn machine_figures(rollout: &Rollout) -> BTreeMap<String, f64> {
    let mut figures = BTreeMap::new();
    let end = rollout.time_to_goal.unwrap_or(f64::INFINITY);
    let within = |k: usize| rollout.t[k] <= end;
    if rollout.channels.power && rollout.power.len() == rollout.len() {
        let joules: f64 = (1..rollout.len())
            .filter(|&k| within(k))
            .map(|k| 0.5 * (rollout.power[k] + rollout.power[k - 1]) * (rollout.t[k] - rollout.t[k - 1]))
            .sum();
        figures.insert("engine_energy_kJ".to_string(), joules / 1e3);
        figures.insert("fuel_g".to_string(), joules / 3.6e6 * SPECIFIC_FUEL_CONSUMPTION);
    }
    let width = rollout.extra_names.len();
    for (c, name) in rollout.extra_names.iter().enumerate().filter(|(_, n)| n.contains("pressure")) {
        let peak = (0..rollout.len()).filter(|&k| within(k)).map(|k| rollout.extras[k * width + c]).fold(0.0, f64::max);
        figures.insert(format!("peak_{name}"), peak);
    }
    figures
}

/// Evaluates search vectors of one scenario, reusing its buffers.
pub struct Evaluator {
    machine: Machine,
    search: Arc<dyn SearchSpace>,
    costs: CostFunction,
    task: Task,
    simulator: Simulator,
    failure_cost: f64,
    failures: usize,
    last_failure: Option<String>,
}

impl Evaluator {
    /// An evaluator for the given parts; `dt` is the simulation step.
    pub fn new(
        machine: Machine,
        search: Arc<dyn SearchSpace>,
        costs: CostFunction,
        task: Task,
        dt: f64,
        failure_cost: f64,
    ) -> Self {
        let simulator = Simulator::new(machine.joint_count(), dt);
        Evaluator { machine, search, costs, task, simulator, failure_cost, failures: 0, last_failure: None }
    }

    /// The search space.
    pub fn search(&self) -> &dyn SearchSpace {
        self.search.as_ref()
    }

    /// The machine model.
    pub fn machine(&self) -> &Machine {
        &self.machine
    }

    fn cost_context(&self) -> CostContext<'_> {
        CostContext { linkage: self.machine.linkage.as_ref(), task: &self.task }
    }

    /// The cost of search vector `v`: the fast path the optimizers call.
    pub fn cost(&mut self, v: &[f64]) -> f64 {
        match self.simulate(v) {
            Ok(()) => {
                let ctx = self.cost_context();
                let cost = self.costs.total(self.simulator.rollout(), &ctx);
                if cost.is_finite() { cost } else { self.fail(format!("cost is {cost}")) }
            }
            Err(e) => self.fail(e.to_string()),
        }
    }

    /// The full record of search vector `v`, with each term.
    pub fn evaluate(&mut self, v: &[f64]) -> Evaluation {
        let outcome = self.simulate(v);
        self.record(v.to_vec(), outcome)
    }

    /// The full record of commanding the goal at once (no knots): the baseline.
    pub fn evaluate_direct(&mut self) -> Evaluation {
        let outcome = self.simulate_direct();
        self.record(Vec::new(), outcome)
    }

    /// The full record of the task's operator strategy, with its rollout (tip path included),
    /// or `None` when the task has none.
    pub fn evaluate_operator_with_rollout(&mut self) -> Option<(Evaluation, Result<Rollout, String>)> {
        let mut program = operator_program(&self.task)?;
        let outcome = self.simulator.run(&mut self.machine, program.as_mut(), &self.task).map(|_| ());
        Some(self.finish(Vec::new(), outcome))
    }

    /// The full record of search vector `v`, or of the direct command for `None`, with its
    /// rollout (tip path included), or the reason the simulation failed.
    pub fn evaluate_with_rollout(&mut self, v: Option<&[f64]>) -> (Evaluation, Result<Rollout, String>) {
        let outcome = if let Some(v) = v { self.simulate(v) } else { self.simulate_direct() };
        self.finish(v.map(<[f64]>::to_vec).unwrap_or_default(), outcome)
    }

    /// The record of the rollout just simulated, with the rollout (tip path included).
    fn finish(
        &mut self,
        vector: Vec<f64>,
        outcome: Result<(), SimulationError>,
    ) -> (Evaluation, Result<Rollout, String>) {
        let rollout = match &outcome {
            Ok(()) => {
                self.simulator.compute_tip_path(&self.machine);
                Ok(self.simulator.rollout().clone())
            }
            Err(e) => Err(e.to_string()),
        };
        (self.record(vector, outcome), rollout)
    }

    /// Simulates `v` and returns its rollout, tip path included.
    pub fn rollout(&mut self, v: Option<&[f64]>) -> Result<&Rollout, SimulationError> {
        if let Some(v) = v {
            self.simulate(v)?;
        } else {
            self.simulate_direct()?;
        }
        self.simulator.compute_tip_path(&self.machine);
        Ok(self.simulator.rollout())
    }

    /// Failed evaluations so far, and the reason of the last one.
    pub fn failures(&self) -> (usize, Option<&str>) {
        (self.failures, self.last_failure.as_deref())
    }

    fn simulate_direct(&mut self) -> Result<(), SimulationError> {
        let mut program = direct_program(&self.task);
        self.simulator.run(&mut self.machine, program.as_mut(), &self.task)?;
        Ok(())
    }

    fn simulate(&mut self, v: &[f64]) -> Result<(), SimulationError> {
        let mut program: Box<dyn CommandProgram> = self.search.decode(v, self.machine.linkage.as_ref())?;
        self.simulator.run(&mut self.machine, program.as_mut(), &self.task)?;
        Ok(())
    }

    fn record(&mut self, vector: Vec<f64>, outcome: Result<(), SimulationError>) -> Evaluation {
        match outcome {
            Ok(()) => {
                let rollout = self.simulator.rollout();
                let ctx = self.cost_context();
                Evaluation {
                    cost: self.costs.total(rollout, &ctx),
                    time_s: rollout.time_to_goal.unwrap_or(rollout.horizon),
                    reached: rollout.reached,
                    vector,
                    terms: self.costs.terms(rollout, &ctx),
                    failure: None,
                    collision: rollout.collision.clone(),
                    machine: machine_figures(rollout),
                }
            }
            Err(e) => {
                let reason = e.to_string();
                let cost = self.fail(reason.clone());
                Evaluation {
                    cost,
                    time_s: self.task.horizon,
                    reached: false,
                    vector,
                    terms: BTreeMap::new(),
                    failure: Some(reason),
                    collision: None,
                    machine: BTreeMap::new(),
                }
            }
        }
    }

    /// Counts a failed evaluation that was not simulated here (a resumed run's log replays it).
    pub fn note_failure(&mut self, reason: String) {
        self.fail(reason);
    }

    fn fail(&mut self, reason: String) -> f64 {
        self.failures += 1;
        self.last_failure = Some(reason);
        self.failure_cost
    }
}
