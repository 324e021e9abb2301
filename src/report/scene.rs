//! The data the report's 3-D viewer animates, as JSON: each motion's link points and tip over
//! time, the obstacles and the ground.

use hexopt_core::run::RunResult;
use hexopt_core::{Evaluation, Rollout, Scenario};
use nalgebra::Point3;
use serde_json::{Value, json};

/// At most this many frames of a motion go into the report (longer rollouts are thinned evenly,
/// their last sample kept), so a long horizon does not make a page of many megabytes.
pub const MAX_FRAMES: usize = 1500;

/// Line colours of the motions in their order, as the plots' palette (a run's best, initial,
/// direct and operator motions; a comparison's reference and model).
const COLORS: [&str; 4] = ["#005ab5", "#dc3220", "#288c3c", "#7846a0"];

/// A millimetre is enough for a drawing.
fn mm(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

fn point(p: &Point3<f64>) -> [f64; 3] {
    [mm(p.x), mm(p.y), mm(p.z)]
}

/// The samples of `rollout` the report shows: every one up to `MAX_FRAMES`, else evenly thinned,
/// always ending with the last.
fn frames(rollout: &Rollout) -> Vec<usize> {
    let n = rollout.len();
    let stride = n.div_ceil(MAX_FRAMES).max(1);
    let mut frames: Vec<usize> = (0..n).step_by(stride).collect();
    if n > 0 && frames.last() != Some(&(n - 1)) {
        frames.push(n - 1);
    }
    frames
}

/// A motion the viewer animates.
pub struct SceneMotion<'a> {
    /// Its name, by which the page and its tests find it (`best`, `reference`, `model`, …).
    pub name: &'a str,
    /// Its legend label.
    pub label: String,
    /// Its rollout.
    pub rollout: &'a Rollout,
}

/// The scene as JSON: `motions` (name, label, colour, times, link points per frame, tips),
/// `obstacles` as the scenario gives them, the ground at grade (y = 0), and `focus`, the tip at
/// the task's first goal (the dump of a loading cycle), which the camera looks across.
pub fn scene_json(scenario: &Scenario, motions: &[SceneMotion<'_>]) -> Value {
    let task = &scenario.task;
    let first_goal = task.segments.first().map_or(&task.goal, |s| &s.goal);
    let focus = point(&scenario.linkage.tip(first_goal));
    let mut links = Vec::new();
    let motions: Vec<Value> = motions
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let keep = frames(m.rollout);
            let t: Vec<f64> = keep.iter().map(|&k| mm(m.rollout.t[k])).collect();
            let chain: Vec<Vec<[f64; 3]>> = keep
                .iter()
                .map(|&k| {
                    scenario.linkage.link_points(m.rollout.q_at(k), &mut links);
                    links.iter().map(point).collect()
                })
                .collect();
            let tip: Vec<[f64; 3]> = keep.iter().map(|&k| point(&m.rollout.tip[k])).collect();
            json!({
                "name": m.name,
                "label": m.label,
                "color": COLORS[i % COLORS.len()],
                "t": t,
                "links": chain,
                "tip": tip,
            })
        })
        .collect();
    json!({
        "motions": motions,
        "obstacles": scenario.task.obstacles,
        "ground": 0.0,
        "focus": focus,
    })
}

/// The evaluation `result` records for the motion named `name` (`best`, `initial`, `direct`,
/// `operator`).
pub fn evaluation_of<'a>(result: &'a RunResult, name: &str) -> Option<&'a Evaluation> {
    match name {
        "best" => Some(&result.best),
        "initial" => Some(&result.initial),
        "direct" => Some(&result.direct),
        "operator" => result.operator.as_ref(),
        _ => None,
    }
}

/// A run's motion's legend label: its title and time to goal (`optimized (9.03 s)`), or that it
/// did not reach the goal.
pub fn label_of(result: &RunResult, name: &str) -> String {
    motion_label(name, evaluation_of(result, name))
}

/// The legend label of the motion `name` evaluated as `evaluation`.
pub fn motion_label(name: &str, evaluation: Option<&Evaluation>) -> String {
    match evaluation {
        Some(e) if e.reached => format!("{} ({:.2} s)", title(name), e.time_s),
        _ => format!("{} (not reached)", title(name)),
    }
}

/// The name a reader sees for a motion.
pub fn title(name: &str) -> &str {
    match name {
        "best" => "optimized",
        "direct" => "goal at once",
        "replay" => "recorded commands",
        other => other,
    }
}
