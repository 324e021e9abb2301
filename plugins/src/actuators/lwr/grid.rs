//! A regular grid of a table's predictions with multilinear interpolation: the proposal's "table
//! look-up" in front of the regression (Sec 6.3), so that a step costs a few dozen multiply-adds
//! instead of a neighbour search and a least-squares fit.

use serde::{Deserialize, Serialize};

/// Values on the nodes of a regular grid, the first axis varying slowest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// Each axis's first node, spacing and node count.
    pub axes: Vec<Axis>,
    /// The values, one per node.
    pub values: Vec<f32>,
}

/// One axis of a grid: nodes evenly spaced in the axis's coordinate `u` (see [`Warp`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    /// The first node, in `u`.
    pub start: f64,
    /// The distance between nodes, in `u`.
    pub step: f64,
    /// The number of nodes (at least 2).
    pub nodes: usize,
    /// How the input maps to `u`.
    #[serde(default)]
    pub warp: Warp,
}

/// How an input maps to the coordinate its axis spaces evenly.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Warp {
    /// `u = x`: even spacing.
    #[default]
    Linear,
    /// `u = sign(x)·√|x|`: nodes crowd towards 0, for an input whose output steps at 0 (the
    /// swing's torque changes sign with its speed when the motor brakes), with a node at 0 when
    /// the axis is symmetric about it with an odd number of nodes.
    SquareRoot,
    /// For a spool of stroke `S` each way whose valve opens past a dead band `d`: `u = x` within
    /// the dead band, and beyond it `u = sign(x)·(d + (S − d)·(1 − √(1 − (|x| − d)/(S − d))))`:
    /// a node at the dead band's edge, and the nodes past it crowding towards the stroke's ends,
    /// where an open-centre valve's bypass closes and the pump's pressure and a function's speed
    /// rise steeply with the spool (a swing at 10 mm turns half as fast as at 11 mm, at 9 mm a
    /// seventh).
    StrokeEnds {
        /// The stroke each way, in the input's units.
        stroke: f64,
        /// The dead band each way, in the input's units (less than the stroke).
        dead_band: f64,
    },
}

impl Warp {
    /// Whether the warp's own terms are ones it can map with: a stroke-ends warp's stroke
    /// positive and finite, its dead band from 0 to under the stroke.
    pub fn is_valid(self) -> bool {
        match self {
            Warp::Linear | Warp::SquareRoot => true,
            Warp::StrokeEnds { stroke, dead_band } => {
                stroke.is_finite() && stroke > 0.0 && (0.0..stroke).contains(&dead_band)
            }
        }
    }

    #[inline]
    fn forward(self, x: f64) -> f64 {
        match self {
            Warp::Linear => x,
            Warp::SquareRoot => x.signum() * x.abs().sqrt(),
            // d + (S − d)·(1 − √(1 − (a − d)/(S − d))) = S − √((S − d)·(S − a)): one product and a
            // root, and neither where the spool is within the dead band or at a stroke end.
            Warp::StrokeEnds { stroke, dead_band } => {
                let a = x.abs();
                if a <= dead_band {
                    x
                } else if a >= stroke {
                    x.signum() * stroke
                } else {
                    x.signum() * (stroke - ((stroke - dead_band) * (stroke - a)).sqrt())
                }
            }
        }
    }

    fn inverse(self, u: f64) -> f64 {
        match self {
            Warp::Linear => u,
            Warp::SquareRoot => u.signum() * u * u,
            Warp::StrokeEnds { stroke, dead_band } => {
                let a = u.abs();
                if a <= dead_band {
                    u
                } else {
                    let left = (stroke - a).max(0.0);
                    u.signum() * (stroke - left * left / (stroke - dead_band))
                }
            }
        }
    }
}

impl Axis {
    /// `nodes` nodes from `lo` to `hi`, evenly spaced.
    pub fn spanning(lo: f64, hi: f64, nodes: usize) -> Axis {
        Axis::warped(lo, hi, nodes, Warp::Linear)
    }

    /// `nodes` nodes from `lo` to `hi`, evenly spaced in `warp`'s coordinate.
    pub fn warped(lo: f64, hi: f64, nodes: usize, warp: Warp) -> Axis {
        let nodes = nodes.max(2);
        let (a, b) = (warp.forward(lo), warp.forward(hi));
        Axis { start: a, step: (b - a) / (nodes - 1) as f64, nodes, warp }
    }

    /// The value of node `i`.
    pub fn node(&self, i: usize) -> f64 {
        self.warp.inverse(self.start + self.step * i as f64)
    }

    /// The cell holding `x` (clamped into the grid) and the fraction of the way through it,
    /// in `u`, with the axis's terms from `plan`.
    #[inline]
    fn locate(&self, x: f64, plan: &AxisPlan) -> (usize, f64) {
        let u = ((self.warp.forward(x) - self.start) * plan.inverse_step).clamp(0.0, plan.last_node);
        // u ≥ 0 (or NaN, which casts to 0 either way): truncation is the floor, without a call;
        // through 32 bits, which x86-64 converts in one instruction each way.
        let cell = (u as i32).min(plan.last_cell);
        (cell as usize, u - f64::from(cell))
    }
}

impl Grid {
    /// The grid over `axes` with `f` at every node.
    pub fn tabulate(axes: Vec<Axis>, mut f: impl FnMut(&[f64]) -> f64) -> Grid {
        let count: usize = axes.iter().map(|a| a.nodes).product();
        let mut values = Vec::with_capacity(count);
        let mut x = vec![0.0; axes.len()];
        for index in 0..count {
            let mut rest = index;
            for d in (0..axes.len()).rev() {
                x[d] = axes[d].node(rest % axes[d].nodes);
                rest /= axes[d].nodes;
            }
            values.push(f(&x) as f32);
        }
        Grid { axes, values }
    }

    /// The interpolated value at `x` (clamped into the grid), and its slope along axis
    /// `slope_axis` across the cell holding `x` (0 when `x` lies outside the grid along it).
    /// The interpolation is linear in each axis's coordinate `u`.
    pub fn interpolate(&self, x: &[f64], slope_axis: usize) -> (f64, f64) {
        self.interpolate_with(&self.plan(slope_axis), x)
    }

    /// What an interpolation with its slope along `slope_axis` works out once: the order in
    /// which the axes are reduced, the strides, each cell corner's offset from the cell's first
    /// node, and the axes' reciprocal spacings and last cells.
    pub fn plan(&self, slope_axis: usize) -> CornerPlan {
        let dims = self.axes.len();
        let slope_axis = slope_axis.min(dims - 1);
        // The axes in reduction order: every other axis, then the slope's.
        let (mut order, mut rank) = ([0usize; MAX_AXES], [0usize; MAX_AXES]);
        for (n, d) in (0..dims).filter(|&d| d != slope_axis).chain(std::iter::once(slope_axis)).enumerate() {
            order[n] = d;
            rank[d] = n;
        }
        let mut stride = [0usize; MAX_AXES];
        let mut step = 1;
        for d in (0..dims).rev() {
            stride[d] = step;
            step *= self.axes[d].nodes;
        }
        // Corner bit i stands for axis order[i]: the first axis reduced is bit 0.
        let mut offsets = [0usize; 1 << MAX_AXES];
        for (c, offset) in offsets.iter_mut().enumerate().take(1 << dims) {
            *offset = (0..dims).filter(|i| (c >> i) & 1 == 1).map(|i| stride[order[i]]).sum();
        }
        let mut axes = [AxisPlan { inverse_step: 0.0, last_node: 0.0, last_cell: 0 }; MAX_AXES];
        for (plan, axis) in axes.iter_mut().zip(&self.axes) {
            // Grids hold a few hundred thousand values: every axis's node count fits in 32 bits.
            let last_cell = i32::try_from(axis.nodes - 2).unwrap_or(i32::MAX);
            *plan = AxisPlan { inverse_step: 1.0 / axis.step, last_node: f64::from(last_cell) + 1.0, last_cell };
        }
        let axis = &self.axes[slope_axis];
        let slope_span = [axis.node(0), axis.node(axis.nodes - 1)];
        let inverse_widths = (0..axis.nodes - 1).map(|i| 1.0 / (axis.node(i + 1) - axis.node(i))).collect();
        CornerPlan { slope_axis, rank, stride, offsets, axes, slope_span, inverse_widths }
    }

    /// [`Grid::interpolate`] along the plan's slope axis. The cell's 2^d corner values are
    /// gathered, then halved one axis at a time by linear interpolation, the slope's axis last:
    /// its two remaining values give the value and the slope.
    pub fn interpolate_with(&self, plan: &CornerPlan, x: &[f64]) -> (f64, f64) {
        let (v0, v1, fraction, cell) = self.reduce(plan, x);
        let [first, last] = plan.slope_span;
        let inside = x.get(plan.slope_axis).is_some_and(|&s| s >= first && s <= last);
        (v0 + fraction * (v1 - v0), if inside { (v1 - v0) * plan.inverse_widths[cell] } else { 0.0 })
    }

    /// The interpolated value at `x` (clamped into the grid), without the slope.
    pub fn value_with(&self, plan: &CornerPlan, x: &[f64]) -> f64 {
        let (v0, v1, fraction, _) = self.reduce(plan, x);
        v0 + fraction * (v1 - v0)
    }

    /// The two values left along the plan's slope axis once the others are interpolated, the
    /// fraction of the way between them and the cell they bound along that axis.
    fn reduce(&self, plan: &CornerPlan, x: &[f64]) -> (f64, f64, f64, usize) {
        // One body per axis count, so that the loops over axes and corners are unrolled.
        match self.axes.len() {
            4 => self.reduce_in::<4, 16>(plan, x),
            3 => self.reduce_in::<3, 8>(plan, x),
            2 => self.reduce_in::<2, 4>(plan, x),
            _ => self.reduce_in::<1, 2>(plan, x),
        }
    }

    /// [`Grid::reduce`] on a grid of `D` axes and `C` = 2^D cell corners.
    fn reduce_in<const D: usize, const C: usize>(&self, plan: &CornerPlan, x: &[f64]) -> (f64, f64, f64, usize) {
        // Each axis's fraction goes where the reduction takes it (`plan.rank`), so that the levels
        // below read theirs at a constant index.
        let (mut base, mut fraction, mut slope_cell) = (0usize, [0.0; D], 0);
        for d in 0..D {
            let (cell, f) = self.axes[d].locate(x[d], &plan.axes[d]);
            base += cell * plan.stride[d];
            fraction[plan.rank[d]] = f;
            if d == plan.slope_axis {
                slope_cell = cell;
            }
        }
        let mut corners: [f64; C] = cell_corners(&self.values, base, &plan.offsets);
        // Level by level, each level's corner count a constant, so that every loop unrolls.
        for (level, &f) in fraction.iter().enumerate().take(D - 1) {
            for k in 0..C >> (level + 1) {
                corners[k] = corners[2 * k] + f * (corners[2 * k + 1] - corners[2 * k]);
            }
        }
        (corners[0], corners[1], fraction[D - 1], slope_cell)
    }
}

/// The `C` corner values of the cell whose first node is `values[base]`, each at its offset
/// `offsets[c]` from it (a [`CornerPlan`]'s), after one bounds check, of the farthest corner:
/// every other corner lies inside it.
#[inline]
fn cell_corners<const C: usize>(values: &[f32], base: usize, offsets: &[usize; 1 << MAX_AXES]) -> [f64; C] {
    let cell = &values[base..=base + offsets[C - 1]];
    std::array::from_fn(|c| {
        let offset = offsets[c];
        debug_assert!(offset < cell.len());
        // SAFETY: `offsets[c]` sums the strides of the axes whose bits `c` sets (`Grid::plan`,
        // which alone builds a plan). Every `c` below `C` sets only bits that `C − 1` sets too,
        // so `offsets[c] ≤ offsets[C − 1]`, the slice's last index.
        f64::from(unsafe { *cell.get_unchecked(offset) })
    })
}

/// The most axes a grid interpolates over (every table has four).
pub const MAX_AXES: usize = 4;

/// A grid's interpolation worked out for one slope axis (see [`Grid::plan`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CornerPlan {
    slope_axis: usize,
    /// Each axis's place in the order of reduction: every other axis, then the slope's.
    rank: [usize; MAX_AXES],
    stride: [usize; MAX_AXES],
    offsets: [usize; 1 << MAX_AXES],
    axes: [AxisPlan; MAX_AXES],
    /// The slope axis's first and last nodes, in its input's own terms (not its warp's).
    slope_span: [f64; 2],
    /// 1 / the width of each of the slope axis's cells, in its input's terms.
    inverse_widths: Vec<f64>,
}

/// One axis's terms of a [`CornerPlan`].
#[derive(Debug, Clone, Copy, PartialEq)]
struct AxisPlan {
    /// 1 / the spacing.
    inverse_step: f64,
    /// The last node's `u`.
    last_node: f64,
    /// The last cell's index.
    last_cell: i32,
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn a_multilinear_function_is_interpolated_exactly_with_its_slope(
            x in proptest::collection::vec(-1.0f64..2.0, 3), c in proptest::collection::vec(-2.0f64..2.0, 4)
        ) {
            let f = |p: &[f64]| c[0] * p[0] + c[1] * p[1] * p[2] + c[2] * p[2] + c[3];
            let axes = vec![Axis::spanning(-1.0, 2.0, 4), Axis::spanning(-1.0, 2.0, 7), Axis::spanning(-1.0, 2.0, 3)];
            let grid = Grid::tabulate(axes, f);
            let (v, slope) = grid.interpolate(&x, 1);
            prop_assert!((v - f(&x)).abs() < 1e-5 * (1.0 + f(&x).abs()), "{} vs {}", v, f(&x));
            prop_assert!((slope - c[1] * x[2]).abs() < 1e-5 * (1.0 + slope.abs()));
        }
    }

    proptest! {
        #[test]
        fn a_square_root_axis_hits_its_nodes_and_crowds_them_towards_zero(
            half in 0.1f64..3.0, pairs in 2usize..12, v in proptest::collection::vec(-1.0f64..1.0, 25)
        ) {
            let nodes = 2 * pairs + 1;
            let axis = Axis::warped(-half, half, nodes, Warp::SquareRoot);
            prop_assert!(axis.node(pairs).abs() < 1e-12 * half, "a node at 0");
            let widths: Vec<f64> = (0..nodes - 1).map(|i| axis.node(i + 1) - axis.node(i)).collect();
            prop_assert!(widths[pairs] < widths[nodes - 2], "finer at 0 than at the end");
            let grid = Grid { axes: vec![axis.clone()], values: v[..nodes].iter().map(|x| *x as f32).collect() };
            for i in 0..nodes {
                let (value, _) = grid.interpolate(&[axis.node(i)], 0);
                prop_assert!((value - f64::from(grid.values[i])).abs() < 1e-5);
            }
        }
    }

    proptest! {
        #[test]
        fn a_stroke_ends_axis_has_nodes_at_neutral_and_the_dead_band_and_crowds_them_towards_the_ends(
            stroke in 0.001f64..0.1, band in 0.0f64..0.4, cells in 4usize..16, x in -1.0f64..1.0
        ) {
            // The stroke in `cells` millimetre-like steps each way, the dead band on the first.
            let dead_band = stroke / cells as f64 * (band * cells as f64).floor().min(1.0);
            let warp = Warp::StrokeEnds { stroke, dead_band };
            let axis = Axis::warped(-stroke, stroke, 2 * cells + 1, warp);
            prop_assert!(axis.node(cells).abs() < 1e-12 * stroke, "a node at neutral");
            prop_assert!((axis.node(0) + stroke).abs() < 1e-12 * stroke && (axis.node(2 * cells) - stroke).abs() < 1e-12 * stroke);
            if dead_band > 0.0 {
                prop_assert!((axis.node(cells + 1) - dead_band).abs() < 1e-9 * stroke, "a node at the dead band's edge");
            }
            let widths: Vec<f64> = (cells..2 * cells).map(|i| axis.node(i + 1) - axis.node(i)).collect();
            prop_assert!(widths.windows(2).skip(1).all(|w| w[1] < w[0]), "finer towards the end: {widths:?}");
            // The warp and its inverse undo each other over the stroke, and keep its sign.
            let x = x * stroke;
            prop_assert!((warp.inverse(warp.forward(x)) - x).abs() < 1e-9 * stroke);
            prop_assert!(warp.forward(x) * x >= 0.0);
        }
    }

    #[test]
    fn a_plan_read_on_a_grid_it_was_not_made_for_stops_at_the_grids_end() {
        // The corners are gathered after one bounds check of the cell's farthest corner: a plan
        // whose strides reach past another grid's values must stop there, not read beyond it.
        let large = Grid::tabulate(vec![Axis::spanning(0.0, 1.0, 9), Axis::spanning(0.0, 1.0, 9)], |p| p[0] + p[1]);
        let small = Grid::tabulate(vec![Axis::spanning(0.0, 1.0, 2), Axis::spanning(0.0, 1.0, 2)], |p| p[0] + p[1]);
        let plan = large.plan(1);
        let read = std::panic::catch_unwind(|| small.interpolate_with(&plan, &[1.0, 1.0]));
        assert!(read.is_err(), "the small grid's 4 values read through the large grid's strides");
    }

    #[test]
    fn outside_the_grid_the_nearest_face_holds() {
        let grid = Grid::tabulate(vec![Axis::spanning(0.0, 1.0, 3)], |p| p[0] * 2.0);
        assert!((grid.interpolate(&[5.0], 0).0 - 2.0).abs() < 1e-12);
        assert!(grid.interpolate(&[5.0], 0).1.abs() < 1e-12);
        assert!((grid.interpolate(&[-5.0], 0).0).abs() < 1e-12);
        // Along a warped axis the grid's ends are its input's, not its warp's: ±0.25 here, where
        // the warp's coordinate runs to ±0.5.
        let warped = Grid::tabulate(vec![Axis::warped(-0.25, 0.25, 5, Warp::SquareRoot)], |p| p[0]);
        assert!(warped.interpolate(&[-0.4], 0).1.abs() < 1e-12, "outside the grid: no slope");
        assert!(warped.interpolate(&[0.4], 0).1.abs() < 1e-12, "outside the grid: no slope");
        assert!((warped.interpolate(&[-0.1], 0).1 - 1.0).abs() < 1e-6, "inside: the function's slope");
    }
}
