//! `cmaes`: the covariance matrix adaptation evolution strategy, (μ/μ_w, λ)-CMA-ES as Hansen's
//! tutorial gives it ("The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772, 2016, Table 1
//! and Sec. B.3), on the unit box, with IPOP restarts (Auger and Hansen, CEC 2005): when a run
//! stops by its own rules the next starts from a random point of the box with twice the
//! population. The strategy samples and learns in an unbounded space that [`box_transform`] maps
//! onto the box (pycma's default bound handling). Each generation's λ points are evaluated as one
//! batch ([`Problem::evaluate_batch`]).

mod box_transform;

use box_transform::{into_box, out_of_box};
use hexopt_core::Rng;
use hexopt_core::error::BuildError;
use hexopt_core::optimize::Problem;
use hexopt_core::traits::{Optimizer, OptimizerConfig, StepReport, Termination};
use nalgebra::{DMatrix, DVector};
use rand::RngExt;
use serde::{Deserialize, Serialize};

/// Configuration of CMA-ES.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CmaesConfig {
    /// Initial step size, unit-box coordinates.
    pub sigma0: f64,
    /// Population of the first run; 0 for the default 4 + ⌊3 ln n⌋.
    pub population: usize,
    /// Restart with a doubled population when a run stops (IPOP), until the budget is spent.
    pub ipop: bool,
    /// A run stops when its best costs over the last generations lie within this.
    pub tol_fun: f64,
    /// ... or when its step size times the widest axis is below this.
    pub tol_x: f64,
    /// Active covariance update: the worse half of each generation gets negative weights
    /// (tutorial eq. 53), as in pycma's default; `false` for the positive-weights-only update.
    pub active: bool,
    /// Added to the numerator of the rank-μ learning rate c_μ = 2(offset + μ_eff − 2 + 1/μ_eff) /
    /// ((n + 2)² + μ_eff): 0 is the tutorial's rate, pycma's default adds 0.25 (a faster
    /// covariance, which pays on smooth tasks and can converge early on rugged ones).
    pub rank_mu_offset: f64,
}

impl Default for CmaesConfig {
    fn default() -> Self {
        CmaesConfig {
            sigma0: 0.3,
            population: 0,
            ipop: true,
            tol_fun: 1e-6,
            tol_x: 1e-6,
            active: true,
            rank_mu_offset: 0.0,
        }
    }
}

hexopt_core::plugin! {
    name: "cmaes",
    summary: "CMA-ES (Hansen's tutorial) on the unit box, bounds by a smooth periodic map, IPOP restarts",
    example: r#"type = "cmaes"
sigma0 = 0.3        # initial step size, unit-box coordinates
population = 0      # first run's population; 0: 4 + floor(3 ln n)
ipop = true         # restart with twice the population when a run stops
tol_fun = 1e-6      # a run stops when its recent best costs lie within this ...
tol_x = 1e-6        # ... or its step size times the widest axis is below this
active = true       # negative weights for the worse half of each generation
rank_mu_offset = 0.0  # added to the rank-mu learning rate's numerator: 0 the tutorial's, 0.25 pycma's
"#,
    impl OptimizerConfig for CmaesConfig {
        fn build(&self, dimension: usize) -> Result<Box<dyn Optimizer>, BuildError> {
            BuildError::check_range("sigma0", self.sigma0, 1e-6, 1.0)?;
            BuildError::check_count_range("population", self.population, 0, 100_000)?;
            BuildError::check_non_negative("tol_fun", self.tol_fun)?;
            BuildError::check_non_negative("tol_x", self.tol_x)?;
            BuildError::check_range("rank_mu_offset", self.rank_mu_offset, 0.0, 1.0)?;
            if dimension == 0 {
                return Err(BuildError::new("type", "CMA-ES needs one search coordinate or more"));
            }
            Ok(Box::new(Cmaes { config: self.clone(), n: dimension, run: 0, state: None, termination: None }))
        }
    }
}

/// The strategy's constants for one population size (tutorial Table 1).
#[derive(Debug, Clone)]
struct Constants {
    lambda: usize,
    /// One weight per rank, best first: the positive ones sum to 1 and recombine the mean; the
    /// rest are negative (active update) or zero.
    weights: Vec<f64>,
    /// The weights' sum, which the covariance's decay is scaled by (1 without the active update).
    weight_total: f64,
    mu_eff: f64,
    c_sigma: f64,
    d_sigma: f64,
    c_c: f64,
    c_1: f64,
    c_mu: f64,
    chi_n: f64,
}

impl Constants {
    fn new(n: usize, lambda: usize, active: bool, rank_mu_offset: f64) -> Constants {
        let nf = n as f64;
        let raw: Vec<f64> = (1..=lambda).map(|i| f64::midpoint(lambda as f64, 1.0).ln() - (i as f64).ln()).collect();
        let positive: f64 = raw.iter().filter(|w| **w > 0.0).sum();
        let mu_eff = positive * positive / raw.iter().filter(|w| **w > 0.0).map(|w| w * w).sum::<f64>();
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
        let c_1 = 2.0 / ((nf + 1.3).powi(2) + mu_eff);
        let c_mu =
            (1.0 - c_1).min(2.0 * (rank_mu_offset + mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0).powi(2) + mu_eff));
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        // The negative weights' total (eq. 53): the least of what keeps the update's decay at
        // most 1, the negative selection's strength, and the covariance positive definite.
        let negative: f64 = raw.iter().filter(|w| **w < 0.0).map(|w| -w).sum();
        let mu_eff_negative = if negative > 0.0 {
            negative * negative / raw.iter().filter(|w| **w < 0.0).map(|w| w * w).sum::<f64>()
        } else {
            0.0
        };
        let negative_total =
            (1.0 + c_1 / c_mu).min(1.0 + 2.0 * mu_eff_negative / (mu_eff + 2.0)).min((1.0 - c_1 - c_mu) / (nf * c_mu));
        let weights = raw
            .iter()
            .map(|&w| {
                if w >= 0.0 {
                    w / positive
                } else if active {
                    negative_total * w / negative
                } else {
                    0.0
                }
            })
            .collect::<Vec<f64>>();
        let weight_total = weights.iter().sum();
        Constants { lambda, weights, weight_total, mu_eff, c_sigma, d_sigma, c_c, c_1, c_mu, chi_n }
    }
}

/// One run's state.
#[derive(Debug, Clone)]
struct State {
    k: Constants,
    mean: DVector<f64>,
    sigma: f64,
    cov: DMatrix<f64>,
    /// Eigenvectors of `cov` (columns) and the square roots of its eigenvalues.
    basis: DMatrix<f64>,
    scales: DVector<f64>,
    p_sigma: DVector<f64>,
    p_c: DVector<f64>,
    generation: usize,
    /// The generation the eigendecomposition was last made in.
    decomposed_at: usize,
    /// The best cost of each recent generation.
    recent: Vec<f64>,
}

impl State {
    /// A fresh run of population `lambda` from the unbounded point `mean`, at `config`'s
    /// initial step size and learning rates.
    fn new(n: usize, lambda: usize, config: &CmaesConfig, mean: &[f64]) -> State {
        State {
            k: Constants::new(n, lambda, config.active, config.rank_mu_offset),
            mean: DVector::from_column_slice(mean),
            sigma: config.sigma0,
            cov: DMatrix::identity(n, n),
            basis: DMatrix::identity(n, n),
            scales: DVector::from_element(n, 1.0),
            p_sigma: DVector::zeros(n),
            p_c: DVector::zeros(n),
            generation: 0,
            decomposed_at: 0,
            recent: Vec::new(),
        }
    }
}

/// CMA-ES at run time.
pub struct Cmaes {
    config: CmaesConfig,
    n: usize,
    /// The restart in progress (0 for the first run).
    run: usize,
    state: Option<State>,
    termination: Option<Termination>,
}

/// A standard normal deviate by the polar Box–Muller method (one of the pair; the other is
/// dropped, so that each deviate costs the same draws wherever it is asked for).
fn normal(rng: &mut Rng) -> f64 {
    loop {
        let u: f64 = 2.0 * rng.random::<f64>() - 1.0;
        let v: f64 = 2.0 * rng.random::<f64>() - 1.0;
        let s = u * u + v * v;
        if s > 0.0 && s < 1.0 {
            return u * (-2.0 * s.ln() / s).sqrt();
        }
    }
}

/// The unbounded point that stands for the box's point `x`.
fn unbounded(x: &[f64]) -> Vec<f64> {
    x.iter().map(|&v| out_of_box(v)).collect()
}

impl Cmaes {
    fn lambda(&self) -> usize {
        let base =
            if self.config.population > 0 { self.config.population } else { 4 + (3.0 * (self.n as f64).ln()) as usize };
        base.max(2) << self.run.min(20)
    }

    /// Whether the run has stopped by its own rules.
    fn stopped(&self, s: &State) -> bool {
        let window = 10 + (30 * self.n).div_ceil(s.k.lambda);
        let flat = s.recent.len() >= window && {
            let tail = &s.recent[s.recent.len() - window..];
            let (lo, hi) = tail.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &f| (lo.min(f), hi.max(f)));
            hi - lo <= self.config.tol_fun
        };
        let widest = (0..self.n).map(|i| s.cov[(i, i)].sqrt()).fold(0.0, f64::max);
        let small = s.sigma * widest < self.config.tol_x;
        let smax = s.scales.max();
        let smin = s.scales.min();
        let ill = smin <= 0.0 || (smax / smin).powi(2) > 1e14;
        flat || small || ill || !s.sigma.is_finite()
    }
}

impl Optimizer for Cmaes {
    fn start(&mut self, problem: &mut Problem<'_>, x0: &[f64], _rng: &mut Rng) {
        problem.begin_run();
        problem.evaluate(x0);
        self.run = 0;
        self.termination = None;
        self.state = Some(State::new(self.n, self.lambda(), &self.config, &unbounded(x0)));
    }

    fn step(&mut self, problem: &mut Problem<'_>, rng: &mut Rng) -> StepReport {
        let n = self.n;
        let Some(mut s) = self.state.take() else {
            return StepReport { current: f64::INFINITY, best: problem.best().1, accepted: 0, run: self.run };
        };
        let lambda = s.k.lambda;
        // Sample λ steps y ~ N(0, C) and evaluate the points of the box that m + σy stand for.
        let mut points: Vec<Vec<f64>> = Vec::with_capacity(lambda);
        let mut steps: Vec<DVector<f64>> = Vec::with_capacity(lambda);
        for _ in 0..lambda {
            let z = DVector::from_fn(n, |_, _| normal(rng));
            let y = &s.basis * z.component_mul(&s.scales);
            points.push((0..n).map(|i| into_box(s.mean[i] + s.sigma * y[i])).collect());
            steps.push(y);
        }
        let costs = problem.evaluate_batch(&points);
        let mut order: Vec<usize> = (0..lambda).collect();
        order.sort_by(|&a, &b| costs[a].total_cmp(&costs[b]).then(a.cmp(&b)));
        let best = costs[order[0]];
        // Recombination and the evolution paths (tutorial eqs. 39–45).
        let k = &s.k;
        let mut y_w = DVector::zeros(n);
        for (w, &i) in k.weights.iter().zip(&order).filter(|(w, _)| **w > 0.0) {
            y_w += &steps[i] * *w;
        }
        s.mean += &y_w * s.sigma;
        let inv_sqrt = &s.basis * DMatrix::from_diagonal(&s.scales.map(|d| 1.0 / d)) * s.basis.transpose();
        s.p_sigma =
            &s.p_sigma * (1.0 - k.c_sigma) + (&inv_sqrt * &y_w) * (k.c_sigma * (2.0 - k.c_sigma) * k.mu_eff).sqrt();
        s.generation += 1;
        let norm = s.p_sigma.norm();
        let h_sigma = norm / (1.0 - (1.0 - k.c_sigma).powi(2 * i32::try_from(s.generation).unwrap_or(i32::MAX))).sqrt()
            < (1.4 + 2.0 / (n as f64 + 1.0)) * k.chi_n;
        let h = if h_sigma { 1.0 } else { 0.0 };
        s.p_c = &s.p_c * (1.0 - k.c_c) + &y_w * (h * (k.c_c * (2.0 - k.c_c) * k.mu_eff).sqrt());
        // Rank-μ update over all λ steps; a negative weight is scaled by n/‖C^(-1/2) y‖² so that a
        // long bad step cannot take the covariance's positive definiteness (eq. 46).
        let mut rank_mu = DMatrix::zeros(n, n);
        for (w, &i) in k.weights.iter().zip(&order).filter(|(w, _)| **w != 0.0) {
            let scale = if *w > 0.0 { 1.0 } else { n as f64 / (&inv_sqrt * &steps[i]).norm_squared().max(1e-300) };
            rank_mu += &steps[i] * steps[i].transpose() * (*w * scale);
        }
        let decay = 1.0 - k.c_1 - k.c_mu * k.weight_total + (1.0 - h) * k.c_1 * k.c_c * (2.0 - k.c_c);
        s.cov = &s.cov * decay + &s.p_c * s.p_c.transpose() * k.c_1 + rank_mu * k.c_mu;
        s.sigma *= ((k.c_sigma / k.d_sigma) * (norm / k.chi_n - 1.0)).exp();
        // The eigendecomposition every so many generations (tutorial Sec. B.2), symmetrized.
        let every = (lambda as f64 / ((k.c_1 + k.c_mu) * n as f64 * 10.0)).max(1.0) as usize;
        if s.generation - s.decomposed_at >= every {
            let symmetric = (&s.cov + s.cov.transpose()) * 0.5;
            let eigen = symmetric.clone().symmetric_eigen();
            s.cov = symmetric;
            s.basis = eigen.eigenvectors;
            s.scales = eigen.eigenvalues.map(|e| e.max(0.0).sqrt());
            s.decomposed_at = s.generation;
        }
        s.recent.push(best);
        let stopped = self.stopped(&s);
        if stopped && self.config.ipop && !problem.exhausted() {
            // IPOP: a fresh run from a random point with twice the population.
            self.run += 1;
            let start: Vec<f64> = (0..n).map(|_| rng.random::<f64>()).collect();
            problem.begin_run();
            self.state = Some(State::new(n, self.lambda(), &self.config, &unbounded(&start)));
        } else if stopped {
            self.termination = Some(Termination::finished("converged"));
            self.state = Some(s);
        } else {
            self.state = Some(s);
        }
        StepReport { current: best, best: problem.best().1, accepted: lambda, run: self.run }
    }

    fn termination(&self) -> Option<Termination> {
        self.termination.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_functions::{rosenbrock_on_box, run};
    use proptest::prelude::*;

    fn sphere(x: &[f64]) -> f64 {
        x.iter().map(|v| (v - 0.3).powi(2)).sum()
    }

    #[test]
    fn it_finds_the_minimum_of_a_sphere_and_of_rosenbrock_in_the_box() {
        for n in [2, 5, 10] {
            let precise = CmaesConfig { ipop: false, tol_fun: 1e-15, tol_x: 1e-12, ..CmaesConfig::default() };
            let mut cma = precise.build(n).unwrap();
            let outcome = run(cma.as_mut(), &mut sphere, &vec![0.5; n], 20_000, 1);
            assert!(outcome.best_f < 1e-10, "sphere n = {n}: {}", outcome.best_f);
        }
        for rank_mu_offset in [0.0, 0.25] {
            let mut cma = CmaesConfig { rank_mu_offset, ..CmaesConfig::default() }.build(4).unwrap();
            let outcome = run(cma.as_mut(), &mut rosenbrock_on_box, &[0.5; 4], 20_000, 2);
            assert!(outcome.best_f < 1e-8, "rosenbrock, rank-mu offset {rank_mu_offset}: {}", outcome.best_f);
        }
    }

    #[test]
    fn a_minimum_on_the_boundary_is_reached_from_inside() {
        let mut corner = |x: &[f64]| x.iter().map(|v| v + 0.1 * v * v).sum::<f64>();
        let mut cma = CmaesConfig::default().build(6).unwrap();
        let outcome = run(cma.as_mut(), &mut corner, &[0.5; 6], 6_000, 3);
        assert!(outcome.best_f < 1e-4, "{}", outcome.best_f);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        #[test]
        fn the_same_seed_gives_the_same_run(seed in 0u64..1000, n in 1usize..6) {
            let go = || {
                let mut cma = CmaesConfig::default().build(n).unwrap();
                run(cma.as_mut(), &mut rosenbrock_on_box, &vec![0.4; n], 500, seed)
            };
            let (a, b) = (go(), go());
            prop_assert_eq!(a.best_f.to_bits(), b.best_f.to_bits());
            prop_assert_eq!(a.best_x, b.best_x);
        }
    }
}
