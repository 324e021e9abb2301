//! The actuators of one rollout (proposal Fig. 10–13): spool commands, joint velocities and cylinder
//! lengths against time.

use std::path::Path;

use hexopt_core::traits::CommandColumn;
use hexopt_core::{HexoptError, Joint, Rollout};
use plotters::prelude::*;

use super::chart::{Panel, Series, Style, draw_panel, write_svg};

/// Writes `path` for a rollout whose commands are not the position targets themselves (spools,
/// written as `column` says), and, where the model reports them, the actuator displacements; the
/// swing's displacement (a motor angle) is left out of the length panel.
pub fn plot_actuators(
    path: &Path,
    joints: &[Joint],
    rollout: &Rollout,
    column: CommandColumn,
) -> Result<(), HexoptError> {
    write_svg(path, (1440, 420), |root| draw_actuators(root, path, joints, rollout, column))
}

fn draw_actuators(
    root: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    path: &Path,
    joints: &[Joint],
    rollout: &Rollout,
    column: CommandColumn,
) -> Result<(), HexoptError> {
    let areas = root.split_evenly((1, 3));
    let series = |flat: &[f64], scale: &dyn Fn(&Joint, f64) -> f64, skip_motor: bool| -> Vec<Series> {
        joints
            .iter()
            .enumerate()
            .filter(|(j, joint)| !(skip_motor && *j == 0 && joint.name == "swing"))
            .map(|(j, joint)| Series {
                label: joint.name.clone(),
                points: rollout.t.iter().copied().zip(rollout.series(flat, j).map(|v| scale(joint, v))).collect(),
                color: j,
                style: Style::Solid,
            })
            .collect()
    };
    let panel = |title, y_label| Panel::new(title, "time (s)", y_label);
    let (title, y_label) = (format!("{} commands", column.suffix), format!("{} ({})", column.suffix, column.unit));
    draw_panel(&areas[0], &panel(&title, &y_label), &series(&rollout.command, &|_, v| v * column.scale, false), path)?;
    draw_panel(
        &areas[1],
        &panel("joint velocities", "velocity (deg/s)"),
        &series(&rollout.qd, &|j, v| j.to_display(v), false),
        path,
    )?;
    if rollout.channels.displacement {
        draw_panel(
            &areas[2],
            &panel("cylinder lengths", "length (m)"),
            &series(&rollout.displacement, &|_, v| v, true),
            path,
        )?;
    }
    Ok(())
}
