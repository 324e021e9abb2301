//! A measurement, not a table folder hexopt trains or ships: the learned model's tables with the
//! teacher's exact steady state at every grid node in place of the regression's (the gap
//! chapter's "Exact tables through the oil columns").
//!
//! ```sh
//! cargo run --release --example exact_tables -- OUT_DIR [FROM_DIR]
//! ```
//!
//! reads the tables in `FROM_DIR` (default `scenarios/tables/excavator_25t`), prints how far each
//! table's training samples lie from the teacher's steady state at their own inputs (for tables
//! that keep them; the shipped ones, trained with `--grid-only`, do not), and writes
//! the same tables into `OUT_DIR` with every grid node worked out from the default 25 t machine's
//! circuits instead (the engine unbounded, as in training; the grids' axes, the samples and
//! everything else kept). `hexopt compare ... --model '{ type = "lwr", tables = "OUT_DIR" }'`
//! then shows what the run-time scheme does with tables as good as their grids allow.

use std::path::{Path, PathBuf};

use hexopt::commands::UNBOUNDED_ENGINE;
use hexopt::plugins::actuators::hydraulic::{FunctionInput, HydraulicConfig};
use hexopt::plugins::actuators::lwr::{Grid, Table, TableKind};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(out) = args.first().map(PathBuf::from) else {
        eprintln!("usage: exact_tables OUT_DIR [FROM_DIR]");
        std::process::exit(2);
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let from = args.get(1).map_or_else(|| root.join("scenarios/tables/excavator_25t"), PathBuf::from);
    if let Err(e) = write_exact(&from, &out) {
        eprintln!("{e}");
        std::process::exit(1);
    }
}

/// The tables of `from`, their grids worked out from the teacher's circuits, written into `out`.
fn write_exact(from: &Path, out: &Path) -> Result<(), String> {
    let teacher = Teacher::new()?;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    for kind in TableKind::EVERY {
        let mut table = Table::read(&kind.path_in(from), kind)?;
        match table.samples.as_ref() {
            Some(samples) => {
                let residuals: Vec<f64> = samples
                    .inputs
                    .iter()
                    .zip(&samples.outputs)
                    .filter(|(x, _)| !(kind == TableKind::Swing && x[3].abs() < 0.02))
                    .map(|(x, y)| {
                        let x: Vec<f64> = x.iter().map(|v| f64::from(*v)).collect();
                        teacher.output(kind, &x) - f64::from(*y)
                    })
                    .collect();
                let rms = (residuals.iter().map(|r| r * r).sum::<f64>() / residuals.len().max(1) as f64).sqrt();
                println!(
                    "{:<6} its samples from the teacher's steady state: {rms:.4} {} RMS (leave-one-out {:.4}){}",
                    kind.name(),
                    table.output.unit,
                    table.leave_one_out_rms,
                    if kind == TableKind::Swing { "; the swing turning faster than 0.02 rad/s" } else { "" }
                );
            }
            // The shipped tables keep no samples (`--grid-only`): their grids are written again
            // all the same.
            None => println!("{:<6} keeps no samples to compare with the teacher", kind.name()),
        }
        table.grid = Grid::tabulate(table.grid.axes.clone(), |x| teacher.output(kind, x));
        let path = kind.path_in(out);
        std::fs::write(&path, table.to_json()?).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    println!("tables in {}", out.display());
    Ok(())
}

/// The default machine's circuits as the teacher of `hexopt train` solves them, with the
/// linkage's valve signs and swing gear.
struct Teacher {
    circuits: hexopt::plugins::actuators::hydraulic::Circuits,
    /// Each joint's ∂C/∂θ sign (joint order): a spool in joint terms times it is the valve's.
    sign: [f64; 4],
    /// The swing motor's turns per turn of the upper structure.
    gear: f64,
}

impl Teacher {
    fn new() -> Result<Teacher, String> {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/excavator_swing_dump.toml");
        let scenario = hexopt::load_scenario(&path).map_err(|e| e.to_string())?;
        let machine = scenario.machine().map_err(|e| e.to_string())?;
        let q: Vec<f64> = scenario.file.task.start.iter().map(|d| d.to_radians()).collect();
        let (mut length, mut dlength) = ([0.0; 4], [0.0; 4]);
        if !machine.linkage.actuator_geometry(&q, &mut length, &mut dlength) {
            return Err("the excavator has no actuator map at the scenario's start".into());
        }
        let mut circuits = HydraulicConfig::default().circuits(dlength[0]);
        circuits.power.engine_power = UNBOUNDED_ENGINE;
        Ok(Teacher { circuits, sign: dlength.map(f64::signum), gear: dlength[0] })
    }

    /// Table `kind`'s output at its inputs `x`: the steady state with the other pump idle.
    fn output(&self, kind: TableKind, x: &[f64]) -> f64 {
        let (mut spool, mut load, mut swing_speed) = ([0.0; 4], [0.0; 4], 0.0);
        if kind.is_swing_stick() {
            (spool[0], spool[2], load[2], swing_speed) = (x[0], x[1], x[2], x[3]);
        } else {
            (spool[1], spool[3], load[1], load[3]) = (x[0], x[1], x[2], x[3]);
        }
        let cylinder =
            |j: usize| FunctionInput { spool: spool[j] * self.sign[j], load: load[j], speed: 0.0, blocked: false };
        let motor = FunctionInput { spool: spool[0], load: 0.0, speed: self.gear * swing_speed, blocked: false };
        // Circuit order: boom, bucket, stick, swing.
        let steady = self.circuits.steady_state(&[cylinder(1), cylinder(3), cylinder(2), motor]);
        match kind {
            TableKind::Boom => steady.functions[0].velocity,
            TableKind::Bucket => steady.functions[1].velocity,
            TableKind::Stick => steady.functions[2].velocity,
            TableKind::Swing => steady.functions[3].torque * self.gear,
            TableKind::Pump1 => steady.pump_pressure[0],
            TableKind::Pump2 => steady.pump_pressure[1],
        }
    }
}
