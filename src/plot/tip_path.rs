//! The tip's path of each motion among the task's obstacles, in a side and a top view: where a
//! reader sees that the optimized motion clears the truck.

use std::path::Path;

use hexopt_core::HexoptError;
use hexopt_core::model::Obstacle;
use nalgebra::Point3;

use super::arm::site_regions;
use super::chart::{Panel, Series, Style, draw_panel_with, write_svg};
use super::paths::Motion;
use super::views::View;

/// Writes `path`: each motion's tip path against `obstacles`, with the task's tips `marks` (the
/// start and each goal) as crosses; the side view looks across the direction of the second mark
/// (the first goal).
pub fn plot_tip_paths(
    path: &Path,
    motions: &[Motion<'_>],
    obstacles: &[Obstacle],
    marks: &[Point3<f64>],
) -> Result<(), HexoptError> {
    let side = View::side_towards(marks.get(1).or(marks.first()).unwrap_or(&Point3::origin()));
    write_svg(path, (1300, 600), |root| {
        let areas = root.split_evenly((1, 2));
        for (area, view, title) in
            [(&areas[0], side, "Tip paths, side view"), (&areas[1], View::Top, "Tip paths, top view")]
        {
            let mut series: Vec<Series> = motions
                .iter()
                .enumerate()
                .map(|(i, m)| Series {
                    label: m.label.clone(),
                    points: m.rollout.tip.iter().map(|p| view.project(p)).collect(),
                    color: i,
                    style: m.style,
                })
                .collect();
            series.push(Series {
                label: "start and goal".into(),
                points: marks.iter().map(|p| view.project(p)).collect(),
                color: 4,
                style: Style::Crosses,
            });
            let regions = site_regions(view, obstacles, &series);
            let (x_label, y_label) = view.labels();
            let panel = Panel { to_scale: true, ..Panel::new(title, x_label, y_label) };
            draw_panel_with(area, &panel, &series, &regions, path)?;
        }
        Ok(())
    })
}
