//! The scenario matrix: every shipped scenario loads, runs on a small budget, and its best cost
//! is never above its initial cost; its resolved file loads back to the same scenario.

use hexopt::core::optimize::History;
use hexopt::core::results::{RunOptions, optimize};

use hexopt::core::scenario::Override;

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

/// Search spaces, optimizers and cost combinations of the matrix, as `--set` values.
const SEARCH_SPACES: &[&str] = &[
    r#"{ type = "joint_knots", knots = 2 }"#,
    r#"{ type = "joint_knots", knots = 1, tolerance_range = [0.5, 30.0] }"#,
    r#"{ type = "spatial_knots", knots = 2, knot_lead = true }"#,
    r#"{ type = "spatial_knots", knots = 1 }"#,
    r#"{ type = "temporal", steps = 3 }"#,
    r#"{ type = "temporal", steps = 2, step_length = 2.0, search_step_length = false }"#,
];
const OPTIMIZERS: &[&str] = &[
    r#"{ type = "simplex" }"#,
    r#"{ type = "simplex", adaptive = true }"#,
    r#"{ type = "annealing", moves = "local" }"#,
    r#"{ type = "restarts", runs = 2, inner = { type = "annealing", polish = true, polish_budget = 40 } }"#,
];
const COSTS: &[&str] = &[
    r#"[{ type = "time" }]"#,
    r#"[{ type = "time" }, { type = "kinematic_limit", mode = "depth" }, { type = "kinematic_limit", ground_height = 0.0 }]"#,
    r#"[{ type = "time" }, { type = "obstacle", weight = 50.0, margin = 0.05 }, { type = "obstacle", mode = "indicator" }]"#,
];

fn matrix_overrides(search: &str, optimizer: &str, costs: &str) -> Vec<Override> {
    [format!("search={search}"), format!("optimizer={optimizer}"), format!("costs={costs}"), "budget=120".into()]
        .iter()
        .map(|s| Override::parse(s).unwrap())
        .collect()
}

#[test]
fn every_search_space_optimizer_and_cost_combination_runs_and_never_ends_worse() {
    let base = super::support::scenarios_dir().join("two_joint_obstacle.toml");
    let mut runs = 0;
    for search in SEARCH_SPACES {
        for optimizer in OPTIMIZERS {
            for costs in COSTS {
                let label = format!("search {search}, optimizer {optimizer}, costs {costs}");
                let scenario = hexopt::load_scenario_with(&base, &matrix_overrides(search, optimizer, costs))
                    .unwrap_or_else(|e| panic!("{label}: {e}"));
                let r = optimize(&scenario, RunOptions { seed: Some(5), budget: None }, &mut History::default())
                    .unwrap()
                    .result;
                assert!(r.evaluations <= 120, "{label}: {} evaluations", r.evaluations);
                assert!(r.best.cost <= r.initial.cost, "{label}: best {} > initial {}", r.best.cost, r.initial.cost);
                assert_eq!(r.failed_evaluations, 0, "{label}: {:?}", r.last_failure);
                assert_eq!(r.best.terms.len(), costs.matches("type").count(), "{label}: every term is reported");
                runs += 1;
            }
        }
    }
    assert_eq!(runs, SEARCH_SPACES.len() * OPTIMIZERS.len() * COSTS.len());
}

#[test]
fn the_energy_term_does_not_apply_to_a_model_without_forces_and_says_so() {
    let base = super::support::scenarios_dir().join("two_joint_swing.toml");
    for search in SEARCH_SPACES.iter().take(1) {
        let overrides = matrix_overrides(search, OPTIMIZERS[0], r#"[{ type = "time" }, { type = "energy" }]"#);
        let e = hexopt::load_scenario_with(&base, &overrides).err().unwrap().to_string();
        assert!(e.contains("costs[1].type") && e.contains("first_order_two_joint") && e.contains("forces"), "{e}");
    }
}
