//! The model-against-reference plots of `hexopt compare`: each joint's spool command, position and
//! velocity in both (the proposal's Fig. 14–17), each joint's contribution to the tip error
//! (Fig. 18) and the total tip error against the tip's reach (Fig. 19).

use std::path::Path;

use hexopt_core::{HexoptError, Joint, Rollout};

use super::chart::{Panel, Series, Style, draw_panel, single_chart, write_svg};

/// One panel's size in the joint responses' grid, px.
const RESPONSE_PANEL: (u32, u32) = (520, 360);

/// Writes `joint_responses.svg`: a row per joint of its spool command (mm), its position and its
/// velocity through the reference and the model, over the first `samples` samples.
pub fn plot_joint_responses(
    dir: &Path,
    joints: &[Joint],
    reference: &Rollout,
    model: &Rollout,
    samples: usize,
) -> Result<(), HexoptError> {
    let path = dir.join("joint_responses.svg");
    let n = reference.joints;
    let column = |r: &Rollout, flat: &[f64], j: usize, scale: &dyn Fn(f64) -> f64| -> Vec<(f64, f64)> {
        (0..samples).map(|k| (r.t[k], scale(flat[k * n + j]))).collect()
    };
    let rows = u32::try_from(joints.len()).unwrap_or(1);
    write_svg(&path, (RESPONSE_PANEL.0 * 3, RESPONSE_PANEL.1 * rows), |root| {
        let areas = root.split_evenly((joints.len(), 3));
        for (j, joint) in joints.iter().enumerate() {
            let display = |v: f64| joint.to_display(v);
            let spool = [Series {
                label: "spool command".into(),
                points: column(reference, &reference.command, j, &|v| 1000.0 * v),
                color: 4,
                style: Style::Solid,
            }];
            let title = format!("{} spool command", joint.name);
            draw_panel(&areas[3 * j], &Panel::new(&title, "time (s)", "spool (mm)"), &spool, &path)?;
            let both = |flat: fn(&Rollout) -> &[f64]| {
                [("reference", 0, reference), ("model", 1, model)].map(|(label, color, r)| Series {
                    label: label.into(),
                    points: column(r, flat(r), j, &display),
                    color,
                    style: Style::Solid,
                })
            };
            let unit = joint.display_unit();
            let (title, y) = (format!("{} position", joint.name), format!("position ({unit})"));
            draw_panel(&areas[3 * j + 1], &Panel::new(&title, "time (s)", &y), &both(|r| &r.q), &path)?;
            let (title, y) = (format!("{} velocity", joint.name), format!("velocity ({unit}/s)"));
            draw_panel(&areas[3 * j + 2], &Panel::new(&title, "time (s)", &y), &both(|r| &r.qd), &path)?;
        }
        Ok(())
    })
}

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
