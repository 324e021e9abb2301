//! `hexopt bound`: the task's time-optimal limit, by a method independent of the search.

use hexopt_core::traits::TimeLimit;
use hexopt_core::{HexoptError, Scenario};

/// The limit of `scenario`'s task at grid spacing `resolution` (display units), or an error
/// naming the actuator model when it has none.
pub fn bound(scenario: &Scenario, resolution: f64) -> Result<TimeLimit, HexoptError> {
    if !(resolution.is_finite() && (0.05..=10.0).contains(&resolution)) {
        return Err(HexoptError::Input(format!(
            "--resolution {resolution}: the grid spacing must lie in [0.05, 10] (display units, deg)"
        )));
    }
    scenario.time_optimal_limit(resolution)?.ok_or_else(|| {
        HexoptError::Input(format!(
            "{}: actuator model `{}` has no time-optimal limit; only models simple enough to solve exactly have one",
            scenario.path.display(),
            scenario.actuator.name
        ))
    })
}
