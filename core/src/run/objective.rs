//! The cost function a run optimizes: the scenario's evaluator behind the checkpoint log, and, for
//! a batch of points (a population method's generation), one more evaluator on each worker thread.
//! A batch is booked in its order (failures counted, the log written) as if its points had been
//! evaluated one by one, so a run gives the same result with any number of threads.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, PoisonError};

use rayon::prelude::*;

use super::checkpoint::{EvaluationLog, Logged};
use crate::error::HexoptError;
use crate::evaluate::Evaluator;
use crate::scenario::Scenario;

/// What a point cost on a worker, and why it failed if it did.
type Costed = (f64, Option<String>);

/// Worker evaluators and the pool they run on.
pub struct Workers {
    pool: rayon::ThreadPool,
    evaluators: Vec<Mutex<Evaluator>>,
}

impl Workers {
    /// `evaluators.len()` worker threads, one evaluator each; `None` for one or none (a batch is
    /// then evaluated in turn).
    pub fn new(evaluators: Vec<Evaluator>) -> Result<Option<Workers>, HexoptError> {
        if evaluators.len() < 2 {
            return Ok(None);
        }
        let pool = thread_pool(evaluators.len())?;
        Ok(Some(Workers { pool, evaluators: evaluators.into_iter().map(Mutex::new).collect() }))
    }

    /// `f` of each point on the evaluator of the worker thread it lands on, across the pool, in
    /// the points' order.
    pub fn map<T: Send>(&self, points: &[&[f64]], f: impl Fn(&mut Evaluator, &[f64]) -> T + Sync) -> Vec<T> {
        let evaluators = &self.evaluators;
        self.pool.install(|| {
            points
                .par_iter()
                .map(|x| {
                    let worker = rayon::current_thread_index().unwrap_or(0) % evaluators.len();
                    let mut e = evaluators[worker].lock().unwrap_or_else(PoisonError::into_inner);
                    f(&mut e, x)
                })
                .collect()
        })
    }

    /// `threads` workers with an evaluator of `scenario` each; `None` for one thread or none.
    pub fn for_scenario(scenario: &Scenario, threads: usize) -> Result<Option<Workers>, HexoptError> {
        if threads < 2 {
            return Ok(None);
        }
        Workers::new((0..threads).map(|_| scenario.evaluator()).collect::<Result<_, _>>()?)
    }

    /// Each point's cost, computed across the pool, in the points' order.
    fn costs(&self, points: &[&[f64]]) -> Vec<Costed> {
        self.map(points, costed)
    }
}

/// A pool of `threads` worker threads (at least one), for `--threads`.
pub fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, HexoptError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .map_err(|e| HexoptError::Input(format!("--threads {threads}: {e}")))
}

/// `x`'s cost on `evaluator`, with the reason when the evaluation failed.
fn costed(evaluator: &mut Evaluator, x: &[f64]) -> Costed {
    let failed_before = evaluator.failures().0;
    let cost = evaluator.cost(x);
    let failure = (evaluator.failures().0 > failed_before).then(|| evaluator.failures().1.unwrap_or("").to_string());
    (cost, failure)
}

/// The run's cost function.
pub struct RunObjective<'a> {
    /// The scenario's evaluator: it counts every failure, and records the run's motions at the end.
    evaluator: Evaluator,
    workers: Option<Workers>,
    log: Option<&'a mut EvaluationLog>,
    stop: Option<&'a AtomicBool>,
    halt: &'a AtomicBool,
    scenario: &'a Path,
    /// The first trouble with the log, which ends the run.
    trouble: Option<HexoptError>,
}

impl<'a> RunObjective<'a> {
    /// The cost function of the scenario at `scenario` through `evaluator` (and `workers` for
    /// batches), answered from `log` while it lasts; `stop` (Ctrl-C) and trouble set `halt`.
    pub fn new(
        evaluator: Evaluator,
        workers: Option<Workers>,
        log: Option<&'a mut EvaluationLog>,
        stop: Option<&'a AtomicBool>,
        halt: &'a AtomicBool,
        scenario: &'a Path,
    ) -> Self {
        RunObjective { evaluator, workers, log, stop, halt, scenario, trouble: None }
    }

    fn check_stop(&self) {
        if self.stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
            self.halt.store(true, Ordering::Relaxed);
        }
    }

    /// The log's answer for `x`, if it has one (`Some(∞)` when the log belongs to another run).
    fn logged(&mut self, x: &[f64]) -> Option<f64> {
        match self.log.as_deref_mut()?.next(x) {
            Logged::Known(cost, failure) => {
                if let Some(reason) = failure {
                    self.evaluator.note_failure(reason);
                }
                Some(cost)
            }
            Logged::Mismatch => {
                self.trouble.get_or_insert(HexoptError::Input(format!(
                    "the checkpoint in {} belongs to another run: its evaluations differ from this scenario's",
                    self.scenario.display()
                )));
                self.halt.store(true, Ordering::Relaxed);
                Some(f64::INFINITY)
            }
            Logged::New => None,
        }
    }

    /// Writes a new evaluation to the log.
    fn book(&mut self, x: &[f64], cost: f64, failure: Option<&str>) {
        if let Some(log) = self.log.as_deref_mut() {
            if let Err(e) = log.record(x, cost, failure) {
                self.trouble.get_or_insert(e);
                self.halt.store(true, Ordering::Relaxed);
            }
        }
    }

    /// The evaluator, the log and the first trouble, once the run is over.
    pub fn finish(self) -> (Evaluator, Option<&'a mut EvaluationLog>, Option<HexoptError>) {
        (self.evaluator, self.log, self.trouble)
    }

    /// The cost of one point.
    pub fn cost(&mut self, x: &[f64]) -> f64 {
        self.check_stop();
        if let Some(cost) = self.logged(x) {
            return cost;
        }
        let (cost, failure) = costed(&mut self.evaluator, x);
        self.book(x, cost, failure.as_deref());
        cost
    }

    /// The costs of a batch, in its order: the log's answers first, the rest across the workers,
    /// booked in order.
    pub fn costs(&mut self, points: &[Vec<f64>]) -> Vec<f64> {
        if self.workers.is_none() {
            return points.iter().map(|x| self.cost(x)).collect();
        }
        self.check_stop();
        let mut out: Vec<Option<f64>> = points.iter().map(|x| self.logged(x)).collect();
        let pending: Vec<usize> = (0..points.len()).filter(|&i| out[i].is_none()).collect();
        let computed = match &self.workers {
            Some(workers) => workers.costs(&pending.iter().map(|&i| points[i].as_slice()).collect::<Vec<_>>()),
            None => Vec::new(),
        };
        for (&i, (cost, failure)) in pending.iter().zip(computed) {
            if let Some(reason) = &failure {
                self.evaluator.note_failure(reason.clone());
            }
            self.book(&points[i], cost, failure.as_deref());
            out[i] = Some(cost);
        }
        out.into_iter().map(|c| c.unwrap_or(f64::INFINITY)).collect()
    }
}
