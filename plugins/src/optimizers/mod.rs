//! `Optimizer` plugins: downhill simplex, simulated annealing (HRSV schedule), CMA-ES, and
//! restarts around any of them.

pub mod annealing;
pub mod cmaes;
mod parallel_runs;
pub mod restarts;
pub mod simplex;

#[cfg(test)]
mod tests {
    use hexopt_core::traits::OptimizerConfig;
    use proptest::prelude::*;

    use crate::test_functions::{rosenbrock_on_box, run};

    /// Every optimizer, with and without the restart wrapper and the annealing's polish.
    const CONFIGS: [&str; 9] = [
        r#"type = "cmaes""#,
        "type = \"cmaes\"\nactive = false",
        r#"type = "simplex""#,
        "type = \"simplex\"\nadaptive = true",
        r#"type = "annealing""#,
        "type = \"annealing\"\nmoves = \"local\"\npolish = true",
        "type = \"restarts\"\nruns = 4\n[inner]\ntype = \"simplex\"",
        "type = \"restarts\"\nruns = 3\n[inner]\ntype = \"annealing\"",
        "type = \"restarts\"\nruns = 3\nparallel = true\n[inner]\ntype = \"annealing\"",
    ];

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn no_optimizer_calls_the_cost_more_often_than_the_budget(
            config in 0..CONFIGS.len(), budget in 0usize..40, dimension in 1usize..7, seed in 0u64..1000,
        ) {
            let config: Box<dyn OptimizerConfig> = toml::from_str(CONFIGS[config]).unwrap();
            let mut optimizer = config.build(dimension).unwrap();
            let mut calls = 0usize;
            let mut f = |x: &[f64]| { calls += 1; rosenbrock_on_box(x) };
            let outcome = run(optimizer.as_mut(), &mut f, &vec![0.3; dimension], budget, seed);
            prop_assert!(outcome.evaluations <= budget);
            prop_assert_eq!(calls, outcome.evaluations);
            prop_assert_eq!(outcome.best_x.len(), dimension);
        }
    }
}
