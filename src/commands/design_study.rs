//! `hexopt study design`: the task optimized for each value of one scenario key (engine power,
//! pump flow, a relief, a cylinder bore, a link length, the payload): the optimal cycle time and
//! engine energy against the design parameter, as a CSV, a JSON record and two plots.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use hexopt_core::HexoptError;
use hexopt_core::optimize::History;
use hexopt_core::output::write_text;
use hexopt_core::run::{RunControl, RunOptions, optimize_with};
use hexopt_core::scenario::Override;
use serde::{Deserialize, Serialize};

use super::design_share::share_motions;
use super::shard::{Shard, write_shard};
use crate::plot::plot_design_study;

/// The study's kind, as its files name it.
pub const DESIGN_STUDY: &str = "design_study";

/// Options of `hexopt study design`.
#[derive(Debug, Clone)]
pub struct DesignStudy {
    /// The scenario file.
    pub scenario: PathBuf,
    /// Overrides applied before each value's.
    pub overrides: Vec<Override>,
    /// The scenario key varied (`machine.actuator.power.engine_power`).
    pub param: String,
    /// Its values, as TOML values.
    pub values: Vec<toml::Value>,
    /// Seed override.
    pub seed: Option<u64>,
    /// Budget override.
    pub budget: Option<usize>,
    /// Output directory (default `results/<scenario name>/design_study`).
    pub out: Option<PathBuf>,
    /// Run only this shard of the values.
    pub shard: Option<Shard>,
    /// Threads that evaluate a batch of points in each optimization.
    pub threads: usize,
}

/// What every shard of one study shares, and what the merge needs to write its files.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignSettings {
    /// The scenario's name.
    pub scenario: String,
    /// The scenario file, as given (each shard and the merge load it to replay the motions).
    pub scenario_path: String,
    /// The key varied.
    pub param: String,
    /// The values, as TOML text.
    pub values: Vec<String>,
    /// The `--set` overrides, as given.
    pub overrides: Vec<String>,
    /// Seed and budget overrides.
    pub seed: Option<u64>,
    /// Budget override.
    pub budget: Option<usize>,
}

/// One value's optimization.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignRow {
    /// The parameter's value, as TOML text.
    pub value: String,
    /// Best cost: of the best motion known at this value (see `motion_from`).
    pub cost: f64,
    /// The best cost this value's own optimization found.
    pub optimized_cost: f64,
    /// The value whose optimized motion is the best known at this one, when it is not its own.
    pub motion_from: Option<String>,
    /// The best motion's search vector (unit box).
    pub vector: Vec<f64>,
    /// Best time to goal (the cycle time), s.
    pub time_s: f64,
    /// Whether the best motion reaches the goal.
    pub reached: bool,
    /// Engine energy of the best motion, kJ, where the actuator model reports engine power.
    pub engine_energy_kj: Option<f64>,
    /// Fuel of the best motion, g.
    pub fuel_g: Option<f64>,
    /// Time of the direct command, s (the horizon when it does not reach the goal).
    pub direct_time_s: f64,
    /// Whether the direct command reaches the goal.
    pub direct_reached: bool,
    /// Cost evaluations used.
    pub evaluations: usize,
    /// Why the optimizer stopped.
    pub termination: String,
}

/// Parses `--values A,B,C` into TOML values (numbers as they are, anything else as a string).
pub fn parse_values(text: &str) -> Result<Vec<toml::Value>, HexoptError> {
    let values: Vec<toml::Value> = text
        .split(',')
        .map(str::trim)
        .filter(|v| !v.is_empty())
        .map(|v| {
            format!("x = {v}")
                .parse::<toml::Table>()
                .ok()
                .and_then(|mut t| t.remove("x"))
                .unwrap_or_else(|| toml::Value::String(v.to_string()))
        })
        .collect();
    if values.is_empty() {
        return Err(HexoptError::Input(format!(
            "--values {text}: give one value or more, as `--values 90e3,125e3,160e3`"
        )));
    }
    Ok(values)
}

/// Runs the study (or its shard); writes the study's files, or the shard's file; returns the
/// rows run (for the whole study, after every value got the best of the study's motions, see
/// [`share_motions`]) and the directory. On Ctrl-C the values finished so far are written as the study (a
/// shard writes nothing: its file must hold all its values).
pub fn design_study(
    study: &DesignStudy,
    mut progress: impl FnMut(&DesignRow),
) -> Result<(Vec<DesignRow>, PathBuf), HexoptError> {
    let base = crate::load_scenario_with(&study.scenario, &study.overrides)?;
    let dir = study.out.clone().unwrap_or_else(|| Path::new("results").join(base.name()).join(DESIGN_STUDY));
    std::fs::create_dir_all(&dir).map_err(|e| HexoptError::io(&dir, e))?;
    // Ctrl-C ends the optimization in progress; the values finished are written.
    super::GRACEFUL.store(true, std::sync::atomic::Ordering::Relaxed);
    let settings = DesignSettings {
        scenario: base.name().to_string(),
        scenario_path: study.scenario.display().to_string(),
        param: study.param.clone(),
        values: study.values.iter().map(ToString::to_string).collect(),
        overrides: study.overrides.iter().map(|o| format!("{}={}", o.key, o.value)).collect(),
        seed: study.seed,
        budget: study.budget,
    };
    let mut rows = Vec::new();
    for (i, value) in study.values.iter().enumerate() {
        if study.shard.is_some_and(|s| !s.takes(i)) {
            continue;
        }
        let mut overrides = study.overrides.clone();
        overrides.push(Override { key: study.param.clone(), value: value.clone() });
        let scenario = crate::load_scenario_with(&study.scenario, &overrides)?;
        let options = RunOptions { seed: study.seed, budget: study.budget, threads: study.threads };
        let control = RunControl { stop: Some(&super::INTERRUPT), log: None };
        let r = optimize_with(&scenario, options, &mut History::default(), control)?.result;
        if r.termination == hexopt_core::traits::Termination::Interrupted {
            // Ctrl-C: the values finished so far make a complete, smaller study.
            if let Some(shard) = study.shard {
                // A shard's file stands for all its values: an incomplete one is not written.
                return Err(HexoptError::Input(format!(
                    "interrupted at {} = {value}: shard {}/{} is incomplete and its file is not written; run it again",
                    study.param, shard.index, shard.count
                )));
            }
            eprintln!("interrupted at {} = {value}: writing the {} values finished", study.param, rows.len());
            break;
        }
        let row = DesignRow {
            value: value.to_string(),
            cost: r.best.cost,
            optimized_cost: r.best.cost,
            motion_from: None,
            vector: r.best.vector.clone(),
            time_s: r.best.time_s,
            reached: r.best.reached,
            engine_energy_kj: r.best.machine.get("engine_energy_kJ").copied(),
            fuel_g: r.best.machine.get("fuel_g").copied(),
            direct_time_s: r.direct.time_s,
            direct_reached: r.direct.reached,
            evaluations: r.evaluations,
            termination: r.termination.to_string(),
        };
        progress(&row);
        rows.push((i, row));
    }
    let text = serde_json::to_string(&settings).unwrap_or_default();
    if let Some(shard) = study.shard {
        write_shard(&dir, DESIGN_STUDY, &text, shard, rows.clone())?;
        Ok((rows.into_iter().map(|(_, r)| r).collect(), dir))
    } else {
        let mut rows: Vec<DesignRow> = rows.into_iter().map(|(_, r)| r).collect();
        share_motions(&settings, &mut rows)?;
        write_design_outputs(&settings, &rows, &dir)?;
        Ok((rows, dir))
    }
}

/// Writes `design_study.csv`, `design_study.json` (with each row's best motion) and the plots (`design_time.svg`, and where the
/// model reports engine power `design_energy.svg` and `design_pareto.svg`).
pub fn write_design_outputs(settings: &DesignSettings, rows: &[DesignRow], dir: &Path) -> Result<(), HexoptError> {
    let optional = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
    let mut csv = format!(
        "{},cost,time_s,reached,engine_energy_kJ,fuel_g,optimized_cost,motion_from,direct_time_s,direct_reached,evaluations,termination\n",
        settings.param
    );
    for r in rows {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{},{},{},{}",
            r.value,
            r.cost,
            r.time_s,
            r.reached,
            optional(r.engine_energy_kj),
            optional(r.fuel_g),
            r.optimized_cost,
            r.motion_from.as_deref().unwrap_or_default(),
            r.direct_time_s,
            r.direct_reached,
            r.evaluations,
            r.termination
        );
    }
    write_text(&dir.join("design_study.csv"), &csv)?;
    let json = serde_json::json!({ "settings": settings, "rows": rows });
    write_text(&dir.join("design_study.json"), &serde_json::to_string_pretty(&json).unwrap_or_default())?;
    plot_design_study(&settings.param, rows, dir)
}
