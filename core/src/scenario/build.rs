//! A loaded scenario: its resolved file and the run-time parts built from it, every value
//! checked once, at load time.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use super::overrides::{self, Override};
use super::{ScenarioFile, load};
use crate::error::{BuildError, HexoptError};
use crate::evaluate::{CostFunction, Evaluator, Weighted};
use crate::model::{Joint, Task, deepest_contact};
use crate::simulate::Machine;
use crate::traits::{ActuatorInfo, BuildContext, LinkageModel, Optimizer, SearchSpace, TimeLimit};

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
    /// The parts built when the scenario was checked, kept for its first evaluator so that
    /// nothing is built twice.
    built: Mutex<Option<(Machine, CostFunction)>>,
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
        if overrides.is_empty() {
            return Scenario::from_toml(&text, path);
        }
        Scenario::parse_and_check(&overrides::apply_all(&text, overrides, path)?, path, true)
    }

    /// Parses and checks scenario `text`, reporting errors against `path`.
    pub fn from_toml(text: &str, path: &Path) -> Result<Scenario, HexoptError> {
        Scenario::parse_and_check(text, path, false)
    }

    fn parse_and_check(text: &str, path: &Path, overridden: bool) -> Result<Scenario, HexoptError> {
        let mut file = load::parse(text, path, overridden)?;
        if file.name.is_empty() {
            // The file stem, with anything but letters, digits, `-` and `_` replaced.
            let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            file.name = stem.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' { c } else { '_' }).collect();
        }
        Scenario::from_file(file, path).map_err(|e| HexoptError::Scenario {
            file: path.to_path_buf(),
            key: e.key,
            message: e.message,
        })
    }

    fn from_file(file: ScenarioFile, path: &Path) -> Result<Scenario, BuildError> {
        check_name(&file.name)?;
        // The fastest dynamics of the shipped models (the toy's 0.2 s lag, hydraulic transients
        // of milliseconds) need steps of at most 0.1 s; below 10 µs a rollout is all overhead.
        BuildError::check_range("machine.time_step", file.machine.time_step, 1e-5, 0.1)?;
        BuildError::check_count_range("budget", file.budget, 0, 100_000_000)?;
        BuildError::check_range("failure_cost", file.failure_cost, 0.0, 1e9)?;
        let linkage: Arc<dyn LinkageModel> =
            Arc::from(file.machine.linkage.build().map_err(|e| e.within("machine.linkage"))?);
        let task = task_in_si(&file, linkage.as_ref())?;
        if file.costs.is_empty() {
            return Err(BuildError::new("costs", "needs at least one [[costs]] table"));
        }
        let dir = scenario_dir(path);
        let ctx = BuildContext::new(linkage.as_ref(), file.machine.linkage.name(), &task, file.machine.time_step, &dir);
        let actuator = file.machine.actuator.build(&ctx).map_err(|e| e.within("machine.actuator"))?;
        let info = ActuatorInfo {
            name: file.machine.actuator.name().to_string(),
            channels: actuator.channels(),
            command_kind: actuator.command_kind(),
        };
        let ctx = ctx.with_actuator(&info);
        let search: Arc<dyn SearchSpace> = Arc::from(file.search.build(&ctx).map_err(|e| e.within("search"))?);
        let controller = file.machine.controller.build(&ctx).map_err(|e| e.within("machine.controller"))?;
        let machine = Machine::new(linkage.clone(), actuator, controller)?;
        let costs = build_costs(&file, &ctx)?;
        file.optimizer.build(search.dimension()).map_err(|e| e.within("optimizer"))?;
        Ok(Scenario {
            path: path.to_path_buf(),
            file,
            task,
            linkage,
            search,
            actuator: info,
            built: Mutex::new(Some((machine, costs))),
        })
    }

    /// The scenario's name.
    pub fn name(&self) -> &str {
        &self.file.name
    }

    /// The joint table.
    pub fn joints(&self) -> &[Joint] {
        self.linkage.joints()
    }

    /// The directory of the scenario file, against which the files it names are found.
    pub fn dir(&self) -> PathBuf {
        scenario_dir(&self.path)
    }

    /// A fresh machine model (actuator and controller keep per-rollout state).
    pub fn machine(&self) -> Result<Machine, HexoptError> {
        let dir = self.dir();
        let ctx = self.context(&dir);
        let actuator = self.file.machine.actuator.build(&ctx).map_err(|e| self.error(e.within("machine.actuator")))?;
        let controller =
            self.file.machine.controller.build(&ctx).map_err(|e| self.error(e.within("machine.controller")))?;
        Machine::new(self.linkage.clone(), actuator, controller).map_err(|e| self.error(e))
    }

    /// The weighted cost terms.
    pub fn cost_function(&self) -> Result<CostFunction, HexoptError> {
        let dir = self.dir();
        let ctx = self.context(&dir);
        build_costs(&self.file, &ctx).map_err(|e| self.error(e))
    }

    /// A fresh optimizer for the search space's dimension.
    pub fn optimizer(&self) -> Result<Box<dyn Optimizer>, HexoptError> {
        self.file.optimizer.build(self.search.dimension()).map_err(|e| self.error(e.within("optimizer")))
    }

    /// An evaluator: the machine, the search space and the cost function, with their buffers.
    /// The first one gets the parts built when the scenario was checked; later ones build their
    /// own.
    pub fn evaluator(&self) -> Result<Evaluator, HexoptError> {
        let built = self.built.lock().map_or(None, |mut b| b.take());
        let (machine, costs) = match built {
            Some(parts) => parts,
            None => (self.machine()?, self.cost_function()?),
        };
        Ok(Evaluator::new(
            machine,
            self.search.clone(),
            costs,
            self.task.clone(),
            self.file.machine.time_step,
            self.file.failure_cost,
        ))
    }

    /// The build context of the scenario's plugins, once the actuator is known.
    fn context<'a>(&'a self, dir: &'a Path) -> BuildContext<'a> {
        BuildContext::new(
            self.linkage.as_ref(),
            self.file.machine.linkage.name(),
            &self.task,
            self.file.machine.time_step,
            dir,
        )
        .with_actuator(&self.actuator)
    }

    fn error(&self, e: BuildError) -> HexoptError {
        HexoptError::Scenario { file: self.path.clone(), key: e.key, message: e.message }
    }

    /// The task's time-optimal limit at grid spacing `resolution` (display units), where the
    /// actuator model can compute one.
    pub fn time_optimal_limit(&self, resolution: f64) -> Result<Option<TimeLimit>, HexoptError> {
        let dir = self.dir();
        let ctx = self.context(&dir);
        match self.file.machine.actuator.time_optimal_limit(&ctx, resolution) {
            None => Ok(None),
            Some(Ok(limit)) => Ok(Some(limit)),
            Some(Err(e)) => Err(self.error(e.within("machine.actuator"))),
        }
    }

    /// The resolved scenario as TOML, every default written out.
    pub fn resolved_toml(&self) -> Result<String, HexoptError> {
        toml::to_string(&self.file)
            .map_err(|e| HexoptError::Output { what: "the resolved scenario".into(), message: e.to_string() })
    }

    /// The resolved scenario of a run with `seed` and `budget` (which may come from the command
    /// line): rerunning it repeats the run.
    pub fn resolved_toml_for_run(&self, seed: u64, budget: usize) -> Result<String, HexoptError> {
        let fail = |message: String| HexoptError::Output { what: "the resolved scenario".into(), message };
        let mut table: toml::Table = self.resolved_toml()?.parse().map_err(|e: toml::de::Error| fail(e.to_string()))?;
        table.insert("seed".into(), toml::Value::Integer(i64::try_from(seed).map_err(|e| fail(e.to_string()))?));
        table.insert("budget".into(), toml::Value::Integer(i64::try_from(budget).map_err(|e| fail(e.to_string()))?));
        toml::to_string(&table).map_err(|e| fail(e.to_string()))
    }
}

/// A scenario name names its results folder: an identifier, never a path.
fn check_name(name: &str) -> Result<(), BuildError> {
    let valid = !name.is_empty()
        && name.len() <= 100
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_' || c == '.')
        && !name.starts_with('.');
    if valid {
        Ok(())
    } else {
        Err(BuildError::new(
            "name",
            format!(
                "`{name}` is not a scenario name: use 1 to 100 letters, digits, `-`, `_` and `.` \
                 (not first); it names the results folder"
            ),
        ))
    }
}

/// The folder a scenario file's relative paths start from.
fn scenario_dir(path: &Path) -> PathBuf {
    path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new(".")).to_path_buf()
}

/// The scenario's weighted cost terms, each weight checked.
fn build_costs(file: &ScenarioFile, ctx: &BuildContext<'_>) -> Result<CostFunction, BuildError> {
    let mut terms = Vec::with_capacity(file.costs.len());
    for (i, config) in file.costs.iter().enumerate() {
        let key = format!("costs[{i}]");
        // A weight turns a term into cost units: beyond 10⁶ per unit it only overflows the sum.
        BuildError::check_range(&format!("{key}.weight"), config.weight, 0.0, 1e6)?;
        let term = config.term.build(ctx).map_err(|e| e.within(&key))?;
        terms.push(Weighted { name: config.term.name(), weight: config.weight, term });
    }
    Ok(CostFunction::new(terms))
}

fn task_in_si(file: &ScenarioFile, linkage: &dyn LinkageModel) -> Result<Task, BuildError> {
    let (joints, linkage_name) = (linkage.joints(), file.machine.linkage.name());
    let t = &file.task;
    BuildError::check_positive("task.goal_tolerance", t.goal_tolerance)?;
    BuildError::check_range("task.goal_tolerance", t.goal_tolerance, 0.0, 90.0)?;
    BuildError::check_positive("task.velocity_tolerance", t.velocity_tolerance)?;
    BuildError::check_range("task.velocity_tolerance", t.velocity_tolerance, 0.0, 1000.0)?;
    BuildError::check_range("task.settle_time", t.settle_time, 0.0, 60.0)?;
    // A task is minutes at most, and spans at least ten simulation steps.
    BuildError::check_range("task.horizon", t.horizon, 10.0 * file.machine.time_step, 3600.0)?;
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
                    "has {} values but linkage `{linkage_name}` has {} joints ({})",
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
    let mut points = Vec::new();
    for (key, q) in [("task.start", &start), ("task.goal", &goal)] {
        linkage.link_points(q, &mut points);
        if let Some((depth, o, link)) = deepest_contact(&points, &t.obstacles) {
            return Err(BuildError::new(
                key,
                format!(
                    "the machine there is inside obstacle `{}` (link {link}, {depth:.3} m deep): \
                     a task must start and end clear of its obstacles",
                    t.obstacles[o].label()
                ),
            ));
        }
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
