//! The knot-count study: the optimum against the knot count (proposal Fig. 32) and the computation
//! time against it with the fitted power law (Fig. 33).

use std::path::Path;

use hexopt_core::HexoptError;

use super::chart::{Panel, Series, Style, Ticks, single_chart};
use crate::commands::{DesignRow, PowerLaw, StudyRow};

/// Writes `optimum_vs_knots.svg` and `time_vs_knots.svg` into `dir`; knot counts whose optimum
/// did not reach the goal are crosses of their own.
pub fn plot_knot_study(rows: &[StudyRow], law: Option<PowerLaw>, dir: &Path) -> Result<(), HexoptError> {
    let x = |r: &StudyRow| r.knots as f64;
    let knots_panel = |title| Panel { x_ticks: Ticks::Integer, ..Panel::new(title, "knots", "best cost") };
    let cost = reached_and_not(rows, |r| r.reached, |r| Some((x(r), r.cost)), "optimum cost");
    single_chart(
        &dir.join("optimum_vs_knots.svg"),
        &knots_panel("Optimum cost against knot count (proposal Fig. 32)"),
        &cost,
    )?;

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
    let panel = Panel { y_label: "time (s)", ..knots_panel("Computation time against knot count (proposal Fig. 33)") };
    single_chart(&dir.join("time_vs_knots.svg"), &panel, &series)
}

/// The rows that reached the goal as a line with a dot at each, and those that did not as red
/// crosses labelled so.
fn reached_and_not<R>(
    rows: &[R],
    reached: impl Fn(&R) -> bool,
    point: impl Fn(&R) -> Option<(f64, f64)>,
    label: &str,
) -> Vec<Series> {
    let (hit, missed): (Vec<&R>, Vec<&R>) = rows.iter().partition(|r| reached(r));
    let hit: Vec<(f64, f64)> = hit.into_iter().filter_map(&point).collect();
    // A dot at each value studied, on the line through them.
    let mut series = vec![
        Series { label: label.into(), points: hit.clone(), color: 0, style: Style::Solid },
        Series { label: String::new(), points: hit, color: 0, style: Style::Dots },
    ];
    let missed: Vec<(f64, f64)> = missed.into_iter().filter_map(&point).collect();
    if !missed.is_empty() {
        series.push(Series { label: "goal not reached".into(), points: missed, color: 1, style: Style::Crosses });
    }
    series
}

/// Writes `design_time.svg` (the optimal cycle time against the parameter) and, where the model
/// reports engine power, `design_energy.svg` (its engine energy) and `design_pareto.svg` (time
/// against energy) into `dir`; runs that did not reach the goal are a series of their own.
pub fn plot_design_study(param: &str, rows: &[DesignRow], dir: &Path) -> Result<(), HexoptError> {
    // A value that is not a number is plotted at its place in the study.
    let indexed: Vec<(usize, &DesignRow)> = rows.iter().enumerate().collect();
    let x = |&(i, r): &(usize, &DesignRow)| r.value.parse::<f64>().unwrap_or(i as f64);
    let split = |y: &dyn Fn(&DesignRow) -> Option<f64>, label: &str| -> Vec<Series> {
        reached_and_not(&indexed, |(_, r)| r.reached, |row| Some((x(row), y(row.1)?)), label)
    };
    let panel = Panel::new("Optimal cycle time against the design", param, "time (s)");
    single_chart(&dir.join("design_time.svg"), &panel, &split(&|r| Some(r.time_s), "optimal cycle time"))?;
    if rows.iter().any(|r| r.engine_energy_kj.is_some()) {
        let panel = Panel::new("Engine energy of the optimal cycle", param, "engine energy (kJ)");
        single_chart(&dir.join("design_energy.svg"), &panel, &split(&|r| r.engine_energy_kj, "engine energy"))?;
        // Each value's optimal cycle as a point of time against energy: for a sweep of the energy
        // term's weight, the Pareto front. The cycles no other is both quicker and leaner than
        // are the front, joined in order; the others are dots of their own.
        let points: Vec<(f64, f64)> =
            rows.iter().filter(|r| r.reached).filter_map(|r| Some((r.engine_energy_kj?, r.time_s))).collect();
        let dominated = |p: &(f64, f64)| points.iter().any(|q| q.0 <= p.0 && q.1 <= p.1 && (q.0 < p.0 || q.1 < p.1));
        let mut front: Vec<(f64, f64)> = points.iter().copied().filter(|p| !dominated(p)).collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0));
        front.dedup();
        let others: Vec<(f64, f64)> = points.iter().copied().filter(dominated).collect();
        let panel =
            Panel::new("Cycle time against engine energy, one point per value", "engine energy (kJ)", "time (s)");
        let mut series = vec![
            Series {
                label: format!("optimal cycles over {param}: the front"),
                points: front.clone(),
                color: 0,
                style: Style::Dots,
            },
            Series { label: String::new(), points: front, color: 0, style: Style::Dashed },
        ];
        if !others.is_empty() {
            series.push(Series {
                label: "a quicker and leaner cycle exists".into(),
                points: others,
                color: 4,
                style: Style::Dots,
            });
        }
        single_chart(&dir.join("design_pareto.svg"), &panel, &series)?;
    }
    Ok(())
}
