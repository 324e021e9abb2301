//! What the search spaces share: checking a vector of the right length inside the unit box,
//! scaling coordinates, the count of knots or steps, and the straight line from start to goal
//! their initial points lie on.

use hexopt_core::error::SimulationError;

/// `Ok` when `v` has `dimension` coordinates, each in [0, 1].
pub fn check(v: &[f64], dimension: usize) -> Result<(), SimulationError> {
    let reject = |reason: String| Err(SimulationError::Decode { reason });
    if v.len() != dimension {
        return reject(format!("expected {dimension} coordinates, got {}", v.len()));
    }
    match v.iter().enumerate().find(|(_, x)| !(0.0..=1.0).contains(*x)) {
        Some((i, x)) => reject(format!("coordinate {i} = {x} is outside [0, 1]")),
        None => Ok(()),
    }
}

/// `lo + u·(hi − lo)`.
pub fn scale(u: f64, [lo, hi]: [f64; 2]) -> f64 {
    lo + u * (hi - lo)
}

/// The unit coordinate of `x` in `[lo, hi]`, clamped into [0, 1].
pub fn unscale(x: f64, [lo, hi]: [f64; 2]) -> f64 {
    ((x - lo) / (hi - lo)).clamp(0.0, 1.0)
}

/// Checks a configured `[min, max]` range: finite, `0 < min < max` when `positive`.
pub fn check_range(key: &str, [lo, hi]: [f64; 2], positive: bool) -> Result<(), hexopt_core::BuildError> {
    if lo.is_finite() && hi.is_finite() && lo < hi && (!positive || lo > 0.0) {
        Ok(())
    } else {
        let need = if positive { "0 < min < max" } else { "min < max" };
        Err(hexopt_core::BuildError::new(key, format!("must be [min, max] with {need}, got [{lo}, {hi}]")))
    }
}

/// Checks a count of knots or steps: between 1 and 1000.
pub fn check_knot_count(key: &str, n: usize) -> Result<(), hexopt_core::BuildError> {
    hexopt_core::BuildError::check_count(key, n, 1)?;
    if n > 1000 {
        return Err(hexopt_core::BuildError::new(key, format!("must be at most 1000, got {n}")));
    }
    Ok(())
}

/// The point a fraction `s` of the way along the straight joint-space line from `start` to
/// `goal`.
pub fn along_line(start: &[f64], goal: &[f64], s: f64) -> Vec<f64> {
    start.iter().zip(goal).map(|(a, b)| a + s * (b - a)).collect()
}

/// The unit-box coordinates of joint positions `q`, clamped into the box.
pub fn to_unit(joints: &[hexopt_core::Joint], q: &[f64]) -> Vec<f64> {
    joints.iter().zip(q).map(|(j, v)| j.to_unit(*v).clamp(0.0, 1.0)).collect()
}
