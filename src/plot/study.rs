//! The knot-count study: the optimum against the knot count (proposal Fig. 32) and the computation
//! time against it with the fitted power law (Fig. 33).

use std::path::Path;

use hexopt_core::HexoptError;

use super::chart::{Panel, Series, Style, single_chart};
use crate::commands::{DesignRow, PowerLaw, StudyRow};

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

/// Writes `design_time.svg` (the optimal cycle time against the parameter) and, where the model
/// reports engine power, `design_energy.svg` (its engine energy) and `design_pareto.svg` (time
/// against energy) into `dir`; runs that did not reach the goal are a series of their own.
pub fn plot_design_study(param: &str, rows: &[DesignRow], dir: &Path) -> Result<(), HexoptError> {
    // A value that is not a number is plotted at its place in the study.
    let x = |i: usize, r: &DesignRow| r.value.parse::<f64>().unwrap_or(i as f64);
    let split = |y: &dyn Fn(&DesignRow) -> Option<f64>, label: &str| -> Vec<Series> {
        let reached: Vec<(f64, f64)> =
            rows.iter().enumerate().filter(|(_, r)| r.reached).filter_map(|(i, r)| Some((x(i, r), y(r)?))).collect();
        let unreached: Vec<(f64, f64)> =
            rows.iter().enumerate().filter(|(_, r)| !r.reached).filter_map(|(i, r)| Some((x(i, r), y(r)?))).collect();
        let mut series = vec![Series { label: label.into(), points: reached, color: 0, style: Style::Solid }];
        if !unreached.is_empty() {
            series.push(Series { label: "goal not reached".into(), points: unreached, color: 1, style: Style::Dashed });
        }
        series
    };
    let panel = Panel {
        title: "Optimal cycle time against the design",
        x_label: param,
        y_label: "time (s)",
        log_y: false,
        legend_lower: false,
    };
    single_chart(&dir.join("design_time.svg"), &panel, &split(&|r| Some(r.time_s), "optimal cycle time"))?;
    if rows.iter().any(|r| r.engine_energy_kj.is_some()) {
        let panel = Panel {
            title: "Engine energy of the optimal cycle",
            x_label: param,
            y_label: "engine energy (kJ)",
            log_y: false,
            legend_lower: false,
        };
        single_chart(&dir.join("design_energy.svg"), &panel, &split(&|r| r.engine_energy_kj, "engine energy"))?;
        // Each value's optimal cycle as a point of time against energy: for a sweep of the energy
        // term's weight, the Pareto front.
        let mut front: Vec<(f64, f64)> =
            rows.iter().filter(|r| r.reached).filter_map(|r| Some((r.engine_energy_kj?, r.time_s))).collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        let panel = Panel {
            title: "Cycle time against engine energy, one point per value",
            x_label: "engine energy (kJ)",
            y_label: "time (s)",
            log_y: false,
            legend_lower: false,
        };
        let series =
            Series { label: format!("optimal cycles over {param}"), points: front, color: 0, style: Style::Solid };
        single_chart(&dir.join("design_pareto.svg"), &panel, &[series])?;
    }
    Ok(())
}
