//! The knot-count study: the optimum against the knot count (proposal Fig. 32) and the computation
//! time against it with the fitted power law (Fig. 33).

use std::path::Path;

use hexopt_core::HexoptError;

use super::chart::{Panel, Series, Style, single_chart};
use crate::commands::{PowerLaw, StudyRow};

/// Writes `optimum_vs_knots.svg` and `time_vs_knots.svg` into `dir`.
pub fn plot_knot_study(rows: &[StudyRow], law: Option<PowerLaw>, dir: &Path) -> Result<(), HexoptError> {
    let x = |r: &StudyRow| r.knots as f64;
    let cost = Series {
        label: "optimum cost".into(),
        points: rows.iter().map(|r| (x(r), r.cost)).collect(),
        color: 0,
        style: Style::Solid,
    };
    let panel = Panel {
        title: "Optimum cost against knot count (proposal Fig. 32)",
        x_label: "knots",
        y_label: "best cost",
        log_y: false,
        legend_lower: false,
    };
    single_chart(&dir.join("optimum_vs_knots.svg"), &panel, &[cost])?;

    let mut series = vec![Series {
        label: "computation time".into(),
        points: rows.iter().map(|r| (x(r), r.wall_s)).collect(),
        color: 0,
        style: Style::Solid,
    }];
    if let Some(law) = law {
        let (lo, hi) = (rows.first().map_or(1.0, x), rows.last().map_or(1.0, x));
        let points = (0..=100).map(|i| lo + (hi - lo) * f64::from(i) / 100.0).map(|l| (l, law.at(l))).collect();
        series.push(Series {
            label: format!("fit {:.3} L^{:.2}", law.factor, law.exponent),
            points,
            color: 1,
            style: Style::Dashed,
        });
    }
    let panel = Panel {
        title: "Computation time against knot count (proposal Fig. 33)",
        x_label: "knots",
        y_label: "time (s)",
        log_y: false,
        legend_lower: false,
    };
    single_chart(&dir.join("time_vs_knots.svg"), &panel, &series)
}
