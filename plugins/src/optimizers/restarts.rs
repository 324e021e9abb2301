//! `restarts`: runs an inner optimizer several times, the first from the scenario's initial
//! point and each later one from a uniformly random point of the box, sharing the remaining
//! budget evenly among the runs left; the best point over all runs is the result (the proposal's
//! recommendation for annealing, Sec 7.4).

use hexopt_core::Rng;
use hexopt_core::error::BuildError;
use hexopt_core::optimize::Problem;
use hexopt_core::traits::{Optimizer, OptimizerConfig, StepReport, Termination};
use rand::RngExt;
use serde::{Deserialize, Serialize};

/// Configuration of the restart wrapper.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RestartsConfig {
    /// Number of runs.
    #[serde(default = "default_runs")]
    pub runs: usize,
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
            Ok(Box::new(Restarts { inners, run: 0, started: false, x0: Vec::new(), last: None }))
        }

        fn label(&self) -> String {
            format!("restarts({}x {})", self.runs, self.inner.label())
        }
    }
}

/// The restart wrapper at run time.
pub struct Restarts {
    inners: Vec<Box<dyn Optimizer>>,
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

impl Optimizer for Restarts {
    fn start(&mut self, problem: &mut Problem<'_>, x0: &[f64], rng: &mut Rng) {
        self.x0 = x0.to_vec();
        self.run = 0;
        self.last = None;
        self.start_run(problem, rng);
    }

    fn step(&mut self, problem: &mut Problem<'_>, rng: &mut Rng) -> StepReport {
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
        if self.run >= self.inners.len() { self.last.clone() } else { None }
    }

    /// The metrics of the run that made the last step.
    fn metrics(&self) -> Option<&dyn erased_serde::Serialize> {
        let run = if self.started { self.run } else { self.run.saturating_sub(1) };
        self.inners.get(run).and_then(|inner| inner.metrics())
    }
}
