//! Template of an `Optimizer`: random search, one uniform point of the box per step. The
//! executor runs it as a state machine; the `Problem` counts the evaluations, keeps the budget
//! and remembers the best point, so the optimizer does none of that.

use hexopt::core::BuildError;
use hexopt::core::Rng;
use hexopt::core::optimize::Problem;
use hexopt::core::traits::{Optimizer, OptimizerConfig, StepReport, Termination};
use rand::RngExt;
use serde::{Deserialize, Serialize};

/// REQUIRED: the configuration.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomSearchConfig {
    /// YOURS: points tried per step (one history record each step).
    #[serde(default = "default_points_per_step")]
    pub points_per_step: usize,
}

fn default_points_per_step() -> usize {
    10
}

hexopt::core::plugin! {
    name: "random_search",
    summary: "Template: uniform random points of the box, the best kept",
    example: r#"type = "random_search"
points_per_step = 10   # points tried per step
"#,
    impl OptimizerConfig for RandomSearchConfig {
        // REQUIRED: check the values and build the optimizer for a box of `dimension` coordinates.
        fn build(&self, dimension: usize) -> Result<Box<dyn Optimizer>, BuildError> {
            BuildError::check_count_range("points_per_step", self.points_per_step, 1, 1_000_000)?;
            Ok(Box::new(RandomSearch { points_per_step: self.points_per_step, point: vec![0.0; dimension] }))
        }
    }
}

/// The run-time optimizer.
pub struct RandomSearch {
    points_per_step: usize,
    point: Vec<f64>,
}

impl Optimizer for RandomSearch {
    // REQUIRED: evaluate the initial point.
    fn start(&mut self, problem: &mut Problem<'_>, x0: &[f64], _rng: &mut Rng) {
        problem.evaluate(x0);
    }

    // REQUIRED: one step; it must return promptly once the budget is spent.
    fn step(&mut self, problem: &mut Problem<'_>, rng: &mut Rng) -> StepReport {
        let mut current = f64::INFINITY;
        let mut tried = 0;
        while tried < self.points_per_step && !problem.exhausted() {
            self.point.iter_mut().for_each(|x| *x = rng.random::<f64>());
            current = problem.evaluate(&self.point);
            tried += 1;
        }
        StepReport { current, best: problem.best().1, accepted: tried, run: 0 }
    }

    // REQUIRED: `Some` once it has finished on its own; random search never does.
    fn termination(&self) -> Option<Termination> {
        None
    }
}
