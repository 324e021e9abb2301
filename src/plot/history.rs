//! The optimizer's history: cost per step (proposal Fig. 28), the cooling curve (Fig. 29) and the
//! evaluations per step (Fig. 30).

use std::path::{Path, PathBuf};

use hexopt_core::HexoptError;
use hexopt_core::optimize::StepRecord;

use super::chart::{Panel, Series, Style, single_chart};

/// Writes `cost_per_step.svg`, `evaluations_per_step.svg` and, when the optimizer has a
/// temperature, `cooling_curve.svg` into `dir`; returns the files written.
pub fn plot_history(records: &[StepRecord], dir: &Path) -> Result<Vec<PathBuf>, HexoptError> {
    let mut written = Vec::new();
    let step = |r: &StepRecord| r.step as f64;
    let series = |label: &str, color, f: &dyn Fn(&StepRecord) -> Option<f64>| Series {
        label: label.into(),
        points: records.iter().filter_map(|r| f(r).map(|y| (step(r), y))).collect(),
        color,
        style: Style::Solid,
    };
    let panel = |title, y_label, log_y| Panel { log_y, ..Panel::new(title, "step", y_label) };

    let path = dir.join("cost_per_step.svg");
    let panel_cost = panel("Cost per step (proposal Fig. 28)", "cost", false);
    single_chart(
        &path,
        &panel_cost,
        &[series("current", 0, &|r| Some(r.current)), series("best", 1, &|r| Some(r.best))],
    )?;
    written.push(path);

    if records.iter().any(|r| r.metric("temperature").is_some()) {
        let path = dir.join("cooling_curve.svg");
        let panel = panel("Cooling curve (proposal Fig. 29)", "temperature", true);
        let runs = records.iter().map(|r| r.run).max().unwrap_or(0) + 1;
        let per_run: Vec<Series> = (0..runs)
            .map(|run| Series {
                label: format!("run {}", run + 1),
                points: records
                    .iter()
                    .filter(|r| r.run == run)
                    .filter_map(|r| r.metric("temperature").map(|t| (step(r), t)))
                    .collect(),
                color: run,
                style: Style::Solid,
            })
            .collect();
        single_chart(&path, &panel, &per_run)?;
        written.push(path);
    }

    let path = dir.join("evaluations_per_step.svg");
    let panel = panel("Cost evaluations per step (proposal Fig. 30)", "evaluations", false);
    single_chart(&path, &panel, &[series("evaluations", 0, &|r| Some(r.evaluations as f64))])?;
    written.push(path);
    Ok(written)
}
