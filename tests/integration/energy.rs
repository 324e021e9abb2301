//! Energy bookkeeping as physics: every actuator model reports each actuator's own force and
//! displacement pair (cylinder force with cylinder length, motor torque with motor angle), so
//! Σ F·ẋ = Σ τ·q̇ at every step, and the actuators never do more work than the engine delivers.

use hexopt::core::Rollout;
use hexopt::core::optimize::History;
use hexopt::core::run::{RunOptions, optimize};
use hexopt::core::scenario::{Override, Scenario};

use super::support::{scenarios_dir, shipped_scenarios};

/// Both energy terms: the actuators' positive work and the engine's energy.
const BOTH_ENERGIES: &str = r#"costs=[{ type = "time" }, { type = "energy" }, { type = "energy", mode = "engine" }]"#;

fn load(name: &str, sets: &[&str]) -> Scenario {
    let overrides: Vec<Override> = sets.iter().map(|s| Override::parse(s).unwrap()).collect();
    hexopt::load_scenario_with(&scenarios_dir().join(format!("{name}.toml")), &overrides).unwrap()
}

/// The loaded 25 t machine swinging to dump through the hydraulic model and spool controllers.
fn loaded_hydraulic(mode: &str) -> Scenario {
    load(
        "excavator_swing_dump",
        &[
            r#"machine.actuator={ type = "hydraulic" }"#,
            &format!(r#"machine.actuator.mode="{mode}""#),
            r#"machine.controller={ type = "spool_p", gain = [6.0, 6.0, 6.0, 6.0] }"#,
            BOTH_ENERGIES,
        ],
    )
}

/// A few search vectors of a scenario: its initial point and points spread over the box.
fn vectors(scenario: &Scenario) -> Vec<Vec<f64>> {
    let d = scenario.search.dimension();
    let mut out = vec![scenario.search.initial_point()];
    for k in 1..4 {
        out.push((0..d).map(|i| ((k * 7 + i * 3) % 10) as f64 / 9.0).collect());
    }
    out
}

/// Each sample's displacement is the linkage's actuator map at that sample's joint positions,
/// and the force-displacement power Σ F·(∂C/∂θ)·q̇ equals the model's own joint power where it
/// reports one (`actuator_power_kW`).
fn check_pairs(scenario: &Scenario, r: &Rollout, label: &str) {
    let n = r.joints;
    let mut length = vec![0.0; n];
    let power_channel = r.extra_names.iter().position(|c| c == "actuator_power_kW");
    for k in 0..r.len() {
        let powers = actuator_powers(scenario, r, k, k, &mut length);
        for (j, (x, l)) in r.displacement[k * n..(k + 1) * n].iter().zip(&length).enumerate() {
            assert!((x - l).abs() <= 1e-9 * l.abs().max(1.0), "{label}: sample {k} joint {j}: {x}");
        }
        let pair_power: f64 = powers.iter().sum();
        if let (Some(c), true) = (power_channel, k > 0) {
            let reported = 1e3 * r.extras[k * r.extra_names.len() + c];
            assert!(
                (pair_power - reported).abs() <= 1e-6 * reported.abs().max(1.0),
                "{label}: sample {k}: Σ F·ẋ = {pair_power} W, the model's Σ τ·q̇ = {reported} W"
            );
        }
    }
}

/// Each actuator's power at sample `k` of `r`, F·(∂C/∂θ)·q̇ (W), with the actuator map taken at
/// sample `at`'s joint positions (`k` itself, or the step's start) and its displacements there
/// left in `length`.
fn actuator_powers(scenario: &Scenario, r: &Rollout, k: usize, at: usize, length: &mut [f64]) -> Vec<f64> {
    powers_at_rates(scenario, r, k, at, |j| r.qd[k * r.joints + j], length)
}

/// As [`actuator_powers`], each joint `j` at the velocity `rate(j)` (rad/s) instead of its own at
/// sample `k`.
fn powers_at_rates(
    scenario: &Scenario,
    r: &Rollout,
    k: usize,
    at: usize,
    rate: impl Fn(usize) -> f64,
    length: &mut [f64],
) -> Vec<f64> {
    let n = r.joints;
    let mut dlength = vec![0.0; n];
    assert!(scenario.linkage.actuator_geometry(r.q_at(at), length, &mut dlength));
    (0..n).map(|j| r.force[k * n + j] * dlength[j] * rate(j)).collect()
}

/// Positive actuator work ≤ the engine's energy, as the two energy terms compute them.
fn check_work_within_engine_energy(terms: &std::collections::BTreeMap<String, f64>, label: &str) {
    let (work, engine) = (terms["energy"], terms["energy#2"]);
    assert!(work > 0.0 && engine > 0.0, "{label}: work {work} J, engine {engine} J");
    assert!(work <= engine, "{label}: the actuators did {work} J, the engine delivered {engine} J");
}

#[test]
fn every_shipped_model_pairs_forces_with_their_own_displacements() {
    let mut checked = 0;
    for path in shipped_scenarios() {
        let scenario = hexopt::load_scenario(&path).unwrap();
        if !(scenario.actuator.channels.force && scenario.actuator.channels.displacement) {
            continue;
        }
        let mut evaluator = scenario.evaluator().unwrap();
        let label = path.file_stem().unwrap().to_string_lossy().into_owned();
        let direct = evaluator.rollout(None).unwrap().clone();
        check_pairs(&scenario, &direct, &format!("{label} direct"));
        for (i, v) in vectors(&scenario).iter().enumerate() {
            let r = evaluator.rollout(Some(v)).unwrap().clone();
            check_pairs(&scenario, &r, &format!("{label} vector {i}"));
        }
        checked += 1;
        // The learned model, where the scenario's machine is the hydraulic excavator.
        if scenario.actuator.name == "hydraulic" {
            let learned = load(&label, &[super::hydraulics::LEARNED]);
            let mut evaluator = learned.evaluator().unwrap();
            let direct = evaluator.rollout(None).unwrap().clone();
            check_pairs(&learned, &direct, &format!("{label} learned, direct"));
            checked += 1;
        }
    }
    assert!(checked >= 8, "scenarios with forces: {checked}");
}

#[test]
fn the_loaded_machine_does_no_more_work_than_its_engine_delivers_in_both_modes() {
    for mode in ["steady_state", "dynamic"] {
        let scenario = loaded_hydraulic(mode);
        let output =
            optimize(&scenario, RunOptions { seed: Some(2), budget: Some(12), threads: 1 }, &mut History::default())
                .unwrap()
                .result;
        for (name, e) in [("direct", &output.direct), ("initial", &output.initial), ("best", &output.best)] {
            assert!(e.failure.is_none(), "{mode} {name}: {:?}", e.failure);
            check_work_within_engine_energy(&e.terms, &format!("{mode} {name}"));
        }
        let mut evaluator = scenario.evaluator().unwrap();
        let r = evaluator.rollout(None).unwrap().clone();
        check_pairs(&scenario, &r, &format!("{mode} direct"));
    }
}

#[test]
fn the_hydraulic_scenarios_do_no_more_work_than_the_engine_delivers_for_any_command() {
    // With the cylinders taken up to speed at the steady state's pump pressure, and with the
    // pumps' pressure rising while a cylinder takes less than its flow.
    for take_up in ["steady_pressure", "stalled_pressure"] {
        let actuator = format!(r#"machine.actuator={{ type = "hydraulic", take_up = "{take_up}" }}"#);
        for name in ["coupling_boom_bucket", "coupling_swing_stick", "excavator_truck_loading"] {
            let scenario = load(
                name,
                &[&actuator, r#"machine.controller={ type = "spool_p", gain = [6.0, 6.0, 6.0, 6.0] }"#, BOTH_ENERGIES],
            );
            let label = format!("{name} {take_up}");
            let mut evaluator = scenario.evaluator().unwrap();
            check_work_within_engine_energy(&evaluator.evaluate_direct().terms, &format!("{label} direct"));
            for (i, v) in vectors(&scenario).iter().enumerate() {
                let e = evaluator.evaluate(v);
                assert!(e.failure.is_none(), "{label} vector {i}: {:?}", e.failure);
                check_work_within_engine_energy(&e.terms, &format!("{label} vector {i}"));
            }
        }
    }
}

#[test]
fn the_learned_machine_never_delivers_more_power_than_its_teachers_engine() {
    // The learned tables map the circuits at the pumps' demanded flow, and the learned model cuts
    // that flow to the engine's power as the teacher's pumps do: at no step may the learned
    // actuators together deliver more mechanical power than that engine's pumps give the oil (each
    // one's positive F·ẋ: an open-centre machine does not return a lowered load's power to the
    // others). Through the oil columns a cylinder may also give back what its oil stored: F·ẋ =
    // F·v_flow − dE/dt with E = F²/2k its column's energy, so there the bound is the pumps'
    // power plus the columns' release, each step accounted as the model's θ-method takes it: a
    // column's new force F′ with the rate that compressed it, θ·v′ + (1 − θ)·v, for which the
    // pumps' power and the release exceed it by (F′ − F)²/(2k·dt), the scheme's own dissipation
    // (F′ with v′ alone would differ by F′·(1 − θ)·(v′ − v), a step's acceleration), and the
    // actuator map at the step's start (at its end it has moved enough to carry a power of 0.3 %
    // past the bound).
    use hexopt::plugins::actuators::lwr::{OIL_COLUMN_THETA, Table, TableKind};
    let tables = scenarios_dir().join("tables/excavator_25t");
    let table = Table::read(&tables.join("swing.json"), TableKind::Swing).unwrap();
    // What the engine's pumps can give the oil, W: the engine's power times their efficiency, as
    // the tables record the teacher's power control.
    let pumps = table.trained_from.pump_control.unwrap().hydraulic_power;
    let columns: Vec<_> = TableKind::CYLINDERS
        .iter()
        .map(|&kind| (kind.joint(), Table::read(&kind.path_in(&tables), kind).unwrap().oil_column.unwrap()))
        .collect();
    for take_up in ["lag", "oil_column"] {
        let learned_with =
            format!(r#"machine.actuator={{ type = "lwr", tables = "tables/excavator_25t", take_up = "{take_up}" }}"#);
        let mut most: f64 = 0.0;
        let mut checked = 0;
        for path in shipped_scenarios() {
            let label = path.file_stem().unwrap().to_string_lossy().into_owned();
            if hexopt::load_scenario(&path).unwrap().actuator.name != "hydraulic" {
                continue;
            }
            let learned = load(&label, &[&learned_with]);
            let travel = learned.linkage.actuator_travel();
            let mut evaluator = learned.evaluator().unwrap();
            let mut length = vec![0.0; learned.joints().len()];
            let mut rollouts = vec![evaluator.rollout(None).unwrap().clone()];
            for v in vectors(&learned) {
                rollouts.push(evaluator.rollout(Some(&v)).unwrap().clone());
            }
            for r in &rollouts {
                let n = r.joints;
                for k in 1..r.len() {
                    // Each step as the model takes it: its forces at its end, the actuator map and
                    // the columns' stiffness at its start (sample k − 1), the swing at its new
                    // speed and each column at the rate that compressed it.
                    let rate = |j: usize| {
                        let (end, start) = (r.qd[k * n + j], r.qd[(k - 1) * n + j]);
                        let column = take_up == "oil_column" && columns.iter().any(|&(c, _)| c == j);
                        if column { OIL_COLUMN_THETA * end + (1.0 - OIL_COLUMN_THETA) * start } else { end }
                    };
                    let delivered: f64 =
                        powers_at_rates(&learned, r, k, k - 1, rate, &mut length).iter().map(|p| p.max(0.0)).sum();
                    // What the columns released over the step.
                    let mut released = 0.0;
                    for &(j, oil) in &columns {
                        let [closed, stroke] = travel[j].unwrap();
                        let (before, after) = (r.force[(k - 1) * n + j], r.force[k * n + j]);
                        let stiffness = oil.stiffness(length[j] - closed, stroke);
                        if take_up == "oil_column" {
                            released += ((before * before - after * after) / (2.0 * stiffness) / (r.t[k] - r.t[k - 1]))
                                .max(0.0);
                        }
                    }
                    assert!(
                        delivered <= pumps + released,
                        "{take_up}, {label}: at {:.2} s the learned actuators deliver {:.1} kW, the pumps have {:.1} kW and \
                         the oil columns released {:.1} kW",
                        r.t[k],
                        delivered / 1e3,
                        pumps / 1e3,
                        released / 1e3
                    );
                    most = most.max(delivered);
                }
            }
            checked += 1;
        }
        assert!(checked >= 5, "excavator scenarios checked: {checked}");
        // Somewhere the machine draws a good part of its pumps' power: the bound is not vacuous.
        assert!(most > 0.3 * pumps, "{take_up}: the most the learned actuators delivered: {:.1} kW", most / 1e3);
    }
}
