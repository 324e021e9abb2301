//! One optimization of a scenario, from its initial point, and its `result.json` record.

use std::cell::RefCell;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::checkpoint::EvaluationLog;
use super::objective::{RunObjective, Workers};
use crate::error::HexoptError;
use crate::evaluate::{Evaluation, Evaluator};
use crate::optimize::{History, Observer, Observers, Outcome, Problem, StepRecord, minimize};
use crate::rng;
use crate::scenario::Scenario;
use crate::simulate::Rollout;
use crate::traits::{LimitBracket, Termination};

/// Overrides of a scenario's run settings from the command line.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions {
    /// Replaces the scenario's seed.
    pub seed: Option<u64>,
    /// Replaces the scenario's evaluation budget.
    pub budget: Option<usize>,
    /// Threads that evaluate a batch of points (a population method's generation); 0 or 1: the
    /// calling thread alone. The result is the same with any number.
    pub threads: usize,
}

impl RunOptions {
    /// The seed a run of `scenario` uses: the override, or the scenario's.
    pub fn seed_for(&self, scenario: &Scenario) -> u64 {
        self.seed.unwrap_or(scenario.file.seed)
    }

    /// The evaluation budget a run of `scenario` uses: the override, or the scenario's.
    pub fn budget_for(&self, scenario: &Scenario) -> usize {
        self.budget.unwrap_or(scenario.file.budget)
    }
}

/// `result.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Scenario name.
    pub scenario: String,
    /// The optimizer's name.
    pub optimizer: String,
    /// The seed used.
    pub seed: u64,
    /// The evaluation budget.
    pub budget: usize,
    /// Cost evaluations used.
    pub evaluations: usize,
    /// Wall-clock time of the optimization, s.
    pub wall_s: f64,
    /// Why the optimizer stopped.
    pub termination: Termination,
    /// Evaluations whose simulation failed, and the last reason.
    pub failed_evaluations: usize,
    /// The reason of the last failed evaluation.
    pub last_failure: Option<String>,
    /// Names of the search vector's coordinates.
    pub coordinates: Vec<String>,
    /// The unoptimized initial point.
    pub initial: Evaluation,
    /// The best point found.
    pub best: Evaluation,
    /// Commanding the goal at once, with no knots (each segment's goal in turn).
    pub direct: Evaluation,
    /// The task's operator strategy (`[task.operator]`), where it has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub operator: Option<Evaluation>,
    /// One record per optimizer step.
    pub history: Vec<StepRecord>,
    /// The task's time-optimal limit, where it was computed (`hexopt run --bound`): a proven
    /// lower bound and a time a command program achieves.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_optimal: Option<LimitBracket>,
}

/// A finished optimization: the record, the optimizer's outcome and the rollouts of the best,
/// initial and direct motions (each simulated once, for the record and the output files).
pub struct RunOutput {
    /// What `result.json` holds.
    pub result: RunResult,
    /// The optimizer's outcome.
    pub outcome: Outcome,
    /// The rollouts, by name (`best`, `initial`, `direct`), or why one failed.
    pub rollouts: Vec<(&'static str, Result<Rollout, String>)>,
}

/// How a run is steered from outside it.
#[derive(Default)]
pub struct RunControl<'a> {
    /// Set (by a Ctrl-C handler) to end the run early with the best point so far.
    pub stop: Option<&'a AtomicBool>,
    /// The checkpoint: replayed first where it has entries, then appended to.
    pub log: Option<&'a mut EvaluationLog>,
}

/// Optimizes `scenario` from its initial point. `observer` sees every step (a progress bar).
pub fn optimize(
    scenario: &Scenario,
    options: RunOptions,
    observer: &mut dyn Observer,
) -> Result<RunOutput, HexoptError> {
    optimize_with(scenario, options, observer, RunControl::default())
}

/// `optimize`, stoppable from outside and checkpointed to (and resumed from) an evaluation log.
/// A resumed run ends with the result the uninterrupted run would have had.
pub fn optimize_with(
    scenario: &Scenario,
    options: RunOptions,
    observer: &mut dyn Observer,
    control: RunControl<'_>,
) -> Result<RunOutput, HexoptError> {
    let (seed, budget) = (options.seed_for(scenario), options.budget_for(scenario));
    let mut optimizer = scenario.optimizer()?;
    let evaluator = scenario.evaluator()?;
    let x0 = evaluator.search().initial_point();
    let dimension = x0.len();
    let mut history = History::default();
    let clock = Instant::now();
    let halt = AtomicBool::new(false);
    let workers = Workers::for_scenario(scenario, options.threads)?;
    let objective =
        RefCell::new(RunObjective::new(evaluator, workers, control.log, control.stop, &halt, &scenario.path));
    let outcome = {
        let mut single = |x: &[f64]| objective.borrow_mut().cost(x);
        let mut batch = |points: &[Vec<f64>]| objective.borrow_mut().costs(points);
        let mut problem = Problem::new(&mut single, dimension, budget).with_stop(&halt).with_batch(&mut batch);
        let mut rng = rng::seeded(seed);
        let mut observers = Observers(vec![&mut history, observer]);
        minimize(optimizer.as_mut(), &mut problem, &x0, &mut rng, &mut observers)
    };
    let (mut evaluator, log, trouble) = objective.into_inner().finish();
    if let Some(log) = log {
        log.flush()?;
    }
    if let Some(e) = trouble {
        return Err(e);
    }
    let wall_s = clock.elapsed().as_secs_f64();
    let (failed_evaluations, last_failure) = {
        let (n, last) = evaluator.failures();
        (n, last.map(str::to_string))
    };
    let Motions { initial, best, direct, operator, rollouts } = evaluate_motions(&mut evaluator, &x0, &outcome.best_x);
    let result = RunResult {
        scenario: scenario.name().to_string(),
        optimizer: scenario.file.optimizer.label(),
        seed,
        budget,
        evaluations: outcome.evaluations,
        wall_s,
        termination: outcome.termination.clone(),
        failed_evaluations,
        last_failure,
        coordinates: evaluator.search().coordinate_names(),
        initial,
        best,
        direct,
        operator,
        history: history.records,
        time_optimal: None,
    };
    Ok(RunOutput { result, outcome, rollouts })
}

/// The motions a run reports, each evaluated with its rollout.
pub struct Motions {
    /// The search's initial point.
    pub initial: Evaluation,
    /// The best point.
    pub best: Evaluation,
    /// The goal commanded at once.
    pub direct: Evaluation,
    /// The operator's strategy, where the task has one.
    pub operator: Option<Evaluation>,
    /// Their rollouts by name (`best`, `initial`, `direct`, `operator`), best first.
    pub rollouts: Vec<(&'static str, Result<Rollout, String>)>,
}

/// Evaluates the initial point `x0`, the best point `best` and the direct and operator commands
/// with their rollouts.
pub fn evaluate_motions(evaluator: &mut Evaluator, x0: &[f64], best: &[f64]) -> Motions {
    let (initial, initial_rollout) = evaluator.evaluate_with_rollout(Some(x0));
    let (best, best_rollout) = evaluator.evaluate_with_rollout(Some(best));
    let (direct, direct_rollout) = evaluator.evaluate_with_rollout(None);
    let operator = evaluator.evaluate_operator_with_rollout();
    let mut rollouts = vec![("best", best_rollout), ("initial", initial_rollout), ("direct", direct_rollout)];
    let operator = operator.map(|(evaluation, rollout)| {
        rollouts.push(("operator", rollout));
        evaluation
    });
    Motions { initial, best, direct, operator, rollouts }
}

/// Simulates again the motions `result` reports, through `scenario` (the run's resolved
/// scenario), and checks that each evaluates to the same cost, bit for bit: a result directory
/// whose scenario or tables have changed since the run is an error, not a quietly different
/// report.
pub fn replay_motions(scenario: &Scenario, result: &RunResult) -> Result<Motions, HexoptError> {
    let mut evaluator = scenario.evaluator()?;
    let x0 = evaluator.search().initial_point();
    let motions = evaluate_motions(&mut evaluator, &x0, &result.best.vector);
    let pairs = [
        ("initial", Some(&motions.initial), Some(&result.initial)),
        ("best", Some(&motions.best), Some(&result.best)),
        ("direct", Some(&motions.direct), Some(&result.direct)),
        ("operator", motions.operator.as_ref(), result.operator.as_ref()),
    ];
    for (name, now, then) in pairs {
        let same = match (now, then) {
            (Some(a), Some(b)) => a.cost.to_bits() == b.cost.to_bits() && a.vector == b.vector,
            (None, None) => true,
            _ => false,
        };
        if !same {
            return Err(HexoptError::Output {
                what: "result.json".into(),
                message: format!(
                    "its {name} motion no longer evaluates as recorded (cost {} then, {} now): the scenario, its \
                     tables or hexopt changed since the run; run it again",
                    then.map_or("none".into(), |e| e.cost.to_string()),
                    now.map_or("none".into(), |e| e.cost.to_string())
                ),
            });
        }
    }
    Ok(motions)
}
