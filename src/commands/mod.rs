//! The commands of the `hexopt` binary (the command-line contract the README and the book's output reference state).

mod bound;
mod compare;
mod cycles;
mod design_share;
mod design_study;
mod dynamics;
mod eval;
mod plugins;
mod report;
mod run;
mod shard;
mod simulate;
mod study;
mod train;
mod validate;

pub use bound::bound;
pub use compare::{CompareCommand, Comparison, OverSequences, compare, over_sequences, sequences};
pub use cycles::{varied_loading_cycles, varied_loading_cycles_dumping};
pub use design_share::share_motions;
pub use design_study::{
    DESIGN_STUDY, DesignRow, DesignSettings, DesignStudy, design_study, parse_values, write_design_outputs,
};
pub use dynamics::{DynamicsReport, dynamics, parse_joint_values};
pub use eval::{EvalOptions, eval};
pub use plugins::{plugins, plugins_markdown};
pub use report::report;
pub use run::{CHECKPOINT, GRACEFUL, INTERRUPT, OUTPUT_FILES, RunCommand, run, write_views};
pub use shard::{Shard, ShardFile, gather, shard_files, write_shard};
pub use simulate::{SimulateCommand, simulate};
pub use study::{
    KNOT_STUDY, KnotStudy, PowerLaw, STUDY_CHECKPOINT, StudyRow, knot_study, merge_studies, write_knot_outputs,
};
pub use train::{TeacherMode, TrainCommand, UNBOUNDED_ENGINE, read_log, train};
pub use validate::validate;

use std::path::{Path, PathBuf};

use hexopt_core::{HexoptError, Scenario};

/// The `--set` override that drives the machine open loop with the spool sequence in `file` (the
/// replay controller in place of the scenario's); the path is made absolute, so that it is not
/// read relative to the scenario.
pub fn replay_override(file: &Path) -> Result<hexopt_core::scenario::Override, HexoptError> {
    let file = std::path::absolute(file).map_err(|e| HexoptError::io(file, e))?;
    let text = format!(
        "machine.controller={{ type = \"replay\", commands = {} }}",
        toml::Value::String(file.display().to_string())
    );
    hexopt_core::scenario::Override::parse(&text).map_err(|e| HexoptError::Input(e.to_string()))
}

/// The overrides that replay the spool sequence in `file` after the user's `overrides`: the
/// replay controller ([`replay_override`]) and, unless `overrides` set the task's horizon
/// (`task.horizon`, or the whole `task`), a horizon at the file's last time or at `at_least`,
/// whichever is later, so that the whole sequence is replayed however short the scenario's own
/// horizon. (A file whose last time cannot be read is left to the replay controller, which names
/// what is wrong with it.)
pub fn replay_overrides(
    file: &Path,
    overrides: &[hexopt_core::scenario::Override],
    at_least: f64,
) -> Result<Vec<hexopt_core::scenario::Override>, HexoptError> {
    let mut all = overrides.to_vec();
    all.push(replay_override(file)?);
    let horizon_set = overrides.iter().any(|o| o.key == "task" || o.key == "task.horizon");
    if let (false, Some(last)) = (horizon_set, last_time(file)) {
        let horizon = format!("task.horizon={:?}", last.max(at_least));
        all.push(hexopt_core::scenario::Override::parse(&horizon).map_err(|e| HexoptError::Input(e.to_string()))?);
    }
    Ok(all)
}

/// The last `t` of a command file, where it is a time after 0.
fn last_time(file: &Path) -> Option<f64> {
    let text = std::fs::read_to_string(file).ok()?;
    let last = text.lines().rev().find(|l| !l.trim().is_empty())?;
    last.split(',').next()?.trim().parse::<f64>().ok().filter(|t| t.is_finite() && *t > 0.0)
}

/// The output directory, `results/<scenario name>` unless `out` says otherwise: created if
/// missing and checked writable before any work is done.
fn output_dir(out: Option<&Path>, scenario: &Scenario) -> Result<PathBuf, HexoptError> {
    let dir = out.map_or_else(|| Path::new("results").join(scenario.name()), Path::to_path_buf);
    std::fs::create_dir_all(&dir).map_err(|e| HexoptError::io(&dir, e))?;
    let probe = dir.join(format!(".hexopt-write-check-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|e| HexoptError::io(&dir, e))?;
    std::fs::remove_file(&probe).map_err(|e| HexoptError::io(&probe, e))?;
    Ok(dir)
}

/// Parses one search vector: numbers separated by spaces or commas, each in [0, 1].
pub fn parse_vector(text: &str, dimension: usize) -> Result<Vec<f64>, String> {
    // Commas separate values (spaces around them allowed); so do runs of spaces. An empty
    // value between two commas is an error, not a value skipped.
    let mut values = Vec::new();
    for field in text.split(',') {
        let parts: Vec<&str> = field.split_whitespace().collect();
        if parts.is_empty() {
            return Err(format!("`{}`: an empty value between commas", text.trim()));
        }
        for s in parts {
            values.push(s.parse::<f64>().map_err(|_| format!("`{s}` is not a number"))?);
        }
    }
    if values.len() != dimension {
        return Err(format!("expected {dimension} numbers (the search space's dimension), got {}", values.len()));
    }
    if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !(0.0..=1.0).contains(*v)) {
        return Err(format!("value {} = {v} is outside the unit box [0, 1]", i + 1));
    }
    Ok(values)
}
