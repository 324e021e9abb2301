//! The move set (proposal Sec 7.4): change one coordinate of the search vector.

use rand::RngExt;
use serde::{Deserialize, Serialize};

use hexopt_core::Rng;

/// How a candidate is drawn from the current point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MoveSet {
    /// The proposal's: one coordinate set to a uniform random value in [0, 1] (its joint range).
    Uniform,
    /// One coordinate moved by a uniform step in ±r, r shrinking with the temperature.
    Local,
}

/// Writes a candidate into `out`: `x` with one random coordinate changed. `radius` is the
/// half-width of a local step, unit-box coordinates.
pub fn propose(set: MoveSet, x: &[f64], radius: f64, rng: &mut Rng, out: &mut Vec<f64>) {
    out.clear();
    out.extend_from_slice(x);
    let i = rng.random_range(0..x.len());
    out[i] = match set {
        MoveSet::Uniform => rng.random::<f64>(),
        MoveSet::Local => (x[i] + radius * (2.0 * rng.random::<f64>() - 1.0)).clamp(0.0, 1.0),
    };
}

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "the tests compare results bit for bit")]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn a_move_changes_at_most_one_coordinate_and_stays_in_the_box(seed in 0u64..1000, local in any::<bool>(), r in 0.0f64..2.0) {
            let mut rng = hexopt_core::rng::seeded(seed);
            let x = vec![0.1, 0.5, 0.9, 1.0];
            let mut out = Vec::new();
            let set = if local { MoveSet::Local } else { MoveSet::Uniform };
            propose(set, &x, r, &mut rng, &mut out);
            prop_assert!(out.iter().all(|v| (0.0..=1.0).contains(v)));
            prop_assert!(out.iter().zip(&x).filter(|(a, b)| a != b).count() <= 1);
            if local {
                prop_assert!(out.iter().zip(&x).all(|(a, b)| (a - b).abs() <= r + 1e-12));
            }
        }
    }
}
