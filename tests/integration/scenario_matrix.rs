//! The scenario matrix: every shipped scenario loads, runs on a small budget, and its best cost
//! is never above its initial cost; its resolved file loads back to the same scenario.

use hexopt::core::optimize::History;
use hexopt::core::results::{RunOptions, optimize};

use super::support::shipped_scenarios;

#[test]
fn every_shipped_scenario_runs_and_never_ends_worse_than_it_started() {
    let files = shipped_scenarios();
    assert!(files.len() >= 2, "{files:?}");
    for path in files {
        let scenario = hexopt::load_scenario(&path).unwrap_or_else(|e| panic!("{e}"));
        let output =
            optimize(&scenario, RunOptions { seed: Some(3), budget: Some(400) }, &mut History::default()).unwrap();
        let r = &output.result;
        assert!(r.evaluations <= 400, "{}: {} evaluations", path.display(), r.evaluations);
        assert!(r.best.cost <= r.initial.cost, "{}: best {} > initial {}", path.display(), r.best.cost, r.initial.cost);
        assert!(r.best.cost.is_finite() && r.failed_evaluations == 0, "{}: {:?}", path.display(), r.last_failure);
        assert!(!r.history.is_empty());
    }
}

#[test]
fn every_shipped_scenario_runs_in_a_few_seconds_of_simulated_time_per_evaluation() {
    // What "runs in a few seconds" rests on: each scenario's horizon bounds every rollout.
    for path in shipped_scenarios() {
        let scenario = hexopt::load_scenario(&path).unwrap();
        assert!(scenario.task.horizon <= 60.0, "{}", path.display());
        assert!(scenario.file.budget <= 50_000, "{}", path.display());
    }
}

#[test]
fn a_resolved_scenario_loads_back_to_the_same_scenario() {
    for path in shipped_scenarios() {
        let scenario = hexopt::load_scenario(&path).unwrap();
        let resolved = scenario.resolved_toml().unwrap();
        let again = hexopt::scenario_from_toml(&resolved, &path).unwrap_or_else(|e| panic!("{e}\n{resolved}"));
        assert_eq!(again.resolved_toml().unwrap(), resolved);
        let (mut a, mut b) = (scenario.evaluator(), again.evaluator());
        let x0 = a.search().initial_point();
        assert_eq!(a.cost(&x0).to_bits(), b.cost(&x0).to_bits());
    }
}
