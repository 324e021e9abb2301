//! The learned actuator model (`lwr`) and `hexopt train`: the shipped tables are what training
//! writes, table files are checked, logs train a model, and the learned machine moves like the
//! analytic one it was trained from. This file holds what the parts share: the machines and the
//! steps from rest they are driven through.

mod cylinders;
mod replay;
mod swing;
mod tables;

use hexopt::core::scenario::Override;

use crate::hydraulics::LEARNED_LAG;
use crate::support::{scenarios_dir, temp_dir};

/// A fresh folder `name` holding a copy of the shipped tables, and the shipped tables' folder.
fn copy_of_the_shipped_tables(name: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let dir = temp_dir(name);
    let shipped = scenarios_dir().join("tables/excavator_25t");
    for name in ["boom", "bucket", "stick", "swing", "pump1", "pump2"] {
        std::fs::copy(shipped.join(format!("{name}.json")), dir.join(format!("{name}.json"))).unwrap();
    }
    (dir, shipped)
}

/// The machine of `excavator_swing_dump` with the actuator override `actuator` and a bucket
/// payload of `payload` kg.
fn machine_with(actuator: &str, payload: f64) -> hexopt::core::simulate::Machine {
    let path = scenarios_dir().join("excavator_swing_dump.toml");
    let payload = Override::parse(&format!("machine.linkage.payload_mass={payload:.1}")).unwrap();
    let scenario = hexopt::load_scenario_with(&path, &[Override::parse(actuator).unwrap(), payload]).unwrap();
    scenario.machine().unwrap()
}

/// The shipped stick table's response time, s.
fn stick_response_time() -> f64 {
    use hexopt::plugins::actuators::lwr::{Table, TableKind};
    let folder = scenarios_dir().join("tables/excavator_25t");
    Table::read(&TableKind::Stick.path_in(&folder), TableKind::Stick).unwrap().response_time
}

/// The learned actuator override with `stick_take_up_for_swing = time` (TOML).
fn stick_take_up_for_swing(time: &str) -> String {
    format!(
        r#"machine.actuator={{ type = "lwr", tables = "tables/excavator_25t", take_up = "lag", stick_take_up_for_swing = {time} }}"#
    )
}

/// Steps `machine`'s learned actuators from rest at `pose` (rad) with joint-frame spools
/// `commands` (m) for `steps` steps of 20 ms; returns the state after every step.
fn learned_steps(
    machine: &mut hexopt::core::simulate::Machine,
    pose: &[f64],
    commands: [f64; 4],
    steps: usize,
) -> Vec<hexopt::core::MachineState> {
    // The learned step works out its own loads (`needs_loads` is false).
    assert!(!machine.actuator.needs_loads());
    steps_from_rest(machine, pose, commands, steps)
}

/// As [`learned_steps`], for any actuator model: the linkage's loads passed in where the model
/// takes them from the simulator.
fn steps_from_rest(
    machine: &mut hexopt::core::simulate::Machine,
    pose: &[f64],
    commands: [f64; 4],
    steps: usize,
) -> Vec<hexopt::core::MachineState> {
    use hexopt::core::MachineState;
    use hexopt::core::traits::{ActuatorOutput, ActuatorStep};
    let linkage = machine.linkage.clone();
    let mut state = MachineState::at_rest(pose);
    machine.actuator.reset(&state);
    let needs_loads = machine.actuator.needs_loads();
    let (mut force, mut displacement, mut loads) = (vec![0.0; 4], vec![0.0; 4], vec![0.0; 4]);
    (0..steps)
        .map(|_| {
            if needs_loads {
                linkage.actuator_loads(&state, &mut loads);
            }
            let loads = needs_loads.then_some(loads.as_slice());
            let input = ActuatorStep { commands: &commands, loads, linkage: linkage.as_ref(), dt: 0.02 };
            let mut out = ActuatorOutput { force: &mut force, displacement: &mut displacement };
            machine.actuator.step(&input, &mut state, &mut out).unwrap();
            state.t += 0.02;
            state.clone()
        })
        .collect()
}

/// The teacher's circuits as training runs them (the default hydraulics, the engine's power
/// unbounded) and the actuator map's ∂C/∂θ at the swing-to-dump task's start: the swing's is the
/// gear ratio, the cylinders' signs turn the tables' joint-term spools into the valves'.
fn teachers_circuits() -> (hexopt::plugins::actuators::hydraulic::Circuits, [f64; 4]) {
    let scenario = crate::support::shipped("excavator_swing_dump");
    let machine = scenario.machine().unwrap();
    let q: Vec<f64> = scenario.file.task.start.iter().map(|d| d.to_radians()).collect();
    let (mut length, mut dlength) = ([0.0; 4], [0.0; 4]);
    assert!(machine.linkage.actuator_geometry(&q, &mut length, &mut dlength));
    let mut circuits = hexopt::plugins::actuators::hydraulic::HydraulicConfig::default().circuits(dlength[0]);
    circuits.power.engine_power = hexopt::commands::UNBOUNDED_ENGINE;
    (circuits, dlength)
}

/// The teacher's steady velocity for cylinder table `kind` at the table's inputs `x` (joint-term
/// spools, cylinder forces, and for the stick the swing's speed, rad/s), on `circuits` with the
/// other pump idle, the valves' signs from `dlength` ([`teachers_circuits`]), m/s.
fn teachers_cylinder_velocity(
    circuits: &hexopt::plugins::actuators::hydraulic::Circuits,
    dlength: &[f64; 4],
    kind: hexopt::plugins::actuators::lwr::TableKind,
    x: &[f64],
) -> f64 {
    use hexopt::plugins::actuators::hydraulic::FunctionInput;
    use hexopt::plugins::actuators::lwr::TableKind;
    let idle = FunctionInput { spool: 0.0, load: 0.0, speed: 0.0, blocked: false };
    // The tables' spools are in joint terms, the valves' in the cylinders'.
    let cylinder =
        |joint: usize, spool: f64, load: f64| FunctionInput { spool: spool * dlength[joint].signum(), load, ..idle };
    // The circuits' order: the boom and the bucket on pump 1, the stick and the swing motor on
    // pump 2.
    let mut inputs = [idle; 4];
    if kind == TableKind::Stick {
        inputs[2] = cylinder(2, x[1], x[2]);
        inputs[3] = FunctionInput { spool: x[0], speed: dlength[0] * x[3], ..idle };
    } else {
        inputs[0] = cylinder(1, x[0], x[2]);
        inputs[1] = cylinder(3, x[1], x[3]);
    }
    let function = match kind {
        TableKind::Boom => 0,
        TableKind::Bucket => 1,
        _ => 2,
    };
    circuits.steady_state(&inputs).functions[function].velocity
}

/// Poses over the working range (rad): swing 0, boom, stick and bucket on a lattice within their
/// stops.
fn working_poses() -> Vec<Vec<f64>> {
    let mut poses = Vec::new();
    for boom in [-10.0f64, 5.0, 20.0, 35.0] {
        for stick in [-125.0f64, -105.0, -85.0, -65.0] {
            for bucket in [0.0f64, 45.0, 100.0] {
                poses.push(vec![0.0, boom.to_radians(), stick.to_radians(), bucket.to_radians()]);
            }
        }
    }
    poses
}
