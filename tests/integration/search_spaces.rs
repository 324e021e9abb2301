//! The three search spaces on the toy task: each beats commanding the goal at once, the best
//! comes within 10% of the time-optimal limit, and an obstacle in the way is avoided.

use hexopt::core::model::Obstacle;
use hexopt::core::optimize::History;
use hexopt::core::results::{RunOptions, RunResult, optimize};
use nalgebra::Point3;

use super::support::shipped;

fn run(name: &str) -> RunResult {
    optimize(&shipped(name), RunOptions::default(), &mut History::default()).unwrap().result
}

#[test]
fn every_search_space_beats_the_direct_command_and_the_best_is_within_10_percent_of_the_limit() {
    let limit = hexopt::commands::bound(&shipped("two_joint_swing"), 1.0).unwrap();
    assert!((limit.policy_time_s - limit.time_s).abs() < 0.02 * limit.time_s, "{limit:?}");
    let mut best = f64::INFINITY;
    for name in ["two_joint_swing", "two_joint_swing_spatial", "two_joint_swing_temporal"] {
        let r = run(name);
        assert!(
            r.best.reached && r.best.time_s < r.direct.time_s,
            "{name}: {} s vs {} s",
            r.best.time_s,
            r.direct.time_s
        );
        // Nothing beats the limit (the simulator's 10 ms step may round a little below it).
        assert!(r.best.time_s >= 0.98 * limit.time_s, "{name}: {} s below the limit {} s", r.best.time_s, limit.time_s);
        best = best.min(r.best.time_s);
    }
    assert!(best <= 1.10 * limit.time_s, "best {best} s vs limit {} s", limit.time_s);
}

/// The deepest any link reaches into an obstacle along the rollout, by sampling each link
/// segment densely (independent of the cost term's exact segment geometry).
fn deepest_penetration(scenario: &hexopt::core::Scenario, vector: Option<&[f64]>) -> f64 {
    let mut evaluator = scenario.evaluator().unwrap();
    let rollout = evaluator.rollout(vector).unwrap().clone();
    let mut points = Vec::new();
    let mut deepest: f64 = 0.0;
    for k in 0..rollout.len() {
        scenario.linkage.link_points(rollout.q_at(k), &mut points);
        for w in points.windows(2) {
            for i in 0..=100 {
                let p: Point3<f64> = w[0] + (w[1] - w[0]) * (i as f64 / 100.0);
                for o in &scenario.task.obstacles {
                    deepest = deepest.max(-o.signed_distance(&p));
                }
            }
        }
    }
    deepest
}

#[test]
fn the_optimized_motion_avoids_the_obstacle_the_direct_motion_hits_and_reaches_the_goal() {
    let scenario = shipped("two_joint_obstacle");
    assert!(matches!(scenario.task.obstacles[..], [Obstacle::Box { .. }]));
    assert!(deepest_penetration(&scenario, None) > 0.5, "the direct motion goes through the box");
    let r = run("two_joint_obstacle");
    assert!(r.best.reached, "{:?}", r.best);
    assert_eq!(deepest_penetration(&scenario, Some(&r.best.vector)), 0.0);
    assert_eq!(r.best.terms["obstacle"], 0.0);
    assert!(r.best.time_s < r.direct.time_s);
}
