//! A cylinder's line reliefs: its trapped oil holds the link's load up to the force the relief on
//! the pressed side allows; beyond it the relief opens, the cylinder's force stays at that limit,
//! and the link moves under the difference. The analytic steady state and the learned model share
//! this: neither the circuit's steady state nor a table of steady velocities sees a load that
//! the oil cannot hold.

/// A cylinder whose load `load` (N, the force that holds its link; positive pushes it out) lies
/// beyond `limits` (`[least, greatest]`, N): the force it exerts (the limit it presses) and its
/// velocity at the end of a step of `dt` (s) from `velocity` (m/s), its link's inertia `mass` (kg,
/// in cylinder terms) moved by the difference. `None` within the limits, where the oil holds.
pub(crate) fn over_line_relief(load: f64, limits: [f64; 2], velocity: f64, mass: f64, dt: f64) -> Option<(f64, f64)> {
    if (limits[0]..=limits[1]).contains(&load) {
        return None;
    }
    let held = load.clamp(limits[0], limits[1]);
    let yielding = if mass.is_finite() && mass > 0.0 { velocity + dt * (held - load) / mass } else { velocity };
    Some((held, yielding))
}

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "the force held is the limit itself, bit for bit")]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn an_overloaded_cylinder_yields_toward_its_load_at_the_limit_and_holds_within_it(
            load in -2.0e6f64..2.0e6,
            velocity in -0.5f64..0.5,
            mass in 1.0e3f64..1.0e6,
        ) {
            let limits = [-5.0e5, 6.0e5];
            match over_line_relief(load, limits, velocity, mass, 0.01) {
                None => prop_assert!((limits[0]..=limits[1]).contains(&load)),
                Some((force, yielding)) => {
                    prop_assert!(force == limits[0] || force == limits[1]);
                    // Pushed out beyond the cap side's limit it retracts faster, pulled beyond the
                    // annulus's it extends faster, by the impulse of the difference.
                    prop_assert!((yielding - velocity) * (load - force) < 0.0);
                    prop_assert!(((yielding - velocity) * mass / 0.01 - (force - load)).abs() < 1e-6 * (force - load).abs());
                }
            }
        }
    }
}
