//! Joint paths of several motions against time, and in joint space (proposal Fig. 31).

use std::path::Path;

use hexopt_core::{HexoptError, Joint, Rollout};
use plotters::prelude::*;

use super::chart::{Panel, Series, Style, draw_panel, write_svg};

/// A motion to draw, with its legend label.
pub struct Motion<'a> {
    /// Legend label (`optimized (5.9 s)`).
    pub label: String,
    /// Its rollout.
    pub rollout: &'a Rollout,
    /// Line style.
    pub style: Style,
}

/// Writes `path`: one panel per joint (position against time) and, for two or more joints, a
/// panel of the second joint against the first; at most three panels a row, each wide enough to
/// read.
pub fn plot_joint_paths(path: &Path, joints: &[Joint], motions: &[Motion<'_>]) -> Result<(), HexoptError> {
    let panels = joints.len() + usize::from(joints.len() >= 2);
    let (rows, columns) = grid(panels);
    write_svg(path, (PANEL.0 * columns, PANEL.1 * rows), |root| {
        draw_joint_paths(root, path, joints, motions, (rows, columns))
    })
}

/// One panel's size, px.
const PANEL: (u32, u32) = (600, 460);

/// Rows and columns for `panels` panels, at most three a row.
fn grid(panels: usize) -> (u32, u32) {
    let columns = panels.clamp(1, 3);
    (panels.div_ceil(columns) as u32, columns as u32)
}

fn draw_joint_paths(
    root: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    path: &Path,
    joints: &[Joint],
    motions: &[Motion<'_>],
    (rows, columns): (u32, u32),
) -> Result<(), HexoptError> {
    let areas = root.split_evenly((rows as usize, columns as usize));
    let display = |j: usize, r: &Rollout| -> Vec<f64> { r.series(&r.q, j).map(|v| joints[j].to_display(v)).collect() };
    for (j, joint) in joints.iter().enumerate() {
        let series: Vec<Series> = motions
            .iter()
            .enumerate()
            .map(|(i, m)| Series {
                label: m.label.clone(),
                points: m.rollout.t.iter().copied().zip(display(j, m.rollout)).collect(),
                color: i,
                style: m.style,
            })
            .collect();
        let title = format!("{} against time", joint.name);
        let y_label = format!("{} ({})", joint.name, joint.display_unit());
        draw_panel(&areas[j], &Panel::new(&title, "time (s)", &y_label), &series, path)?;
    }
    if joints.len() >= 2 {
        let series: Vec<Series> = motions
            .iter()
            .enumerate()
            .map(|(i, m)| Series {
                label: m.label.clone(),
                points: display(0, m.rollout).into_iter().zip(display(1, m.rollout)).collect(),
                color: i,
                style: m.style,
            })
            .collect();
        let x_label = format!("{} ({})", joints[0].name, joints[0].display_unit());
        let y_label = format!("{} ({})", joints[1].name, joints[1].display_unit());
        let panel = Panel::new("joint space", &x_label, &y_label);
        draw_panel(&areas[joints.len()], &panel, &series, path)?;
    }
    Ok(())
}
