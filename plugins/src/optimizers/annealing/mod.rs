//! `annealing`: simulated annealing as the proposal runs it (Sec 7.4): the move set changes one
//! coordinate at a time, the start temperature is White's, the cooling schedule is HRSV's, and
//! each temperature lasts until quasi-equilibrium (Kirkpatrick's rule: enough accepted moves, or
//! enough tries). It stops at steady state (the current and best costs unchanged beyond a
//! tolerance over a number of temperatures), when frozen, or at the budget; an optional downhill-simplex polish
//! starts from the best point (the proposal's suggestion). The best point ever seen is the result.

mod moves;
mod schedule;

use hexopt_core::Rng;
use hexopt_core::error::BuildError;
use hexopt_core::optimize::Problem;
use hexopt_core::registry;
use hexopt_core::traits::{Optimizer, OptimizerConfig, StepReport, Termination};
use rand::RngExt;
use serde::{Deserialize, Serialize};

pub use moves::MoveSet;
pub use schedule::{hrsv_next_temperature, standard_deviation, white_start_temperature};

/// Configuration of simulated annealing.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AnnealingConfig {
    /// The move set.
    pub moves: MoveSet,
    /// Half-width of a local move at the start temperature, unit-box coordinates.
    pub local_step: f64,
    /// A local move's half-width is `local_step·(T/T0)^local_step_exponent`.
    pub local_step_exponent: f64,
    /// Smallest half-width of a local move.
    pub min_local_step: f64,
    /// Acceptance ratio at the start temperature (White).
    pub accept: f64,
    /// Moves at infinite temperature used to measure σ∞ (White).
    pub infinity_moves: usize,
    /// λ of the HRSV schedule.
    pub cooling: f64,
    /// Lower bound of T(i+1)/T(i).
    pub min_cooling_factor: f64,
    /// Accepted moves per coordinate that end a temperature.
    pub accepts_per_dimension: usize,
    /// Tried moves per coordinate that end a temperature.
    pub moves_per_dimension: usize,
    /// Temperatures without a change of the current and best cost that count as steady state.
    pub steady_temperatures: usize,
    /// Relative change of the best cost below which it counts as unchanged.
    pub steady_tolerance: f64,
    /// Frozen when T falls below this fraction of T0.
    pub frozen_ratio: f64,
    /// Finish with a downhill simplex (the registered `simplex` at its defaults) from the best
    /// point.
    pub polish: bool,
    /// Evaluations the polish may spend.
    pub polish_budget: usize,
}

impl Default for AnnealingConfig {
    fn default() -> Self {
        AnnealingConfig {
            moves: MoveSet::Uniform,
            local_step: 0.5,
            local_step_exponent: 0.25,
            min_local_step: 0.01,
            accept: 0.85,
            infinity_moves: 50,
            cooling: 0.7,
            min_cooling_factor: 0.5,
            accepts_per_dimension: 10,
            moves_per_dimension: 50,
            steady_temperatures: 8,
            steady_tolerance: 1e-4,
            frozen_ratio: 1e-9,
            polish: false,
            polish_budget: 500,
        }
    }
}

impl AnnealingConfig {
    /// The run-time optimizer for `dimension` coordinates (values unchecked; see `build`).
    pub fn annealing(&self, dimension: usize) -> Result<Annealing, BuildError> {
        let polisher = if self.polish { Some(registry::default_optimizer("simplex", dimension)?) } else { None };
        Ok(Annealing {
            config: self.clone(),
            dimension,
            temperature: 0.0,
            start_temperature: 0.0,
            current: Vec::new(),
            current_cost: f64::INFINITY,
            steady_count: 0,
            steady_reference: [f64::INFINITY; 2],
            candidate: Vec::new(),
            accepted_costs: Vec::new(),
            phase: Phase::Annealing,
            metrics: AnnealingMetrics::default(),
            polisher,
            polished: false,
        })
    }
}

hexopt_core::plugin! {
    name: "annealing",
    summary: "Simulated annealing: White's start temperature, HRSV cooling, steady-state stop, optional simplex polish",
    example: r#"type = "annealing"
moves = "uniform"             # "uniform" (seed: one coordinate set anywhere in its range) or "local"
local_step = 0.5              # local moves: half-width at T0 (unit box) ...
local_step_exponent = 0.25    # ... times (T/T0)^exponent
min_local_step = 0.01         # local moves: smallest half-width
accept = 0.85                 # White: acceptance ratio wanted at T0
infinity_moves = 50           # White: moves at infinite temperature to measure sigma
cooling = 0.7                 # HRSV lambda
min_cooling_factor = 0.5      # T(i+1) >= this * T(i)
accepts_per_dimension = 10    # equilibrium: this many accepted moves per coordinate ...
moves_per_dimension = 50      # ... or this many tries per coordinate, per temperature
steady_temperatures = 8       # steady state: current and best cost unchanged over this many temperatures ...
steady_tolerance = 1e-4       # ... beyond this relative change
frozen_ratio = 1e-9           # stop when T < frozen_ratio * T0
polish = false                # finish with a downhill simplex from the best point
polish_budget = 500           # evaluations the polish may spend
"#,
    impl OptimizerConfig for AnnealingConfig {
        fn build(&self, dimension: usize) -> Result<Box<dyn Optimizer>, BuildError> {
            BuildError::check_range("accept", self.accept, 1e-6, 1.0 - 1e-6)?;
            BuildError::check_count("infinity_moves", self.infinity_moves, 2)?;
            BuildError::check_positive("cooling", self.cooling)?;
            BuildError::check_range("min_cooling_factor", self.min_cooling_factor, 0.0, 1.0 - 1e-9)?;
            BuildError::check_count("accepts_per_dimension", self.accepts_per_dimension, 1)?;
            BuildError::check_count("moves_per_dimension", self.moves_per_dimension, 1)?;
            BuildError::check_count("steady_temperatures", self.steady_temperatures, 1)?;
            BuildError::check_non_negative("steady_tolerance", self.steady_tolerance)?;
            BuildError::check_range("frozen_ratio", self.frozen_ratio, 0.0, 1.0)?;
            BuildError::check_range("local_step", self.local_step, 0.0, 1.0)?;
            BuildError::check_range("local_step_exponent", self.local_step_exponent, 0.0, 4.0)?;
            BuildError::check_range("min_local_step", self.min_local_step, 0.0, 1.0)?;
            if self.polish {
                BuildError::check_count("polish_budget", self.polish_budget, dimension + 2)?;
            }
            Ok(Box::new(self.annealing(dimension)?))
        }
    }
}

/// What one annealing step measured, recorded in the history.
#[derive(Debug, Clone, Default, Serialize)]
pub struct AnnealingMetrics {
    /// The temperature of the step (the cooling curve, proposal Fig. 29).
    pub temperature: f64,
    /// Standard deviation of the costs accepted at the temperature (HRSV's σ).
    pub sigma: f64,
    /// Accepted moves over tried moves at the temperature.
    pub acceptance_ratio: f64,
    /// The next temperature.
    pub next_temperature: f64,
    /// Half-width of local moves at the temperature (unit box), with `moves = "local"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub local_step: Option<f64>,
}

enum Phase {
    Annealing,
    Polishing { outer_limit: Option<usize>, finished: Termination },
    Done(Termination),
}

/// Simulated annealing at run time.
pub struct Annealing {
    config: AnnealingConfig,
    dimension: usize,
    temperature: f64,
    start_temperature: f64,
    current: Vec<f64>,
    current_cost: f64,
    steady_count: usize,
    steady_reference: [f64; 2],
    candidate: Vec<f64>,
    accepted_costs: Vec<f64>,
    phase: Phase,
    metrics: AnnealingMetrics,
    /// The optimizer of the final polish, where `polish` is on.
    polisher: Option<Box<dyn Optimizer>>,
    /// Whether the polish has begun in this run (its metrics are then the step's).
    polished: bool,
}

impl Annealing {
    fn local_radius(&self) -> f64 {
        let c = &self.config;
        (c.local_step * (self.temperature / self.start_temperature).powf(c.local_step_exponent)).max(c.min_local_step)
    }

    fn evaluate_candidate(&mut self, problem: &mut Problem<'_>) -> f64 {
        problem.evaluate(&self.candidate)
    }

    /// One temperature: moves until quasi-equilibrium; returns the accepted and tried counts.
    fn anneal_one_temperature(&mut self, problem: &mut Problem<'_>, rng: &mut Rng) -> (usize, usize) {
        let accept_target = self.config.accepts_per_dimension * self.dimension;
        let move_target = self.config.moves_per_dimension * self.dimension;
        self.accepted_costs.clear();
        let (mut tries, mut accepted) = (0, 0);
        while accepted < accept_target && tries < move_target && !problem.exhausted() {
            let radius = self.local_radius();
            moves::propose(self.config.moves, &self.current, radius, rng, &mut self.candidate);
            let f = self.evaluate_candidate(problem);
            tries += 1;
            let uphill = f - self.current_cost;
            if uphill <= 0.0 || rng.random::<f64>() < (-uphill / self.temperature).exp() {
                std::mem::swap(&mut self.current, &mut self.candidate);
                self.current_cost = f;
                self.accepted_costs.push(f);
                accepted += 1;
            }
        }
        (accepted, tries)
    }

    /// Steady state, frozen, or still going. Steady state: neither the current cost nor the best
    /// cost has moved beyond the tolerance over `steady_temperatures` temperatures (at a high
    /// temperature the current cost keeps moving, so the run goes on until the chain freezes).
    fn finished(&mut self, best_cost: f64) -> Option<Termination> {
        let tolerance = |reference: f64| self.config.steady_tolerance * reference.abs().max(f64::MIN_POSITIVE);
        let [current_ref, best_ref] = self.steady_reference;
        let moved = |now: f64, reference: f64| !reference.is_finite() || (now - reference).abs() > tolerance(reference);
        if moved(self.current_cost, current_ref) || moved(best_cost, best_ref) {
            self.steady_reference = [self.current_cost, best_cost];
            self.steady_count = 0;
        } else {
            self.steady_count += 1;
        }
        if self.steady_count >= self.config.steady_temperatures {
            Some(Termination::finished("steady_state"))
        } else if self.temperature < self.config.frozen_ratio * self.start_temperature {
            Some(Termination::finished("frozen"))
        } else {
            None
        }
    }

    fn report(&self, problem: &Problem<'_>, accepted: usize) -> StepReport {
        StepReport { current: self.current_cost, best: problem.run_best().1, accepted, run: 0 }
    }
}

impl Optimizer for Annealing {
    /// Evaluates `x0`, then measures σ∞ with `infinity_moves` moves that are all accepted (a
    /// random walk at infinite temperature) and sets White's start temperature. The annealing
    /// itself starts from `x0`.
    fn start(&mut self, problem: &mut Problem<'_>, x0: &[f64], rng: &mut Rng) {
        self.phase = Phase::Annealing;
        self.polished = false;
        problem.begin_run();
        self.current = x0.to_vec();
        self.candidate = x0.to_vec();
        self.current_cost = self.evaluate_candidate(problem);
        let mut walk = x0.to_vec();
        let mut costs = vec![self.current_cost];
        for _ in 0..self.config.infinity_moves {
            if problem.exhausted() {
                break;
            }
            moves::propose(self.config.moves, &walk, self.config.local_step, rng, &mut self.candidate);
            costs.push(self.evaluate_candidate(problem));
            walk.clone_from(&self.candidate);
        }
        let sigma = standard_deviation(&costs);
        let scale = self.current_cost.abs().max(1.0);
        // A flat cost gives σ∞ = 0; a tiny positive temperature then makes the run a descent.
        self.start_temperature = white_start_temperature(sigma, self.config.accept).max(1e-12 * scale);
        self.temperature = self.start_temperature;
        self.steady_reference = [f64::INFINITY; 2];
        self.steady_count = 0;
    }

    fn step(&mut self, problem: &mut Problem<'_>, rng: &mut Rng) -> StepReport {
        match &mut self.phase {
            Phase::Annealing => {
                let temperature = self.temperature;
                let local_step = (self.config.moves == MoveSet::Local).then(|| self.local_radius());
                let (accepted, tries) = self.anneal_one_temperature(problem, rng);
                let sigma = standard_deviation(&self.accepted_costs);
                let c = &self.config;
                self.temperature = hrsv_next_temperature(self.temperature, sigma, c.cooling, c.min_cooling_factor);
                self.metrics = AnnealingMetrics {
                    temperature,
                    sigma,
                    acceptance_ratio: accepted as f64 / tries.max(1) as f64,
                    next_temperature: self.temperature,
                    local_step,
                };
                if let Some(finished) = self.finished(problem.run_best().1) {
                    self.phase = if let Some(polisher) = self.polisher.as_mut().filter(|_| !problem.exhausted()) {
                        let limit = problem.evaluations() + self.config.polish_budget;
                        let outer_limit =
                            problem.set_local_limit(Some(problem.local_limit().map_or(limit, |l| l.min(limit))));
                        let best = problem.run_best().0.to_vec();
                        polisher.start(problem, &best, rng);
                        Phase::Polishing { outer_limit, finished }
                    } else {
                        Phase::Done(finished)
                    };
                }
                self.report(problem, accepted)
            }
            Phase::Polishing { outer_limit, finished } => {
                let Some(polisher) = self.polisher.as_mut() else {
                    self.phase = Phase::Done(finished.clone());
                    return self.report(problem, 0);
                };
                let best_before = problem.run_best().1;
                let report = polisher.step(problem, rng);
                self.polished = true;
                if report.best < best_before {
                    self.current_cost = report.best;
                }
                if polisher.termination().is_some() || problem.exhausted() {
                    problem.set_local_limit(*outer_limit);
                    self.phase = Phase::Done(finished.clone());
                }
                self.report(problem, report.accepted)
            }
            Phase::Done(_) => self.report(problem, 0),
        }
    }

    fn termination(&self) -> Option<Termination> {
        match &self.phase {
            Phase::Done(t) => Some(t.clone()),
            _ => None,
        }
    }

    /// The annealing metrics of the last temperature, or the polisher's during the polish.
    fn metrics(&self) -> Option<&dyn erased_serde::Serialize> {
        match self.polisher.as_ref().filter(|_| self.polished) {
            Some(polisher) => polisher.metrics(),
            None => Some(&self.metrics),
        }
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "the tests compare results bit for bit")]
mod tests {
    use super::*;
    use crate::test_functions::{rastrigin_on_box, run};

    #[test]
    fn finds_the_global_minimum_of_2d_rastrigin_for_most_seeds() {
        let config = AnnealingConfig { moves: MoveSet::Local, polish: true, ..Default::default() };
        let found = (0..20)
            .filter(|&seed| {
                let outcome = run(&mut config.annealing(2).unwrap(), &mut rastrigin_on_box, &[0.9, 0.1], 20_000, seed);
                outcome.best_f < 1e-3
            })
            .count();
        assert!(found >= 18, "global minimum found for {found} of 20 seeds");
    }

    #[test]
    fn the_proposals_uniform_move_set_gets_into_the_global_basin() {
        // Uniform moves alone cannot resolve a minimum finely; the polish does.
        let config = AnnealingConfig { polish: true, ..Default::default() };
        let found = (0..20)
            .filter(|&seed| {
                run(&mut config.annealing(2).unwrap(), &mut rastrigin_on_box, &[0.9, 0.1], 20_000, seed).best_f < 1e-3
            })
            .count();
        assert!(found >= 18, "global minimum found for {found} of 20 seeds");
    }

    #[test]
    fn same_seed_same_result_bit_for_bit() {
        let config = AnnealingConfig::default();
        let a = run(&mut config.annealing(3).unwrap(), &mut rastrigin_on_box, &[0.2; 3], 5_000, 7);
        let b = run(&mut config.annealing(3).unwrap(), &mut rastrigin_on_box, &[0.2; 3], 5_000, 7);
        assert_eq!(a.best_f.to_bits(), b.best_f.to_bits());
        assert_eq!(a.best_x, b.best_x);
        let c = run(&mut config.annealing(3).unwrap(), &mut rastrigin_on_box, &[0.2; 3], 5_000, 8);
        assert_ne!(a.best_x, c.best_x, "another seed takes another path");
    }

    #[test]
    fn stops_at_steady_state_and_never_returns_worse_than_seen() {
        let mut seen_best = f64::INFINITY;
        let mut f = |x: &[f64]| {
            let v = rastrigin_on_box(x);
            seen_best = seen_best.min(v);
            v
        };
        let outcome = run(&mut AnnealingConfig::default().annealing(2).unwrap(), &mut f, &[0.5, 0.5], 1_000_000, 3);
        assert!(
            [Termination::finished("steady_state"), Termination::finished("frozen")].contains(&outcome.termination),
            "{:?}",
            outcome.termination
        );
        assert_eq!(outcome.best_f, seen_best);
    }
}
