//! Forces as physics: an actuator exerts no more than its oil can. A cylinder's force lies
//! between what its line reliefs hold on its two sides (one chamber at 37 MPa, the other at
//! tank), the swing motor's within its crossover reliefs. A model that states its limits is held
//! to them by the simulator, which fails a rollout beyond them; these tests hold the stated limits
//! to the machine's data, and the models' forces within them.

use hexopt::core::MachineState;
use hexopt::core::scenario::{Override, Scenario};
use hexopt::core::simulate::Machine;
use hexopt::core::traits::{ActuatorOutput, ActuatorStep};
use proptest::prelude::*;

use super::hydraulics::{LEARNED, LEARNED_LAG};
use super::support::{scenarios_dir, shipped_scenarios};

const STEADY: &str = r#"machine.actuator={ type = "hydraulic" }"#;
const STALLED: &str = r#"machine.actuator={ type = "hydraulic", take_up = "stalled_pressure" }"#;
const DYNAMIC: &str = r#"machine.actuator={ type = "hydraulic", mode = "dynamic" }"#;

/// The 25 t machine's limits in joint order, from its data: the swing motor's 74 kN·m at the
/// 29.4 MPa swing relief through the 106:1 gear (in motor terms), and the cylinders (boom two of
/// bore 135 mm and rod 50 mm, stick 145/50 mm, bucket 95/50 mm) at the 37 MPa line reliefs.
fn machine_limits() -> [[f64; 2]; 4] {
    let area = |d: f64| std::f64::consts::PI / 4.0 * d * d;
    let cylinder =
        |bore: f64, rod: f64, count: f64| [-count * (area(bore) - area(rod)) * 37.0e6, count * area(bore) * 37.0e6];
    let motor = 74.0e3 / 106.0;
    [[-motor, motor], cylinder(0.135, 0.05, 2.0), cylinder(0.145, 0.05, 1.0), cylinder(0.095, 0.05, 1.0)]
}

fn scenario(path: &std::path::Path, sets: &[&str]) -> Scenario {
    let overrides: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    hexopt::load_scenario_with(path, &overrides).unwrap()
}

fn swing_dump(sets: &[&str]) -> Scenario {
    scenario(&scenarios_dir().join("excavator_swing_dump.toml"), sets)
}

/// Every force of every sample after the first (the first is the linkage's own load at the
/// start) within `limits` of the joints in `joints`.
fn assert_within(r: &hexopt::core::Rollout, limits: &[[f64; 2]; 4], joints: std::ops::Range<usize>, label: &str) {
    for k in 1..r.len() {
        for j in joints.clone() {
            let f = r.force[k * 4 + j];
            let [least, greatest] = limits[j];
            assert!(
                f >= least * (1.0 + 1e-9) && f <= greatest * (1.0 + 1e-9),
                "{label}: joint {j} at {:.2} s: {f:.0}, beyond {least:.0} to {greatest:.0}",
                r.t[k]
            );
        }
    }
}

#[test]
fn the_analytic_and_the_learned_model_state_the_machines_relief_limits() {
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
    let expected = machine_limits();
    for sets in [STEADY, STALLED] {
        let stated = swing_dump(&[sets]).machine().unwrap().actuator.force_limits().expect("the steady state's");
        for (j, (s, e)) in stated.iter().zip(&expected).enumerate() {
            assert!(close(s[0], e[0]) && close(s[1], e[1]), "{sets}: joint {j}: {s:?} against {e:?}");
        }
    }
    // The learned cylinders keep their teacher's line reliefs in their tables; the swing's torque
    // is its table's.
    let stated = swing_dump(&[LEARNED]).machine().unwrap().actuator.force_limits().expect("the tables'");
    assert_eq!(stated[0], [f64::NEG_INFINITY, f64::INFINITY]);
    for j in 1..4 {
        assert!(close(stated[j][0], expected[j][0]) && close(stated[j][1], expected[j][1]), "learned joint {j}");
    }
    // The dynamic mode's chambers rise over the reliefs by their override as they pass flow: it
    // states no hard limit.
    assert!(swing_dump(&[DYNAMIC]).machine().unwrap().actuator.force_limits().is_none());
}

#[test]
fn every_excavator_rollout_keeps_its_forces_within_the_reliefs() {
    // Every shipped excavator task's direct command and the operator's three loading cycles
    // replayed (full throughout and with the load dumped), through the steady state (either
    // take-up) and the learned model. The learned model stops a cylinder at once, and the
    // reaction of such a stop on its neighbours' loads is an impulse of one step: without the
    // line reliefs the learned stick was loaded to −814 kN in the full replay, 1.5 times what its
    // annulus holds.
    let limits = machine_limits();
    let replays = ["loading_cycles.csv", "loading_cycles_dumping.csv"]
        .map(|f| hexopt::commands::replay_override(&scenarios_dir().join("commands").join(f)).unwrap());
    let mut checked = 0;
    for path in shipped_scenarios() {
        if hexopt::load_scenario(&path).unwrap().actuator.name != "hydraulic" {
            continue;
        }
        for model in [STEADY, STALLED, LEARNED] {
            let joints = if model == LEARNED { 1..4 } else { 0..4 };
            let label = format!("{} {model}", path.display());
            let mut evaluator = scenario(&path, &[model]).evaluator().unwrap();
            let r = evaluator.rollout(None).unwrap_or_else(|e| panic!("{label}: {e}"));
            assert_within(r, &limits, joints.clone(), &label);
            if path.ends_with("excavator_swing_dump.toml") {
                for replay in &replays {
                    let s =
                        hexopt::load_scenario_with(&path, &[Override::parse(model).unwrap(), replay.clone()]).unwrap();
                    let r =
                        s.evaluator().unwrap().rollout(None).unwrap_or_else(|e| panic!("{label} replay: {e}")).clone();
                    assert!(r.t.last().unwrap() > &30.0, "{label}: the replay ran {} s", r.t.last().unwrap());
                    assert_within(&r, &limits, joints.clone(), &format!("{label} replay"));
                }
            }
            checked += 1;
        }
    }
    assert!(checked >= 15, "{checked} rollouts");
}

/// One actuator step of `machine` from `state` with spools `commands` (joint terms, m) and the
/// linkage's loads where the model needs them; the actuators' forces.
fn step(machine: &mut Machine, state: &mut MachineState, commands: &[f64; 4]) -> [f64; 4] {
    let linkage = machine.linkage.clone();
    let mut loads = [0.0; 4];
    let has_loads = machine.actuator.needs_loads() && linkage.actuator_loads(state, &mut loads);
    let (mut force, mut displacement) = ([0.0; 4], [0.0; 4]);
    let input =
        ActuatorStep { commands, loads: has_loads.then_some(loads.as_slice()), linkage: linkage.as_ref(), dt: 0.02 };
    machine
        .actuator
        .step(&input, state, &mut ActuatorOutput { force: &mut force, displacement: &mut displacement })
        .unwrap();
    state.t += 0.02;
    force
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn a_closed_spool_holds_its_cylinder_until_its_line_relief_opens(
        pose in (0.1f64..0.9, 0.1f64..0.9, 0.1f64..0.9),
        speed in (-0.8f64..0.8, -0.5f64..0.5, -0.7f64..0.7, -1.3f64..1.3),
        levers in proptest::array::uniform4(prop_oneof![Just(0.0), -0.011f64..0.011]),
        full in proptest::bool::ANY,
    ) {
        // From a state moving as fast as the loading cycles do (the bucket up to 75°/s), each
        // joint's spool closed or anywhere over its stroke: a cylinder whose spool closes stops at once, and in the learned
        // model that stop loads its neighbours with the impulse of its link's momentum.
        let payload = Override::parse(&format!("machine.linkage.payload_mass={}", if full { 2000.0 } else { 0.0 })).unwrap();
        let limits = machine_limits();
        // The learned model under the lag, whose trapped oil is stiff; through the oil columns a
        // held cylinder gives as its oil does (the learned model's tests), within its reliefs.
        for model in [STEADY, LEARNED_LAG, LEARNED] {
            let path = scenarios_dir().join("excavator_swing_dump.toml");
            let s = hexopt::load_scenario_with(&path, &[Override::parse(model).unwrap(), payload.clone()]).unwrap();
            let mut machine = s.machine().unwrap();
            let joints = machine.linkage.joints().to_vec();
            let at = |j: usize, u: f64| joints[j].min + u * (joints[j].max - joints[j].min);
            let mut state = MachineState::at_rest(&[0.0, at(1, pose.0), at(2, pose.1), at(3, pose.2)]);
            state.qd.copy_from_slice(&[speed.0, speed.1, speed.2, speed.3]);
            machine.actuator.reset(&state);
            let commands = levers;
            for k in 0..3 {
                let before = state.q.clone();
                let force = step(&mut machine, &mut state, &commands);
                for j in 1..4 {
                    let [least, greatest] = limits[j];
                    prop_assert!(
                        force[j] >= least * (1.0 + 1e-9) && force[j] <= greatest * (1.0 + 1e-9),
                        "{model}, step {k}: joint {j} exerts {:.0}, beyond {least:.0} to {greatest:.0}", force[j]
                    );
                    let closed = commands[j] == 0.0;
                    let relieved = force[j] <= least * (1.0 - 1e-9) || force[j] >= greatest * (1.0 - 1e-9);
                    if closed && !relieved && model != LEARNED {
                        prop_assert!(state.q[j] == before[j], "{model}, step {k}: held joint {j} moved");
                    }
                }
            }
        }
    }
}
