//! `hexopt report DIR`: rebuilds a result directory's plots and `report.html` from its
//! `result.json` and resolved scenario, simulating its motions again.

use std::path::Path;

use hexopt_core::run::{RunResult, replay_motions};
use hexopt_core::{HexoptError, Rollout};

use super::run::write_views;

/// Rebuilds the plots and `report.html` of the complete run in `dir`; returns the report's path.
pub fn report(dir: &Path) -> Result<std::path::PathBuf, HexoptError> {
    let result_path = dir.join("result.json");
    if !result_path.exists() {
        return Err(HexoptError::Input(format!(
            "{}: holds no result.json: a report is made from a complete run (`hexopt run`); `hexopt compare` and \
             `hexopt simulate` write their own report.html as they go",
            dir.display()
        )));
    }
    let text = std::fs::read_to_string(&result_path).map_err(|e| HexoptError::io(&result_path, e))?;
    let result: RunResult = serde_json::from_str(&text)
        .map_err(|e| HexoptError::Input(format!("{}: not a run's result: {e}", result_path.display())))?;
    let scenario = crate::load_scenario(&dir.join("scenario.resolved.toml"))?;
    let motions = replay_motions(&scenario, &result)?;
    let mut simulated: Vec<(&str, &Rollout)> = Vec::new();
    for (name, rollout) in &motions.rollouts {
        let rollout = rollout.as_ref().map_err(|e| HexoptError::Output {
            what: format!("the {name} motion"),
            message: format!("its rollout failed: {e}"),
        })?;
        simulated.push((name, rollout));
    }
    write_views(&scenario, &result, &simulated, dir)?;
    Ok(dir.join(crate::report::REPORT))
}
