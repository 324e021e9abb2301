//! The scenario matrix: every shipped scenario loads, runs on a small budget and improves on its
//! initial point, with a best that a fresh evaluator reproduces bit for bit; its resolved file
//! loads back to the same scenario.

use hexopt::core::optimize::History;
use hexopt::core::run::{RunOptions, optimize};

use hexopt::core::scenario::Override;

use super::support::shipped_scenarios;

#[test]
fn every_shipped_scenario_improves_on_its_initial_point_with_a_reproducible_best() {
    let files = shipped_scenarios();
    assert!(files.len() >= 2, "{files:?}");
    for path in files {
        let scenario = hexopt::load_scenario(&path).unwrap_or_else(|e| panic!("{e}"));
        let output =
            optimize(&scenario, RunOptions { seed: Some(3), budget: Some(400), threads: 1 }, &mut History::default())
                .unwrap();
        let r = &output.result;
        let name = path.display();
        assert!(r.evaluations <= 400, "{name}: {} evaluations", r.evaluations);
        assert!(
            r.best.cost < r.initial.cost,
            "{name}: best {} is no better than initial {}",
            r.best.cost,
            r.initial.cost
        );
        assert!(r.best.cost.is_finite() && r.failed_evaluations == 0, "{name}: {:?}", r.last_failure);
        // The optimizer's best, as its history last reported it, is the cost a fresh evaluator
        // gives the best vector: no state leaks from one rollout into the next.
        assert_eq!(r.history.last().unwrap().best.to_bits(), r.best.cost.to_bits(), "{name}");
        let fresh = hexopt::load_scenario(&path).unwrap().evaluator().unwrap().evaluate(&r.best.vector);
        assert_eq!(fresh.cost.to_bits(), r.best.cost.to_bits(), "{name}");
    }
}

#[test]
fn every_shipped_scenario_bounds_its_rollouts_and_its_budget() {
    // Each scenario's horizon bounds every rollout, and its budget the number of them.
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
        let (mut a, mut b) = (scenario.evaluator().unwrap(), again.evaluator().unwrap());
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
fn every_search_space_optimizer_and_cost_combination_runs_and_reports_its_best() {
    let base = super::support::scenarios_dir().join("two_joint_obstacle.toml");
    let mut runs = 0;
    for search in SEARCH_SPACES {
        for optimizer in OPTIMIZERS {
            for costs in COSTS {
                let label = format!("search {search}, optimizer {optimizer}, costs {costs}");
                let scenario = hexopt::load_scenario_with(&base, &matrix_overrides(search, optimizer, costs))
                    .unwrap_or_else(|e| panic!("{label}: {e}"));
                let r = optimize(
                    &scenario,
                    RunOptions { seed: Some(5), budget: None, threads: 1 },
                    &mut History::default(),
                )
                .unwrap()
                .result;
                assert!(r.evaluations <= 120, "{label}: {} evaluations", r.evaluations);
                assert_eq!(r.history.last().unwrap().best.to_bits(), r.best.cost.to_bits(), "{label}");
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

#[test]
fn a_reached_goal_means_the_machine_is_at_rest_there_for_the_settle_time() {
    for path in shipped_scenarios() {
        let scenario = hexopt::load_scenario(&path).unwrap();
        let output =
            optimize(&scenario, RunOptions { seed: Some(1), budget: Some(60), threads: 1 }, &mut History::default())
                .unwrap();
        let task = &scenario.task;
        for (name, rollout) in &output.rollouts {
            let r = rollout.as_ref().unwrap();
            let label = format!("{} {name}", path.display());
            let Some(t0) = r.time_to_goal else { continue };
            assert!(r.reached && t0 <= task.horizon, "{label}");
            // From the time to goal to the end of the record (at least the settle time), every
            // joint is within its tolerances of the goal.
            assert!(r.t[r.len() - 1] - t0 >= task.settle_time - 1e-9, "{label}: the hold is in the record");
            for k in (0..r.len()).filter(|&k| r.t[k] >= t0) {
                for j in 0..r.joints {
                    let (q, v) = (r.q[k * r.joints + j], r.qd[k * r.joints + j]);
                    assert!((q - task.goal[j]).abs() <= task.goal_tolerance[j] + 1e-12, "{label}: joint {j} at {q}");
                    assert!(v.abs() <= task.velocity_tolerance[j] + 1e-12, "{label}: joint {j} moving at {v}");
                }
            }
        }
    }
}
