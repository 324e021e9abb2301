//! The proposal's two-joint task (Sec 8, Fig. 31): what the optimized motion must show.

use hexopt::core::optimize::History;
use hexopt::core::run::{RunOptions, optimize};
use proptest::prelude::*;

use super::support::shipped;

#[test]
fn commanding_the_goal_at_once_takes_about_6_75_s() {
    let mut evaluator = shipped("two_joint_swing").evaluator().unwrap();
    let direct = evaluator.evaluate_direct();
    assert!(direct.reached);
    // τ_sw = 1.5 s at stick −90°: 1.5·ln(180°/2°) = 6.7495 s.
    assert!((direct.time_s - 1.5 * 90f64.ln()).abs() < 2e-3, "{}", direct.time_s);
}

#[test]
fn cmaes_and_the_annealing_beat_the_direct_command_by_10_percent_for_seeds_1_to_5_by_pulling_the_stick_in() {
    // The default scenario (CMA-ES) and the same task with the proposal's annealing.
    for name in ["two_joint_swing", "two_joint_swing_annealing"] {
        seeds_1_to_5_find_the_stick_pulled_in(name);
    }
}

fn seeds_1_to_5_find_the_stick_pulled_in(name: &str) {
    let scenario = shipped(name);
    let mut best_times = Vec::new();
    for seed in 1..=5 {
        let r = optimize(&scenario, RunOptions { seed: Some(seed), budget: None, threads: 1 }, &mut History::default())
            .unwrap()
            .result;
        assert!(r.best.reached, "{name}, seed {seed}");
        assert!(
            r.best.time_s <= 0.9 * r.direct.time_s,
            "{name}, seed {seed}: {} s vs {} s",
            r.best.time_s,
            r.direct.time_s
        );
        let mut evaluator = scenario.evaluator().unwrap();
        let rollout = evaluator.rollout(Some(&r.best.vector)).unwrap();
        let deepest_stick = rollout.series(&rollout.q, 1).fold(f64::INFINITY, f64::min).to_degrees();
        assert!(deepest_stick < -120.0, "{name}, seed {seed}: the stick only went to {deepest_stick}°");
        best_times.push(r.best.time_s);
    }
    let best = best_times.iter().copied().fold(f64::INFINITY, f64::min);
    for (seed, t) in best_times.iter().enumerate() {
        assert!(*t <= 1.01 * best, "{name}, seed {}: {t} s vs the best {best} s", seed + 1);
    }
}

#[test]
fn the_restarted_simplex_also_beats_the_direct_command() {
    let r =
        optimize(&shipped("two_joint_swing_simplex"), RunOptions::default(), &mut History::default()).unwrap().result;
    assert!(r.best.reached && r.best.time_s <= 0.9 * r.direct.time_s, "{} vs {}", r.best.time_s, r.direct.time_s);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// The time-to-goal cost is continuous: a tiny step of the knot changes it a little
    /// (bounded by the knot switching being resolved to one simulation step).
    #[test]
    fn the_time_cost_is_nearly_continuous_in_the_knot(u in 0.05f64..0.95, v in 0.05f64..0.95) {
        let scenario = shipped("two_joint_swing");
        let mut evaluator = scenario.evaluator().unwrap();
        let a = evaluator.evaluate(&[u, v]);
        let b = evaluator.evaluate(&[u + 1e-7, v + 1e-7]);
        prop_assume!(a.reached && b.reached);
        prop_assert!((a.time_s - b.time_s).abs() <= 2.0 * scenario.file.machine.time_step, "{} vs {}", a.time_s, b.time_s);
    }
}
