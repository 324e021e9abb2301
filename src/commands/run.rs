//! `hexopt run`: optimize a scenario and write its results and plots.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use hexopt_core::optimize::Observer;
use std::sync::atomic::{AtomicBool, Ordering};

use hexopt_core::output::{trajectory_csv, write_text};
use hexopt_core::run::{EvaluationLog, RunControl, RunOptions, RunResult, optimize_with};
use hexopt_core::traits::Termination;
use hexopt_core::{HexoptError, Rollout, Scenario};

use nalgebra::Point3;

use crate::plot::{Motion, Style, plot_actuators, plot_history, plot_joint_paths, plot_machine, plot_tip_paths};
use crate::progress::ProgressObserver;
use crate::report::{REPORT, ReportMotion, write_report};
use crate::say;

/// Options of `hexopt run`.
#[derive(Debug, Clone, Default)]
pub struct RunCommand {
    /// Output directory (default `results/<scenario name>`).
    pub out: Option<PathBuf>,
    /// Seed override.
    pub seed: Option<u64>,
    /// Budget override.
    pub budget: Option<usize>,
    /// No progress bar and no summary.
    pub quiet: bool,
    /// Also compute the task's time-optimal limit (at this grid spacing, display units) and
    /// report the result against it.
    pub bound: Option<f64>,
    /// Continue the interrupted run in `out` from its checkpoint.
    pub resume: bool,
    /// Threads that evaluate a batch of points.
    pub threads: usize,
}

/// Set by the Ctrl-C handler: the run ends with the best point so far.
pub static INTERRUPT: AtomicBool = AtomicBool::new(false);

/// Set by the commands that end gracefully on Ctrl-C (`run`, `study`); any other command is
/// stopped at once.
pub static GRACEFUL: AtomicBool = AtomicBool::new(false);

/// The checkpoint of a run in progress (or interrupted), in its directory.
pub const CHECKPOINT: &str = "checkpoint.log";

/// Every file a run writes, `result.json` first: a directory with `result.json` holds a
/// complete run, and a new run removes the files of an earlier one before it starts.
pub const OUTPUT_FILES: &[&str] = &[
    "result.json",
    "best.csv",
    "initial.csv",
    "direct.csv",
    "scenario.resolved.toml",
    "joint_paths.svg",
    "tip_paths.svg",
    "actuators.svg",
    "machine.svg",
    REPORT,
    "cost_per_step.svg",
    "cooling_curve.svg",
    "evaluations_per_step.svg",
    CHECKPOINT,
];

struct Silent;
impl Observer for Silent {}

/// Optimizes `scenario`, writes `result.json`, `best.csv`, `initial.csv`, `direct.csv`, the
/// resolved scenario and the plots; returns the result and the output directory.
pub fn run(scenario: &Scenario, command: &RunCommand) -> Result<(RunResult, PathBuf), HexoptError> {
    let dir = super::output_dir(command.out.as_deref(), scenario)?;
    GRACEFUL.store(true, Ordering::Relaxed);
    let checkpoint = dir.join(CHECKPOINT);
    let options = RunOptions { seed: command.seed, budget: command.budget, threads: command.threads };
    let mut log = if command.resume {
        EvaluationLog::resume(&checkpoint)?
    } else {
        for file in OUTPUT_FILES {
            remove_stale(&dir.join(file))?;
        }
        // The scenario as this run will use it, first: a resumed run reads it back.
        let (seed, budget) = (options.seed_for(scenario), options.budget_for(scenario));
        write_text(&dir.join("scenario.resolved.toml"), &scenario.resolved_toml_for_run(seed, budget)?)?;
        EvaluationLog::create(&checkpoint)?
    };
    let show_progress = !command.quiet && std::io::stderr().is_terminal();
    let control = RunControl { stop: Some(&INTERRUPT), log: Some(&mut log) };
    let output = if show_progress {
        optimize_with(scenario, options, &mut ProgressObserver::new(scenario.name()), control)?
    } else {
        optimize_with(scenario, options, &mut Silent, control)?
    };
    let mut result = output.result;
    if let Some(resolution) = command.bound {
        result.time_optimal = Some(super::bound(scenario, resolution)?.bracket);
    }
    write_outputs(scenario, &result, &output.rollouts, &dir)?;
    // Complete: the checkpoint is kept only for an interrupted run, to resume it.
    if result.termination != Termination::Interrupted {
        drop(log);
        std::fs::remove_file(&checkpoint).map_err(|e| HexoptError::io(&checkpoint, e))?;
    }
    if !command.quiet {
        print_summary(&result, &dir);
    }
    Ok((result, dir))
}

fn write_outputs(
    scenario: &Scenario,
    result: &RunResult,
    rollouts: &[(&str, Result<Rollout, String>)],
    dir: &Path,
) -> Result<(), HexoptError> {
    let kind = scenario.actuator.command_kind;
    let joints = scenario.joints();
    let mut simulated: Vec<(&str, &Rollout)> = Vec::new();
    for (name, rollout) in rollouts {
        let rollout = rollout.as_ref().map_err(|e| HexoptError::Output {
            what: format!("{name}.csv"),
            message: format!("its rollout failed: {e}"),
        })?;
        write_text(&dir.join(format!("{name}.csv")), &trajectory_csv(rollout, joints, kind))?;
        simulated.push((name, rollout));
    }
    write_views(scenario, result, &simulated, dir)?;
    // Last: result.json marks the directory complete.
    let json = serde_json::to_string_pretty(result)
        .map_err(|e| HexoptError::Output { what: "result.json".into(), message: e.to_string() })?;
    write_text(&dir.join("result.json"), &json)
}

/// Writes the plots of a run and its `report.html` into `dir` from its result and the rollouts of
/// its motions by name (best first).
pub fn write_views(
    scenario: &Scenario,
    result: &RunResult,
    simulated: &[(&str, &Rollout)],
    dir: &Path,
) -> Result<(), HexoptError> {
    let motions: Vec<Motion<'_>> = simulated
        .iter()
        .map(|&(name, rollout)| {
            let style = if name == "best" { Style::Solid } else { Style::Dashed };
            Motion { label: crate::report::label_of(result, name), rollout, style }
        })
        .collect();
    plot_joint_paths(&dir.join("joint_paths.svg"), scenario.joints(), &motions)?;
    plot_tip_paths(&dir.join("tip_paths.svg"), &motions, &scenario.task.obstacles, &task_tips(scenario))?;
    // The optimized motion's actuators (spools, velocities, cylinder lengths) where the
    // controllers command spools, and its pumps and engine where the model reports them.
    let best = simulated.first().map(|&(_, rollout)| rollout);
    let actuators = dir.join("actuators.svg");
    match (best, scenario.actuator.command_kind.column()) {
        (Some(best), Some(column)) => plot_actuators(&actuators, scenario.joints(), best, column)?,
        _ => remove_stale(&actuators)?,
    }
    let machine = dir.join("machine.svg");
    if !best.map(|best| plot_machine(&machine, best, "optimized")).transpose()?.unwrap_or(false) {
        remove_stale(&machine)?;
    }
    plot_history(&result.history, dir)?;
    let motions: Vec<ReportMotion<'_>> =
        simulated.iter().map(|&(name, rollout)| ReportMotion { name, rollout }).collect();
    write_report(dir, scenario, result, &motions)
}

/// Removes a file an earlier run wrote, if it is there.
pub(super) fn remove_stale(path: &Path) -> Result<(), HexoptError> {
    if path.exists() {
        std::fs::remove_file(path).map_err(|e| HexoptError::io(path, e))?;
    }
    Ok(())
}

/// The tips of the task's start and of each goal (each segment's, or the one goal).
fn task_tips(scenario: &Scenario) -> Vec<Point3<f64>> {
    let task = &scenario.task;
    let goals: Vec<&Vec<f64>> =
        if task.segments.is_empty() { vec![&task.goal] } else { task.segments.iter().map(|s| &s.goal).collect() };
    std::iter::once(&task.start).chain(goals).map(|q| scenario.linkage.tip(q)).collect()
}

fn print_summary(result: &RunResult, dir: &Path) {
    let line = |name: &str, e: &hexopt_core::Evaluation| {
        let time = if e.reached { format!("{:8.3} s", e.time_s) } else { "not reached".to_string() };
        let collision = e
            .collision
            .as_ref()
            .map(|c| format!("   hits `{}` at {:.2} s ({:.2} m deep)", c.obstacle, c.t, c.depth))
            .unwrap_or_default();
        say!("  {name:<14} cost {:10.4}   time to goal {time}{collision}", e.cost);
    };
    say!("{}: {} with seed {}", result.scenario, result.optimizer, result.seed);
    line("goal at once", &result.direct);
    if let Some(operator) = &result.operator {
        line("operator", operator);
    }
    line("initial", &result.initial);
    line("best", &result.best);
    let against = |name: &str, other: &hexopt_core::Evaluation| {
        if other.reached && result.best.reached {
            let gain = 100.0 * (1.0 - result.best.time_s / other.time_s);
            let (amount, word) = if gain >= 0.0 { (gain, "sooner") } else { (-gain, "later") };
            say!("  best reaches the goal {amount:.1}% {word} than {name}");
        }
    };
    against("commanding it at once", &result.direct);
    if let Some(operator) = &result.operator {
        against("the operator", operator);
    }
    let figure = |e: &hexopt_core::Evaluation, name: &str| e.machine.get(name).copied();
    let energy = |e: &hexopt_core::Evaluation| figure(e, "engine_energy_kJ");
    if let (Some(best), Some(fuel), Some(direct)) =
        (energy(&result.best), figure(&result.best, "fuel_g"), energy(&result.direct))
    {
        let operator =
            result.operator.as_ref().and_then(energy).map(|e| format!(", operator {e:.0} kJ")).unwrap_or_default();
        say!(
            "  engine energy: best {best:.0} kJ ({fuel:.0} g of fuel at {} g/kWh), goal at once {direct:.0} kJ{operator}",
            hexopt_core::evaluate::SPECIFIC_FUEL_CONSUMPTION
        );
    }
    if let Some(limit) = &result.time_optimal {
        say!(
            "  least possible time between {:.3} s (proven lower bound) and {:.3} s (a shot command program); \
             estimate {:.3} s",
            limit.lower_bound_s,
            limit.achieved_s,
            limit.estimate_s
        );
        if result.best.reached {
            say!(
                "  the best time is at most {:.1}% above the least possible (best / lower bound = {:.3})",
                100.0 * (result.best.time_s / limit.lower_bound_s - 1.0),
                result.best.time_s / limit.lower_bound_s
            );
        }
    }
    say!(
        "  {} evaluations in {:.2} s ({}); {} failed",
        result.evaluations,
        result.wall_s,
        result.termination,
        result.failed_evaluations
    );
    if result.termination == Termination::Interrupted {
        say!("  interrupted: these are the best results so far; `hexopt run --resume {}` continues", dir.display());
    }
    say!("  results in {}", dir.display());
}
