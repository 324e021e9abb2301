//! `simplex`: the Nelder–Mead downhill simplex (the proposal's first optimizer, Sec 7.4) on the unit
//! box. Standard coefficients (reflection 1, expansion 2, contraction ½, shrink ½) or Gao and
//! Han's adaptive ones for higher dimensions (Comput. Optim. Appl. 51, 2012). Trial points are
//! clipped into the box. It stops when the spread of the simplex's costs is within `fatol` and
//! its vertices are within `xatol` of the best one (as SciPy's `fmin` tests), or at the budget.

use hexopt_core::Rng;
use hexopt_core::error::BuildError;
use hexopt_core::optimize::Problem;
use hexopt_core::traits::{Optimizer, OptimizerConfig, StepReport, Termination};
use serde::{Deserialize, Serialize};

/// Configuration of the downhill simplex.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimplexConfig {
    /// Use Gao and Han's dimension-dependent coefficients.
    pub adaptive: bool,
    /// Edge length of the initial simplex, unit-box coordinates.
    pub initial_step: f64,
    /// Convergence tolerance on the vertices (max norm).
    pub xatol: f64,
    /// Convergence tolerance on the costs.
    pub fatol: f64,
}

impl Default for SimplexConfig {
    fn default() -> Self {
        SimplexConfig { adaptive: false, initial_step: 0.1, xatol: 1e-4, fatol: 1e-4 }
    }
}

impl SimplexConfig {
    /// The run-time optimizer for `dimension` coordinates (unchecked; see `build`).
    pub fn simplex(&self, dimension: usize) -> Simplex {
        let n = dimension as f64;
        let coefficients = if self.adaptive && dimension > 1 {
            Coefficients {
                reflect: 1.0,
                expand: 1.0 + 2.0 / n,
                contract: 0.75 - 1.0 / (2.0 * n),
                shrink: 1.0 - 1.0 / n,
            }
        } else {
            Coefficients { reflect: 1.0, expand: 2.0, contract: 0.5, shrink: 0.5 }
        };
        Simplex {
            config: self.clone(),
            coefficients,
            vertices: Vec::new(),
            costs: Vec::new(),
            termination: None,
            metrics: SimplexMetrics::default(),
        }
    }
}

hexopt_core::plugin! {
    name: "simplex",
    summary: "Nelder-Mead downhill simplex on the unit box, standard or Gao-Han adaptive coefficients",
    example: r#"type = "simplex"
adaptive = false      # Gao-Han coefficients (better above ~5 dimensions)
initial_step = 0.1    # edge of the initial simplex, unit-box coordinates
xatol = 1e-4          # converged when every vertex is this close to the best one ...
fatol = 1e-4          # ... and every cost this close to the best cost
"#,
    impl OptimizerConfig for SimplexConfig {
        fn build(&self, dimension: usize) -> Result<Box<dyn Optimizer>, BuildError> {
            BuildError::check_range("initial_step", self.initial_step, 1e-9, 1.0)?;
            BuildError::check_non_negative("xatol", self.xatol)?;
            BuildError::check_non_negative("fatol", self.fatol)?;
            Ok(Box::new(self.simplex(dimension)))
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Coefficients {
    reflect: f64,
    expand: f64,
    contract: f64,
    shrink: f64,
}

/// The downhill simplex at run time.
pub struct Simplex {
    config: SimplexConfig,
    coefficients: Coefficients,
    vertices: Vec<Vec<f64>>,
    costs: Vec<f64>,
    termination: Option<Termination>,
    metrics: SimplexMetrics,
}

/// What one simplex iteration did, recorded in the history.
#[derive(Debug, Clone, Default, Serialize)]
pub struct SimplexMetrics {
    /// `reflect`, `expand`, `contract` or `shrink`.
    pub operation: &'static str,
    /// Largest distance of a vertex from the best one (max norm, unit box).
    pub x_spread: f64,
    /// Largest cost difference from the best vertex.
    pub f_spread: f64,
}

/// `a + t·(b − a)`, clipped into the unit box.
fn along(a: &[f64], b: &[f64], t: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(a, b)| (a + t * (b - a)).clamp(0.0, 1.0)).collect()
}

impl Simplex {
    fn order(&mut self) {
        let mut idx: Vec<usize> = (0..self.costs.len()).collect();
        idx.sort_by(|&a, &b| self.costs[a].total_cmp(&self.costs[b]));
        self.vertices = idx.iter().map(|&i| self.vertices[i].clone()).collect();
        self.costs = idx.iter().map(|&i| self.costs[i]).collect();
    }

    /// The largest vertex distance and cost difference from the best vertex.
    fn spreads(&self) -> (f64, f64) {
        let best = &self.vertices[0];
        let x_spread =
            self.vertices[1..].iter().flat_map(|v| v.iter().zip(best).map(|(a, b)| (a - b).abs())).fold(0.0, f64::max);
        let f_spread = self.costs[1..].iter().map(|f| (f - self.costs[0]).abs()).fold(0.0, f64::max);
        (x_spread, f_spread)
    }

    fn report(&self, accepted: usize) -> StepReport {
        StepReport { current: self.costs[0], best: self.costs[0], accepted, run: 0 }
    }

    /// One Nelder–Mead iteration; returns the operation that ended it.
    fn iterate(&mut self, problem: &mut Problem<'_>) -> &'static str {
        let n = self.vertices.len() - 1;
        let c = self.coefficients;
        let centroid: Vec<f64> =
            (0..n).map(|i| self.vertices[..n].iter().map(|v| v[i]).sum::<f64>() / n as f64).collect();
        let worst = self.vertices[n].clone();
        let reflected = along(&centroid, &worst, -c.reflect);
        let f_reflected = problem.evaluate(&reflected);
        let (point, cost, operation) = if f_reflected < self.costs[0] {
            if problem.exhausted() {
                (reflected, f_reflected, "reflect")
            } else {
                let expanded = along(&centroid, &reflected, c.expand);
                let f_expanded = problem.evaluate(&expanded);
                if f_expanded < f_reflected {
                    (expanded, f_expanded, "expand")
                } else {
                    (reflected, f_reflected, "reflect")
                }
            }
        } else if f_reflected < self.costs[n - 1] {
            (reflected, f_reflected, "reflect")
        } else {
            if problem.exhausted() {
                return "none";
            }
            let (contracted, limit) = if f_reflected < self.costs[n] {
                (along(&centroid, &reflected, c.contract), f_reflected)
            } else {
                (along(&centroid, &worst, c.contract), self.costs[n])
            };
            let f_contracted = problem.evaluate(&contracted);
            if f_contracted <= limit {
                (contracted, f_contracted, "contract")
            } else {
                self.shrink(problem);
                return "shrink";
            }
        };
        self.vertices[n] = point;
        self.costs[n] = cost;
        operation
    }

    fn shrink(&mut self, problem: &mut Problem<'_>) {
        let best = self.vertices[0].clone();
        for i in 1..self.vertices.len() {
            if problem.exhausted() {
                return;
            }
            self.vertices[i] = along(&best, &self.vertices[i], self.coefficients.shrink);
            self.costs[i] = problem.evaluate(&self.vertices[i]);
        }
    }
}

impl Optimizer for Simplex {
    /// The initial simplex: `x0` and one vertex per coordinate, `initial_step` away along it
    /// (toward the inside of the box when that would leave it).
    fn start(&mut self, problem: &mut Problem<'_>, x0: &[f64], _rng: &mut Rng) {
        self.termination = None;
        self.vertices = vec![x0.to_vec()];
        self.costs = vec![problem.evaluate(x0)];
        for i in 0..x0.len() {
            let mut v = x0.to_vec();
            let step = self.config.initial_step;
            v[i] = if v[i] + step <= 1.0 { v[i] + step } else { v[i] - step };
            self.costs.push(problem.evaluate(&v));
            self.vertices.push(v);
        }
        self.order();
    }

    fn step(&mut self, problem: &mut Problem<'_>, _rng: &mut Rng) -> StepReport {
        if self.vertices.len() < 2 {
            self.termination = Some(Termination::finished("converged"));
            return self.report(0);
        }
        let operation = self.iterate(problem);
        self.order();
        let (x_spread, f_spread) = self.spreads();
        self.metrics = SimplexMetrics { operation, x_spread, f_spread };
        if x_spread <= self.config.xatol && f_spread <= self.config.fatol {
            self.termination = Some(Termination::finished("converged"));
        }
        self.report(usize::from(matches!(operation, "reflect" | "expand" | "contract")))
    }

    fn termination(&self) -> Option<Termination> {
        self.termination.clone()
    }

    fn metrics(&self) -> Option<&dyn erased_serde::Serialize> {
        Some(&self.metrics)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_functions::{rosenbrock_on_box, run};

    #[test]
    fn finds_the_minimum_of_the_2d_rosenbrock_function() {
        let config = SimplexConfig { xatol: 1e-8, fatol: 1e-10, ..Default::default() };
        let outcome = run(&mut config.simplex(2), &mut rosenbrock_on_box, &[0.2, 0.3], 5_000, 0);
        assert!(outcome.best_f < 1e-8, "{outcome:?}");
        assert_eq!(outcome.termination, Termination::finished("converged"));
    }

    #[test]
    fn adaptive_coefficients_find_the_minimum_of_the_10d_rosenbrock_function() {
        let config = SimplexConfig { adaptive: true, xatol: 1e-9, fatol: 1e-12, ..Default::default() };
        let x0 = vec![0.3; 10];
        // Nelder–Mead stalls in 10-D now and then; restarting from its own best point is the
        // textbook remedy (and what the `restarts` wrapper does).
        let mut x = x0;
        let mut best = f64::INFINITY;
        for _ in 0..5 {
            let outcome = run(&mut config.simplex(10), &mut rosenbrock_on_box, &x, 40_000, 0);
            x = outcome.best_x;
            best = outcome.best_f;
        }
        assert!(best < 1e-6, "{best}");
    }

    #[test]
    fn stays_inside_the_box_when_the_minimum_is_on_its_edge() {
        let mut f = |x: &[f64]| {
            assert!(x.iter().all(|v| (0.0..=1.0).contains(v)), "left the box: {x:?}");
            (x[0] + 1.0).powi(2) + (x[1] - 0.5).powi(2)
        };
        let outcome = run(&mut SimplexConfig::default().simplex(2), &mut f, &[0.9, 0.9], 2_000, 0);
        assert!(outcome.best_x[0] < 1e-4 && (outcome.best_x[1] - 0.5).abs() < 1e-2, "{outcome:?}");
    }

    #[test]
    fn never_spends_more_than_the_budget() {
        let outcome = run(&mut SimplexConfig::default().simplex(10), &mut rosenbrock_on_box, &[0.3; 10], 100, 0);
        assert!(outcome.evaluations <= 100, "{}", outcome.evaluations);
        assert_eq!(outcome.termination, Termination::BudgetExhausted);
    }
}
