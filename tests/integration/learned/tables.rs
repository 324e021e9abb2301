//! Table files and `hexopt train`: the shipped tables are the bytes training writes, a file of
//! another version, table or malformed field is refused by name, and logs train a model that runs.

use hexopt::commands::{TrainCommand, train};
use hexopt::core::scenario::Override;
use hexopt::plugins::actuators::lwr::TableKind;

use super::*;
use crate::support::{scenarios_dir, temp_dir};

fn command(out: &std::path::Path) -> TrainCommand {
    TrainCommand {
        scenario: scenarios_dir().join("coupling_swing_stick.toml"),
        out: out.to_path_buf(),
        logs: Vec::new(),
        payloads: vec![0.0, 1000.0, 2000.0],
        // The shipped tables' training: seed 3, 192 motions a spool pair, written without their
        // samples (`hexopt train scenarios/coupling_swing_stick.toml --out
        // scenarios/tables/excavator_25t --seed 3 --motions 192 --grid-only`).
        seed: Some(3),
        overrides: Vec::new(),
        // Two threads: the tables are the same bytes with any number.
        threads: 2,
        teacher: hexopt::commands::TeacherMode::SteadyState,
        motions: 192,
        load_spread: hexopt::plugins::actuators::lwr::DEFAULT_LOAD_SPREAD,
        grid_only: true,
    }
}

#[test]
fn the_teachers_motions_and_load_spread_are_the_users_choice_recorded_in_the_tables_and_checked() {
    // One motion for every spool pair of the 1 mm lattice (23 by 23) at one payload: a sample
    // each for the boom and bucket tables, two (with its mirror image) for the stick and swing
    // tables, but for motions a line relief ended before they settled.
    let out = temp_dir("train-motions");
    let tables = train(&one_motion_a_pair(&out, false)).unwrap();
    for t in &tables {
        assert_eq!(t.trained_from.motions, Some(1), "{}", t.table);
        assert_eq!(
            t.trained_from.load_spread,
            Some(hexopt::plugins::actuators::lwr::DEFAULT_LOAD_SPREAD),
            "{}",
            t.table
        );
        let most = if t.table == "boom" || t.table == "bucket" || t.table == "pump1" { 529 } else { 1058 };
        let n = t.sample_count();
        assert!(n <= most && n >= most * 9 / 10, "{}: {n} samples from one motion a pair", t.table);
    }
    let e = train(&TrainCommand { motions: 0, ..command(&out) }).unwrap_err().to_string();
    assert!(e.contains("--motions") && e.contains("at least 1"), "{e}");
    for spread in [-0.1, 1.0, f64::NAN] {
        let e = train(&TrainCommand { load_spread: spread, ..command(&out) }).unwrap_err().to_string();
        assert!(e.contains("--load-spread") && e.contains("from 0 to under 1"), "{spread}: {e}");
    }
}

/// One motion a spool pair at one payload, into `out`, with or without the samples.
fn one_motion_a_pair(out: &std::path::Path, grid_only: bool) -> TrainCommand {
    TrainCommand { motions: 1, payloads: vec![1000.0], grid_only, ..command(out) }
}

#[test]
fn the_teachers_cylinder_samples_are_its_steady_state_at_their_inputs() {
    // Each motion holds its pose until its cylinders have settled: a loaded link comes up to
    // speed through its inertia against its valve's orifices, a heavy one at a wide-open valve
    // over a second or more. Held a fixed 1.2 s, the boom's samples lay 2.3 mm/s RMS from their
    // teacher's steady state at their own inputs (1.8 in this training, 0.3 settled), and 4 to
    // 7 mm/s short of it on average at full lever (a 125 mm/s raise), which the tables learned as
    // a slow full-lever raise; the bucket's 27 mm/s RMS. A swing–stick motion still stops at
    // 1.2 s (its stick's steady velocity moves with the swing's speed), and its stick's samples lie
    // about 6 mm/s from their teacher.
    use hexopt::plugins::actuators::lwr::Table;
    let out = temp_dir("train-settled");
    train(&one_motion_a_pair(&out, false)).unwrap();
    let (circuits, dlength) = teachers_circuits();
    for (kind, largest_rms) in [(TableKind::Boom, 0.0012), (TableKind::Bucket, 0.015), (TableKind::Stick, 0.008)] {
        let table = Table::read(&kind.path_in(&out), kind).unwrap();
        let samples = table.samples.as_ref().unwrap();
        let (mut squares, mut full_lever) = (Vec::new(), Vec::new());
        for (x, y) in samples.inputs.iter().zip(&samples.outputs) {
            let x: Vec<f64> = x.iter().map(|v| f64::from(*v)).collect();
            let residual = f64::from(*y) - teachers_cylinder_velocity(&circuits, &dlength, kind, &x);
            squares.push(residual * residual);
            // The boom raised at full lever, the bucket's closed: the flow of a whole pump.
            if kind == TableKind::Boom && x[0] >= 0.0105 && x[1].abs() < 0.001 {
                full_lever.push(residual);
            }
        }
        let rms = (squares.iter().sum::<f64>() / squares.len() as f64).sqrt();
        assert!(rms < largest_rms, "{}: samples {rms:.4} m/s RMS from the teacher's steady state", table.table);
        if kind == TableKind::Boom {
            assert!(!full_lever.is_empty(), "no boom sample at full lever");
            let mean = full_lever.iter().sum::<f64>() / full_lever.len() as f64;
            assert!(mean.abs() < 0.0015, "the boom raised at full lever {mean:.4} m/s from the teacher on average");
        }
    }
}

#[test]
fn tables_without_their_samples_move_the_learned_machine_as_their_grids_do_and_refuse_the_regression() {
    // The same training written with its samples and without them (`--grid-only`): the same
    // grids and closed bands without the samples' bytes, and the same machine bit for bit.
    let (full, grid_only) = (temp_dir("train-with-samples"), temp_dir("train-grid-only"));
    let tables = train(&one_motion_a_pair(&full, false)).unwrap();
    train(&one_motion_a_pair(&grid_only, true)).unwrap();
    for t in &tables {
        let kind = TableKind::named(&t.table).unwrap();
        let written = hexopt::plugins::actuators::lwr::Table::read(&kind.path_in(&grid_only), kind).unwrap();
        assert_eq!(written.sample_count(), 0, "{}", t.table);
        assert_eq!(written.grid, t.grid, "{}", t.table);
        assert_eq!(written.closed_band, t.closed_band, "{}", t.table);
        if kind.is_cylinder() {
            assert!(written.closed_band.is_some(), "{}: a cylinder table stores its closed band", t.table);
        }
    }
    let size = |folder: &std::path::Path| -> u64 {
        std::fs::read_dir(folder).unwrap().map(|e| e.unwrap().metadata().unwrap().len()).sum()
    };
    // What is left out is the samples: at least 40 bytes each (a row of inputs and an output).
    let samples: usize = tables.iter().map(hexopt::plugins::actuators::lwr::Table::sample_count).sum();
    let saved = size(&full).saturating_sub(size(&grid_only));
    assert!(saved >= 40 * samples as u64, "{saved} bytes fewer for {samples} samples");
    let scenario = scenarios_dir().join("excavator_swing_dump.toml");
    let with = |tables: &std::path::Path, lookup: &str| {
        let set = format!(
            "machine.actuator={{ type = \"lwr\", tables = {:?}, lookup = \"{lookup}\", take_up = \"oil_column\" }}",
            tables.display().to_string()
        );
        hexopt::load_scenario_with(&scenario, &[Override::parse(&set).unwrap()])
    };
    let rollout = |tables: &std::path::Path| {
        let mut evaluator = with(tables, "grid").unwrap().evaluator().unwrap();
        let r = evaluator.rollout(None).unwrap().clone();
        (r.t, r.q, r.qd, r.command)
    };
    assert_eq!(rollout(&grid_only), rollout(&full), "the direct command without the samples");
    let e = with(&grid_only, "regression").err().unwrap().to_string();
    assert!(e.contains("machine.actuator.lookup") && e.contains("boom.json") && e.contains("--grid-only"), "{e}");
    assert!(with(&full, "regression").is_ok(), "the regression of tables with their samples");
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
            "scenarios/tables/excavator_25t/{file} is stale: run `hexopt train scenarios/coupling_swing_stick.toml --out \
             scenarios/tables/excavator_25t --seed 3 --motions 192 --grid-only`"
        );
        // The proposal's tables held 5,500 to 6,400 points (these, from 192 motions a spool pair,
        // 300,000 to 610,000); leave-one-out errors well below the outputs' own spread.
        assert!(t.sample_count() >= 5500, "{}: {} samples", t.table, t.sample_count());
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
    let (dir, shipped) = copy_of_the_shipped_tables("bad-tables");
    let scenario = scenarios_dir().join("coupling_swing_stick.toml");
    let with_tables = |folder: &std::path::Path| {
        let set = format!("machine.actuator={{ type = \"lwr\", tables = {:?} }}", folder.display().to_string());
        hexopt::load_scenario_with(&scenario, &[Override::parse(&set).unwrap()]).err().map(|e| e.to_string())
    };
    assert_eq!(with_tables(&dir), None, "a copy of the shipped tables loads");
    let swing = dir.join("swing.json");
    let text = std::fs::read_to_string(&swing).unwrap();
    std::fs::write(&swing, text.replacen("\"version\":7", "\"version\":99", 1)).unwrap();
    let e = with_tables(&dir).unwrap();
    assert!(e.contains("machine.actuator.tables") && e.contains("swing.json") && e.contains("version 99"), "{e}");
    // A table of the version before, whose file this build could still parse (a boom table's
    // format did not change), is told its version and to retrain: its swing motor's oil held no
    // pump.
    let boom = dir.join("boom.json");
    let text = std::fs::read_to_string(&boom).unwrap();
    std::fs::write(&boom, text.replacen("\"version\":7", "\"version\":6", 1)).unwrap();
    let e = with_tables(&dir).unwrap();
    assert!(e.contains("boom.json") && e.contains("version 6") && e.contains("retrain"), "{e}");
    // One of version 4, whose oil column has no cushions, is told its version too, not which
    // field it lacks.
    let at = text.find(",\"cushion_length\"").unwrap();
    let end = at + text[at..].find('}').unwrap();
    std::fs::write(&boom, format!("{}{}", &text[..at], &text[end..]).replacen("\"version\":7", "\"version\":4", 1))
        .unwrap();
    let e = with_tables(&dir).unwrap();
    assert!(e.contains("boom.json") && e.contains("version 4") && e.contains("retrain"), "{e}");
    std::fs::copy(shipped.join("boom.json"), &boom).unwrap();
    std::fs::copy(shipped.join("boom.json"), &swing).unwrap();
    let e = with_tables(&dir).unwrap();
    assert!(e.contains("holds table `boom`") && e.contains("expected `swing`"), "{e}");
    // A grid whose spool warp has a stroke shorter than its dead band cannot map its spools.
    std::fs::copy(shipped.join("swing.json"), &swing).unwrap();
    let text = std::fs::read_to_string(&swing).unwrap();
    assert!(text.contains("{\"stroke_ends\":{\"stroke\":0.0109"), "the swing grid's spool warp");
    std::fs::write(
        &swing,
        text.replacen("{\"stroke_ends\":{\"stroke\":0.0109", "{\"stroke_ends\":{\"stroke\":0.0000", 1),
    )
    .unwrap();
    let e = with_tables(&dir).unwrap();
    assert!(e.contains("swing.json") && e.contains("`grid` is malformed"), "{e}");
    // The table's other run-time terms are each refused by name, with what they may be.
    std::fs::copy(shipped.join("swing.json"), &swing).unwrap();
    let text = std::fs::read_to_string(&boom).unwrap();
    // Each term as the shipped file writes it (the shortest decimal that reads back the same).
    let shipped_boom =
        hexopt::plugins::actuators::lwr::Table::read(&shipped.join("boom.json"), TableKind::Boom).unwrap();
    let written = |key: &str, value: f64| format!("\"{key}\":{value}");
    for (key, from, to, told) in [
        (
            "response_time",
            written("response_time", shipped_boom.response_time),
            "\"response_time\":-1.0",
            "from 0 to 10 s",
        ),
        (
            "joint_speed_limit",
            written("joint_speed_limit", shipped_boom.joint_speed_limit),
            "\"joint_speed_limit\":-0.3",
            "above 0",
        ),
        ("trained_from.pump_control", "\"dead_band\":0.001}".to_string(), "\"dead_band\":0.02}", "under the stroke"),
        (
            "closed_band",
            written("closed_band", shipped_boom.closed_band.unwrap()),
            "\"closed_band\":-1.0",
            "at least 0 m",
        ),
    ] {
        assert!(text.contains(&from), "the boom table holds {from}");
        std::fs::write(&boom, text.replacen(&from, to, 1)).unwrap();
        let e = with_tables(&dir).unwrap();
        assert!(e.contains("boom.json") && e.contains(&format!("`{key}`")) && e.contains(told), "{e}");
    }
    // A cylinder's table without its samples needs its closed band.
    let mut table = hexopt::plugins::actuators::lwr::Table::read(&shipped.join("boom.json"), TableKind::Boom).unwrap();
    (table.samples, table.closed_band) = (None, None);
    std::fs::write(&boom, table.to_json().unwrap()).unwrap();
    let e = with_tables(&dir).unwrap();
    assert!(e.contains("boom.json") && e.contains("closed_band") && e.contains("retrain"), "{e}");
    std::fs::copy(shipped.join("boom.json"), &boom).unwrap();
    // A cylinder's force limits must hold it both ways.
    std::fs::copy(shipped.join("swing.json"), &swing).unwrap();
    let text = std::fs::read_to_string(&boom).unwrap();
    let at = text.find("\"force_limits\":[").unwrap();
    let end = at + text[at..].find(']').unwrap() + 1;
    std::fs::write(&boom, format!("{}\"force_limits\":[1.0,2.0]{}", &text[..at], &text[end..])).unwrap();
    let e = with_tables(&dir).unwrap();
    assert!(e.contains("boom.json") && e.contains("`force_limits` [1.0, 2.0]"), "{e}");
    std::fs::copy(shipped.join("boom.json"), &boom).unwrap();
    let e = with_tables(&dir.join("missing")).unwrap();
    assert!(e.contains("machine.actuator.tables") && e.contains("boom.json"), "{e}");
    // The pumps' pressure tables belong with the others: one trained from other motions (here
    // another seed's, by its provenance) is refused, and so is a folder without them.
    std::fs::copy(shipped.join("swing.json"), &swing).unwrap();
    let pump2 = dir.join("pump2.json");
    let text = std::fs::read_to_string(&pump2).unwrap();
    std::fs::write(&pump2, text.replacen("\"seed\":3", "\"seed\":2", 1)).unwrap();
    let e = with_tables(&dir).unwrap();
    assert!(e.contains("pump2.json") && e.contains("trained from other motions"), "{e}");
    std::fs::remove_file(&pump2).unwrap();
    let e = with_tables(&dir).unwrap();
    assert!(e.contains("machine.actuator.tables") && e.contains("pump2.json"), "{e}");
}

#[test]
fn logs_in_the_trajectory_columns_train_a_model_that_runs() {
    // A log of the analytic machine: the coupling test's direct command through the hydraulics.
    let logged = temp_dir("log-run");
    let scenario = hexopt::load_scenario(&scenarios_dir().join("coupling_swing_stick.toml")).unwrap();
    let simulate = hexopt::commands::SimulateCommand { direct: true, out: Some(logged.clone()), ..Default::default() };
    hexopt::commands::simulate(&scenario, &simulate).unwrap();
    let out = temp_dir("from-log");
    // Into a folder that holds a training from the analytic model: its pump tables, which belong
    // to those tables, go with them.
    for name in ["boom", "pump1", "pump2"] {
        let from = scenarios_dir().join(format!("tables/excavator_25t/{name}.json"));
        std::fs::copy(from, out.join(format!("{name}.json"))).unwrap();
    }
    let tables = train(&TrainCommand { logs: vec![logged.join("trajectory.csv")], ..command(&out) }).unwrap();
    assert!(tables.iter().all(|t| t.trained_from.source == "logs" && t.trained_from.logs == ["trajectory.csv"]));
    assert_eq!(tables.len(), 4, "four tables from logs");
    assert!(
        !out.join("pump1.json").exists() && !out.join("pump2.json").exists(),
        "stale pump tables left in the folder"
    );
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
