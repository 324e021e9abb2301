//! `hexopt validate`: load scenario files, build every part and evaluate the initial point.

use std::path::Path;

use hexopt_core::HexoptError;
use hexopt_core::scenario::Override;

/// Checks each file with `overrides` applied; returns one line per file, `Ok` for the good ones.
pub fn validate(paths: &[impl AsRef<Path>], overrides: &[Override]) -> Vec<Result<String, HexoptError>> {
    paths
        .iter()
        .map(|path| {
            let scenario = crate::load_scenario_with(path.as_ref(), overrides)?;
            let mut evaluator = scenario.evaluator()?;
            let x0 = evaluator.search().initial_point();
            let initial = evaluator.evaluate(&x0);
            let direct = evaluator.evaluate_direct();
            Ok(format!(
                "{}: ok — {} joints, {} search coordinates; initial cost {:.4}, goal at once {:.4}{}",
                path.as_ref().display(),
                scenario.joints().len(),
                x0.len(),
                initial.cost,
                direct.cost,
                initial.failure.map(|f| format!(" (initial point failed: {f})")).unwrap_or_default()
            ))
        })
        .collect()
}
