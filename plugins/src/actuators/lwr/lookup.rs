//! A table as the learned model reads it at run time: the grid's interpolation, or the
//! regression itself.

use std::path::Path;

use hexopt_core::error::BuildError;

use super::{CornerPlan, Grid, Lookup, Regression, Table};

/// A table as the model reads it.
pub(super) enum TableLookup {
    /// The grid, with its interpolation planned for the table's slope axis.
    Grid(Grid, Box<CornerPlan>),
    /// The regression itself, and the input along which the model needs its slope.
    Regression(Box<Regression>, usize),
}

impl TableLookup {
    /// `table` (read from `path`) read as `lookup` says, its slope taken along input
    /// `slope_axis`; the regression needs the table's samples.
    pub(super) fn new(table: Table, path: &Path, lookup: Lookup, slope_axis: usize) -> Result<TableLookup, BuildError> {
        Ok(match lookup {
            Lookup::Grid => {
                let plan = Box::new(table.grid.plan(slope_axis));
                TableLookup::Grid(table.grid, plan)
            }
            Lookup::Regression => {
                let regression = table.regression().ok_or_else(|| {
                    BuildError::new(
                        "lookup",
                        format!(
                            "\"regression\" fits the table's samples, and {} keeps none (trained with `--grid-only`): \
                             use lookup = \"grid\", or train the folder again without `--grid-only`",
                            path.display()
                        ),
                    )
                })?;
                TableLookup::Regression(Box::new(regression), slope_axis)
            }
        })
    }

    /// The table's value at `x`.
    pub(super) fn value(&self, x: &[f64; 4]) -> f64 {
        match self {
            TableLookup::Grid(g, plan) => g.value_with(plan, x),
            TableLookup::Regression(r, _) => r.predict(x),
        }
    }

    /// The table's value at `x` and its slope along the input the model needs it along.
    pub(super) fn value_and_slope(&self, x: &[f64; 4]) -> (f64, f64) {
        match self {
            TableLookup::Grid(g, plan) => g.interpolate_with(plan, x),
            TableLookup::Regression(r, axis) => {
                let axis = *axis;
                let h = 1e-3;
                let (mut lo, mut hi) = (*x, *x);
                lo[axis] -= h;
                hi[axis] += h;
                (r.predict(x), (r.predict(&hi) - r.predict(&lo)) / (2.0 * h))
            }
        }
    }

    /// The largest magnitude input `axis` takes: the grid's extent along it, or the training
    /// data's.
    pub(super) fn largest_input(&self, axis: usize) -> f64 {
        match self {
            TableLookup::Grid(g, _) => g.axes[axis].start.abs().max(g.axes[axis].node(g.axes[axis].nodes - 1).abs()),
            TableLookup::Regression(r, _) => r.inputs().fold(0.0_f64, |m, x| m.max(x[axis].abs())),
        }
    }
}
