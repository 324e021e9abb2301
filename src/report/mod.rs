//! `report.html`: one self-contained page per run, every asset inline, that opens offline in any
//! browser. The machine moves in 3-D along the best, the initial, the direct and the operator's
//! motions among the task's obstacles (three.js, inlined); below it the summary table and the
//! run's plots.

mod page;
mod scene;
mod summary;

use std::path::Path;

use hexopt_core::run::RunResult;
use hexopt_core::{HexoptError, Rollout, Scenario};

pub use scene::label_of;
use scene::scene_json;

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

/// A motion the report animates.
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
    let mut plots = Vec::new();
    for (file, caption) in PLOTS {
        let path = dir.join(file);
        if path.exists() {
            let svg = std::fs::read_to_string(&path).map_err(|e| HexoptError::io(&path, e))?;
            plots.push((*caption, svg));
        }
    }
    let scene = scene_json(scenario, result, motions);
    let html = page::render(scenario, result, &scene, &plots);
    hexopt_core::output::write_text(&dir.join(REPORT), &html)
}
