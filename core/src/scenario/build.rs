//! A loaded scenario: its resolved file and the run-time parts built from it, every value
//! checked once, at load time.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::overrides::{self, Override};
use super::{ScenarioFile, load};
use crate::error::{BuildError, HexoptError};
use crate::evaluate::{CostFunction, Evaluator};
use crate::model::{Joint, Task};
use crate::simulate::Machine;
use crate::traits::{ActuatorInfo, BuildContext, LinkageModel, Optimizer, SearchSpace, TimeOptimalLimit};

/// A scenario ready to run.
pub struct Scenario {
    /// The file it came from.
    pub path: PathBuf,
    /// The parsed file, with the name filled in.
    pub file: ScenarioFile,
    /// The task in SI units.
    pub task: Task,
    /// The linkage.
    pub linkage: Arc<dyn LinkageModel>,
    /// The search space.
    pub search: Arc<dyn SearchSpace>,
    /// The actuator model's name and channels.
    pub actuator: ActuatorInfo,
}

impl Scenario {
    /// Reads, parses and checks the scenario file at `path`.
    pub fn load(path: &Path) -> Result<Scenario, HexoptError> {
        Scenario::load_with(path, &[])
    }

    /// Reads the scenario file at `path`, applies `overrides` (`--set key=value`), parses and
    /// checks it.
    pub fn load_with(path: &Path, overrides: &[Override]) -> Result<Scenario, HexoptError> {
        let text = std::fs::read_to_string(path).map_err(|e| HexoptError::io(path, e))?;
        Scenario::from_toml(&overrides::apply_all(&text, overrides, path)?, path)
    }

    /// Parses and checks scenario `text`, reporting errors against `path`.
    pub fn from_toml(text: &str, path: &Path) -> Result<Scenario, HexoptError> {
        let mut file = load::parse(text, path)?;
        if file.name.is_empty() {
            file.name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        }
        Scenario::from_file(file, path).map_err(|e| HexoptError::Scenario {
            file: path.to_path_buf(),
            key: e.key,
            message: e.message,
        })
    }

    fn from_file(file: ScenarioFile, path: &Path) -> Result<Scenario, BuildError> {
        BuildError::check_positive("machine.time_step", file.machine.time_step)?;
        BuildError::check_count("budget", file.budget, 0)?;
        BuildError::check_non_negative("failure_cost", file.failure_cost)?;
        let linkage: Arc<dyn LinkageModel> =
            Arc::from(file.machine.linkage.build().map_err(|e| e.within("machine.linkage"))?);
        let task = task_in_si(&file, linkage.joints(), linkage.name())?;
        if file.costs.is_empty() {
            return Err(BuildError::new("costs", "needs at least one [[costs]] table"));
        }
        let ctx = BuildContext { joints: linkage.joints(), task: &task, linkage: linkage.as_ref(), actuator: None };
        let actuator = file.machine.actuator.build(&ctx).map_err(|e| e.within("machine.actuator"))?;
        let actuator = ActuatorInfo { name: actuator.name().to_string(), channels: actuator.channels() };
        let ctx = BuildContext { actuator: Some(&actuator), ..ctx };
        let search: Arc<dyn SearchSpace> = Arc::from(file.search.build(&ctx).map_err(|e| e.within("search"))?);
        let scenario = Scenario { path: path.to_path_buf(), file, task, linkage, search, actuator };
        scenario.machine()?;
        scenario.cost_function()?;
        scenario.optimizer()?;
        Ok(scenario)
    }

    /// The scenario's name.
    pub fn name(&self) -> &str {
        &self.file.name
    }

    /// The joint table.
    pub fn joints(&self) -> &[Joint] {
        self.linkage.joints()
    }

    fn context(&self) -> BuildContext<'_> {
        BuildContext {
            joints: self.linkage.joints(),
            task: &self.task,
            linkage: self.linkage.as_ref(),
            actuator: Some(&self.actuator),
        }
    }

    /// A fresh machine model (actuator and controller keep per-rollout state).
    pub fn machine(&self) -> Result<Machine, BuildError> {
        let ctx = self.context();
        let actuator = self.file.machine.actuator.build(&ctx).map_err(|e| e.within("machine.actuator"))?;
        let controller = self.file.machine.controller.build(&ctx).map_err(|e| e.within("machine.controller"))?;
        Machine::new(self.linkage.clone(), actuator, controller)
    }

    /// The weighted cost terms.
    pub fn cost_function(&self) -> Result<CostFunction, BuildError> {
        let ctx = self.context();
        let mut terms = Vec::with_capacity(self.file.costs.len());
        for (i, config) in self.file.costs.iter().enumerate() {
            let key = format!("costs[{i}]");
            BuildError::check_non_negative(&format!("{key}.weight"), config.weight())?;
            terms.push((config.weight(), config.build(&ctx).map_err(|e| e.within(&key))?));
        }
        Ok(CostFunction::new(terms))
    }

    /// A fresh optimizer for the search space's dimension.
    pub fn optimizer(&self) -> Result<Box<dyn Optimizer>, BuildError> {
        self.file.optimizer.build(self.search.dimension()).map_err(|e| e.within("optimizer"))
    }

    /// An evaluator: the machine, the search space and the cost function, with their buffers.
    pub fn evaluator(&self) -> Evaluator {
        let machine = self.machine().expect("checked when the scenario was loaded");
        let costs = self.cost_function().expect("checked when the scenario was loaded");
        Evaluator::new(
            machine,
            self.search.clone(),
            costs,
            self.task.clone(),
            self.file.machine.time_step,
            self.file.failure_cost,
        )
    }

    /// The task's time-optimal limit at grid spacing `resolution` (display units), where the
    /// actuator model can compute one.
    pub fn time_optimal_limit(&self, resolution: f64) -> Result<Option<TimeOptimalLimit>, HexoptError> {
        match self.file.machine.actuator.time_optimal_limit(&self.context(), resolution) {
            None => Ok(None),
            Some(Ok(limit)) => Ok(Some(limit)),
            Some(Err(e)) => {
                let e = e.within("machine.actuator");
                Err(HexoptError::Scenario { file: self.path.clone(), key: e.key, message: e.message })
            }
        }
    }

    /// The resolved scenario as TOML, every default written out.
    pub fn resolved_toml(&self) -> Result<String, HexoptError> {
        toml::to_string(&self.file)
            .map_err(|e| HexoptError::Output { what: "the resolved scenario".into(), message: e.to_string() })
    }
}

fn task_in_si(file: &ScenarioFile, joints: &[Joint], linkage: &str) -> Result<Task, BuildError> {
    let t = &file.task;
    BuildError::check_positive("task.goal_tolerance", t.goal_tolerance)?;
    BuildError::check_positive("task.velocity_tolerance", t.velocity_tolerance)?;
    BuildError::check_non_negative("task.settle_time", t.settle_time)?;
    BuildError::check_positive("task.horizon", t.horizon)?;
    if t.horizon / file.machine.time_step > 1e7 {
        return Err(BuildError::new(
            "task.horizon",
            "more than 10^7 simulation steps: raise machine.time_step or lower the horizon",
        ));
    }
    let names: Vec<&str> = joints.iter().map(|j| j.name.as_str()).collect();
    let to_si = |key: &str, values: &[f64]| -> Result<Vec<f64>, BuildError> {
        if values.len() != joints.len() {
            return Err(BuildError::new(
                key,
                format!(
                    "has {} values but linkage `{linkage}` has {} joints ({})",
                    values.len(),
                    joints.len(),
                    names.join(", ")
                ),
            ));
        }
        values
            .iter()
            .zip(joints)
            .enumerate()
            .map(|(i, (&v, j))| {
                let q = j.from_display(v);
                if q.is_finite() && q >= j.min - 1e-12 && q <= j.max + 1e-12 {
                    Ok(q)
                } else {
                    Err(BuildError::new(
                        format!("{key}[{i}]"),
                        format!(
                            "{v} {unit} is outside the limits of joint `{name}`: [{lo}, {hi}] {unit}",
                            unit = j.display_unit(),
                            name = j.name,
                            lo = rounded(j.to_display(j.min)),
                            hi = rounded(j.to_display(j.max))
                        ),
                    ))
                }
            })
            .collect()
    };
    let start = to_si("task.start", &t.start)?;
    let goal = to_si("task.goal", &t.goal)?;
    let goal_tolerance = joints.iter().map(|j| j.from_display(t.goal_tolerance)).collect();
    for (i, obstacle) in t.obstacles.iter().enumerate() {
        obstacle.check().map_err(|m| BuildError::new(format!("task.obstacles[{i}]"), m))?;
    }
    let velocity_tolerance = joints.iter().map(|j| j.from_display(t.velocity_tolerance)).collect();
    Ok(Task {
        start,
        goal,
        goal_tolerance,
        velocity_tolerance,
        settle_time: t.settle_time,
        horizon: t.horizon,
        obstacles: t.obstacles.clone(),
    })
}

/// A limit shown without the noise of a degree–radian round trip.
fn rounded(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}
