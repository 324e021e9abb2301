//! `hexopt validate`: load scenario files, build every part and evaluate the initial point.

use std::path::Path;

use hexopt_core::HexoptError;
use hexopt_core::run::thread_pool;
use hexopt_core::scenario::Override;

/// Checks each file with `overrides` applied, on up to `threads` threads; returns one line per
/// file in the files' order, `Ok` for the good ones.
pub fn validate(
    paths: &[impl AsRef<Path> + Sync],
    overrides: &[Override],
    threads: usize,
) -> Result<Vec<Result<String, HexoptError>>, HexoptError> {
    use rayon::prelude::*;
    Ok(thread_pool(threads)?.install(|| paths.par_iter().map(|path| check(path.as_ref(), overrides)).collect()))
}

/// One file's line: its joints, search coordinates, and the costs of its initial point and of
/// commanding the goal at once.
fn check(path: &Path, overrides: &[Override]) -> Result<String, HexoptError> {
    let scenario = crate::load_scenario_with(path, overrides)?;
    let mut evaluator = scenario.evaluator()?;
    let x0 = evaluator.search().initial_point();
    let initial = evaluator.evaluate(&x0);
    let direct = evaluator.evaluate_direct();
    Ok(format!(
        "{}: ok — {} joints, {} search coordinates; initial cost {:.4}, goal at once {:.4}{}",
        path.display(),
        scenario.joints().len(),
        x0.len(),
        initial.cost,
        direct.cost,
        initial.failure.map(|f| format!(" (initial point failed: {f})")).unwrap_or_default()
    ))
}
