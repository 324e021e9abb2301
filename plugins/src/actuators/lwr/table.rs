//! The learned tables (proposal Sec 6.2.1, and the two pump pressures) and their file format.
//!
//! | table | inputs | output |
//! | --- | --- | --- |
//! | `boom` | boom spool, bucket spool, boom force, bucket force | boom cylinder velocity |
//! | `bucket` | boom spool, bucket spool, boom force, bucket force | bucket cylinder velocity |
//! | `stick` | swing spool, stick spool, stick force, swing velocity | stick cylinder velocity |
//! | `swing` | swing spool, stick spool, stick force, swing velocity | swing motor torque |
//! | `pump1` | as `boom` | pump 1's pressure |
//! | `pump2` | as `swing` | pump 2's pressure |
//!
//! Spools are in joint terms (positive moves the joint positively), m; forces are the cylinders'
//! loads, N. The swing motor's torque is taken at the swing joint, N·m. The proposal's stick and
//! swing tables took the swing's inertia where these take its velocity, and the swing table
//! mapped the acceleration: the flow the motor draws from the pump the stick shares is its
//! displacement times its speed, so the speed, not the inertia, sets both the stick's flow and the
//! motor's torque; the model takes the swing's loads and inertia from the linkage at each step
//! (`I·ω̇ = τ − load`), so that the table learns only what the hydraulics do.
//!
//! The two pressure tables are hexopt's, not the proposal's: the pumps share one engine, whose
//! power cuts both pumps' flow when their pressures together ask for more (the total-horsepower
//! control). The tables are trained with the engine's power unbounded, so that each maps its
//! pump's circuit at the flow its displacement asks for; the learned model applies the cut itself
//! from the two pressures and the teacher's power control (`PumpControl`).

use std::path::{Path, PathBuf};

use hexopt_core::traits::{MotorOil, OilColumn};
use serde::{Deserialize, Serialize};

use super::grid::{Grid, Warp};
use super::regression::{Parameters, Regression};

/// The file format's name, first in every table file.
pub const FORMAT: &str = "hexopt-lwr-table";
/// The format version this build reads and writes (2: the stick and swing tables take the swing's
/// velocity instead of its inertia, and the swing table maps the motor's torque; 3: the tables
/// map the circuits at the pumps' demanded flow, with the two pump pressure tables and the
/// teacher's power control beside them; 4: each cylinder's table holds the force its line reliefs
/// allow; 5: each cylinder's oil column holds its end cushions; 6: the grids' nodes along the
/// spools crowd towards the stroke's ends; 7: the swing motor's oil holds its pump's volume and
/// flow).
pub const VERSION: u32 = 7;

/// What a table predicts from, per time sample: spools and forces in joint order (swing, boom,
/// stick, bucket).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Features {
    /// Spool positions in joint terms, m.
    pub spool: [f64; 4],
    /// Actuator loads: the cylinders' forces, N (the swing's entry is not used).
    pub force: [f64; 4],
    /// The swing's velocity, rad/s.
    pub swing_velocity: f64,
}

/// The tables, in file order: the four that move the joints, then the two pump pressures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableKind {
    /// Boom cylinder velocity.
    Boom,
    /// Bucket cylinder velocity.
    Bucket,
    /// Stick cylinder velocity.
    Stick,
    /// Swing motor torque.
    Swing,
    /// Pump 1's pressure (the boom and the bucket's pump).
    Pump1,
    /// Pump 2's pressure (the stick and the swing's pump).
    Pump2,
}

impl TableKind {
    /// The four that move the joints.
    pub const ALL: [TableKind; 4] = [TableKind::Boom, TableKind::Bucket, TableKind::Stick, TableKind::Swing];
    /// The two pump pressures, pump 1's first.
    pub const PUMPS: [TableKind; 2] = [TableKind::Pump1, TableKind::Pump2];
    /// Every table a folder may hold: the four that move the joints, then the two pumps'.
    pub const EVERY: [TableKind; 6] =
        [TableKind::Boom, TableKind::Bucket, TableKind::Stick, TableKind::Swing, TableKind::Pump1, TableKind::Pump2];

    /// The table whose [`TableKind::name`] is `name`.
    pub fn named(name: &str) -> Option<TableKind> {
        TableKind::EVERY.into_iter().find(|kind| kind.name() == name)
    }

    /// Its file in a folder of tables: `<name>.json`.
    pub fn path_in(self, folder: &Path) -> PathBuf {
        folder.join(format!("{}.json", self.name()))
    }

    /// The table's name and file stem.
    pub fn name(self) -> &'static str {
        match self {
            TableKind::Boom => "boom",
            TableKind::Bucket => "bucket",
            TableKind::Stick => "stick",
            TableKind::Swing => "swing",
            TableKind::Pump1 => "pump1",
            TableKind::Pump2 => "pump2",
        }
    }

    /// Its inputs: name and unit.
    pub fn inputs(self) -> &'static [(&'static str, &'static str)] {
        match self {
            TableKind::Boom | TableKind::Bucket | TableKind::Pump1 => {
                &[("boom_spool", "m"), ("bucket_spool", "m"), ("boom_force", "N"), ("bucket_force", "N")]
            }
            TableKind::Stick | TableKind::Swing | TableKind::Pump2 => {
                &[("swing_spool", "m"), ("stick_spool", "m"), ("stick_force", "N"), ("swing_velocity", "rad/s")]
            }
        }
    }

    /// Its output: name and unit.
    pub fn output(self) -> (&'static str, &'static str) {
        match self {
            TableKind::Boom => ("boom_cylinder_velocity", "m/s"),
            TableKind::Bucket => ("bucket_cylinder_velocity", "m/s"),
            TableKind::Stick => ("stick_cylinder_velocity", "m/s"),
            TableKind::Swing => ("swing_motor_torque", "N m"),
            TableKind::Pump1 => ("pump1_pressure", "Pa"),
            TableKind::Pump2 => ("pump2_pressure", "Pa"),
        }
    }

    /// The joint whose motion it predicts (a pump's table: the joint of the table whose samples
    /// it learns from, the boom's or the swing's).
    pub fn joint(self) -> usize {
        match self {
            TableKind::Swing | TableKind::Pump2 => 0,
            TableKind::Boom | TableKind::Pump1 => 1,
            TableKind::Stick => 2,
            TableKind::Bucket => 3,
        }
    }

    /// The cylinders' tables.
    pub const CYLINDERS: [TableKind; 3] = [TableKind::Boom, TableKind::Stick, TableKind::Bucket];

    /// Whether it is a cylinder's table (the boom's, the stick's or the bucket's).
    pub fn is_cylinder(self) -> bool {
        TableKind::CYLINDERS.contains(&self)
    }

    /// Whether it is a pump's pressure table.
    pub fn is_pump(self) -> bool {
        matches!(self, TableKind::Pump1 | TableKind::Pump2)
    }

    /// Whether it learns from the swing–stick motions (else from the boom–bucket ones).
    pub fn is_swing_stick(self) -> bool {
        matches!(self, TableKind::Stick | TableKind::Swing | TableKind::Pump2)
    }

    /// Its input vector for `f`, written into `x`.
    pub fn inputs_of(self, f: &Features, x: &mut [f64; 4]) {
        *x = match self {
            TableKind::Boom | TableKind::Bucket | TableKind::Pump1 => [f.spool[1], f.spool[3], f.force[1], f.force[3]],
            TableKind::Stick | TableKind::Swing | TableKind::Pump2 => {
                [f.spool[0], f.spool[2], f.force[2], f.swing_velocity]
            }
        };
    }

    /// The input that is the joint's own spool.
    pub fn own_spool(self) -> usize {
        match self {
            TableKind::Boom | TableKind::Swing | TableKind::Pump1 | TableKind::Pump2 => 0,
            TableKind::Bucket | TableKind::Stick => 1,
        }
    }

    /// The input that is a cylinder's own load: the bucket's fourth, every other table's third
    /// (the boom's and the stick's own force; the swing's and the pumps' the stick's or the
    /// boom's).
    pub fn own_force(self) -> usize {
        if self == TableKind::Bucket { 3 } else { 2 }
    }

    /// The input that is the spool of the cylinder sharing the joint's pump, and that cylinder's
    /// joint (the stick's partner, the swing, is seen through its velocity instead).
    pub fn partner_spool(self) -> Option<(usize, usize)> {
        match self {
            TableKind::Boom => Some((1, 3)),
            TableKind::Bucket => Some((0, 1)),
            TableKind::Swing => Some((1, 2)),
            TableKind::Stick | TableKind::Pump1 | TableKind::Pump2 => None,
        }
    }

    /// Whether input `input` is the swing's velocity.
    pub fn is_swing_velocity(self, input: usize) -> bool {
        self.is_swing_stick() && input == 3
    }

    /// How the grid spaces input `input`, whose training values reach `half_span` either side of
    /// 0: the spools' nodes past the valve's `dead_band` crowd towards the stroke's ends, where
    /// the bypass closes; the swing velocity's towards 0, where a braking motor's torque changes
    /// sign.
    pub fn grid_warp(self, input: usize, half_span: f64, dead_band: f64) -> Warp {
        if input < 2 {
            Warp::StrokeEnds { stroke: half_span, dead_band: dead_band.clamp(0.0, 0.5 * half_span) }
        } else if self.is_swing_velocity(input) {
            Warp::SquareRoot
        } else {
            Warp::Linear
        }
    }

    /// Grid nodes along each input: as many along a spool as it has millimetres of stroke (one
    /// every millimetre on average), twice as many along the swing table's two spools, 25 along
    /// the swing's velocity, 17 along the smooth loads. The swing motor's torque at a part-open
    /// lever is pump 2's pressure, which the closing bypass sets: at 0.1 rad/s it is 8.9 kN·m at
    /// 9 mm, 29 at 9.8 mm and 43 at 10 mm, and a node a millimetre reads 9.8 mm a quarter high.
    pub fn grid_nodes(self, range: [f64; 2], input: usize) -> usize {
        let per_millimetre = if self == TableKind::Swing { 2.0 } else { 1.0 };
        match input {
            0 | 1 => (((range[1] - range[0]) * 1000.0 * per_millimetre).round() as usize + 1).clamp(2, 80),
            _ if self.is_swing_velocity(input) => 25,
            _ => 17,
        }
    }
}

/// One input or output of a table as the file describes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Channel {
    /// Its name.
    pub name: String,
    /// Its unit.
    pub unit: String,
    /// The least value in the training data.
    pub min: f64,
    /// The greatest value in the training data.
    pub max: f64,
}

/// Where a table's training data came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// `analytic model` or `logs`.
    pub source: String,
    /// The name of the scenario whose machine was trained.
    pub scenario: String,
    /// The teacher's resolved `[machine.actuator]` table (for the analytic model), TOML.
    pub teacher: String,
    /// The log files' names (for logs).
    pub logs: Vec<String>,
    /// The payloads of the training motions, kg.
    pub payloads: Vec<f64>,
    /// The seed of the training motions' poses.
    pub seed: u64,
    /// The teacher's motions per spool pair and payload (`None` for logs, and for tables written
    /// before hexopt recorded it, which had 12).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motions: Option<usize>,
    /// The share of each cylinder's larger line relief within which a motion's extra load was
    /// drawn (`MotionPlan::load_spread`; `None` for logs, and for tables written before hexopt
    /// drew one, whose motions bore the holding loads alone).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load_spread: Option<f64>,
    /// The teacher's total-horsepower control, which the learned model applies to the tables
    /// (trained at the pumps' demanded flow); `None` for tables from logs, which learned the
    /// machine with its pumps' cut as the logs ran.
    pub pump_control: Option<PumpControl>,
}

/// The pumps' total-horsepower control (the `hydraulic` model's power unit and valve): both
/// pumps deliver the flow their spools ask for, cut to the same flow where their pressures
/// together would draw more than the engine gives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PumpControl {
    /// The engine's power at the pumps' shafts times their efficiency, W.
    pub hydraulic_power: f64,
    /// Each pump's largest flow, m³/s.
    pub max_flow: f64,
    /// The flow with every spool in neutral, as a share of the largest.
    pub idle_fraction: f64,
    /// The spools' stroke each way, m.
    pub stroke: f64,
    /// The spools' dead band each way, m.
    pub dead_band: f64,
}

impl PumpControl {
    /// The share of its demanded flow each pump delivers (1 where the engine has the power)
    /// with spools `spool` (joint order, joint terms, m) and pump pressures `pressure`, Pa. A
    /// pump's displacement follows the widest opening of its spools (pump 1: boom and bucket;
    /// pump 2: swing and stick).
    pub fn flow_shares(&self, spool: &[f64; 4], pressure: [f64; 2]) -> [f64; 2] {
        let per_stroke = 1.0 / (self.stroke - self.dead_band);
        let opening = |s: f64| ((s.abs() - self.dead_band) * per_stroke).clamp(0.0, 1.0);
        let demanded = |a: f64, b: f64| {
            self.max_flow * (self.idle_fraction + (1.0 - self.idle_fraction) * opening(a).max(opening(b)))
        };
        let cut = self.hydraulic_power / (pressure[0] + pressure[1]).max(1.0);
        [demanded(spool[1], spool[3]), demanded(spool[0], spool[2])].map(|q| (cut / q).min(1.0))
    }

    /// Whether every value is one a machine can have.
    fn is_valid(&self) -> bool {
        let positive = |v: f64| v.is_finite() && v > 0.0;
        positive(self.hydraulic_power)
            && positive(self.max_flow)
            && (0.0..=1.0).contains(&self.idle_fraction)
            && positive(self.stroke)
            && (0.0..self.stroke).contains(&self.dead_band)
    }
}

/// The training samples, as stored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Samples {
    /// One row of inputs per sample.
    pub inputs: Vec<Vec<f32>>,
    /// One output per sample.
    pub outputs: Vec<f32>,
}

/// What a table file says of itself before anything else: its format and version.
#[derive(Deserialize)]
struct Header {
    format: String,
    version: u32,
}

/// A learned table file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table {
    /// Always `hexopt-lwr-table`.
    pub format: String,
    /// The format version.
    pub version: u32,
    /// `boom`, `bucket`, `stick`, `swing`, `pump1` or `pump2`.
    pub table: String,
    /// The inputs, with their ranges in the training data.
    pub inputs: Vec<Channel>,
    /// The output, with its range in the training data.
    pub output: Channel,
    /// The regression's parameters, chosen by leave-one-out cross-validation.
    pub parameters: Parameters,
    /// The leave-one-out RMS residual over every training point, in the output's unit.
    pub leave_one_out_rms: f64,
    /// The RMS of the output itself, for scale.
    pub output_rms: f64,
    /// The RMS difference between the grid's interpolation and the regression at the training
    /// points, in the output's unit.
    pub grid_rms: f64,
    /// The joint's speed that 99 % of the training samples stay within, rad/s: the learned
    /// model holds the joint to it, where the table's steady cylinder velocity over a small
    /// lever (a linkage near its toggle) would otherwise ask for more than the teacher did.
    pub joint_speed_limit: f64,
    /// The median time the teacher's cylinder took to reach 63 % of a new steady velocity from
    /// rest, s: the learned model's cylinders follow the table's steady velocity with this first-
    /// order lag, as the teacher's link inertia makes them (0 for the swing, whose table is its
    /// torque, for the pumps' pressures, and for tables trained from logs).
    pub response_time: f64,
    /// A cylinder's table: the least and the greatest force the cylinder exerts, N, with one
    /// chamber at the teacher's line relief and the other at tank; beyond them the learned
    /// cylinder yields. `None` for the swing, the pumps, and tables trained from logs (which show
    /// the forces a machine met, not what its reliefs hold).
    pub force_limits: Option<[f64; 2]>,
    /// A cylinder's table: the cylinder as an oil column (its areas, the oil's stiffness, the
    /// hoses' volume, its friction, its end cushions), from the teacher or the scenario the logs
    /// were recorded on, which the learned model's `take_up = "oil_column"` steps and whose
    /// cushions slow the learned piston near its ends under either take-up. `None` for the swing,
    /// the pumps, and where the source states none (the learned cylinder then has no cushions).
    #[serde(default)]
    pub oil_column: Option<OilColumn>,
    /// The swing's table: the swing motor's oil (its displacement, its ports' volume, the oil's
    /// stiffness), from the teacher or the scenario the logs were recorded on, through which the
    /// learned model's `take_up = "oil_column"` turns the upper structure. `None` for the
    /// cylinders, the pumps, and where the source states none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor_oil: Option<MotorOil>,
    /// A cylinder's table: the spool band about neutral within which the learned model holds
    /// the cylinder, m ([`Table::closed_band_of_samples`]); 0 for the swing and the pumps. Tables
    /// written before hexopt stored it have none and are given it from their samples.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub closed_band: Option<f64>,
    /// What it was trained from.
    pub trained_from: Provenance,
    /// The training samples; `None` in a table trained with `--grid-only`, which the learned
    /// model reads on its grid alone.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<Samples>,
    /// The regression tabulated on a grid over the inputs' ranges.
    pub grid: Grid,
}

impl Table {
    /// The regression of the stored samples with the stored parameters; `None` for a table
    /// without its samples.
    pub fn regression(&self) -> Option<Regression> {
        let samples = self.samples.as_ref()?;
        let inputs: Vec<Vec<f64>> =
            samples.inputs.iter().map(|row| row.iter().map(|v| f64::from(*v)).collect()).collect();
        let outputs: Vec<f64> = samples.outputs.iter().map(|v| f64::from(*v)).collect();
        Some(Regression::new(&inputs, &outputs, self.parameters.clone()))
    }

    /// The table's closed band (see [`Table::closed_band_of_samples`]): the stored one, or for a
    /// table written before it was stored, the one its samples give.
    pub fn closed_band(&self, kind: TableKind) -> f64 {
        self.closed_band.unwrap_or_else(|| self.closed_band_of_samples(kind))
    }

    /// The spool band about neutral within which every training sample of a cylinder's table was
    /// still (its output within 1 % of the output's RMS), m: the valve's dead band as the data
    /// show it, where the closed spool holds the cylinder. A local linear fit smooths the step at
    /// the band's edge into it, so the learned model holds the cylinder there itself. 0 for the
    /// swing, whose motor brakes on its reliefs with the spool closed, for the pumps, and for a
    /// table without its samples.
    pub fn closed_band_of_samples(&self, kind: TableKind) -> f64 {
        let Some(samples) = self.samples.as_ref().filter(|_| kind.is_cylinder()) else {
            return 0.0;
        };
        let still = 0.01 * self.output_rms;
        let own = kind.own_spool();
        samples
            .inputs
            .iter()
            .zip(&samples.outputs)
            .filter(|(_, v)| f64::from(v.abs()) > still)
            .map(|(x, _)| f64::from(x[own].abs()))
            .fold(f64::INFINITY, f64::min)
            .min(self.inputs[own].max.abs().max(self.inputs[own].min.abs()))
    }

    /// The number of training samples the file keeps (0 without them).
    pub fn sample_count(&self) -> usize {
        self.samples.as_ref().map_or(0, |s| s.outputs.len())
    }

    /// Reads and checks the table of `kind` from `path`.
    pub fn read(path: &Path, kind: TableKind) -> Result<Table, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let header_problem = |format: &str, version: u32| {
            if format != FORMAT {
                Some(format!("format `{format}`, expected `{FORMAT}`"))
            } else if version != VERSION {
                Some(format!(
                    "format version {version}, this build reads version {VERSION}: retrain with `hexopt train`"
                ))
            } else {
                None
            }
        };
        let table: Table = match serde_json::from_str(&text) {
            Ok(table) => table,
            // A file of another format or version is told so, not which of this version's
            // fields it lacks: its header is read only when the whole does not parse.
            Err(e) => {
                let problem = serde_json::from_str::<Header>(&text)
                    .ok()
                    .and_then(|header| header_problem(&header.format, header.version))
                    .unwrap_or_else(|| format!("not a table file: {e}"));
                return Err(format!("{}: {problem}", path.display()));
            }
        };
        if let Some(problem) = header_problem(&table.format, table.version) {
            return Err(format!("{}: {problem}", path.display()));
        }
        let inputs: Vec<&str> = table.inputs.iter().map(|c| c.name.as_str()).collect();
        let expected: Vec<&str> = kind.inputs().iter().map(|(n, _)| *n).collect();
        let problem = if table.table != kind.name() || inputs != expected {
            Some(format!(
                "holds table `{}` of inputs {inputs:?}, expected `{}` of {expected:?}",
                table.table,
                kind.name()
            ))
        } else if table.grid.axes.len() != expected.len()
            || table.grid.values.len() != table.grid.axes.iter().map(|a| a.nodes).product::<usize>()
            || table
                .grid
                .axes
                .iter()
                .any(|a| a.nodes < 2 || !(a.step.is_finite() && a.step > 0.0) || !a.warp.is_valid())
            || table.grid.values.iter().any(|v| !v.is_finite())
        {
            Some(format!(
                "its `grid` is malformed: it needs one axis for each of the {} inputs, each of at least 2 nodes a \
                 finite step apart above 0 with a warp it can map, and a finite value at every node",
                expected.len()
            ))
        } else if let Some(control) = table.trained_from.pump_control.filter(|c| !c.is_valid()) {
            Some(format!(
                "`trained_from.pump_control` {control:?} is not a pump control: its hydraulic power, largest flow and \
                 stroke must be finite and above 0, its idle fraction from 0 to 1 and its dead band from 0 to under \
                 the stroke"
            ))
        } else if !(table.joint_speed_limit.is_finite() && table.joint_speed_limit > 0.0) {
            Some(format!("`joint_speed_limit` {} is not a finite speed above 0", table.joint_speed_limit))
        } else if !(table.response_time.is_finite() && (0.0..=10.0).contains(&table.response_time)) {
            Some(format!("`response_time` {} s is not a time from 0 to 10 s", table.response_time))
        } else if let Some(limits) = table
            .force_limits
            .filter(|[least, greatest]| !(least.is_finite() && *least < 0.0 && *greatest > 0.0 && greatest.is_finite()))
        {
            Some(format!("`force_limits` {limits:?} are not a finite least force below 0 N and greatest above 0 N"))
        } else if let Some(oil) = table.oil_column.filter(|o| {
            let positive = [o.cap_area, o.annulus_area, o.dead_volume, o.bulk_modulus, o.cushion_speed]
                .iter()
                .all(|v| v.is_finite() && *v > 0.0);
            let non_negative = [o.friction, o.cushion_length].iter().all(|v| v.is_finite() && *v >= 0.0);
            !(positive && non_negative)
        }) {
            Some(format!(
                "`oil_column` {oil:?} is not a cylinder: its areas, dead volume and bulk modulus must be finite and above \
                 0, its friction and cushion length finite and at least 0, its cushion speed finite and above 0"
            ))
        } else if let Some(oil) = table.motor_oil.filter(|o| {
            let positive =
                [o.displacement, o.port_volume, o.pump_flow, o.bulk_modulus].iter().all(|v| v.is_finite() && *v > 0.0);
            !(positive && o.pump_volume.is_finite() && o.pump_volume >= 0.0)
        }) {
            Some(format!(
                "`motor_oil` {oil:?} is not a motor's oil: its displacement, port volume, pump flow and bulk modulus must \
                 be finite and above 0, its pump volume finite and at least 0"
            ))
        } else if table.samples.as_ref().is_some_and(|samples| {
            samples.inputs.len() != samples.outputs.len() || samples.inputs.iter().any(|r| r.len() != expected.len())
        }) {
            Some("its samples are malformed".to_string())
        } else if let Some(band) = table.closed_band.filter(|b| !(b.is_finite() && *b >= 0.0)) {
            Some(format!("`closed_band` {band} m is not a finite spool band of at least 0 m"))
        } else if table.samples.is_none() && table.closed_band.is_none() && kind.is_cylinder() {
            Some("it keeps neither its samples nor its `closed_band`: retrain with `hexopt train`".to_string())
        } else {
            None
        };
        match problem {
            Some(p) => Err(format!("{}: {p}", path.display())),
            None => Ok(table),
        }
    }

    /// The file's text: compact JSON, the same bytes for the same table.
    pub fn to_json(&self) -> Result<String, String> {
        let mut text = serde_json::to_string(self).map_err(|e| format!("table `{}`: {e}", self.table))?;
        text.push('\n');
        Ok(text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn control() -> PumpControl {
        PumpControl {
            hydraulic_power: 106_250.0,
            max_flow: 3.575e-3,
            idle_fraction: 0.15,
            stroke: 0.011,
            dead_band: 0.001,
        }
    }

    proptest! {
        #[test]
        fn the_pumps_cut_flow_never_draws_more_than_the_engine_gives_and_only_cuts_where_it_must(
            spool in proptest::collection::vec(-0.011f64..0.011, 4),
            p1 in 0.0f64..4e7,
            p2 in 0.0f64..4e7,
        ) {
            let c = control();
            let spool: [f64; 4] = std::array::from_fn(|j| spool[j]);
            let shares = c.flow_shares(&spool, [p1, p2]);
            let opening = |s: f64| ((s.abs() - c.dead_band) / (c.stroke - c.dead_band)).clamp(0.0, 1.0);
            let demanded = [spool[1].abs().max(spool[3].abs()), spool[0].abs().max(spool[2].abs())]
                .map(|s| c.max_flow * (c.idle_fraction + (1.0 - c.idle_fraction) * opening(s)));
            for k in 0..2 {
                prop_assert!(shares[k] > 0.0 && shares[k] <= 1.0, "share {}", shares[k]);
                if (p1 + p2) * demanded[k] <= c.hydraulic_power {
                    prop_assert!(shares[k] >= 1.0, "pump {} cut with power to spare", k + 1);
                }
            }
            let drawn = p1 * shares[0] * demanded[0] + p2 * shares[1] * demanded[1];
            prop_assert!(drawn <= c.hydraulic_power * (1.0 + 1e-12), "{} W drawn", drawn);
        }
    }

    #[test]
    fn a_power_control_no_machine_has_is_refused() {
        assert!(control().is_valid());
        assert!(!PumpControl { hydraulic_power: 0.0, ..control() }.is_valid());
        assert!(!PumpControl { dead_band: 0.011, ..control() }.is_valid());
        assert!(!PumpControl { idle_fraction: 1.5, ..control() }.is_valid());
    }
}
