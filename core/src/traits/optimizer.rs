//! `Optimizer`: a minimizer over the unit box, written as a state machine (`start`, `step`,
//! `termination`) that the executor in [`crate::optimize`] runs, argmin-style. Optimizers never
//! print and never touch files; the executor counts evaluations and enforces the budget.

use serde::{Deserialize, Serialize};

use crate::error::BuildError;
use crate::optimize::Problem;
use crate::rng::Rng;

/// Why an optimization stopped, as `result.json` spells it (`budget_exhausted`, `interrupted`,
/// or the optimizer's own rule).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(from = "String", into = "String")]
pub enum Termination {
    /// The optimizer's own stopping rule fired, by the name it gives it (simplex: `converged`;
    /// annealing: `steady_state`, `frozen`).
    Finished(String),
    /// The evaluation budget is spent.
    BudgetExhausted,
    /// The run was interrupted (Ctrl-C); the result is the best point so far.
    Interrupted,
}

impl Termination {
    /// The optimizer's own stopping rule called `rule`.
    pub fn finished(rule: &str) -> Self {
        Termination::Finished(rule.to_string())
    }
}

impl std::fmt::Display for Termination {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Termination::Finished(rule) => rule,
            Termination::BudgetExhausted => "budget_exhausted",
            Termination::Interrupted => "interrupted",
        })
    }
}

impl From<Termination> for String {
    fn from(t: Termination) -> String {
        t.to_string()
    }
}

impl From<String> for Termination {
    fn from(s: String) -> Termination {
        match s.as_str() {
            "budget_exhausted" => Termination::BudgetExhausted,
            "interrupted" => Termination::Interrupted,
            _ => Termination::Finished(s),
        }
    }
}

/// What one optimizer step did (one simplex iteration, one annealing temperature); the
/// optimizer's own figures (a temperature) go in [`Optimizer::metrics`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepReport {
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
///     fn start(&mut self, problem: &mut Problem<'_>, x0: &[f64], _rng: &mut Rng) {
///         problem.evaluate(x0);
///     }
///     fn step(&mut self, problem: &mut Problem<'_>, rng: &mut Rng) -> StepReport {
///         let x: Vec<f64> = (0..problem.dimension()).map(|_| rng.random::<f64>()).collect();
///         let current = problem.evaluate(&x);
///         StepReport { current, best: problem.best().1, accepted: 1, run: 0 }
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
    /// The plugin's `type` name; [`plugin!`](crate::plugin) writes it from the registered name.
    fn name(&self) -> &'static str;

    /// How results name the optimizer: its `type` name unless it wraps others
    /// (`restarts(4x annealing)`).
    fn label(&self) -> String {
        self.name().to_string()
    }

    /// Checks the values and builds the optimizer for a `dimension`-dimensional box.
    fn build(&self, dimension: usize) -> Result<Box<dyn Optimizer>, BuildError>;
}
