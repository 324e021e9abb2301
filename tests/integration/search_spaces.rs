//! The three search spaces on the toy task: each beats commanding the goal at once, the best
//! comes within 10% of the time-optimal limit, and an obstacle in the way is avoided.

use hexopt::core::model::Obstacle;
use hexopt::core::optimize::History;
use hexopt::core::run::{RunOptions, RunResult, optimize};
use nalgebra::Point3;

use hexopt::core::scenario::Override;

use super::support::{scenarios_dir, shipped};

fn run(name: &str) -> RunResult {
    optimize(&shipped(name), RunOptions::default(), &mut History::default()).unwrap().result
}

#[test]
fn every_search_space_beats_the_direct_command_and_none_beats_the_proven_lower_bound() {
    let limit = hexopt::commands::bound(&shipped("two_joint_swing"), 1.0).unwrap();
    assert!(
        limit.bracket.lower_bound_s < limit.bracket.estimate_s
            && limit.bracket.estimate_s < limit.bracket.achieved_s + 0.02,
        "{limit:?}"
    );
    let mut best = f64::INFINITY;
    for name in ["two_joint_swing", "two_joint_swing_spatial", "two_joint_swing_temporal"] {
        let r = run(name);
        assert!(
            r.best.reached && r.best.time_s < r.direct.time_s,
            "{name}: {} s vs {} s",
            r.best.time_s,
            r.direct.time_s
        );
        // Nothing beats the proven bound.
        assert!(
            r.best.time_s >= limit.bracket.lower_bound_s,
            "{name}: {} s below the bound {} s",
            r.best.time_s,
            limit.bracket.lower_bound_s
        );
        best = best.min(r.best.time_s);
    }
    assert!(
        best <= 1.10 * limit.bracket.achieved_s,
        "best {best} s vs the shot program's {} s",
        limit.bracket.achieved_s
    );
}

#[test]
fn the_shot_program_replayed_through_the_simulator_takes_the_time_the_bound_reports() {
    // The second method's commands as a fixed-step `temporal` stream: the simulator, with the
    // bound's goal condition (position only, no hold), reaches the goal when the bound says.
    let limit = hexopt::commands::bound(&shipped("two_joint_swing"), 1.0).unwrap();
    let commands: Vec<Vec<f64>> = serde_json::from_value(limit.report["achieved_commands"].clone()).unwrap();
    let interval = limit.report["achieved_interval_s"].as_f64().unwrap();
    let steps = commands.len();
    let overrides: Vec<Override> = [
        format!(
            "search={{ type = \"temporal\", steps = {steps}, step_length = {interval}, search_step_length = false }}"
        ),
        "task.velocity_tolerance=1000.0".into(),
        "task.settle_time=0.0".into(),
    ]
    .iter()
    .map(|s| Override::parse(s).unwrap())
    .collect();
    let scenario = hexopt::load_scenario_with(&scenarios_dir().join("two_joint_swing.toml"), &overrides).unwrap();
    let joints = scenario.joints().to_vec();
    let vector: Vec<f64> = commands
        .iter()
        .flat_map(|row| row.iter().zip(&joints).map(|(v, j)| j.to_unit(j.from_display(*v))).collect::<Vec<_>>())
        .collect();
    let e = scenario.evaluator().unwrap().evaluate(&vector);
    assert!(e.reached, "{e:?}");
    assert!(
        (e.time_s - limit.bracket.achieved_s).abs() <= 0.011,
        "simulator {} s vs the bound's replay {} s",
        e.time_s,
        limit.bracket.achieved_s
    );
    assert!(e.time_s >= limit.bracket.lower_bound_s);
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
                let p: Point3<f64> = w[0] + (w[1] - w[0]) * (f64::from(i) / 100.0);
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

const TRUCK: &str =
    r#"task.obstacles=[{ shape = "box", name = "truck", min = [-1.2, 0.0, -9.0], max = [1.2, 4.5, -3.0] }]"#;

#[test]
fn an_obstacle_of_the_task_counts_without_an_obstacle_term() {
    // The default scenario has no obstacle term; a truck across its swing is still avoided,
    // and the motions that hit it say so instead of claiming the goal.
    let scenario =
        hexopt::load_scenario_with(&scenarios_dir().join("two_joint_swing.toml"), &[Override::parse(TRUCK).unwrap()])
            .unwrap();
    let r = optimize(&scenario, RunOptions::default(), &mut History::default()).unwrap().result;
    assert!(!r.best.terms.contains_key("obstacle"), "no obstacle term: {:?}", r.best.terms);
    let hit = r.direct.collision.as_ref().expect("the direct swing hits the truck");
    assert!(!r.direct.reached && hit.obstacle == "truck" && hit.depth > 0.5, "{:?}", r.direct);
    assert!(r.best.reached && r.best.collision.is_none(), "{:?}", r.best);
    assert_eq!(deepest_penetration(&scenario, Some(&r.best.vector)), 0.0);
}

#[test]
fn a_task_that_starts_or_ends_inside_an_obstacle_is_refused() {
    let path = scenarios_dir().join("two_joint_swing.toml");
    for (obstacle, key) in [
        // Around the start pose's tip (the swing at 0° points along +x).
        (r#"task.obstacles=[{ shape = "sphere", center = [7.0, 3.0, 0.0], radius = 2.0 }]"#, "task.start"),
        (r#"task.obstacles=[{ shape = "sphere", center = [-7.0, 3.0, 0.0], radius = 2.0 }]"#, "task.goal"),
        (r#"task.obstacles=[{ shape = "sphere", center = [0.0, 0.0, 0.0], radius = 1e300 }]"#, "task.obstacles[0]"),
    ] {
        let e = hexopt::load_scenario_with(&path, &[Override::parse(obstacle).unwrap()]).err().unwrap().to_string();
        assert!(e.contains(&format!("at `{key}`")), "{obstacle}: {e}");
    }
}
