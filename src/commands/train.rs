//! `hexopt train`: fits the learned actuator model's tables (the `lwr` plugin) to motions of the
//! analytic hydraulic model, or to recorded logs, and writes them as table files.

use std::path::{Path, PathBuf};

use hexopt_core::output::write_text;
use hexopt_core::run::thread_pool;
use hexopt_core::scenario::Override;
use hexopt_core::traits::{LinkageModel, MotorOil, OilColumn};
use hexopt_core::{HexoptError, Scenario, rng};
use hexopt_plugins::actuators::hydraulic::HydraulicConfig;
use hexopt_plugins::actuators::lwr::{self, MotionPlan, Provenance, PumpControl, Sample, Table, TableKind, Trajectory};

/// Options of `hexopt train`.
#[derive(Debug, Clone)]
pub struct TrainCommand {
    /// The scenario whose machine is trained (its linkage; its actuator, when hydraulic, is the
    /// teacher).
    pub scenario: PathBuf,
    /// The folder the table files go to.
    pub out: PathBuf,
    /// Recorded logs to train from instead of the analytic model.
    pub logs: Vec<PathBuf>,
    /// The bucket payloads of the teacher's motions, kg.
    pub payloads: Vec<f64>,
    /// The seed of the motions' random poses [default: the scenario's].
    pub seed: Option<u64>,
    /// `--set` overrides of the scenario.
    pub overrides: Vec<Override>,
    /// Threads that fit the tables side by side (the tables are the same with any number).
    pub threads: usize,
    /// The hydraulic model's mode the teacher runs in.
    pub teacher: TeacherMode,
    /// The teacher's motions per spool pair and payload (at least 1).
    pub motions: usize,
    /// The share of each cylinder's larger line relief within which a motion's extra load is
    /// drawn either way (0 to under 1).
    pub load_spread: f64,
    /// Write each table without its samples: its grid alone, which the learned model reads with
    /// `lookup = "grid"` (the default), in a fraction of the file.
    pub grid_only: bool,
}

/// The mode of the analytic model that teaches the tables.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum TeacherMode {
    /// Steady state: the tables learn the quantities they hold, without transients (the
    /// proposal's choice, and fast).
    #[default]
    SteadyState,
    /// The dynamic mode, pressures as states: the tables learn the machine as the testbed's
    /// stand-in moves it, transients and all (about 15 times slower to train).
    Dynamic,
}

impl TeacherMode {
    /// The mode's name in a `hydraulic` table.
    pub fn name(self) -> &'static str {
        match self {
            TeacherMode::SteadyState => "steady_state",
            TeacherMode::Dynamic => "dynamic",
        }
    }
}

/// Trains the tables (the four, and from the analytic model the two pump pressures) and writes
/// them into `command.out`; returns them.
pub fn train(command: &TrainCommand) -> Result<Vec<Table>, HexoptError> {
    let base = crate::load_scenario_with(&command.scenario, &command.overrides)?;
    let seed = command.seed.unwrap_or(base.file.seed);
    // The scenario's name, not its path: the same scenario trained from anywhere gives the same
    // bytes.
    let scenario_name = base.name().to_string();
    let (samples, provenance, force_limits, (oil_columns, motor_oils)) = if command.logs.is_empty() {
        let (teacher, pump_control) = teacher_table(&base, command.teacher)?;
        let mut samples = [Vec::new(), Vec::new()];
        let mut force_limits = None;
        let mut oil_columns = None;
        let mut motor_oils = None;
        if command.motions == 0 {
            return Err(HexoptError::Input("--motions: 0 motions a spool pair; it needs at least 1".into()));
        }
        if !(0.0..1.0).contains(&command.load_spread) {
            return Err(HexoptError::Input(format!(
                "--load-spread: {} is not a share of the line reliefs from 0 to under 1",
                command.load_spread
            )));
        }
        let plan = MotionPlan { motions: command.motions, load_spread: command.load_spread, ..MotionPlan::default() };
        let mut generator = rng::seeded(seed);
        for &payload in &command.payloads {
            if !(payload.is_finite() && payload >= 0.0) {
                return Err(HexoptError::Input(format!("--payloads: {payload} is not a mass >= 0 kg")));
            }
            let mut overrides = command.overrides.clone();
            overrides.push(parse(&format!("machine.linkage.payload_mass={payload:?}"))?);
            overrides.push(parse(&format!("machine.actuator={teacher}"))?);
            let scenario = crate::load_scenario_with(&command.scenario, &overrides)?;
            let mut machine = scenario.machine()?;
            force_limits = machine.actuator.force_limits();
            oil_columns = machine.actuator.oil_columns();
            motor_oils = machine.actuator.motor_oils();
            let found =
                lwr::teacher_samples(machine.actuator.as_mut(), machine.linkage.as_ref(), &plan, &mut generator)
                    .map_err(|e| HexoptError::Input(format!("{scenario_name}: the teacher failed: {e}")))?;
            for (all, new) in samples.iter_mut().zip(found) {
                all.extend(new);
            }
        }
        let provenance = Provenance {
            source: "analytic model".into(),
            scenario: scenario_name,
            teacher,
            logs: Vec::new(),
            payloads: command.payloads.clone(),
            seed,
            motions: Some(command.motions),
            load_spread: Some(command.load_spread),
            pump_control: Some(pump_control),
        };
        (samples, provenance, force_limits, (oil_columns, motor_oils))
    } else {
        let mut samples = Vec::new();
        for log in &command.logs {
            let trajectory = read_log(log, base.linkage.as_ref())?;
            samples.extend(lwr::samples_of(&trajectory, base.linkage.as_ref(), 0.02));
        }
        let samples = [samples.clone(), samples];
        let provenance = Provenance {
            source: "logs".into(),
            scenario: scenario_name,
            teacher: String::new(),
            logs: command
                .logs
                .iter()
                .map(|p| p.file_name().map_or_else(|| p.display().to_string(), |n| n.to_string_lossy().into_owned()))
                .collect(),
            payloads: Vec::new(),
            seed,
            motions: None,
            load_spread: None,
            pump_control: None,
        };
        // The logs' machine is the scenario's: its cylinders' oil columns and its swing motor's
        // oil, where its actuator model builds and states them (tables without them refuse
        // `take_up = "oil_column"`).
        let machine = base.machine().ok();
        let oil = machine.map(|machine| (machine.actuator.oil_columns(), machine.actuator.motor_oils()));
        (samples, provenance, None, oil.unwrap_or_default())
    };
    let limits = Limits {
        force: force_limits.as_deref(),
        oil_columns: oil_columns.as_deref(),
        motor_oils: motor_oils.as_deref(),
    };
    fit_and_write(&samples, &provenance, limits, &command.out, command.threads, command.grid_only)
}

fn parse(text: &str) -> Result<Override, HexoptError> {
    Override::parse(text).map_err(|e| HexoptError::Input(e.to_string()))
}

/// The engine power the teacher runs with, W: the most the hydraulic model allows, so that no
/// motion of the training reaches it.
pub const UNBOUNDED_ENGINE: f64 = 1e7;

/// The teacher's `[machine.actuator]` table: the scenario's own hydraulic model in `mode`, or the
/// default hydraulic model when the scenario has another; with its engine's power unbounded, so
/// that the tables map the circuits at the flow the pumps' displacement asks for. Also returns
/// that model's own power control, which the learned model applies to the tables.
fn teacher_table(scenario: &Scenario, mode: TeacherMode) -> Result<(String, PumpControl), HexoptError> {
    let fail = |message: String| HexoptError::Output { what: "the teacher's table".into(), message };
    let own = toml::Value::try_from(&scenario.file.machine.actuator).map_err(|e| fail(e.to_string()))?;
    let mut table = match own.get("type").and_then(toml::Value::as_str) {
        Some("hydraulic") => own.as_table().cloned().unwrap_or_default(),
        _ => toml::Table::from_iter([("type".to_string(), toml::Value::String("hydraulic".into()))]),
    };
    table.insert("mode".into(), toml::Value::String(mode.name().into()));
    let mut settings = table.clone();
    settings.remove("type");
    let config: HydraulicConfig = toml::Value::Table(settings).try_into().map_err(|e| fail(e.to_string()))?;
    let control = PumpControl {
        hydraulic_power: config.power.efficiency * config.power.engine_power,
        max_flow: config.power.max_flow,
        idle_fraction: config.power.idle_fraction,
        stroke: config.valve.stroke,
        dead_band: config.valve.dead_band,
    };
    let mut power = config.power;
    power.engine_power = UNBOUNDED_ENGINE;
    let power = toml::Value::try_from(power).map_err(|e| fail(e.to_string()))?;
    table.insert("power".into(), power);
    Ok((toml::Value::Table(table).to_string(), control))
}

/// What the source states of each joint's actuator (joint order), which the tables keep.
#[derive(Clone, Copy)]
struct Limits<'a> {
    /// The actuators' force limits (`ActuatorModel::force_limits`).
    force: Option<&'a [[f64; 2]]>,
    /// The cylinders' oil columns (`ActuatorModel::oil_columns`).
    oil_columns: Option<&'a [Option<OilColumn>]>,
    /// The motors' oil (`ActuatorModel::motor_oils`).
    motor_oils: Option<&'a [Option<MotorOil>]>,
}

/// Fits each table to its samples (`samples[0]` the boom and bucket's, `samples[1]` the stick and
/// swing's), with the source's force limits, oil columns and motor oil `limits` where it has them, on up to
/// `threads` threads, one table each, and writes them in order (without their samples if
/// `grid_only`). Returns the tables as fitted, samples and all.
fn fit_and_write(
    samples: &[Vec<Sample>; 2],
    provenance: &Provenance,
    limits: Limits<'_>,
    out: &Path,
    threads: usize,
    grid_only: bool,
) -> Result<Vec<Table>, HexoptError> {
    use rayon::prelude::*;
    std::fs::create_dir_all(out).map_err(|e| HexoptError::io(out, e))?;
    let pool = thread_pool(threads)?;
    // The pumps' pressure tables where the learned model applies the teacher's power control.
    let with_pumps = provenance.pump_control.is_some();
    let kinds: Vec<TableKind> = TableKind::EVERY.into_iter().filter(|kind| with_pumps || !kind.is_pump()).collect();
    let fitted: Vec<Result<Table, String>> = pool.install(|| {
        kinds
            .par_iter()
            .map(|&kind| {
                let force = limits.force.map(|force| force[kind.joint()]);
                let mut table =
                    lwr::fit_table(kind, &samples[usize::from(kind.is_swing_stick())], provenance.clone(), force)?;
                if kind.is_cylinder() {
                    table.oil_column =
                        limits.oil_columns.and_then(|columns| columns.get(kind.joint()).copied().flatten());
                }
                if kind == TableKind::Swing {
                    table.motor_oil = limits.motor_oils.and_then(|oils| oils.get(kind.joint()).copied().flatten());
                }
                Ok(table)
            })
            .collect()
    });
    let mut tables = Vec::new();
    for (kind, table) in kinds.into_iter().zip(fitted) {
        let mut table = table.map_err(HexoptError::Input)?;
        let kept = if grid_only { table.samples.take() } else { None };
        let text = table.to_json().map_err(|message| HexoptError::Output { what: kind.name().into(), message })?;
        table.samples = table.samples.or(kept);
        write_text(&kind.path_in(out), &text)?;
        tables.push(table);
    }
    if !with_pumps {
        // Tables from logs carry no power control: pump tables an earlier training left in the
        // folder belong to other tables, and go with them.
        for kind in TableKind::PUMPS {
            let stale = kind.path_in(out);
            if stale.exists() {
                std::fs::remove_file(&stale).map_err(|e| HexoptError::io(&stale, e))?;
            }
        }
    }
    Ok(tables)
}

/// A trajectory from a CSV log in hexopt's trajectory columns: `t` (s), and per joint `<joint>`
/// (deg), `<joint>_vel` (deg/s), `<joint>_spool` (mm) and `<joint>_force` (N); other columns
/// are ignored.
pub fn read_log(path: &Path, linkage: &dyn LinkageModel) -> Result<Trajectory, HexoptError> {
    let text = std::fs::read_to_string(path).map_err(|e| HexoptError::io(path, e))?;
    let fail = |line: usize, message: String| HexoptError::Input(format!("{}: line {line}: {message}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').map(str::trim).collect();
    let column = |name: &str| {
        header.iter().position(|h| *h == name).ok_or_else(|| {
            fail(1, format!("no `{name}` column; a log needs t and, per joint, <joint>, <joint>_vel, <joint>_spool, <joint>_force"))
        })
    };
    let joints = linkage.joints();
    if joints.len() != 4 {
        return Err(HexoptError::Input(format!("{}: the learned model needs a four-joint excavator", path.display())));
    }
    let t = column("t")?;
    let mut columns = Vec::new();
    for j in joints {
        let name = &j.name;
        columns.push([
            column(name)?,
            column(&format!("{name}_vel"))?,
            column(&format!("{name}_spool"))?,
            column(&format!("{name}_force"))?,
        ]);
    }
    let mut trajectory = Trajectory::default();
    for (i, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let number = i + 2;
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let value = |c: usize| -> Result<f64, HexoptError> {
            let cell = cells
                .get(c)
                .ok_or_else(|| fail(number, format!("{} cells, the header has {}", cells.len(), header.len())))?;
            cell.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| fail(number, format!("`{cell}` in column `{}` is not a finite number", header[c])))
        };
        let time = value(t)?;
        if trajectory.t.last().is_some_and(|last| time <= *last) {
            return Err(fail(number, format!("t = {time} does not come after the row before")));
        }
        trajectory.t.push(time);
        let mut row = [[0.0; 4]; 4];
        for (j, joint) in joints.iter().enumerate() {
            let [q, qd, spool, force] = columns[j];
            row[0][j] = joint.from_display(value(q)?);
            row[1][j] = joint.from_display(value(qd)?);
            row[2][j] = value(spool)? / 1000.0;
            row[3][j] = value(force)?;
        }
        trajectory.q.push(row[0]);
        trajectory.qd.push(row[1]);
        trajectory.spool.push(row[2]);
        trajectory.force.push(row[3]);
    }
    if trajectory.t.len() < 2 {
        return Err(HexoptError::Input(format!("{}: a log needs at least two rows", path.display())));
    }
    Ok(trajectory)
}
