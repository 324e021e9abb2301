//! Standard test functions on the unit box, and a helper to run an optimizer on them.

use hexopt_core::optimize::{History, Outcome, Problem, minimize};
use hexopt_core::rng;
use hexopt_core::traits::Optimizer;

/// Rosenbrock's function with the box mapped to [−2, 2]^n: minimum 0 at x = 0.75 (1 in the
/// function's own coordinates).
pub fn rosenbrock_on_box(x: &[f64]) -> f64 {
    let y: Vec<f64> = x.iter().map(|u| 4.0 * u - 2.0).collect();
    y.windows(2).map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2)).sum()
}

/// Rastrigin's function with the box mapped to [−5.12, 5.12]^n, shifted so the global minimum
/// (0) is at y = 0.5 in every coordinate, off the box's centre: many local minima one unit apart.
pub fn rastrigin_on_box(x: &[f64]) -> f64 {
    x.iter()
        .map(|u| {
            let y = 10.24 * u - 5.12 - 0.5;
            y * y - 10.0 * (2.0 * std::f64::consts::PI * y).cos() + 10.0
        })
        .sum()
}

/// Runs `optimizer` on `f` from `x0` with `budget` evaluations and seed `seed`.
pub fn run(
    optimizer: &mut dyn Optimizer,
    f: &mut dyn FnMut(&[f64]) -> f64,
    x0: &[f64],
    budget: usize,
    seed: u64,
) -> Outcome {
    let mut problem = Problem::new(f, x0.len(), budget);
    minimize(optimizer, &mut problem, x0, &mut rng::seeded(seed), &mut History::default())
}
