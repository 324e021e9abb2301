//! `hexopt study knots`: the optimization repeated for each knot count, as the proposal's Fig. 32
//! (the optimum against the knot count) and Fig. 33 (computation time, with a fitted power law).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::Instant;

use hexopt_core::optimize::History;
use hexopt_core::output::write_text;
use hexopt_core::run::{RunControl, RunOptions, optimize_with};
use hexopt_core::scenario::Override;
use hexopt_core::traits::Termination;
use hexopt_core::{HexoptError, Scenario};
use serde::{Deserialize, Serialize};

use super::shard::{Shard, gather, shard_files, write_shard};
use super::{DESIGN_STUDY, DesignRow, DesignSettings, share_motions, write_design_outputs};
use crate::plot::plot_knot_study;

/// Options of `hexopt study knots`.
#[derive(Debug, Clone)]
pub struct KnotStudy {
    /// The scenario file.
    pub scenario: PathBuf,
    /// Overrides applied before each knot count's.
    pub overrides: Vec<Override>,
    /// First knot count.
    pub from: usize,
    /// Last knot count.
    pub to: usize,
    /// Seed override.
    pub seed: Option<u64>,
    /// Budget override.
    pub budget: Option<usize>,
    /// Output directory (default `results/<scenario name>/knot_study`).
    pub out: Option<PathBuf>,
    /// Continue an interrupted study in the output directory from its checkpoint.
    pub resume: bool,
    /// Run only this shard of the knot counts.
    pub shard: Option<Shard>,
    /// Threads that evaluate a batch of points in each optimization.
    pub threads: usize,
}

/// The study's kind, as its files name it.
pub const KNOT_STUDY: &str = "knot_study";

/// The study's checkpoint in its directory: its settings and the rows finished so far.
pub const STUDY_CHECKPOINT: &str = "study_checkpoint.json";

/// What a study checkpoint holds.
#[derive(Debug, Serialize, Deserialize)]
struct StudyCheckpoint {
    /// The study's settings, as given: a resumed study must be the same one.
    settings: String,
    /// The rows finished so far.
    rows: Vec<StudyRow>,
}

impl KnotStudy {
    /// The settings a resumed study must share, in one line.
    fn settings(&self) -> String {
        let overrides: Vec<String> = self.overrides.iter().map(|o| format!("{}={}", o.key, o.value)).collect();
        format!(
            "{} [{}] knots {}..={} seed {:?} budget {:?}",
            self.scenario.display(),
            overrides.join(", "),
            self.from,
            self.to,
            self.seed,
            self.budget
        )
    }
}

/// One knot count's optimization.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StudyRow {
    /// Knots (or temporal steps).
    pub knots: usize,
    /// Search coordinates.
    pub dimension: usize,
    /// Best cost.
    pub cost: f64,
    /// Best time to goal, s.
    pub time_s: f64,
    /// Whether the best motion reaches the goal.
    pub reached: bool,
    /// Cost evaluations used.
    pub evaluations: usize,
    /// Computation time, s.
    pub wall_s: f64,
    /// Why the optimizer stopped.
    pub termination: String,
}

/// A power law t = a·L^b fitted by least squares on logarithms.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PowerLaw {
    /// The factor a.
    pub factor: f64,
    /// The exponent b.
    pub exponent: f64,
}

impl PowerLaw {
    /// Fits `y = a·x^b` to the points with positive coordinates; `None` with fewer than two.
    pub fn fit(points: &[(f64, f64)]) -> Option<PowerLaw> {
        let logs: Vec<(f64, f64)> =
            points.iter().filter(|(x, y)| *x > 0.0 && *y > 0.0).map(|(x, y)| (x.ln(), y.ln())).collect();
        let n = logs.len() as f64;
        if logs.len() < 2 {
            return None;
        }
        let (mx, my) = (logs.iter().map(|p| p.0).sum::<f64>() / n, logs.iter().map(|p| p.1).sum::<f64>() / n);
        let sxx: f64 = logs.iter().map(|p| (p.0 - mx).powi(2)).sum();
        if sxx == 0.0 {
            return None;
        }
        let b = logs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>() / sxx;
        Some(PowerLaw { factor: (my - b * mx).exp(), exponent: b })
    }

    /// a·x^b.
    pub fn at(&self, x: f64) -> f64 {
        self.factor * x.powf(self.exponent)
    }
}

/// The key of the knot count in the scenario's search table.
fn count_key(scenario: &Scenario) -> Result<&'static str, HexoptError> {
    let table: toml::Table = scenario.resolved_toml()?.parse().map_err(|e: toml::de::Error| HexoptError::Output {
        what: "the resolved scenario".into(),
        message: e.to_string(),
    })?;
    ["knots", "steps"].into_iter().find(|k| table["search"].get(k).is_some()).ok_or_else(|| {
        HexoptError::Input(format!(
            "{}: the search space `{}` has neither `knots` nor `steps` to vary",
            scenario.path.display(),
            table["search"]["type"].as_str().unwrap_or("?")
        ))
    })
}

/// Runs the study; writes `knot_study.csv`, `knot_study.json`, `optimum_vs_knots.svg` and
/// `time_vs_knots.svg`; returns the rows, the fitted law and the directory. `progress` is told
/// each finished row.
pub fn knot_study(
    study: &KnotStudy,
    mut progress: impl FnMut(&StudyRow),
) -> Result<(Vec<StudyRow>, Option<PowerLaw>, PathBuf), HexoptError> {
    if study.from < 1 || study.to < study.from {
        return Err(HexoptError::Input(format!("--from {} --to {}: need 1 <= from <= to", study.from, study.to)));
    }
    let base = crate::load_scenario_with(&study.scenario, &study.overrides)?;
    let key = count_key(&base)?;
    let dir = study.out.clone().unwrap_or_else(|| Path::new("results").join(base.name()).join("knot_study"));
    std::fs::create_dir_all(&dir).map_err(|e| HexoptError::io(&dir, e))?;
    super::GRACEFUL.store(true, Ordering::Relaxed);
    let checkpoint = dir.join(match study.shard {
        Some(s) => format!("{}.{STUDY_CHECKPOINT}", s.file_name(KNOT_STUDY).trim_end_matches(".json")),
        None => STUDY_CHECKPOINT.to_string(),
    });
    let mut rows = if study.resume {
        let text = std::fs::read_to_string(&checkpoint).map_err(|e| HexoptError::io(&checkpoint, e))?;
        let saved: StudyCheckpoint = serde_json::from_str(&text)
            .map_err(|e| HexoptError::Input(format!("{}: not a study checkpoint: {e}", checkpoint.display())))?;
        if saved.settings != study.settings() {
            return Err(HexoptError::Input(format!(
                "{}: the checkpoint is of another study ({}); resume it with the same scenario, --set, --from, --to, --seed and --budget",
                checkpoint.display(),
                saved.settings
            )));
        }
        saved.rows
    } else {
        Vec::new()
    };
    let mut interrupted = false;
    let done: Vec<usize> = rows.iter().map(|r| r.knots).collect();
    let mine = |k: &usize| study.shard.is_none_or(|s| s.takes(k - study.from));
    for knots in (study.from..=study.to).filter(|k| mine(k) && !done.contains(k)) {
        let mut overrides = study.overrides.clone();
        overrides.push(Override {
            key: format!("search.{key}"),
            value: toml::Value::Integer(i64::try_from(knots).unwrap_or(i64::MAX)),
        });
        let scenario = crate::load_scenario_with(&study.scenario, &overrides)?;
        let clock = Instant::now();
        let options = RunOptions { seed: study.seed, budget: study.budget, threads: study.threads };
        let control = RunControl { stop: Some(&super::INTERRUPT), log: None };
        let output = optimize_with(&scenario, options, &mut History::default(), control)?;
        let r = output.result;
        if r.termination == Termination::Interrupted {
            // Ctrl-C: the rows finished so far make a complete, smaller study.
            interrupted = true;
            break;
        }
        let row = StudyRow {
            knots,
            dimension: r.coordinates.len(),
            cost: r.best.cost,
            time_s: r.best.time_s,
            reached: r.best.reached,
            evaluations: r.evaluations,
            wall_s: clock.elapsed().as_secs_f64(),
            termination: r.termination.to_string(),
        };
        progress(&row);
        rows.push(row);
        let saved = StudyCheckpoint { settings: study.settings(), rows: rows.clone() };
        write_text(&checkpoint, &serde_json::to_string(&saved).unwrap_or_default())?;
    }
    if let Some(shard) = study.shard {
        if !interrupted {
            let named = serde_json::json!({ "scenario": base.name(), "settings": study.settings() }).to_string();
            let indexed = rows.iter().map(|r| (r.knots - study.from, r.clone())).collect();
            write_shard(&dir, KNOT_STUDY, &named, shard, indexed)?;
            if checkpoint.exists() {
                std::fs::remove_file(&checkpoint).map_err(|e| HexoptError::io(&checkpoint, e))?;
            }
        }
        return Ok((rows, None, dir));
    }
    let law = write_knot_outputs(base.name(), &rows, interrupted, &dir)?;
    // Complete: the checkpoint is kept only for an interrupted study, to resume it.
    if !interrupted && checkpoint.exists() {
        std::fs::remove_file(&checkpoint).map_err(|e| HexoptError::io(&checkpoint, e))?;
    }
    Ok((rows, law, dir))
}

/// Writes `knot_study.csv`, `knot_study.json`, `optimum_vs_knots.svg` and `time_vs_knots.svg` of
/// `rows` into `dir`; returns the computation time's fitted power law.
pub fn write_knot_outputs(
    scenario: &str,
    rows: &[StudyRow],
    interrupted: bool,
    dir: &Path,
) -> Result<Option<PowerLaw>, HexoptError> {
    let law = PowerLaw::fit(&rows.iter().map(|r| (r.knots as f64, r.wall_s)).collect::<Vec<_>>());
    // Evaluations are the machine-independent measure of the same growth.
    let evaluations_law =
        PowerLaw::fit(&rows.iter().map(|r| (r.knots as f64, r.evaluations as f64)).collect::<Vec<_>>());
    let mut csv = String::from("knots,dimension,cost,time_s,reached,evaluations,wall_s,termination\n");
    for r in rows {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{:.4},{}",
            r.knots, r.dimension, r.cost, r.time_s, r.reached, r.evaluations, r.wall_s, r.termination
        );
    }
    write_text(&dir.join("knot_study.csv"), &csv)?;
    let json = serde_json::json!({
        "scenario": scenario,
        "rows": rows,
        "time_power_law": law,
        "evaluations_power_law": evaluations_law,
        "interrupted": interrupted,
    });
    write_text(&dir.join("knot_study.json"), &serde_json::to_string_pretty(&json).unwrap_or_default())?;
    plot_knot_study(rows, law, dir)?;
    Ok(law)
}

/// `hexopt study merge DIR`: combines the shard files of each study in `dir` into the files the
/// unsharded study writes; returns the studies merged.
pub fn merge_studies(dir: &Path) -> Result<Vec<String>, HexoptError> {
    let files = shard_files(dir)?;
    if files.is_empty() {
        return Err(HexoptError::Input(format!(
            "{}: no shard files (`<study>.shard-I-of-N.json`) to merge",
            dir.display()
        )));
    }
    let mut merged = Vec::new();
    for study in [KNOT_STUDY, DESIGN_STUDY] {
        let paths: Vec<PathBuf> = files.iter().filter(|(s, _)| s == study).map(|(_, p)| p.clone()).collect();
        if paths.is_empty() {
            continue;
        }
        if study == KNOT_STUDY {
            let (settings, rows) = gather::<StudyRow>(study, &paths)?;
            let named: serde_json::Value = serde_json::from_str(&settings).unwrap_or_default();
            let scenario = named["scenario"].as_str().ok_or_else(|| {
                HexoptError::Input(format!("{}: the knot study's shards name no scenario", dir.display()))
            })?;
            write_knot_outputs(scenario, &rows, false, dir)?;
        } else {
            let (settings, mut rows) = gather::<DesignRow>(study, &paths)?;
            let settings: DesignSettings = serde_json::from_str(&settings)
                .map_err(|e| HexoptError::Input(format!("{}: unreadable study settings: {e}", dir.display())))?;
            share_motions(&settings, &mut rows)?;
            write_design_outputs(&settings, &rows, dir)?;
        }
        merged.push(study.to_string());
    }
    if merged.is_empty() {
        return Err(HexoptError::Input(format!(
            "{}: the shard files there are of no study hexopt knows",
            dir.display()
        )));
    }
    Ok(merged)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_power_law_fit_recovers_an_exact_law() {
        let points: Vec<(f64, f64)> = (1..=25).map(|l| (f64::from(l), 0.3 * f64::from(l).powf(2.2))).collect();
        let law = PowerLaw::fit(&points).unwrap();
        assert!((law.exponent - 2.2).abs() < 1e-9 && (law.factor - 0.3).abs() < 1e-9, "{law:?}");
        assert!(PowerLaw::fit(&[(1.0, 2.0)]).is_none());
    }
}
