//! The learned actuator model (`lwr`) and `hexopt train`: the shipped tables are what training
//! writes, table files are checked, logs train a model, and the learned machine moves like the
//! analytic one it was trained from.

use hexopt::commands::{TrainCommand, train};
use hexopt::core::scenario::Override;

use super::hydraulics::LEARNED;
use super::support::{scenarios_dir, temp_dir};

fn command(out: &std::path::Path) -> TrainCommand {
    TrainCommand {
        scenario: scenarios_dir().join("coupling_swing_stick.toml"),
        out: out.to_path_buf(),
        logs: Vec::new(),
        payloads: vec![0.0, 1000.0, 2000.0],
        seed: None,
        overrides: Vec::new(),
        // Two threads: the tables are the shipped ones, which one thread wrote.
        threads: 2,
        teacher: hexopt::commands::TeacherMode::SteadyState,
    }
}

#[test]
fn the_shipped_tables_are_the_bytes_training_writes_for_their_scenario_and_seed() {
    let out = temp_dir("train");
    let tables = train(&command(&out)).unwrap();
    let shipped = scenarios_dir().join("tables/excavator_25t");
    for t in &tables {
        let file = format!("{}.json", t.table);
        let fresh = std::fs::read(out.join(&file)).unwrap();
        let kept = std::fs::read(shipped.join(&file)).unwrap();
        assert!(
            fresh == kept,
            "scenarios/tables/excavator_25t/{file} is stale: run `hexopt train scenarios/coupling_swing_stick.toml --out scenarios/tables/excavator_25t`"
        );
        // The proposal's tables held 5,500 to 6,400 points; leave-one-out errors well below the
        // outputs' own spread.
        assert!(t.samples.outputs.len() >= 5500, "{}: {} samples", t.table, t.samples.outputs.len());
        assert!(
            t.leave_one_out_rms < 0.2 * t.output_rms,
            "{}: LOO {} vs {}",
            t.table,
            t.leave_one_out_rms,
            t.output_rms
        );
    }
}

#[test]
fn a_table_file_of_another_version_or_table_is_refused_naming_the_file() {
    let dir = temp_dir("bad-tables");
    let shipped = scenarios_dir().join("tables/excavator_25t");
    for name in ["boom", "bucket", "stick", "swing"] {
        std::fs::copy(shipped.join(format!("{name}.json")), dir.join(format!("{name}.json"))).unwrap();
    }
    let scenario = scenarios_dir().join("coupling_swing_stick.toml");
    let with_tables = |folder: &std::path::Path| {
        let set = format!("machine.actuator={{ type = \"lwr\", tables = {:?} }}", folder.display().to_string());
        hexopt::load_scenario_with(&scenario, &[Override::parse(&set).unwrap()]).err().map(|e| e.to_string())
    };
    assert_eq!(with_tables(&dir), None, "a copy of the shipped tables loads");
    let swing = dir.join("swing.json");
    let text = std::fs::read_to_string(&swing).unwrap();
    std::fs::write(&swing, text.replacen("\"version\":2", "\"version\":99", 1)).unwrap();
    let e = with_tables(&dir).unwrap();
    assert!(e.contains("machine.actuator.tables") && e.contains("swing.json") && e.contains("version 99"), "{e}");
    std::fs::copy(shipped.join("boom.json"), &swing).unwrap();
    let e = with_tables(&dir).unwrap();
    assert!(e.contains("holds table `boom`") && e.contains("expected `swing`"), "{e}");
    let e = with_tables(&dir.join("missing")).unwrap();
    assert!(e.contains("machine.actuator.tables") && e.contains("boom.json"), "{e}");
}

#[test]
fn logs_in_the_trajectory_columns_train_a_model_that_runs() {
    // A log of the analytic machine: the coupling test's direct command through the hydraulics.
    let logged = temp_dir("log-run");
    let scenario = hexopt::load_scenario(&scenarios_dir().join("coupling_swing_stick.toml")).unwrap();
    let simulate = hexopt::commands::SimulateCommand { direct: true, out: Some(logged.clone()), ..Default::default() };
    hexopt::commands::simulate(&scenario, &simulate).unwrap();
    let out = temp_dir("from-log");
    let tables = train(&TrainCommand { logs: vec![logged.join("trajectory.csv")], ..command(&out) }).unwrap();
    assert!(tables.iter().all(|t| t.trained_from.source == "logs" && t.trained_from.logs == ["trajectory.csv"]));
    let set = format!("machine.actuator={{ type = \"lwr\", tables = {:?} }}", out.display().to_string());
    let learned = hexopt::load_scenario_with(
        &scenarios_dir().join("coupling_swing_stick.toml"),
        &[Override::parse(&set).unwrap()],
    )
    .unwrap();
    let e = learned.evaluator().unwrap().evaluate_direct();
    assert!(e.failure.is_none(), "{e:?}");
    // A log without a needed column is refused with the file and the column.
    let bad = logged.join("bad.csv");
    std::fs::write(&bad, "t,swing\n0,0\n").unwrap();
    let e = train(&TrainCommand { logs: vec![bad], ..command(&out) }).unwrap_err().to_string();
    assert!(e.contains("bad.csv") && e.contains("no `swing_vel` column"), "{e}");
}

#[test]
fn the_learned_machine_brings_every_excavator_task_to_rest_near_the_analytic_time() {
    // The steady-state analytic times of the direct commands under the joint servos.
    for (name, analytic) in [
        ("coupling_boom_bucket", 6.6),
        ("coupling_swing_stick", 9.1),
        ("excavator_swing_dump", 8.63),
        ("excavator_truck_loading", 8.63),
    ] {
        let path = scenarios_dir().join(format!("{name}.toml"));
        let learned = hexopt::load_scenario_with(&path, &[Override::parse(LEARNED).unwrap()]).unwrap();
        let e = learned.evaluator().unwrap().evaluate_direct();
        assert!(e.reached, "{name}: {e:?}");
        assert!(
            (e.time_s - analytic).abs() < 0.15 * analytic,
            "{name}: learned {} s vs analytic {analytic} s",
            e.time_s
        );
    }
}

#[test]
fn motions_optimized_through_the_learned_model_are_still_better_replayed_through_the_dynamic_mode() {
    // Four seeds, so that one motion's settling (a boom that rings on its oil at the goal) does
    // not decide it: the median optimized motion beats both unoptimized ones in the dynamic mode.
    use hexopt::core::optimize::History;
    use hexopt::core::run::{RunOptions, optimize};
    let path = scenarios_dir().join("excavator_swing_dump.toml");
    let learned = hexopt::load_scenario_with(&path, &[Override::parse(LEARNED).unwrap()]).unwrap();
    let set = Override::parse(r#"machine.actuator={ type = "hydraulic", mode = "dynamic" }"#).unwrap();
    let reference = hexopt::load_scenario_with(&path, &[set]).unwrap();
    let mut evaluator = reference.evaluator().unwrap();
    let mut replayed = Vec::new();
    let mut initial = None;
    for seed in 1..=4 {
        let options = RunOptions { seed: Some(seed), ..RunOptions::default() };
        let run = optimize(&learned, options, &mut History::default()).unwrap().result;
        assert!(run.best.reached && run.best.time_s < run.direct.time_s, "seed {seed}: {:?}", run.best);
        let best = evaluator.evaluate(&run.best.vector);
        assert!(best.reached, "seed {seed}: {best:?}");
        replayed.push(best.time_s);
        initial.get_or_insert_with(|| evaluator.evaluate(&run.initial.vector).time_s);
    }
    let direct = evaluator.evaluate_direct();
    let initial = initial.unwrap();
    replayed.sort_by(f64::total_cmp);
    let median = 0.5 * (replayed[1] + replayed[2]);
    assert!(
        median < initial && median < direct.time_s,
        "through the dynamic mode: optimized {replayed:?} s (median {median}), initial {initial} s, direct {} s",
        direct.time_s
    );
}

#[test]
fn compare_replays_the_loading_cycles_through_two_models_and_measures_the_tip_error() {
    use hexopt::commands::{CompareCommand, compare};
    let out = temp_dir("compare");
    let command = |model: &str| CompareCommand {
        scenario: scenarios_dir().join("excavator_swing_dump.toml"),
        commands: scenarios_dir().join("commands/loading_cycles.csv"),
        model: Some(model.to_string()),
        reference: r#"{ type = "hydraulic" }"#.to_string(),
        out: Some(out.clone()),
        overrides: Vec::new(),
        threads: 1,
    };
    // A model against itself: no error anywhere.
    let same = compare(&command(r#"{ type = "hydraulic" }"#)).unwrap();
    assert!(same.worst_error == 0.0 && same.mean_relative == 0.0, "{same:?}");
    // The learned model: the error is measured, against a reach of metres.
    let learned = compare(&command(r#"{ type = "lwr", tables = "tables/excavator_25t" }"#)).unwrap();
    assert!(learned.mean_error > 0.0 && learned.mean_error.is_finite() && learned.worst_error >= learned.mean_error);
    let csv = std::fs::read_to_string(out.join("comparison.csv")).unwrap();
    // The two replays side by side: the same figures and the same file.
    let learned_command = command(r#"{ type = "lwr", tables = "tables/excavator_25t" }"#);
    let side_by_side = compare(&CompareCommand { threads: 2, ..learned_command }).unwrap();
    assert_eq!(side_by_side, learned);
    assert_eq!(std::fs::read_to_string(out.join("comparison.csv")).unwrap(), csv);
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("t,swing_reference,swing_model,swing_tip_error") && header.ends_with("tip_error,reach"));
    // Three cycles of 11.5 s at 20 ms steps.
    assert!(csv.lines().count() > 1700, "{} rows", csv.lines().count());
    for plot in ["joint_tip_errors.svg", "tip_error.svg"] {
        assert!(std::fs::metadata(out.join(plot)).unwrap().len() > 1000, "{plot}");
    }
    // Each joint's command, position and velocity, the reference's and the model's (Fig. 14-17).
    let responses = std::fs::read_to_string(out.join("joint_responses.svg")).unwrap();
    for joint in ["swing", "boom", "stick", "bucket"] {
        for panel in ["spool command", "position", "velocity"] {
            assert!(responses.contains(&format!("{joint} {panel}")), "no panel `{joint} {panel}`");
        }
    }
    assert!(responses.contains("reference") && responses.contains("model"));
}

#[test]
fn a_learned_rollout_does_not_inherit_the_payload_of_the_one_before() {
    // Set II ends at the dig with the bucket empty and the next cycle starts there full: a reset
    // learned model must step the full bucket as a fresh one does, not with the empty bucket's
    // swing inertia kept from the rollout before.
    use hexopt::core::MachineState;
    use hexopt::core::simulate::Machine;
    use hexopt::core::traits::{ActuatorOutput, ActuatorStep, LinkageModel};
    let path = scenarios_dir().join("loading_set2.toml");
    let scenario = hexopt::load_scenario_with(&path, &[Override::parse(LEARNED).unwrap()]).unwrap();
    let start = scenario.task.start.clone();
    let swing_after_a_step = |machine: &mut Machine, linkage: &dyn LinkageModel| {
        let mut state = MachineState::at_rest(&start);
        machine.actuator.reset(&state);
        let mut loads = vec![0.0; 4];
        assert!(linkage.actuator_loads(&state, &mut loads));
        let (mut force, mut displacement) = (vec![0.0; 4], vec![0.0; 4]);
        let input = ActuatorStep { commands: &[0.011, 0.0, 0.0, 0.0], loads: Some(&loads), linkage, dt: 0.02 };
        let mut out = ActuatorOutput { force: &mut force, displacement: &mut displacement };
        machine.actuator.step(&input, &mut state, &mut out).unwrap();
        state.qd[0]
    };
    let mut machine = scenario.machine().unwrap();
    let (loaded, empty) = (machine.linkage.clone(), machine.unloaded.clone().expect("Set II dumps its load"));
    let empty_swing = swing_after_a_step(&mut machine, empty.as_ref());
    let after = swing_after_a_step(&mut machine, loaded.as_ref());
    let fresh = swing_after_a_step(&mut scenario.machine().unwrap(), loaded.as_ref());
    assert!(empty_swing > fresh, "the empty bucket swings off faster: {empty_swing} vs {fresh}");
    assert_eq!(after.to_bits(), fresh.to_bits(), "after an empty rollout {after}, fresh {fresh}");
}
