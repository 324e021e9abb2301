//! A side view of the linkage at a few poses: each pose's chain of link points in the arm's
//! plane (reach from the swing axis, height).

use std::path::Path;

use hexopt_core::HexoptError;
use hexopt_core::traits::LinkageModel;

use super::chart::{Panel, Series, Style, single_chart};

/// Writes `path`: the link chain at each labelled pose (joint values in SI).
pub fn plot_arm(path: &Path, linkage: &dyn LinkageModel, poses: &[(String, Vec<f64>)]) -> Result<(), HexoptError> {
    let mut points = Vec::new();
    let mut series: Vec<Series> = poses
        .iter()
        .enumerate()
        .map(|(i, (label, q))| {
            linkage.link_points(q, &mut points);
            let (s, c) = q[0].sin_cos();
            Series {
                label: label.clone(),
                points: points.iter().map(|p| (p.x * c - p.z * s, p.y)).collect(),
                color: i,
                style: Style::Solid,
            }
        })
        .collect();
    let reach = series.iter().flat_map(|s| s.points.iter().map(|p| p.0)).fold(0.0, f64::max);
    series.push(Series {
        label: "ground".into(),
        points: vec![(-1.0, 0.0), (reach + 1.0, 0.0)],
        color: 4,
        style: Style::Dashed,
    });
    let panel = Panel {
        title: "The arm in its plane",
        x_label: "reach from the swing axis (m)",
        y_label: "height (m)",
        log_y: false,
        legend_lower: false,
    };
    single_chart(path, &panel, &series)
}
