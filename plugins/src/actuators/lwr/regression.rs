//! Locally weighted linear regression, as the proposal's tables used it (Vizier's LWLR, Sec 6.2.1):
//! a query is answered by a linear model fitted to its nearest training points, each weighted by
//! a Gaussian kernel of its distance in scaled input coordinates, with a ridge on the slopes.
//! The kernel width, the per-input scales and the ridge are chosen by leave-one-out
//! cross-validation, which for a local linear model has a closed form: the residual of a point
//! left out of its own fit is its residual with it in, divided by 1 − hᵢᵢ, hᵢᵢ the diagonal of the
//! local fit's hat matrix.

use std::num::NonZero;

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// The least 1 − hᵢᵢ for which the closed-form leave-one-out residual is used.
const SELF_FIT: f64 = 1e-3;

/// The most inputs a table has (the swing table's five); smaller tables pad with zeros.
pub const MAX_INPUTS: usize = 5;
const COLUMNS: usize = MAX_INPUTS + 1;

/// The regression's parameters, as the table file records them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    /// Gaussian kernel width, in scaled input units.
    pub bandwidth: f64,
    /// Each input's length scale, in its own units: an input is divided by it before distances
    /// are taken (a larger scale makes the input matter less).
    pub scales: Vec<f64>,
    /// Ridge added to the slopes' normal equations (scaled units).
    pub ridge: f64,
    /// Nearest training points each query fits.
    pub neighbours: usize,
}

/// A training set with its kd-tree and parameters.
pub struct Regression {
    inputs: Vec<[f64; MAX_INPUTS]>,
    outputs: Vec<f64>,
    dims: usize,
    parameters: Parameters,
    scaled: Vec<[f64; MAX_INPUTS]>,
    tree: ImmutableKdTree<f64, MAX_INPUTS>,
}

impl Regression {
    /// The regression of `outputs` on `inputs` (each of `dims` values) with `parameters`.
    pub fn new(inputs: &[Vec<f64>], outputs: &[f64], parameters: Parameters) -> Regression {
        let dims = parameters.scales.len();
        let inputs: Vec<[f64; MAX_INPUTS]> =
            inputs.iter().map(|x| std::array::from_fn(|i| if i < dims { x[i] } else { 0.0 })).collect();
        let scaled: Vec<[f64; MAX_INPUTS]> = inputs.iter().map(|x| scale(x, &parameters.scales)).collect();
        let tree = ImmutableKdTree::new_from_slice(&scaled);
        Regression { inputs, outputs: outputs.to_vec(), dims, parameters, scaled, tree }
    }

    /// The parameters.
    pub fn parameters(&self) -> &Parameters {
        &self.parameters
    }

    /// The number of training points.
    pub fn len(&self) -> usize {
        self.outputs.len()
    }

    /// True with no training points.
    pub fn is_empty(&self) -> bool {
        self.outputs.is_empty()
    }

    /// The prediction at `x`.
    pub fn predict(&self, x: &[f64]) -> f64 {
        let query: [f64; MAX_INPUTS] = std::array::from_fn(|i| if i < self.dims { x[i] } else { 0.0 });
        self.fit(&scale(&query, &self.parameters.scales), None).0
    }

    /// The local fit at the scaled point `z`, without training point `without` if given: its
    /// intercept (the prediction) and the hat matrix's diagonal element of a training point at
    /// `z` itself, weight 1.
    fn fit(&self, z: &[f64; MAX_INPUTS], without: Option<usize>) -> (f64, f64) {
        let p = &self.parameters;
        let wanted = p.neighbours + usize::from(without.is_some());
        let k = NonZero::new(wanted.clamp(1, self.len().max(1))).unwrap_or(NonZero::<usize>::MIN);
        let mut neighbours = self.tree.nearest_n::<SquaredEuclidean>(z, k);
        neighbours.retain(|n| Some(n.item as usize) != without);
        let mut a = SMatrix::<f64, COLUMNS, COLUMNS>::zeros();
        let mut b = SVector::<f64, COLUMNS>::zeros();
        let columns = self.dims + 1;
        let two_h2 = 2.0 * p.bandwidth * p.bandwidth;
        for n in &neighbours {
            let i = n.item as usize;
            let w = (-n.distance / two_h2).exp();
            let mut row = [0.0; COLUMNS];
            row[0] = 1.0;
            for d in 0..self.dims {
                row[d + 1] = self.scaled[i][d] - z[d];
            }
            for r in 0..columns {
                b[r] += w * row[r] * self.outputs[i];
                for c in 0..columns {
                    a[(r, c)] += w * row[r] * row[c];
                }
            }
        }
        for d in columns..COLUMNS {
            a[(d, d)] = 1.0;
        }
        for d in 1..columns {
            a[(d, d)] += p.ridge;
        }
        // Away from the data a local line extrapolates without bound; the prediction stays within
        // the outputs of the neighbours it was fitted to.
        let (lo, hi) = neighbours
            .iter()
            .map(|n| self.outputs[n.item as usize])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| (lo.min(y), hi.max(y)));
        match a.cholesky() {
            Some(chol) => {
                let beta = chol.solve(&b);
                let mut e0 = SVector::<f64, COLUMNS>::zeros();
                e0[0] = 1.0;
                (beta[0].clamp(lo, hi), chol.solve(&e0)[0])
            }
            // No weight anywhere (every neighbour far beyond the kernel): the nearest output.
            None => (neighbours.first().map_or(0.0, |n| self.outputs[n.item as usize]), 0.0),
        }
    }

    /// The leave-one-out residual of each training point in `sample` (indices): its residual
    /// from the fit at its own inputs, divided by 1 − hᵢᵢ. Where the point all but makes its own
    /// fit (1 − hᵢᵢ below [`SELF_FIT`]: a kernel too narrow to reach its neighbours), that
    /// quotient is 0/0 in floating point, and the fit is made again without the point.
    pub fn leave_one_out(&self, sample: &[usize]) -> Vec<f64> {
        sample
            .iter()
            .map(|&i| {
                let (prediction, hat) = self.fit(&self.scaled[i], None);
                if 1.0 - hat >= SELF_FIT {
                    (self.outputs[i] - prediction) / (1.0 - hat)
                } else {
                    self.outputs[i] - self.fit(&self.scaled[i], Some(i)).0
                }
            })
            .collect()
    }

    /// The root-mean-square leave-one-out residual over `sample`.
    pub fn leave_one_out_rms(&self, sample: &[usize]) -> f64 {
        rms(&self.leave_one_out(sample))
    }

    /// The training inputs (without padding).
    pub fn inputs(&self) -> impl Iterator<Item = &[f64]> {
        self.inputs.iter().map(|x| &x[..self.dims])
    }
}

fn scale(x: &[f64; MAX_INPUTS], scales: &[f64]) -> [f64; MAX_INPUTS] {
    std::array::from_fn(|i| if i < scales.len() { x[i] / scales[i] } else { 0.0 })
}

/// √(mean of squares).
pub fn rms(values: &[f64]) -> f64 {
    if values.is_empty() { 0.0 } else { (values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64).sqrt() }
}

/// Parameters chosen by leave-one-out cross-validation on every `stride`-th training point:
/// first the kernel width and ridge with each input scaled to its range, then each input's scale
/// by factors of two, twice round, the width re-chosen around the best at each trial. Returns
/// the chosen parameters and their leave-one-out RMS residual over the whole training set.
pub fn choose_parameters(inputs: &[Vec<f64>], outputs: &[f64], neighbours: usize, stride: usize) -> (Parameters, f64) {
    let dims = inputs.first().map_or(0, Vec::len);
    let ranges: Vec<f64> = (0..dims)
        .map(|d| {
            let (lo, hi) =
                inputs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x[d]), hi.max(x[d])));
            if hi > lo { hi - lo } else { 1.0 }
        })
        .collect();
    let sample: Vec<usize> = (0..outputs.len()).step_by(stride.max(1)).collect();
    let score = |p: &Parameters| Regression::new(inputs, outputs, p.clone()).leave_one_out_rms(&sample);
    let widths = [0.01, 0.02, 0.035, 0.05, 0.08, 0.12, 0.2, 0.35];
    let ridges = [1e-8, 1e-4, 1e-2];
    let mut best = Parameters { bandwidth: widths[0], scales: ranges.clone(), ridge: ridges[0], neighbours };
    let mut best_score = f64::INFINITY;
    for &bandwidth in &widths {
        for &ridge in &ridges {
            let p = Parameters { bandwidth, ridge, ..best.clone() };
            let s = score(&p);
            if s < best_score {
                (best, best_score) = (p, s);
            }
        }
    }
    for _ in 0..2 {
        for d in 0..dims {
            for factor in [0.5, 2.0] {
                let mut scales = best.scales.clone();
                scales[d] *= factor;
                for width_factor in [0.7, 1.0, 1.4] {
                    let p =
                        Parameters { scales: scales.clone(), bandwidth: best.bandwidth * width_factor, ..best.clone() };
                    let s = score(&p);
                    if s < best_score {
                        (best, best_score) = (p, s);
                    }
                }
            }
        }
    }
    let all: Vec<usize> = (0..outputs.len()).collect();
    let loo = Regression::new(inputs, outputs, best.clone()).leave_one_out_rms(&all);
    (best, loo)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn parameters(dims: usize) -> Parameters {
        Parameters { bandwidth: 0.3, scales: vec![1.0; dims], ridge: 1e-9, neighbours: 30 }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]

        #[test]
        fn a_linear_function_is_reproduced_exactly(a in -3.0f64..3.0, b in -3.0f64..3.0, c in -1.0f64..1.0, x in 0.1f64..0.9, y in 0.1f64..0.9) {
            let inputs: Vec<Vec<f64>> = (0..200).map(|i| vec![f64::from(i % 20) / 19.0, f64::from(i / 20) / 9.0]).collect();
            let outputs: Vec<f64> = inputs.iter().map(|p| a * p[0] + b * p[1] + c).collect();
            let r = Regression::new(&inputs, &outputs, parameters(2));
            prop_assert!((r.predict(&[x, y]) - (a * x + b * y + c)).abs() < 1e-6);
            // Leaving a point out of a linear function changes nothing.
            prop_assert!(r.leave_one_out_rms(&(0..200).collect::<Vec<_>>()) < 1e-6);
        }

        #[test]
        fn the_closed_form_leave_one_out_matches_refitting_without_the_point(a in 1usize..11, b in 1usize..9, bandwidth in 0.1f64..0.5) {
            // An interior point, where the refit interpolates (the prediction is held to the
            // neighbours' outputs only where a fit would extrapolate).
            let i = b * 12 + a;
            let inputs: Vec<Vec<f64>> = (0..120).map(|k| vec![f64::from(k % 12) / 11.0, f64::from(k / 12) / 9.0]).collect();
            let f = |p: &[f64]| (3.0 * p[0]).sin() + p[1] * p[1];
            let outputs: Vec<f64> = inputs.iter().map(|p| f(p)).collect();
            // Every point a neighbour, so that leaving one out changes no neighbourhood.
            let p = Parameters { bandwidth, neighbours: 200, ..parameters(2) };
            let closed = Regression::new(&inputs, &outputs, p.clone()).leave_one_out(&[i])[0];
            let (rest_in, rest_out): (Vec<Vec<f64>>, Vec<f64>) =
                inputs.iter().zip(&outputs).enumerate().filter(|(k, _)| *k != i).map(|(_, (x, y))| (x.clone(), *y)).unzip();
            let refit = outputs[i] - Regression::new(&rest_in, &rest_out, p).predict(&inputs[i]);
            prop_assert!((closed - refit).abs() < 1e-6 * (1.0 + refit.abs()), "{} vs {}", closed, refit);
        }
    }

    #[test]
    fn a_kernel_too_narrow_to_reach_any_neighbour_is_not_scored_as_perfect() {
        // Distinct points of a smooth function: a kernel that sees only the point itself would
        // make the closed form 0/0; leaving the point out must cost what the nearest neighbour
        // gets wrong.
        let inputs: Vec<Vec<f64>> = (0..100).map(|k| vec![f64::from(k) / 99.0]).collect();
        let outputs: Vec<f64> = inputs.iter().map(|p| (6.0 * p[0]).sin()).collect();
        let narrow = Parameters { bandwidth: 1e-6, ..parameters(1) };
        let loo = Regression::new(&inputs, &outputs, narrow).leave_one_out_rms(&(1..99).collect::<Vec<_>>());
        assert!(loo > 0.02, "leave-one-out RMS {loo} with a kernel that reaches no neighbour");
        let (p, _) = choose_parameters(&inputs, &outputs, 30, 1);
        assert!(p.bandwidth > 1e-3, "cross-validation chose width {}", p.bandwidth);
    }

    #[test]
    fn cross_validation_prefers_a_narrow_kernel_for_a_kinked_function_and_ignores_a_useless_input() {
        // y = |x0 − 0.5| with a second input that does not matter.
        let inputs: Vec<Vec<f64>> =
            (0..600).map(|k| vec![f64::from(k % 30) / 29.0, f64::from((k * 7) % 20) / 19.0]).collect();
        let outputs: Vec<f64> = inputs.iter().map(|p| (p[0] - 0.5).abs()).collect();
        let (p, loo) = choose_parameters(&inputs, &outputs, 30, 3);
        assert!(loo < 0.01, "leave-one-out RMS {loo}");
        assert!(p.scales[1] >= 2.0 * p.scales[0], "the useless input matters less: {:?}", p.scales);
    }
}
