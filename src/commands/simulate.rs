//! `hexopt simulate`: one rollout without optimizing.

use std::path::PathBuf;

use hexopt_core::output::{trajectory_csv, write_text};
use hexopt_core::{HexoptError, Scenario};

use crate::plot::{Motion, Style, plot_actuators, plot_joint_paths};
use crate::report::write_simulation_report;

/// Options of `hexopt simulate`.
#[derive(Debug, Clone, Default)]
pub struct SimulateCommand {
    /// The search vector (numbers separated by spaces or commas); the initial point if absent.
    pub vector: Option<String>,
    /// Command the goal at once instead of a search vector.
    pub direct: bool,
    /// Simulate the task's operator strategy instead.
    pub operator: bool,
    /// The scenario's controller replays recorded commands (`--commands`): the motion is named
    /// `replay`, not `direct`.
    pub replay: bool,
    /// Output directory (default `results/<scenario name>`).
    pub out: Option<PathBuf>,
}

/// Simulates one rollout and writes `trajectory.csv`, `trajectory.svg`, for a model driven by
/// spools `actuators.svg` (spools, joint velocities, cylinder lengths), and `report.html` (the
/// motion in 3-D, its figures and the plots); returns the evaluation and the directory.
pub fn simulate(
    scenario: &Scenario,
    command: &SimulateCommand,
) -> Result<(hexopt_core::Evaluation, PathBuf), HexoptError> {
    let dir = super::output_dir(command.out.as_deref(), scenario)?;
    let mut evaluator = scenario.evaluator()?;
    let dimension = evaluator.search().dimension();
    let kind = evaluator.machine().actuator.command_kind();
    let failed =
        |e: String| HexoptError::Output { what: "trajectory.csv".into(), message: format!("the rollout failed: {e}") };
    if command.operator {
        if command.vector.is_some() || command.direct {
            return Err(HexoptError::Input("give one of --vector, --direct and --operator".into()));
        }
        let (evaluation, rollout) = evaluator.evaluate_operator_with_rollout().ok_or_else(|| {
            HexoptError::Input(format!("--operator: scenario `{}` has no [task.operator] strategy", scenario.name()))
        })?;
        write_outputs(scenario, "operator", &evaluation, &rollout.map_err(failed)?, kind, &dir)?;
        return Ok((evaluation, dir));
    }
    let vector = match (&command.vector, command.direct) {
        (Some(_), true) => return Err(HexoptError::Input("give either --vector or --direct, not both".into())),
        (Some(text), false) => {
            Some(super::parse_vector(text, dimension).map_err(|m| HexoptError::Input(format!("--vector: {m}")))?)
        }
        (None, true) => None,
        (None, false) => Some(evaluator.search().initial_point()),
    };
    let evaluation = match &vector {
        Some(v) => evaluator.evaluate(v),
        None => evaluator.evaluate_direct(),
    };
    let rollout = evaluator.rollout(vector.as_deref()).map_err(|e| failed(e.to_string()))?.clone();
    let name = match (&command.vector, command.direct) {
        (_, true) if command.replay => "replay",
        (_, true) => "direct",
        (Some(_), false) => "vector",
        (None, false) => "initial",
    };
    write_outputs(scenario, name, &evaluation, &rollout, kind, &dir)?;
    Ok((evaluation, dir))
}

/// Writes the rollout's trajectory, plots and report into `dir`, the motion named `name`.
fn write_outputs(
    scenario: &Scenario,
    name: &str,
    evaluation: &hexopt_core::Evaluation,
    rollout: &hexopt_core::simulate::Rollout,
    kind: hexopt_core::traits::CommandKind,
    dir: &std::path::Path,
) -> Result<(), HexoptError> {
    write_text(&dir.join("trajectory.csv"), &trajectory_csv(rollout, scenario.joints(), kind))?;
    let label =
        if evaluation.reached { format!("reached in {:.2} s", evaluation.time_s) } else { "goal not reached".into() };
    plot_joint_paths(
        &dir.join("trajectory.svg"),
        scenario.joints(),
        &[Motion { label, rollout, style: Style::Solid }],
    )?;
    let actuators = dir.join("actuators.svg");
    match kind.column() {
        Some(column) => plot_actuators(&actuators, scenario.joints(), rollout, column)?,
        None => super::run::remove_stale(&actuators)?,
    }
    write_simulation_report(dir, scenario, name, evaluation, rollout)
}
