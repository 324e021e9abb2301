//! The model-against-reference plots of `hexopt compare`: each joint's contribution to the tip
//! error (the proposal's Fig. 18) and the total tip error against the tip's reach (Fig. 19).

use std::path::Path;

use hexopt_core::HexoptError;

use super::chart::{Panel, Series, Style, single_chart};

/// Writes `joint_tip_errors.svg` and `tip_error.svg` into `dir` from the samples' times, each
/// joint's contribution (m, by name) and the total error and reach (m).
pub fn plot_comparison(
    dir: &Path,
    t: &[f64],
    contributions: &[(String, Vec<f64>)],
    total: &[f64],
    reach: &[f64],
) -> Result<(), HexoptError> {
    let line = |label: &str, color, values: &[f64]| Series {
        label: label.into(),
        points: t.iter().copied().zip(values.iter().copied()).collect(),
        color,
        style: Style::Solid,
    };
    let joints: Vec<Series> =
        contributions.iter().enumerate().map(|(j, (name, values))| line(name, j, values)).collect();
    let panel = Panel::new("Tip error due to each joint (proposal Fig. 18)", "time (s)", "tip error (m)");
    single_chart(&dir.join("joint_tip_errors.svg"), &panel, &joints)?;
    let panel = Panel::new("Tip error and the tip's distance from the boom foot (proposal Fig. 19)", "time (s)", "m");
    single_chart(
        &dir.join("tip_error.svg"),
        &panel,
        &[line("tip error", 0, total), line("tip distance from the boom foot", 1, reach)],
    )
}
