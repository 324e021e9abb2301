//! `report.html`: one self-contained page per run, simulation or comparison, every asset inline,
//! that opens offline in any browser. The machine moves in 3-D among the task's obstacles
//! (three.js, inlined): along a run's best, initial, direct and operator's motions, a
//! simulation's one motion, or a replay through the reference and the model side by side; below
//! it the summary table and the plots.

mod comparison;
mod page;
mod scene;
mod summary;

use std::path::Path;

use hexopt_core::run::RunResult;
use hexopt_core::{Evaluation, HexoptError, Rollout, Scenario};

pub use comparison::{ComparisonSummary, JointShare};
pub use scene::label_of;
use scene::{SceneMotion, motion_label, scene_json};

/// The report's file name in a result directory.
pub const REPORT: &str = "report.html";

/// The plots of a result directory the report shows, in order, with their captions; a plot the
/// run did not write is left out.
pub const PLOTS: &[(&str, &str)] = &[
    ("tip_paths.svg", "The tip's path against the obstacles"),
    ("joint_paths.svg", "Joint positions"),
    ("actuators.svg", "Spool commands, joint velocities and cylinder lengths of the optimized motion"),
    ("machine.svg", "Pumps and engine along the optimized motion"),
    ("cost_per_step.svg", "Cost per step"),
    ("cooling_curve.svg", "Cooling curve"),
    ("evaluations_per_step.svg", "Evaluations per step"),
];

/// The plots of a comparison's directory the report shows, in order, with their captions.
const COMPARISON_PLOTS: &[(&str, &str)] = &[
    ("joint_responses.svg", "Each joint's spool command, position and velocity through the reference and the model"),
    ("joint_tip_errors.svg", "Each joint's share of the tip error"),
    ("tip_error.svg", "The tip error beside the tip's distance from the boom foot"),
];

/// The plots of a simulation's directory the report shows, in order, with their captions.
const SIMULATION_PLOTS: &[(&str, &str)] = &[
    ("trajectory.svg", "Joint positions"),
    ("actuators.svg", "Spool commands, joint velocities and cylinder lengths"),
];

/// A motion of a run the report animates.
pub struct ReportMotion<'a> {
    /// Its name in `result.json` (`best`, `initial`, `direct`, `operator`).
    pub name: &'a str,
    /// Its rollout.
    pub rollout: &'a Rollout,
}

/// Writes `report.html` into `dir` (atomically) from the run's `result`, its `motions` and the
/// plots already in `dir`.
pub fn write_report(
    dir: &Path,
    scenario: &Scenario,
    result: &RunResult,
    motions: &[ReportMotion<'_>],
) -> Result<(), HexoptError> {
    let motions: Vec<SceneMotion<'_>> = motions
        .iter()
        .map(|m| SceneMotion { name: m.name, label: label_of(result, m.name), rollout: m.rollout })
        .collect();
    let scene = scene_json(scenario, &motions);
    let html = page::render(scenario, &result.scenario, &summary::summary_html(result), &scene, &plots(dir, PLOTS)?);
    hexopt_core::output::write_text(&dir.join(REPORT), &html)
}

/// Writes `report.html` into a comparison's `dir` (atomically): the replay through the
/// `reference` and the `model` side by side, the `summary` and the comparison's plots already in
/// `dir`.
pub fn write_comparison_report(
    dir: &Path,
    scenario: &Scenario,
    reference: &Rollout,
    model: &Rollout,
    summary: &ComparisonSummary,
) -> Result<(), HexoptError> {
    let motions = [
        SceneMotion { name: "reference", label: format!("reference: {}", summary.reference), rollout: reference },
        SceneMotion { name: "model", label: format!("model: {}", summary.model), rollout: model },
    ];
    let scene = scene_json(scenario, &motions);
    let title = format!("{}: {} replayed", scenario.name(), summary.commands);
    let html = page::render(scenario, &title, &summary.html(), &scene, &plots(dir, COMPARISON_PLOTS)?);
    hexopt_core::output::write_text(&dir.join(REPORT), &html)
}

/// Writes `report.html` into a simulation's `dir` (atomically): the one motion `name` (`direct`,
/// `operator`, `initial`, `vector` or `replay`), its `evaluation` and the plots already in `dir`.
pub fn write_simulation_report(
    dir: &Path,
    scenario: &Scenario,
    name: &str,
    evaluation: &Evaluation,
    rollout: &Rollout,
) -> Result<(), HexoptError> {
    let motions = [SceneMotion { name, label: motion_label(name, Some(evaluation)), rollout }];
    let scene = scene_json(scenario, &motions);
    let summary = summary::motions_table(&[(name, evaluation)]);
    let html = page::render(scenario, scenario.name(), &summary, &scene, &plots(dir, SIMULATION_PLOTS)?);
    hexopt_core::output::write_text(&dir.join(REPORT), &html)
}

/// The plots of `wanted` that `dir` holds, with their captions, read in.
fn plots<'a>(dir: &Path, wanted: &[(&str, &'a str)]) -> Result<Vec<(&'a str, String)>, HexoptError> {
    let mut plots = Vec::new();
    for (file, caption) in wanted {
        let path = dir.join(file);
        if path.exists() {
            let svg = std::fs::read_to_string(&path).map_err(|e| HexoptError::io(&path, e))?;
            plots.push((*caption, svg));
        }
    }
    Ok(plots)
}
