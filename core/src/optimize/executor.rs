//! The executor: runs an optimizer's state machine until it finishes or the budget is spent.

use serde::{Deserialize, Serialize};

use super::{Observer, Problem, StepRecord};
use crate::rng::Rng;
use crate::traits::{Optimizer, Termination};

/// The result of one optimization.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// The best point ever evaluated.
    pub best_x: Vec<f64>,
    /// Its cost.
    pub best_f: f64,
    /// Cost evaluations used.
    pub evaluations: usize,
    /// Optimizer steps taken.
    pub steps: usize,
    /// Why it stopped.
    pub termination: Termination,
}

/// Minimizes `problem` with `optimizer` from `x0` (which the optimizer's `start` evaluates), telling `observer` about every step. Always
/// returns the best point ever evaluated, whatever the optimizer's own current point is.
pub fn minimize(
    optimizer: &mut dyn Optimizer,
    problem: &mut Problem<'_>,
    x0: &[f64],
    rng: &mut Rng,
    observer: &mut dyn Observer,
) -> Outcome {
    observer.on_start(problem.budget());
    optimizer.start(problem, x0, rng);
    let mut steps = 0;
    let termination = loop {
        if problem.interrupted() {
            break Termination::Interrupted;
        }
        if let Some(t) = optimizer.termination() {
            break t;
        }
        if problem.budget_spent() {
            break Termination::BudgetExhausted;
        }
        let before = problem.evaluations();
        let report = optimizer.step(problem, rng);
        steps += 1;
        let spent = problem.evaluations() - before;
        let record = StepRecord::from_report(
            steps,
            &report,
            optimizer.metrics(),
            problem.best().1,
            spent,
            problem.evaluations(),
        );
        observer.on_step(&record);
    };
    observer.on_end(&termination);
    let (best_x, best_f) = problem.best();
    // With a budget of 0 nothing was evaluated: the best point is the initial one.
    let best_x = if problem.evaluations() == 0 { x0.to_vec() } else { best_x.to_vec() };
    Outcome { best_x, best_f, evaluations: problem.evaluations(), steps, termination }
}
