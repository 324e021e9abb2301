//! The arm's new velocities within their bounds: the least of the step's convex quadratic over a
//! box, found exactly. A joint against its stop is held at its bound only where
//! the others, moving as they then would, still drive it there: one that was pushed out only by
//! a neighbour that is itself held stays free.

use nalgebra::{Matrix3, Vector3};

/// The v that minimises ½·vᵀ·A·v − rᵀ·v with each vᵢ within `bounds[i]` ([least, greatest];
/// infinite where unbounded), for A (`matrix`) symmetric positive definite: A·v = r where that lies
/// within the bounds, else the best of the solutions with some velocities held at a bound and the
/// others solved for. A held velocity is its bound exactly. Crossed bounds (least > greatest, from
/// a degenerate actuator map) hold theirs at the greatest. `None` where a system is singular.
pub(super) fn solve_within(matrix: &Matrix3<f64>, rhs: &Vector3<f64>, bounds: &[[f64; 2]; 3]) -> Option<Vector3<f64>> {
    let inside = |v: &Vector3<f64>, held: &[Option<f64>; 3]| {
        (0..3).all(|i| held[i].is_some() || (bounds[i][0]..=bounds[i][1]).contains(&v[i]))
    };
    let crossed = |i: usize| bounds[i][0] > bounds[i][1];
    let free = matrix.try_inverse()? * rhs;
    if (0..3).all(|i| !crossed(i)) && inside(&free, &[None; 3]) {
        return Some(free);
    }
    // Each velocity's choices: free, or held at one of its finite bounds (crossed: the greatest).
    let choices = |i: usize| -> Vec<Option<f64>> {
        if crossed(i) {
            return vec![Some(bounds[i][1])];
        }
        std::iter::once(None).chain(bounds[i].iter().filter(|b| b.is_finite()).map(|b| Some(*b))).collect()
    };
    let [c0, c1, c2] = [choices(0), choices(1), choices(2)];
    let objective = |v: &Vector3<f64>| 0.5 * v.dot(&(matrix * v)) - rhs.dot(v);
    let mut best: Option<(f64, Vector3<f64>)> = None;
    for &h0 in &c0 {
        for &h1 in &c1 {
            for &h2 in &c2 {
                let held = [h0, h1, h2];
                // All free is the solve above, which left the bounds.
                if held.iter().all(Option::is_none) {
                    continue;
                }
                let Some(v) = solve_held(matrix, rhs, &held) else { continue };
                if !inside(&v, &held) {
                    continue;
                }
                let f = objective(&v);
                if best.as_ref().is_none_or(|(least, _)| f < *least) {
                    best = Some((f, v));
                }
            }
        }
    }
    best.map(|(_, v)| v)
}

/// A·v = r with the velocities `held` fixed at their values and the others solved for.
fn solve_held(matrix: &Matrix3<f64>, rhs: &Vector3<f64>, held: &[Option<f64>; 3]) -> Option<Vector3<f64>> {
    let (mut m, mut r) = (*matrix, *rhs);
    for (i, value) in held.iter().enumerate() {
        let Some(value) = *value else { continue };
        for k in (0..3).filter(|&k| k != i) {
            r[k] -= m[(k, i)] * value;
        }
        m.row_mut(i).fill(0.0);
        m.column_mut(i).fill(0.0);
        m[(i, i)] = 1.0;
        r[i] = value;
    }
    let mut v = m.try_inverse()? * r;
    // The held values exactly (the solve gives them back only to rounding).
    for (i, value) in held.iter().enumerate() {
        if let Some(value) = *value {
            v[i] = value;
        }
    }
    Some(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const FREE: [f64; 2] = [f64::NEG_INFINITY, f64::INFINITY];

    /// A coupled system like the arm's: the bucket pushed past its bound only through the boom,
    /// which is against its stop.
    fn coupled() -> (Matrix3<f64>, Vector3<f64>) {
        let m = Matrix3::new(4.0, 0.0, 1.8, 0.0, 2.0, 0.3, 1.8, 0.3, 1.0);
        (m, m * Vector3::new(-1.0, 0.1, 1.5))
    }

    #[test]
    fn within_its_bounds_the_system_is_solved_as_it_stands() {
        let (m, r) = coupled();
        let v = solve_within(&m, &r, &[FREE; 3]).unwrap();
        assert!((v - Vector3::new(-1.0, 0.1, 1.5)).norm() < 1e-12);
    }

    #[test]
    fn a_velocity_pushed_out_only_by_a_held_neighbour_stays_free() {
        // Free, the first goes to -1 (below its stop at 0) and the third to 1.5 (above its 1.2).
        // With the first held at its stop the third no longer reaches 1.2.
        let (m, r) = coupled();
        let bounds = [[0.0, f64::INFINITY], FREE, [f64::NEG_INFINITY, 1.2]];
        let v = solve_within(&m, &r, &bounds).unwrap();
        assert_eq!(v[0].to_bits(), 0.0f64.to_bits());
        assert!(v[2] < 1.2, "{v}");
        // The others satisfy their own rows of A·v = r.
        let residual = m * v - r;
        assert!(residual[1].abs() < 1e-12 && residual[2].abs() < 1e-12, "{residual}");
    }

    #[test]
    fn crossed_bounds_hold_the_velocity_at_the_greatest() {
        let (m, r) = coupled();
        let v = solve_within(&m, &r, &[FREE, FREE, [0.5, 0.2]]).unwrap();
        assert_eq!(v[2].to_bits(), 0.2f64.to_bits());
    }

    fn spd() -> impl Strategy<Value = Matrix3<f64>> {
        (proptest::array::uniform9(-1.0..1.0f64), 0.05..2.0f64).prop_map(|(a, shift)| {
            let l = Matrix3::from_row_slice(&a);
            l * l.transpose() + Matrix3::identity() * shift
        })
    }

    fn bound() -> impl Strategy<Value = [f64; 2]> {
        prop_oneof![
            Just(FREE),
            (-2.0..0.0f64).prop_map(|l| [l, f64::INFINITY]),
            (0.0..2.0f64).prop_map(|g| [f64::NEG_INFINITY, g]),
            (-2.0..0.0f64, 0.0..2.0f64).prop_map(|(l, g)| [l, g]),
        ]
    }

    proptest! {
        /// The answer satisfies the box's optimality conditions: within the bounds, each free
        /// velocity's row of A·v = r holds, and a held one is held where the rest push it out.
        #[test]
        fn the_answer_is_the_least_of_the_quadratic_within_the_bounds(
            m in spd(),
            r in proptest::array::uniform3(-3.0..3.0f64),
            bounds in proptest::array::uniform3(bound()),
        ) {
            let r = Vector3::from(r);
            let v = solve_within(&m, &r, &bounds).unwrap();
            let gradient = m * v - r;
            for i in 0..3 {
                let [least, greatest] = bounds[i];
                prop_assert!(v[i] >= least && v[i] <= greatest);
                let scale = 1e-9 * (1.0 + r.norm() + m.norm() * v.norm());
                if v[i].to_bits() == least.to_bits() && least.is_finite() {
                    prop_assert!(gradient[i] >= -scale, "held at least {i}: {gradient}");
                } else if v[i].to_bits() == greatest.to_bits() && greatest.is_finite() {
                    prop_assert!(gradient[i] <= scale, "held at greatest {i}: {gradient}");
                } else {
                    prop_assert!(gradient[i].abs() <= scale, "free {i}: {gradient}");
                }
            }
        }
    }
}
