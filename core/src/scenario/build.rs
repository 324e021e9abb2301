//! A loaded scenario: its resolved file and the run-time parts built from it, every value
//! checked once, at load time.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use super::overrides::{self, Override};
use super::{ScenarioFile, load};
use crate::error::{BuildError, HexoptError};
use crate::evaluate::{CostFunction, Evaluator, Weighted};
use crate::model::{Joint, OperatorStrategy, Segment, Task, deepest_contact};
use crate::simulate::{Machine, SegmentedSpace};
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

    /// Reads the scenario file at `path` and applies `overrides`, parsed but neither checked nor
    /// built: its sections as written, for a value wanted before the scenario is loaded.
    pub fn file_with(path: &Path, overrides: &[Override]) -> Result<ScenarioFile, HexoptError> {
        let text = std::fs::read_to_string(path).map_err(|e| HexoptError::io(path, e))?;
        load::parse(&overrides::apply_all(&text, overrides, path)?, path, !overrides.is_empty())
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
        let dir = files_dir(path, &file);
        let ctx = BuildContext::new(linkage.as_ref(), file.machine.linkage.name(), &task, file.machine.time_step, &dir);
        let actuator = file.machine.actuator.build(&ctx).map_err(|e| e.within("machine.actuator"))?;
        let info = ActuatorInfo {
            name: file.machine.actuator.name().to_string(),
            channels: actuator.channels(),
            command_kind: actuator.command_kind(),
        };
        let ctx = ctx.with_actuator(&info);
        let search = build_search(&file, &ctx)?;
        let controller = file.machine.controller.build(&ctx).map_err(|e| e.within("machine.controller"))?;
        let machine = with_unloaded(&file, &task, Machine::new(linkage.clone(), actuator, controller)?)?;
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

    /// The folder against which the files the scenario names are found: the scenario file's,
    /// unless its `files_relative_to` names another.
    pub fn dir(&self) -> PathBuf {
        files_dir(&self.path, &self.file)
    }

    /// A fresh machine model (actuator and controller keep per-rollout state).
    pub fn machine(&self) -> Result<Machine, HexoptError> {
        let dir = self.dir();
        let ctx = self.context(&dir);
        let actuator = self.file.machine.actuator.build(&ctx).map_err(|e| self.error(e.within("machine.actuator")))?;
        let controller =
            self.file.machine.controller.build(&ctx).map_err(|e| self.error(e.within("machine.controller")))?;
        let machine = Machine::new(self.linkage.clone(), actuator, controller).map_err(|e| self.error(e))?;
        with_unloaded(&self.file, &self.task, machine).map_err(|e| self.error(e))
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
        // The copy sits in the result's folder: it finds the files the scenario names where the
        // scenario itself found them.
        let dir = std::path::absolute(self.dir()).map_err(|e| fail(format!("the scenario's folder: {e}")))?;
        table.insert("files_relative_to".into(), toml::Value::String(dir.to_string_lossy().into_owned()));
        toml::to_string(&table).map_err(|e| fail(e.to_string()))
    }
}

/// The scenario's search space: its `[search]` built for the task, or for a multi-segment task
/// once for each searched segment (from the previous segment's goal to its own), side by side.
fn build_search(file: &ScenarioFile, ctx: &BuildContext<'_>) -> Result<Arc<dyn SearchSpace>, BuildError> {
    let task = ctx.task;
    if task.segments.is_empty() {
        return Ok(Arc::from(file.search.build(ctx).map_err(|e| e.within("search"))?));
    }
    let mut spaces = Vec::with_capacity(task.segments.len());
    for (i, segment) in task.segments.iter().enumerate() {
        if segment.fixed {
            spaces.push(None);
            continue;
        }
        let sub = SegmentedSpace::segment_task(task, i);
        let sub_ctx = BuildContext { task: &sub, ..*ctx };
        let space = file.search.build(&sub_ctx).map_err(|e| {
            BuildError::new(e.key.clone(), format!("{} (for segment `{}`)", e.message, segment.name)).within("search")
        })?;
        spaces.push(Some(Arc::from(space)));
    }
    Ok(Arc::new(SegmentedSpace::new(task, spaces)))
}

/// `machine` with the linkage emptied of its payload for the task's unloaded segments, or for the
/// times its controller's commands empty the bucket, where the linkage carries a payload. A
/// controller that empties the bucket of a linkage without one is an error.
fn with_unloaded(file: &ScenarioFile, task: &Task, machine: Machine) -> Result<Machine, BuildError> {
    let empties = machine.controller.empties_bucket();
    if !task.has_unloaded_segment() && !empties {
        return Ok(machine);
    }
    match file.machine.linkage.without_payload() {
        Some(config) => {
            let unloaded: Arc<dyn LinkageModel> = Arc::from(config.build().map_err(|e| e.within("machine.linkage"))?);
            Ok(machine.with_unloaded(unloaded))
        }
        None if empties => Err(BuildError::new(
            "commands",
            format!(
                "the command file's `loaded` column empties the bucket, but the `{}` linkage carries no payload to \
                 drop (an excavator's `payload_mass`)",
                file.machine.linkage.name()
            ),
        )
        .within("machine.controller")),
        None => Ok(machine),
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

/// The folder a scenario file's relative paths start from: the file's own, or its
/// `files_relative_to` from there.
fn files_dir(path: &Path, file: &ScenarioFile) -> PathBuf {
    let own = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    file.files_relative_to.as_ref().map_or_else(|| own.to_path_buf(), |dir| own.join(dir))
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
    let segments = segments_in_si(t, joints, &to_si)?;
    let goal = match (t.goal.is_empty(), segments.last()) {
        (false, None) => to_si("task.goal", &t.goal)?,
        (true, Some(last)) => last.goal.clone(),
        (true, None) => return Err(BuildError::new("task.goal", "is missing: give the goal, or [[task.segments]]")),
        (false, Some(_)) => {
            return Err(BuildError::new(
                "task.goal",
                "is given with [[task.segments]]: the last segment's goal is the task's; remove one",
            ));
        }
    };
    let operator = t.operator.as_ref().map(|o| operator_in_si(o, "task.operator", &names)).transpose()?;
    let goal_tolerance = joints.iter().map(|j| j.from_display(t.goal_tolerance)).collect();
    for (i, obstacle) in t.obstacles.iter().enumerate() {
        obstacle.check().map_err(|m| BuildError::new(format!("task.obstacles[{i}]"), m))?;
    }
    let mut points = Vec::new();
    let segment_keys: Vec<String> = (0..segments.len()).map(|i| format!("task.segments[{i}].goal")).collect();
    let poses = std::iter::once(("task.start", &start))
        .chain(segments.iter().zip(&segment_keys).map(|(s, k)| (k.as_str(), &s.goal)))
        .chain(segments.is_empty().then_some(("task.goal", &goal)));
    for (key, q) in poses {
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
        segments,
        operator,
    })
}

/// Display units to SI for the values at a key, checked against the joint limits.
type ToSi<'a> = dyn Fn(&str, &[f64]) -> Result<Vec<f64>, BuildError> + 'a;

/// `[[task.segments]]` in SI units, checked: names unique identifiers, goals inside the joint
/// limits, pass tolerances positive.
fn segments_in_si(t: &super::TaskSection, joints: &[Joint], to_si: &ToSi<'_>) -> Result<Vec<Segment>, BuildError> {
    let names: Vec<&str> = joints.iter().map(|j| j.name.as_str()).collect();
    let mut segments: Vec<Segment> = Vec::with_capacity(t.segments.len());
    for (i, s) in t.segments.iter().enumerate() {
        let key = |field: &str| format!("task.segments[{i}].{field}");
        if s.name.is_empty() || !s.name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(BuildError::new(
                key("name"),
                format!("`{}` is not a name: use letters, digits and `_`", s.name),
            ));
        }
        if segments.iter().any(|other| other.name == s.name) {
            return Err(BuildError::new(key("name"), format!("`{}` names two segments", s.name)));
        }
        BuildError::check_positive(&key("pass_tolerance"), s.pass_tolerance)?;
        BuildError::check_range(&key("pass_tolerance"), s.pass_tolerance, 0.0, 90.0)?;
        segments.push(Segment {
            name: s.name.clone(),
            goal: to_si(&key("goal"), &s.goal)?,
            pass_tolerance: joints.iter().map(|j| j.from_display(s.pass_tolerance)).collect(),
            loaded: s.loaded,
            fixed: s.fixed,
            operator: s.operator.as_ref().map(|o| operator_in_si(o, &key("operator"), &names)).transpose()?,
        });
    }
    if segments.len() == 1 {
        return Err(BuildError::new(
            "task.segments",
            "has one segment: give a point-to-point task its `goal`, or give two segments or more",
        ));
    }
    if !segments.is_empty() && segments.iter().all(|s| s.fixed) {
        return Err(BuildError::new("task.segments", "are all `fixed`: at least one must be searched"));
    }
    Ok(segments)
}

/// An operator table (at `key`) with joint indices, checked: stages not empty, each joint in one
/// stage at most.
fn operator_in_si(
    o: &super::schema::OperatorSection,
    key: &str,
    names: &[&str],
) -> Result<OperatorStrategy, BuildError> {
    BuildError::check_range(&format!("{key}.follow_at"), o.follow_at, 0.0, 1.0)?;
    let stages_key = format!("{key}.stages");
    if o.stages.is_empty() || o.stages.iter().any(Vec::is_empty) {
        return Err(BuildError::new(
            stages_key,
            "needs stages of one joint or more: `[[\"boom\"], [\"swing\", \"stick\"]]`",
        ));
    }
    let mut seen = Vec::new();
    let mut stages = Vec::with_capacity(o.stages.len());
    for stage in &o.stages {
        let mut joints = Vec::with_capacity(stage.len());
        for name in stage {
            let j = names.iter().position(|n| n == name).ok_or_else(|| {
                BuildError::new(&stages_key, format!("`{name}` is not a joint; the joints are {}", names.join(", ")))
            })?;
            if seen.contains(&j) {
                return Err(BuildError::new(&stages_key, format!("names joint `{name}` twice")));
            }
            seen.push(j);
            joints.push(j);
        }
        stages.push(joints);
    }
    Ok(OperatorStrategy { stages, follow_at: o.follow_at })
}

/// A limit shown without the noise of a degree–radian round trip.
fn rounded(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}
