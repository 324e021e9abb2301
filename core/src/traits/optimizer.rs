//! `Optimizer`: a minimizer over the unit box, written as a state machine (`start`, `step`,
//! `termination`) that the executor in [`crate::optimize`] runs, argmin-style. Optimizers never
//! print and never touch files; the executor counts evaluations and enforces the budget.

use serde::{Deserialize, Serialize};

use crate::error::BuildError;
use crate::optimize::Problem;
use crate::rng::Rng;

/// Why an optimization stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// The optimizer's own convergence test passed (simplex: fatol and xatol).
    Converged,
    /// The best cost did not change beyond the tolerance over the configured number of steps.
    SteadyState,
    /// The temperature fell below its floor.
    Frozen,
    /// The evaluation budget is spent.
    BudgetExhausted,
    /// The run was interrupted (Ctrl-C); the result is the best point so far.
    Interrupted,
}

/// What one optimizer step did (one simplex iteration, one annealing temperature).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepReport {
    /// Temperature during the step, for optimizers that have one.
    pub temperature: Option<f64>,
    /// Cost of the current point at the end of the step.
    pub current: f64,
    /// Best cost this optimizer has seen.
    pub best: f64,
    /// Moves accepted in the step.
    pub accepted: usize,
    /// Which restart the step belongs to (0 without restarts).
    pub run: usize,
}

/// A minimizer over `[0, 1]^d`.
///
/// # Example
///
/// Random search as a state machine: `start` evaluates the initial point, each `step` one random
/// point; the executor owns the budget and the best point.
///
/// ```
/// use hexopt_core::Rng;
/// use hexopt_core::optimize::{History, Problem, minimize};
/// use hexopt_core::rng;
/// use hexopt_core::traits::{Optimizer, StepReport, Termination};
/// use rand::RngExt;
///
/// struct RandomSearch;
///
/// impl Optimizer for RandomSearch {
///     fn name(&self) -> &str {
///         "random_search"
///     }
///     fn start(&mut self, problem: &mut Problem<'_>, x0: &[f64], _rng: &mut Rng) {
///         problem.evaluate(x0);
///     }
///     fn step(&mut self, problem: &mut Problem<'_>, rng: &mut Rng) -> StepReport {
///         let x: Vec<f64> = (0..problem.dimension()).map(|_| rng.random::<f64>()).collect();
///         let current = problem.evaluate(&x);
///         StepReport { temperature: None, current, best: problem.best().1, accepted: 1, run: 0 }
///     }
///     fn termination(&self) -> Option<Termination> {
///         None
///     }
/// }
///
/// let mut f = |x: &[f64]| (x[0] - 0.3).powi(2);
/// let mut problem = Problem::new(&mut f, 1, 200);
/// let outcome = minimize(&mut RandomSearch, &mut problem, &[0.9], &mut rng::seeded(1), &mut History::default());
/// assert_eq!(outcome.evaluations, 200);
/// assert!(outcome.best_f < 0.01);
/// ```
pub trait Optimizer: Send {
    /// The plugin name, for results.
    fn name(&self) -> &str;

    /// Prepares a run from `x0`, evaluating it.
    fn start(&mut self, problem: &mut Problem<'_>, x0: &[f64], rng: &mut Rng);

    /// Does one step. Must return promptly once `problem.exhausted()`.
    fn step(&mut self, problem: &mut Problem<'_>, rng: &mut Rng) -> StepReport;

    /// `Some` once the optimizer has finished on its own.
    fn termination(&self) -> Option<Termination>;

    /// The optimizer's own metrics of its last step (annealing: σ of the accepted costs, the
    /// acceptance ratio; simplex: the operation), recorded in the history as they serialize.
    fn metrics(&self) -> Option<&dyn erased_serde::Serialize> {
        None
    }
}

/// Scenario configuration of an optimizer (`[optimizer]`).
#[typetag::serde(tag = "type")]
pub trait OptimizerConfig: std::fmt::Debug + Send + Sync {
    /// Checks the values and builds the optimizer for a `dimension`-dimensional box.
    fn build(&self, dimension: usize) -> Result<Box<dyn Optimizer>, BuildError>;
}
