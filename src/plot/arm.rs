//! `hexopt draw`: the linkage at a few poses among the task's obstacles, in a side view and a top
//! view drawn to scale.

use std::path::Path;

use hexopt_core::HexoptError;
use hexopt_core::model::Obstacle;
use hexopt_core::traits::LinkageModel;
use nalgebra::Point3;

use super::chart::{Panel, Region, Series, Style, draw_panel_with, write_svg};
use super::views::{View, clip, ground_under};

/// Writes `path`: the link chain at each labelled pose (joint values in SI) with `obstacles`, the
/// side view looking across the direction of the last pose's tip.
pub fn plot_arm(
    path: &Path,
    linkage: &dyn LinkageModel,
    poses: &[(String, Vec<f64>)],
    obstacles: &[Obstacle],
) -> Result<(), HexoptError> {
    let chains: Vec<(String, Vec<Point3<f64>>)> = poses
        .iter()
        .map(|(label, q)| {
            let mut points = Vec::new();
            linkage.link_points(q, &mut points);
            (label.clone(), points)
        })
        .collect();
    let towards = poses.get(1).or(poses.first()).map_or_else(Point3::origin, |(_, q)| linkage.tip(q));
    let side = View::side_towards(&towards);
    write_svg(path, (1300, 600), |root| {
        let areas = root.split_evenly((1, 2));
        for (area, view, title) in
            [(&areas[0], side, "Side view, across the goal direction"), (&areas[1], View::Top, "Top view")]
        {
            let series: Vec<Series> = chains
                .iter()
                .enumerate()
                .map(|(i, (label, points))| Series {
                    label: label.clone(),
                    points: points.iter().map(|p| view.project(p)).collect(),
                    color: i,
                    style: Style::Solid,
                })
                .collect();
            let regions = site_regions(view, obstacles, &series);
            let (x_label, y_label) = view.labels();
            let panel = Panel { to_scale: true, ..Panel::new(title, x_label, y_label) };
            draw_panel_with(area, &panel, &series, &regions, path)?;
        }
        Ok(())
    })
}

/// The obstacles in `view` and, in a side view, the ground, cut to the machine's surroundings:
/// what `series` draws and a quarter of its size (at least 2 m) around it, so a wide ground box
/// does not shrink the machine to a speck.
pub fn site_regions(view: View, obstacles: &[Obstacle], series: &[Series]) -> Vec<Region> {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in series.iter().flat_map(|s| s.points.iter()).filter(|p| p.0.is_finite() && p.1.is_finite()) {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    if !x0.is_finite() {
        return Vec::new();
    }
    let margin = (0.25 * (x1 - x0).max(y1 - y0)).max(2.0);
    let (lo, hi) = ((x0 - margin, y0 - margin), (x1 + margin, y1 + margin));
    let mut regions: Vec<Region> =
        obstacles.iter().enumerate().filter_map(|(i, o)| clip(view.obstacle(o, 1 + i), lo, hi)).collect();
    let around = [lo, hi].into_iter().chain(regions.iter().flat_map(|r| r.outline.iter().copied()));
    regions.extend(ground_under(view, around.map(|(x, y)| (x, y.max(lo.1)))));
    regions
}
