//! `lwr`: the actuator model learned by locally weighted regression from the analytic one (or from
//! a real machine's logs), as the proposal built it (Sec 6.2): four tables, stepped in the serial
//! scheme. Each step takes the actuator loads from the linkage (Step #1), looks up the cylinders'
//! steady velocities and the swing motor's torque (Step #2), and integrates them (Step #3). The
//! tables are files that `hexopt train` writes; a scenario names their folder relative to itself.
//! Tables trained from the analytic model map its circuits at the pumps' demanded flow; two more
//! tables give the pumps' pressures, from which the model cuts both pumps' flow to the engine's
//! power as the teacher's total-horsepower control does.

mod bounded_solve;
mod grid;
mod lookup;
mod model;
mod oil_column;
mod pump_cut;
mod regression;
mod swing_oil;
mod table;
mod training;

use std::path::{Path, PathBuf};

use hexopt_core::error::BuildError;
use hexopt_core::traits::{ActuatorConfig, ActuatorModel, BuildContext};
use serde::{Deserialize, Serialize};

pub use grid::{Axis, CornerPlan, Grid, Warp};
use model::CylinderSettings;
pub use model::Lwr;
pub use oil_column::OIL_COLUMN_THETA;
use oil_column::{Column, OilColumns};
use swing_oil::SwingOil;

use lookup::TableLookup;
use pump_cut::PumpCut;
pub use regression::{Parameters, Regression};
pub use table::{Channel, FORMAT, Features, Provenance, PumpControl, Samples, Table, TableKind, VERSION};
pub use training::{
    DEFAULT_LOAD_SPREAD, DEFAULT_MOTIONS, MotionPlan, Sample, Trajectory, fit_table, samples_of, teacher_samples,
};

/// How a table is read at run time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Lookup {
    /// Multilinear interpolation on the precomputed grid (fast).
    Grid,
    /// The regression itself at every step: neighbours and a local fit (slow; for checking the
    /// grid).
    Regression,
}

/// How the learned cylinders come up to the speed their tables give.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TakeUp {
    /// Each follows its table's steady velocity with a first-order lag of the table's
    /// `response_time`, its teacher's: the proposal's scheme.
    Lag,
    /// Each cylinder's oil is a spring between the flow its table passes and its piston, and
    /// the arm's links move under those springs through the full mass matrix (the tables'
    /// `oil_column`s, from their teacher); the swing motor's torque builds through its lines'
    /// oil (the swing table's `motor_oil`): the default, nearer the dynamic mode.
    #[default]
    OilColumn,
}

/// Configuration of the learned model.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LwrConfig {
    /// The folder of the table files (`boom.json`, `bucket.json`, `stick.json`, `swing.json`,
    /// and for tables trained from the analytic model `pump1.json` and `pump2.json`), relative
    /// to the scenario file.
    pub tables: PathBuf,
    /// Grid interpolation or the regression itself.
    #[serde(default = "default_lookup")]
    pub lookup: Lookup,
    /// How the cylinders come up to speed (`oil_column` unless given).
    #[serde(default)]
    pub take_up: Option<TakeUp>,
    /// Under the lag: the time with which the swing table sees the stick's spool come up as the
    /// stick takes up its flow, s (0: as commanded; [`DEFAULT_STICK_TAKE_UP_FOR_SWING`] unless
    /// given). The stick itself follows its table with the table's own `response_time`. The oil
    /// columns take their flow at once, and every table sees its partner's spool as commanded.
    #[serde(default)]
    pub stick_take_up_for_swing: Option<f64>,
}

fn default_lookup() -> Lookup {
    Lookup::Grid
}

/// The default `stick_take_up_for_swing`, s: the stick's response time under the steady state
/// that takes it up with its pump's pressure rising (`take_up = "stalled_pressure"`), as the
/// dynamic mode's stick comes up to speed, where the shipped tables' steady-pressure teacher
/// creeps up in 0.16 s.
pub const DEFAULT_STICK_TAKE_UP_FOR_SWING: f64 = 0.06;

hexopt_core::plugin! {
    name: "lwr",
    summary: "Actuators learned by locally weighted regression: the proposal's four tables and two pump pressures",
    example: r#"type = "lwr"
tables = "tables/excavator_25t"   # folder of boom.json, bucket.json, stick.json, swing.json, pump1.json, pump2.json (from `hexopt train`), relative to the scenario
lookup = "grid"                   # "grid" (interpolated, fast) or "regression" (the local fit at every step)
take_up = "oil_column"            # "oil_column" (each cylinder and the swing motor through its oil's compliance) or "lag" (each follows its table with its teacher's response time; then stick_take_up_for_swing = 0.06 s: how fast the swing table sees the stick's spool come up)
"#,
    impl ActuatorConfig for LwrConfig {
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn ActuatorModel>, BuildError> {
            super::require_excavator(ctx, "the learned model")?;
            let folder = ctx.scenario_dir.join(&self.tables);
            let mut lookups = Vec::with_capacity(4);
            let take_up = self.take_up.unwrap_or_default();
            let stick_take_up_for_swing = match (take_up, self.stick_take_up_for_swing) {
                (TakeUp::OilColumn, Some(_)) => {
                    return Err(BuildError::new(
                        "stick_take_up_for_swing",
                        "applies to take_up = \"lag\" only, and the take-up is \"oil_column\" (the default unless \
                         take_up = \"lag\" is given): the oil columns take their flow at once, and every table sees \
                         its partner's spool as commanded",
                    ));
                }
                (TakeUp::OilColumn, None) => 0.0,
                (TakeUp::Lag, time) => {
                    let time = time.unwrap_or(DEFAULT_STICK_TAKE_UP_FOR_SWING);
                    BuildError::check_range("stick_take_up_for_swing", time, 0.0, 10.0)?;
                    time
                }
            };
            let travel = ctx.linkage.actuator_travel();
            let mut columns = [None; 4];
            let mut cylinders = CylinderSettings {
                speed_limit: [0.0; 4],
                response_time: [0.0; 4],
                seen_time: [0.0; 4],
                closed_band: [0.0; 4],
                force_limits: [[f64::NEG_INFINITY, f64::INFINITY]; 4],
                cushions: [None; 4],
            };
            let mut trained_from = None;
            let mut swing_oil = None;
            for kind in TableKind::ALL {
                let table = read_table(&folder, kind)?;
                trained_from.get_or_insert_with(|| table.trained_from.clone());
                let joint = kind.joint();
                cylinders.speed_limit[joint] = table.joint_speed_limit;
                cylinders.response_time[joint] = table.response_time;
                cylinders.seen_time[joint] = match (kind, take_up) {
                    (TableKind::Stick, _) => stick_take_up_for_swing,
                    (_, TakeUp::OilColumn) => 0.0,
                    (_, TakeUp::Lag) => table.response_time,
                };
                if take_up == TakeUp::OilColumn && kind.is_cylinder() {
                    columns[joint] = Some(oil_column(&folder, kind, &table, travel.get(joint).copied().flatten())?);
                }
                if take_up == TakeUp::OilColumn && kind == TableKind::Swing {
                    swing_oil = Some(motor_oil(&folder, &table)?);
                }
                // Under the lag a piston's end cushions bound its speed, where the table states
                // them (the oil columns push it with their oil instead).
                if let (TakeUp::Lag, Some(oil), Some(Some(travel))) = (take_up, table.oil_column, travel.get(joint)) {
                    cylinders.cushions[joint] = Some(Column { oil, travel: *travel });
                }
                cylinders.closed_band[joint] = table.closed_band(kind);
                if let Some(limits) = table.force_limits {
                    cylinders.force_limits[joint] = limits;
                }
                // The swing's step needs its table's slope along the swing's speed, the oil columns'
                // a cylinder's along its own load.
                let slope_axis = if kind == TableKind::Swing { 3 } else { kind.own_force() };
                lookups.push((kind.joint(), TableLookup::new(table, &kind.path_in(&folder), self.lookup, slope_axis)?));
            }
            // In the order of the joints the tables move, so that a joint indexes its table.
            lookups.sort_by_key(|(joint, _)| *joint);
            let lookups: Vec<TableLookup> = lookups.into_iter().map(|(_, lookup)| lookup).collect();
            let swing_velocity_limit = lookups[TableKind::Swing.joint()].largest_input(3);
            let pumps = match trained_from.as_ref().map(|p| (p, p.pump_control)) {
                Some((trained_from, Some(control))) => Some(PumpCut::read(&folder, self.lookup, control, trained_from)?),
                _ => None,
            };
            // Beyond 1.5 times the fastest swing of the training the tables know nothing.
            // Under the oil columns the swing's table holds its motor's oil (or the build failed).
            let oil = swing_oil.map(|swing| (OilColumns::new(&columns), swing));
            Ok(Box::new(Lwr::new(lookups, pumps, ctx.linkage.joints(), 1.5 * swing_velocity_limit, cylinders, oil)))
        }
    }
}

/// The oil column of the cylinder `kind`'s table holds, on a cylinder of `travel` (closed length
/// and stroke, m, from the linkage).
fn oil_column(folder: &Path, kind: TableKind, table: &Table, travel: Option<[f64; 2]>) -> Result<Column, BuildError> {
    let oil = table.oil_column.ok_or_else(|| {
        BuildError::new(
            "take_up",
            format!(
                "\"oil_column\" needs each cylinder's oil column, and {} holds none (tables from logs recorded on a \
                 scenario without the hydraulic model, or from an older hexopt): retrain the folder with `hexopt train`, \
                 or use take_up = \"lag\"",
                kind.path_in(folder).display()
            ),
        )
    })?;
    let travel = travel.ok_or_else(|| {
        BuildError::new("take_up", format!("\"oil_column\" needs the linkage's travel of the {} cylinder", kind.name()))
    })?;
    Ok(Column { oil, travel })
}

/// The swing motor's oil the swing table holds.
fn motor_oil(folder: &Path, table: &Table) -> Result<SwingOil, BuildError> {
    let oil = table.motor_oil.ok_or_else(|| {
        BuildError::new(
            "take_up",
            format!(
                "\"oil_column\" needs the swing motor's oil, and {} holds none (tables from logs recorded on a scenario \
                 without the hydraulic model, or from an older hexopt): retrain the folder with `hexopt train`, or use \
                 take_up = \"lag\"",
                TableKind::Swing.path_in(folder).display()
            ),
        )
    })?;
    Ok(SwingOil::new(&oil))
}

/// Table `kind` read and checked from `folder`, an error naming the `tables` key and the file.
pub(super) fn read_table(folder: &Path, kind: TableKind) -> Result<Table, BuildError> {
    Table::read(&kind.path_in(folder), kind).map_err(|e| BuildError::new("tables", e))
}
