//! The problem wrapper: every evaluation goes through it, so it counts them, enforces the
//! budget and remembers the best point ever seen (optimizers need not).

use std::sync::atomic::{AtomicBool, Ordering};

/// The costs of a batch of points, in their order.
pub type BatchCost<'a> = dyn FnMut(&[Vec<f64>]) -> Vec<f64> + 'a;

/// A cost function over the unit box with an evaluation budget.
pub struct Problem<'a> {
    objective: &'a mut dyn FnMut(&[f64]) -> f64,
    batch: Option<&'a mut BatchCost<'a>>,
    stop: Option<&'a AtomicBool>,
    dimension: usize,
    budget: usize,
    local_limit: Option<usize>,
    evaluations: usize,
    best_x: Vec<f64>,
    best_f: f64,
    run_best_x: Vec<f64>,
    run_best_f: f64,
}

impl<'a> Problem<'a> {
    /// Wraps `objective` on `[0, 1]^dimension` with at most `budget` evaluations.
    pub fn new(objective: &'a mut dyn FnMut(&[f64]) -> f64, dimension: usize, budget: usize) -> Self {
        Problem {
            objective,
            batch: None,
            stop: None,
            dimension,
            budget,
            local_limit: None,
            evaluations: 0,
            best_x: vec![0.5; dimension],
            best_f: f64::INFINITY,
            run_best_x: vec![0.5; dimension],
            run_best_f: f64::INFINITY,
        }
    }

    /// Stops the problem when `stop` is set (by a signal handler): from then on it evaluates
    /// nothing more, as if the budget were spent, and the executor ends the run as interrupted.
    pub fn with_stop(mut self, stop: &'a AtomicBool) -> Self {
        self.stop = Some(stop);
        self
    }

    /// Evaluates batches with `batch` (the same costs as `objective` point by point, computed as
    /// it likes: on several threads).
    pub fn with_batch(mut self, batch: &'a mut BatchCost<'a>) -> Self {
        self.batch = Some(batch);
        self
    }

    /// True once the stop flag is set.
    pub fn interrupted(&self) -> bool {
        self.stop.is_some_and(|s| s.load(Ordering::Relaxed))
    }

    /// The number of coordinates.
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// Evaluates the cost at `x` (each coordinate clamped into [0, 1]). A NaN cost counts as
    /// +∞, so that no comparison is ever undefined. The budget is a hard limit: once it is spent
    /// the objective is not called again and every further point costs +∞ (and is not counted),
    /// whatever the optimizer asks for in the middle of its step.
    pub fn evaluate(&mut self, x: &[f64]) -> f64 {
        debug_assert_eq!(x.len(), self.dimension);
        if self.budget_spent() || self.interrupted() {
            return f64::INFINITY;
        }
        let f = (self.objective)(x);
        self.account(x, f)
    }

    /// Counts an evaluation of `x` that cost `f`, and keeps the best point; returns the cost
    /// (NaN as +∞).
    fn account(&mut self, x: &[f64], f: f64) -> f64 {
        self.evaluations += 1;
        let f = if f.is_nan() { f64::INFINITY } else { f };
        if f < self.run_best_f {
            self.run_best_f = f;
            self.run_best_x.clear();
            self.run_best_x.extend(x.iter().map(|v| v.clamp(0.0, 1.0)));
            if f < self.best_f {
                self.best_f = f;
                self.best_x.clone_from(&self.run_best_x);
            }
        }
        f
    }

    /// Evaluates a batch of points, one generation of a population method (argmin's
    /// `bulk_cost`), in order: the same costs, budget accounting and best point as evaluating
    /// them one by one.
    /// With a batch evaluator ([`Problem::with_batch`]) the points within the budget go to it at
    /// once.
    pub fn evaluate_batch(&mut self, points: &[Vec<f64>]) -> Vec<f64> {
        if self.batch.is_none() {
            return points.iter().map(|x| self.evaluate(x)).collect();
        }
        let n = if self.budget_spent() || self.interrupted() {
            0
        } else {
            points.len().min(self.budget - self.evaluations)
        };
        let costs = self.batch.as_mut().map_or_else(Vec::new, |batch| batch(&points[..n]));
        let mut out: Vec<f64> = points[..n].iter().zip(costs).map(|(x, f)| self.account(x, f)).collect();
        out.resize(points.len(), f64::INFINITY);
        out
    }

    /// Evaluations so far.
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// The evaluation budget.
    pub fn budget(&self) -> usize {
        self.budget
    }

    /// Evaluations left in the budget.
    pub fn remaining(&self) -> usize {
        self.budget.saturating_sub(self.evaluations)
    }

    /// True once the budget, or the local limit a wrapping optimizer set, is spent: an
    /// optimizer stops its step when it sees this.
    pub fn exhausted(&self) -> bool {
        self.budget_spent() || self.interrupted() || self.local_limit.is_some_and(|limit| self.evaluations >= limit)
    }

    /// True once the whole budget is spent.
    pub fn budget_spent(&self) -> bool {
        self.evaluations >= self.budget
    }

    /// Sets a limit on the evaluation count (total, not additional) below the budget, for
    /// wrappers that share the budget out (restarts, a final polish); returns the previous one
    /// so a nested user can put it back.
    pub fn set_local_limit(&mut self, limit: Option<usize>) -> Option<usize> {
        std::mem::replace(&mut self.local_limit, limit)
    }

    /// The local limit in force, if any.
    pub fn local_limit(&self) -> Option<usize> {
        self.local_limit
    }

    /// The best point ever evaluated, and its cost (+∞ before the first evaluation).
    pub fn best(&self) -> (&[f64], f64) {
        (&self.best_x, self.best_f)
    }

    /// Starts a new run (an optimizer's `start`, one of several restarts): from here
    /// [`Problem::run_best`] counts only the points evaluated since.
    pub fn begin_run(&mut self) {
        self.run_best_f = f64::INFINITY;
    }

    /// The best point evaluated since the last [`Problem::begin_run`] (since the start when
    /// there was none), and its cost: the one place an optimizer finds its own best point.
    pub fn run_best(&self) -> (&[f64], f64) {
        (&self.run_best_x, self.run_best_f)
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "the tests compare results bit for bit")]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn the_best_is_the_least_cost_ever_evaluated(points in proptest::collection::vec((0.0f64..=1.0, 0.0f64..=1.0), 1..50)) {
            let mut f = |x: &[f64]| (x[0] - 0.3).powi(2) + (x[1] - 0.6).abs();
            let expected = points.iter().map(|&(a, b)| f(&[a, b])).fold(f64::INFINITY, f64::min);
            let mut problem = Problem::new(&mut f, 2, points.len());
            for &(a, b) in &points {
                problem.evaluate(&[a, b]);
            }
            prop_assert_eq!(problem.best().1, expected);
            prop_assert!(problem.budget_spent());
            prop_assert_eq!(problem.evaluations(), points.len());
        }
    }

    proptest! {
        #[test]
        fn the_objective_is_never_called_past_the_budget(budget in 0usize..20, asks in 0usize..40) {
            let mut calls = 0usize;
            let mut f = |_: &[f64]| { calls += 1; 1.0 };
            let mut problem = Problem::new(&mut f, 1, budget);
            for _ in 0..asks {
                let cost = problem.evaluate(&[0.5]);
                prop_assert!(cost == 1.0 || (cost == f64::INFINITY && problem.budget_spent()));
            }
            prop_assert_eq!(problem.evaluations(), asks.min(budget));
            drop(problem);
            prop_assert_eq!(calls, asks.min(budget));
        }
    }

    #[test]
    fn a_nan_cost_counts_as_infinite_and_never_becomes_the_best() {
        let mut f = |x: &[f64]| if x[0] > 0.5 { f64::NAN } else { 1.0 };
        let mut problem = Problem::new(&mut f, 1, 10);
        assert_eq!(problem.evaluate(&[0.9]), f64::INFINITY);
        problem.evaluate(&[0.1]);
        assert_eq!(problem.best(), (&[0.1][..], 1.0));
    }

    #[test]
    fn a_local_limit_ends_a_share_of_the_budget() {
        let mut f = |_: &[f64]| 0.0;
        let mut problem = Problem::new(&mut f, 1, 10);
        assert_eq!(problem.set_local_limit(Some(3)), None);
        for _ in 0..3 {
            problem.evaluate(&[0.0]);
        }
        assert!(problem.exhausted() && !problem.budget_spent());
        assert_eq!(problem.set_local_limit(None), Some(3));
        assert!(!problem.exhausted());
    }
}
