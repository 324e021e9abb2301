//! `restarts`: runs an inner optimizer several times, the first from the scenario's initial
//! point and each later one from a uniformly random point of the box, sharing the remaining
//! budget evenly among the runs left; the best point over all runs is the result (the proposal's
//! recommendation for annealing, Sec 7.4). With `parallel = true` the runs go side by side
//! instead, each with its own random numbers and an equal share of the budget, their points
//! evaluated a round at a time on the run's threads (see `parallel_runs`).

use hexopt_core::Rng;
use hexopt_core::error::BuildError;
use hexopt_core::optimize::Problem;
use hexopt_core::traits::{Optimizer, OptimizerConfig, StepReport, Termination};
use rand::RngExt;

use super::parallel_runs::Lockstep;
use serde::{Deserialize, Serialize};

/// Configuration of the restart wrapper.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RestartsConfig {
    /// Number of runs.
    #[serde(default = "default_runs")]
    pub runs: usize,
    /// Run side by side (each with an equal, fixed share of the budget and its own random
    /// numbers) instead of one after another; the same result with any number of threads.
    #[serde(default)]
    pub parallel: bool,
    /// The optimizer each run uses.
    pub inner: Box<dyn OptimizerConfig>,
}

fn default_runs() -> usize {
    4
}

hexopt_core::plugin! {
    name: "restarts",
    summary: "Runs an inner optimizer from several start points (the initial one, then random) and keeps the best",
    example: r#"type = "restarts"
runs = 4                # the first from the initial point, the others from random points
parallel = false        # true: the runs side by side, a fixed share of the budget each
[optimizer.inner]       # any optimizer's table
type = "simplex"
adaptive = false
initial_step = 0.1
xatol = 1e-4
fatol = 1e-4
"#,
    impl OptimizerConfig for RestartsConfig {
        fn build(&self, dimension: usize) -> Result<Box<dyn Optimizer>, BuildError> {
            BuildError::check_count_range("runs", self.runs, 1, 10_000)?;
            let first = self.inner.build(dimension).map_err(|e| e.within("inner"))?;
            let mut inners = vec![first];
            for _ in 1..self.runs {
                inners.push(self.inner.build(dimension).map_err(|e| e.within("inner"))?);
            }
            Ok(Box::new(Restarts {
                inners,
                parallel: self.parallel,
                lockstep: None,
                run: 0,
                started: false,
                x0: Vec::new(),
                last: None,
            }))
        }

        fn label(&self) -> String {
            let side_by_side = if self.parallel { " side by side" } else { "" };
            format!("restarts({}x {}{side_by_side})", self.runs, self.inner.label())
        }
    }
}

/// The restart wrapper at run time.
pub struct Restarts {
    inners: Vec<Box<dyn Optimizer>>,
    parallel: bool,
    /// The runs side by side, once started (`parallel`).
    lockstep: Option<Lockstep>,
    run: usize,
    started: bool,
    x0: Vec<f64>,
    last: Option<Termination>,
}

impl Restarts {
    fn start_run(&mut self, problem: &mut Problem<'_>, rng: &mut Rng) {
        let left = self.inners.len() - self.run;
        let share = problem.remaining() / left.max(1);
        problem.set_local_limit(Some(problem.evaluations() + share.max(1)));
        let x0 =
            if self.run == 0 { self.x0.clone() } else { (0..self.x0.len()).map(|_| rng.random::<f64>()).collect() };
        self.inners[self.run].start(problem, &x0, rng);
        self.started = true;
    }
}

impl Restarts {
    /// Starts every run at once: the first from the initial point, the others from random
    /// points, each with random numbers of its own drawn from `rng` and an equal share of the
    /// budget.
    fn start_side_by_side(&mut self, problem: &mut Problem<'_>, rng: &mut Rng) {
        let inners = std::mem::take(&mut self.inners);
        let runs = inners.len();
        let dimension = self.x0.len();
        let starts: Vec<Vec<f64>> = (0..runs)
            .map(|r| if r == 0 { self.x0.clone() } else { (0..dimension).map(|_| rng.random::<f64>()).collect() })
            .collect();
        let rngs = (0..runs).map(|_| hexopt_core::rng::seeded(rng.random::<u64>())).collect();
        let share = (problem.remaining() / runs.max(1)).max(1);
        self.lockstep = Some(Lockstep::start(inners, starts, rngs, dimension, share));
    }
}

impl Optimizer for Restarts {
    fn start(&mut self, problem: &mut Problem<'_>, x0: &[f64], rng: &mut Rng) {
        self.x0 = x0.to_vec();
        self.run = 0;
        self.last = None;
        if self.parallel {
            self.start_side_by_side(problem, rng);
        } else {
            self.start_run(problem, rng);
        }
    }

    fn step(&mut self, problem: &mut Problem<'_>, rng: &mut Rng) -> StepReport {
        if let Some(lockstep) = self.lockstep.as_mut() {
            if let Some(report) = lockstep.round(problem) {
                return report;
            }
            // Every run has ended (a wrapper started a second time has none left to run).
            self.last = Some(lockstep.last_termination().unwrap_or_else(|| Termination::finished("no_runs_left")));
            return StepReport { current: f64::INFINITY, best: problem.best().1, accepted: 0, run: 0 };
        }
        if !self.started {
            self.start_run(problem, rng);
        }
        let mut report = self.inners[self.run].step(problem, rng);
        report.run = self.run;
        report.best = report.best.min(problem.best().1);
        if let Some(t) =
            self.inners[self.run].termination().or(problem.exhausted().then_some(Termination::BudgetExhausted))
        {
            self.last = Some(t);
            self.run += 1;
            self.started = false;
            problem.set_local_limit(None);
        }
        report
    }

    fn termination(&self) -> Option<Termination> {
        if self.lockstep.is_some() {
            return self.last.clone();
        }
        if self.run >= self.inners.len() { self.last.clone() } else { None }
    }

    /// The metrics of the run that made the last step.
    fn metrics(&self) -> Option<&dyn erased_serde::Serialize> {
        let run = if self.started { self.run } else { self.run.saturating_sub(1) };
        self.inners.get(run).and_then(|inner| inner.metrics())
    }
}
