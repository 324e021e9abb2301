//! The same scenario and seed give the same result, bit for bit.

use hexopt::core::optimize::History;
use hexopt::core::run::{RunOptions, RunResult, optimize};
use proptest::prelude::*;

use super::support::shipped;

fn result(name: &str, seed: u64, budget: usize) -> RunResult {
    let mut r = optimize(
        &shipped(name),
        RunOptions { seed: Some(seed), budget: Some(budget), threads: 1 },
        &mut History::default(),
    )
    .unwrap()
    .result;
    r.wall_s = 0.0;
    r
}

#[test]
fn same_seed_same_result_bit_for_bit() {
    for name in ["two_joint_swing", "two_joint_swing_simplex"] {
        let (a, b) = (result(name, 11, 3000), result(name, 11, 3000));
        assert_eq!(serde_json::to_string(&a).unwrap(), serde_json::to_string(&b).unwrap(), "{name}");
        assert_eq!(a.best.cost.to_bits(), b.best.cost.to_bits());
    }
}

#[test]
fn any_number_of_threads_gives_the_same_result_bit_for_bit() {
    // CMA-ES evaluates each generation as one batch, spread over the threads; the loaded
    // excavator's model fails some evaluations, which must be counted the same way.
    let set = |s: &str| hexopt::core::scenario::Override::parse(s).unwrap();
    for (name, budget) in [("two_joint_swing", 2000), ("excavator_swing_dump", 300)] {
        let scenario = hexopt::load_scenario_with(
            &super::support::scenarios_dir().join(format!("{name}.toml")),
            &[set(r#"optimizer={ type = "cmaes" }"#), set("search.knots=3")],
        )
        .unwrap();
        let run = |threads| {
            let options = RunOptions { seed: Some(4), budget: Some(budget), threads };
            let mut r = optimize(&scenario, options, &mut History::default()).unwrap().result;
            r.wall_s = 0.0;
            serde_json::to_string(&r).unwrap()
        };
        let one = run(1);
        assert_eq!(one, run(2), "{name}: two threads");
        assert_eq!(one, run(3), "{name}: three threads");
    }
    // Restarts side by side: each round's points, one per run, as one batch.
    let scenario = hexopt::load_scenario_with(
        &super::support::scenarios_dir().join("two_joint_swing_annealing.toml"),
        &[set("optimizer.parallel=true")],
    )
    .unwrap();
    let run = |threads| {
        let options = RunOptions { seed: Some(4), budget: Some(3000), threads };
        let mut r = optimize(&scenario, options, &mut History::default()).unwrap().result;
        r.wall_s = 0.0;
        r
    };
    let one = run(1);
    assert!(one.optimizer.contains("side by side"), "{}", one.optimizer);
    assert!(one.evaluations <= 3000 && one.best.reached, "{one:?}");
    for threads in [2, 3] {
        assert_eq!(
            serde_json::to_string(&one).unwrap(),
            serde_json::to_string(&run(threads)).unwrap(),
            "{threads} threads"
        );
    }
}

#[test]
fn another_seed_takes_another_path() {
    let (a, b) = (result("two_joint_swing", 1, 3000), result("two_joint_swing", 2, 3000));
    assert_ne!(a.history, b.history);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn evaluating_a_vector_is_a_pure_function(u in 0.0f64..=1.0, v in 0.0f64..=1.0) {
        let scenario = shipped("two_joint_swing");
        let mut evaluator = scenario.evaluator().unwrap();
        let first = evaluator.evaluate(&[u, v]);
        evaluator.evaluate(&[1.0 - u, 1.0 - v]);
        let again = evaluator.evaluate(&[u, v]);
        prop_assert_eq!(first.cost.to_bits(), again.cost.to_bits());
        prop_assert_eq!(evaluator.cost(&[u, v]).to_bits(), first.cost.to_bits());
        prop_assert!(first.cost.is_finite() && first.cost > 0.0);
        if first.reached {
            prop_assert!(first.time_s <= scenario.task.horizon);
        }
    }
}
