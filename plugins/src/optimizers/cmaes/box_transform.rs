//! The map from CMA-ES's unbounded search space onto the unit box: pycma's default bound
//! handling (`BoundTransform`, `BoxConstraintsLinQuadTransformation`; Hansen, "The CMA Evolution
//! Strategy: A Tutorial", Sec. B.3). It is the identity on [a, 1 − a], a parabola on each margin
//! that meets the bound with zero slope, and periodic beyond, so that it is continuous with a
//! continuous slope everywhere: the strategy samples and learns in the unbounded space, where a
//! minimum on a bound is a smooth minimum, and every sample it evaluates lies in the box.

/// The margin on each side where the map is quadratic (pycma's 0.05 × max(|bound|, 1)).
const MARGIN: f64 = 0.05;

/// The point of the box that the unbounded coordinate `x` stands for.
pub(super) fn into_box(x: f64) -> f64 {
    let period = 2.0 * (1.0 + 2.0 * MARGIN);
    let mut t = (x + MARGIN).rem_euclid(period);
    if t > 1.0 + 2.0 * MARGIN {
        t = period - t;
    }
    let x = t - MARGIN; // in [−a, 1 + a], where the map is one-to-one
    if x < MARGIN {
        (x + MARGIN).powi(2) / (4.0 * MARGIN)
    } else if x < 1.0 - MARGIN {
        x
    } else {
        1.0 - (x - (1.0 + MARGIN)).powi(2) / (4.0 * MARGIN)
    }
}

/// The unbounded coordinate in [−a, 1 + a] that `y` (clamped into the box) stands for.
pub(super) fn out_of_box(y: f64) -> f64 {
    let y = y.clamp(0.0, 1.0);
    if y < MARGIN {
        -MARGIN + 2.0 * (MARGIN * y).sqrt()
    } else if y < 1.0 - MARGIN {
        y
    } else {
        1.0 + MARGIN - 2.0 * (MARGIN * (1.0 - y)).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        #[test]
        fn every_real_lands_in_the_box_and_the_inside_stays_put(x in -10.0f64..10.0, inside in MARGIN..(1.0 - MARGIN)) {
            prop_assert!((0.0..=1.0).contains(&into_box(x)));
            prop_assert!((into_box(inside) - inside).abs() < 1e-15);
        }

        #[test]
        fn the_inverse_undoes_the_map(y in 0.0f64..=1.0) {
            prop_assert!((into_box(out_of_box(y)) - y).abs() < 1e-12);
        }

        #[test]
        fn the_map_and_its_slope_are_continuous(x in -3.0f64..3.0) {
            let h = 1e-6;
            let slope = |x: f64| (into_box(x + h) - into_box(x - h)) / (2.0 * h);
            prop_assert!((into_box(x + h) - into_box(x)).abs() <= 1.0001 * h);
            prop_assert!((slope(x + 1e-4) - slope(x)).abs() < 1e-4 / (2.0 * MARGIN) + 1e-3);
        }
    }
}
