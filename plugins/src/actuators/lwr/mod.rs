//! `lwr`: the actuator model learned by locally weighted regression from the analytic one (or from
//! a real machine's logs), as the proposal built it (Sec 6.2): four tables, stepped in the serial
//! scheme. Each step takes the actuator loads from the linkage (Step #1), looks up the cylinders'
//! steady velocities and the swing motor's torque (Step #2), and integrates them (Step #3). The
//! tables are files that `hexopt train` writes; a scenario names their folder relative to itself.
//! Tables trained from the analytic model map its circuits at the pumps' demanded flow; two more
//! tables give the pumps' pressures, from which the model cuts both pumps' flow to the engine's
//! power as the teacher's total-horsepower control does.

mod grid;
mod lookup;
mod model;
mod pump_cut;
mod regression;
mod table;
mod training;

use std::path::{Path, PathBuf};

use hexopt_core::error::BuildError;
use hexopt_core::traits::{ActuatorConfig, ActuatorModel, BuildContext};
use serde::{Deserialize, Serialize};

pub use grid::{Axis, CornerPlan, Grid, Warp};
use model::CylinderSettings;
pub use model::Lwr;

use lookup::TableLookup;
use pump_cut::PumpCut;
pub use regression::{Parameters, Regression};
pub use table::{Channel, FORMAT, Features, Provenance, PumpControl, Samples, Table, TableKind, VERSION};
pub use training::{MotionPlan, Sample, Trajectory, fit_table, samples_of, teacher_samples};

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
    /// The time with which the swing table sees the stick's spool come up as the stick takes up
    /// its flow, s (0: as commanded). The stick itself follows its table with the table's own
    /// `response_time`.
    #[serde(default = "default_stick_take_up_for_swing")]
    pub stick_take_up_for_swing: f64,
}

fn default_lookup() -> Lookup {
    Lookup::Grid
}

/// The default `stick_take_up_for_swing`, s: the stick's response time under the steady state
/// that takes it up with its pump's pressure rising (`take_up = "stalled_pressure"`), as the
/// dynamic mode's stick comes up to speed, where the shipped tables' steady-pressure teacher
/// creeps up in 0.16 s.
pub const DEFAULT_STICK_TAKE_UP_FOR_SWING: f64 = 0.06;

fn default_stick_take_up_for_swing() -> f64 {
    DEFAULT_STICK_TAKE_UP_FOR_SWING
}

hexopt_core::plugin! {
    name: "lwr",
    summary: "Actuators learned by locally weighted regression: the proposal's four tables and two pump pressures",
    example: r#"type = "lwr"
tables = "tables/excavator_25t"   # folder of boom.json, bucket.json, stick.json, swing.json, pump1.json, pump2.json (from `hexopt train`), relative to the scenario
lookup = "grid"                   # "grid" (interpolated, fast) or "regression" (the local fit at every step)
stick_take_up_for_swing = 0.06    # s: how fast the swing table sees the stick's spool come up (0: as commanded)
"#,
    impl ActuatorConfig for LwrConfig {
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn ActuatorModel>, BuildError> {
            super::require_excavator(ctx, "the learned model")?;
            let folder = ctx.scenario_dir.join(&self.tables);
            let mut lookups = Vec::with_capacity(4);
            BuildError::check_range("stick_take_up_for_swing", self.stick_take_up_for_swing, 0.0, 10.0)?;
            let mut cylinders = CylinderSettings {
                speed_limit: [0.0; 4],
                response_time: [0.0; 4],
                seen_time: [0.0; 4],
                closed_band: [0.0; 4],
                force_limits: [[f64::NEG_INFINITY, f64::INFINITY]; 4],
            };
            let mut trained_from = None;
            for kind in TableKind::ALL {
                let table = read_table(&folder, kind)?;
                trained_from.get_or_insert_with(|| table.trained_from.clone());
                let joint = kind.joint();
                cylinders.speed_limit[joint] = table.joint_speed_limit;
                cylinders.response_time[joint] = table.response_time;
                cylinders.seen_time[joint] = match kind {
                    TableKind::Stick => self.stick_take_up_for_swing,
                    _ => table.response_time,
                };
                cylinders.closed_band[joint] = table.closed_band(kind);
                if let Some(limits) = table.force_limits {
                    cylinders.force_limits[joint] = limits;
                }
                // The swing's step needs its table's slope along the swing's speed; the
                // cylinders' need none, and take it along the first input.
                let slope_axis = if kind == TableKind::Swing { 3 } else { 0 };
                lookups.push((kind.joint(), TableLookup::new(table, self.lookup, slope_axis)));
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
            Ok(Box::new(Lwr::new(
                lookups,
                pumps,
                ctx.linkage.joints(),
                1.5 * swing_velocity_limit,
                cylinders,
            )))
        }
    }
}

/// Table `kind` read and checked from `folder`, an error naming the `tables` key and the file.
pub(super) fn read_table(folder: &Path, kind: TableKind) -> Result<Table, BuildError> {
    Table::read(&kind.path_in(folder), kind).map_err(|e| BuildError::new("tables", e))
}
