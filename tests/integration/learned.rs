//! The learned actuator model (`lwr`) and `hexopt train`: the shipped tables are what training
//! writes, table files are checked, logs train a model, and the learned machine moves like the
//! analytic one it was trained from.

use hexopt::commands::{TrainCommand, train};
use hexopt::core::scenario::Override;

use super::hydraulics::LEARNED;
use super::support::{csv_column, report_in, scenarios_dir, temp_dir};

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

/// A fresh folder `name` holding a copy of the shipped tables, and the shipped tables' folder.
fn copy_of_the_shipped_tables(name: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let dir = temp_dir(name);
    let shipped = scenarios_dir().join("tables/excavator_25t");
    for name in ["boom", "bucket", "stick", "swing", "pump1", "pump2"] {
        std::fs::copy(shipped.join(format!("{name}.json")), dir.join(format!("{name}.json"))).unwrap();
    }
    (dir, shipped)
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
    std::fs::write(&swing, text.replacen("\"version\":6", "\"version\":99", 1)).unwrap();
    let e = with_tables(&dir).unwrap();
    assert!(e.contains("machine.actuator.tables") && e.contains("swing.json") && e.contains("version 99"), "{e}");
    // A table of the version before, whose grid spaces its spools evenly and whose file this
    // build could still parse, is told its version and to retrain: its grid is not this build's.
    let boom = dir.join("boom.json");
    let text = std::fs::read_to_string(&boom).unwrap();
    std::fs::write(&boom, text.replacen("\"version\":6", "\"version\":5", 1)).unwrap();
    let e = with_tables(&dir).unwrap();
    assert!(e.contains("boom.json") && e.contains("version 5") && e.contains("retrain"), "{e}");
    // One of version 4, whose oil column has no cushions, is told its version too, not which
    // field it lacks.
    let at = text.find(",\"cushion_length\"").unwrap();
    let end = at + text[at..].find('}').unwrap();
    std::fs::write(&boom, format!("{}{}", &text[..at], &text[end..]).replacen("\"version\":6", "\"version\":4", 1))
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
    for (key, from, to, told) in [
        ("response_time", "\"response_time\":0.1,", "\"response_time\":-1.0,", "from 0 to 10 s"),
        ("joint_speed_limit", "\"joint_speed_limit\":0.3", "\"joint_speed_limit\":-0.3", "above 0"),
        ("trained_from.pump_control", "\"dead_band\":0.001}", "\"dead_band\":0.02}", "under the stroke"),
    ] {
        assert!(text.contains(from), "the boom table holds {from}");
        std::fs::write(&boom, text.replacen(from, to, 1)).unwrap();
        let e = with_tables(&dir).unwrap();
        assert!(e.contains("boom.json") && e.contains(&format!("`{key}`")) && e.contains(told), "{e}");
    }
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
    std::fs::write(&pump2, text.replacen("\"seed\":1", "\"seed\":2", 1)).unwrap();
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
    use hexopt::commands::{CompareCommand, Comparison, compare};
    let out = temp_dir("compare");
    let command = |model: &str| CompareCommand {
        scenario: scenarios_dir().join("excavator_swing_dump.toml"),
        commands: vec![scenarios_dir().join("commands/loading_cycles.csv")],
        models: vec![model.to_string()],
        reference: r#"{ type = "hydraulic" }"#.to_string(),
        out: Some(out.clone()),
        overrides: Vec::new(),
        threads: 1,
    };
    let learned_model = r#"{ type = "lwr", tables = "tables/excavator_25t" }"#;
    // A model against itself: no error anywhere.
    let same = compare(&command(r#"{ type = "hydraulic" }"#)).unwrap().remove(0);
    assert!(same.summary.worst_error == 0.0 && same.summary.mean_relative == 0.0, "{same:?}");
    let drawn = report_in(&out);
    assert_eq!(drawn.names, ["reference", "model"]);
    assert_eq!(drawn.tips[0], drawn.tips[1], "the model against itself is drawn where the reference is");
    // The learned model: the error is measured, against a reach of metres.
    let learned = compare(&command(learned_model)).unwrap().remove(0);
    assert!(
        learned.summary.mean_error > 0.0
            && learned.summary.mean_error.is_finite()
            && learned.summary.worst_error >= learned.summary.mean_error
    );
    let csv = std::fs::read_to_string(out.join("comparison.csv")).unwrap();
    // The report draws the two replays the comparison measured: at every sample the page's tips
    // lie as far apart as the file's tip error says (the page rounds to the millimetre), and its
    // summary gives the figures and each joint's share.
    let drawn = report_in(&out);
    let (errors, times) = (csv_column(&csv, "tip_error"), csv_column(&csv, "t"));
    for (k, at) in drawn.t.iter().enumerate() {
        let row = times.iter().position(|t| (t - at).abs() < 1e-3).unwrap_or_else(|| panic!("no row at {at} s"));
        let [reference, model] = [&drawn.tips[0][k], &drawn.tips[1][k]];
        let apart = (0..3).map(|c| (reference[c] - model[c]).powi(2)).sum::<f64>().sqrt();
        assert!(
            (apart - errors[row]).abs() < 2e-3,
            "at {at} s the page's tips are {apart} m apart, the file says {}",
            errors[row]
        );
    }
    // The whole replay, a frame at least every 50 ms.
    assert!((drawn.t[drawn.t.len() - 1] - times[times.len() - 1]).abs() < 1e-3);
    assert!(drawn.t.windows(2).all(|w| w[1] - w[0] <= 0.05 + 1e-9), "a gap between frames");
    let summary = &drawn.summary;
    let figures = format!(
        "<td class=\"mean\">{:.3}</td><td class=\"worst\">{:.3}</td>",
        learned.summary.mean_error, learned.summary.worst_error
    );
    assert!(summary.contains(&figures), "the summary does not give {figures}");
    for joint in ["swing", "boom", "stick", "bucket"] {
        assert!(summary.contains(&format!("data-share=\"{joint}\"")), "no share of the {joint}");
    }
    assert!(summary.contains("tables/excavator_25t") && summary.contains("loading_cycles.csv"));
    // The two replays side by side: the same figures and the same file.
    let side_by_side = compare(&CompareCommand { threads: 2, ..command(learned_model) }).unwrap().remove(0);
    assert_eq!(side_by_side, learned);
    assert_eq!(std::fs::read_to_string(out.join("comparison.csv")).unwrap(), csv);
    // Both models against one replay of the reference, on three threads: the same figures and
    // files, each model in its own folder.
    let both = CompareCommand {
        models: vec![r#"{ type = "hydraulic" }"#.to_string(), learned_model.to_string()],
        threads: 3,
        ..command(learned_model)
    };
    let together = compare(&both).unwrap();
    assert_eq!(together.len(), 2);
    for (k, (alone, with_other)) in [&same, &learned].into_iter().zip(&together).enumerate() {
        let folder = out.join(format!("model_{}", k + 1));
        assert_eq!(with_other.dir, folder);
        assert_eq!(Comparison { dir: alone.dir.clone(), ..with_other.clone() }, *alone);
    }
    assert_eq!(std::fs::read_to_string(out.join("model_2").join("comparison.csv")).unwrap(), csv);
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
fn compare_measures_each_sequence_in_a_folder_of_its_own_and_gives_the_figures_over_all_of_them() {
    // Several sequences, given one by one or as a folder: each is compared as it would be alone,
    // into a folder named for its file, `summary.csv` lists them all, and the figures over the
    // sequences are those of their comparisons; the same on any number of threads.
    use hexopt::commands::{CompareCommand, compare, over_sequences};
    let out = temp_dir("compare-sequences");
    let files = ["loading_cycles", "swing_stick"].map(|name| scenarios_dir().join(format!("commands/{name}.csv")));
    let command = |commands: Vec<std::path::PathBuf>, out: std::path::PathBuf, threads: usize| CompareCommand {
        scenario: scenarios_dir().join("excavator_swing_dump.toml"),
        commands,
        models: vec![r#"{ type = "lwr", tables = "tables/excavator_25t" }"#.to_string()],
        reference: r#"{ type = "hydraulic" }"#.to_string(),
        out: Some(out),
        overrides: Vec::new(),
        threads,
    };
    let alone: Vec<_> =
        files.iter().map(|f| compare(&command(vec![f.clone()], out.join("alone"), 1)).unwrap().remove(0)).collect();
    let together = compare(&command(files.to_vec(), out.join("together"), 1)).unwrap();
    assert_eq!(together.len(), 2);
    for ((one, with_others), name) in alone.iter().zip(&together).zip(["loading_cycles", "swing_stick"]) {
        assert_eq!(with_others.summary, one.summary, "{name}");
        assert_eq!(with_others.dir, out.join("together").join(name));
        assert!(with_others.dir.join("comparison.csv").is_file() && with_others.dir.join("report.html").is_file());
    }
    assert!(alone[0].summary.mean_relative != alone[1].summary.mean_relative, "two sequences alike");
    // A folder: its .csv files in their names' order, anything else left alone.
    let folder = out.join("sequences");
    std::fs::create_dir_all(&folder).unwrap();
    for f in &files {
        std::fs::copy(f, folder.join(f.file_name().unwrap())).unwrap();
    }
    std::fs::write(folder.join("notes.txt"), "not a sequence").unwrap();
    let from_folder = compare(&command(vec![folder.clone()], out.join("folder"), 3)).unwrap();
    let summaries = |c: &[hexopt::commands::Comparison]| c.iter().map(|c| c.summary.clone()).collect::<Vec<_>>();
    assert_eq!(summaries(&from_folder), summaries(&together));
    // summary.csv: a row a sequence with its figures.
    let summary = std::fs::read_to_string(out.join("together").join("summary.csv")).unwrap();
    let rows: Vec<&str> = summary.lines().collect();
    assert!(rows[0].starts_with("commands,model,mean_error_m,mean_relative,worst_error_m,worst_relative,swing_mean_m"));
    assert_eq!(rows.len(), 3);
    for (row, c) in rows[1..].iter().zip(&together) {
        assert!(row.starts_with(&format!("\"{}\",", c.summary.commands)), "{row}");
        assert!(row.contains(&format!(",{:.6},{:.6},", c.summary.mean_error, c.summary.mean_relative)), "{row}");
    }
    assert_eq!(std::fs::read_to_string(out.join("folder").join("summary.csv")).unwrap(), summary);
    // Over the sequences: the mean of their figures, and which sequence gave the least and most.
    let over = over_sequences(&together);
    assert_eq!(over.len(), 1);
    let (a, b) = (alone[0].summary.mean_relative, alone[1].summary.mean_relative);
    assert_eq!(over[0].sequences, 2);
    assert!((over[0].mean_relative - 0.5 * (a + b)).abs() < 1e-15);
    let (least, most) = if a < b { (0, 1) } else { (1, 0) };
    assert_eq!(over[0].least, (together[least].summary.commands.clone(), a.min(b)));
    assert_eq!(over[0].greatest, (together[most].summary.commands.clone(), a.max(b)));
    // A model given twice is two models over the sequences, each with its own figures.
    let twice_over = compare(&CompareCommand {
        models: vec![command(Vec::new(), out.clone(), 1).models[0].clone(); 2],
        ..command(files.to_vec(), out.join("model-twice"), 2)
    })
    .unwrap();
    let over_twice = over_sequences(&twice_over);
    assert_eq!(over_twice.len(), 2);
    assert!(over_twice.iter().all(|o| o.sequences == 2 && o.mean_relative == over[0].mean_relative), "{over_twice:?}");
    // Two files of one name would share a folder, and an empty folder holds no sequence: refused,
    // naming them.
    let twice = compare(&command(vec![files[0].clone(), folder.join("loading_cycles.csv")], out.join("twice"), 1));
    let message = twice.unwrap_err().to_string();
    assert!(message.contains("loading_cycles.csv") && message.contains("same name"), "{message}");
    let empty = out.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let message = compare(&command(vec![empty.clone()], out.join("none"), 1)).unwrap_err().to_string();
    assert!(message.contains(&empty.display().to_string()) && message.contains("no .csv"), "{message}");
}

#[test]
fn through_their_oil_columns_the_learned_cylinders_replay_the_loading_cycles_nearer_the_dynamic_mode() {
    // The cylinders' oil columns carry what the lag cannot: a full bucket curled in from the dump
    // pulls on the stick's oil, whose give holds the bucket back as the dynamic mode's does. On
    // both cycles the replay comes nearer the dynamic mode than the lag's, within 3.5 % of the
    // reach, and the bucket's share of the tip error falls to under half the lag's.
    use hexopt::commands::{CompareCommand, compare};
    for cycles in ["loading_cycles", "loading_cycles_dumping"] {
        let models = ["lag", "oil_column"]
            .map(|take_up| format!(r#"{{ type = "lwr", tables = "tables/excavator_25t", take_up = "{take_up}" }}"#));
        let replays = compare(&CompareCommand {
            scenario: scenarios_dir().join("excavator_swing_dump.toml"),
            commands: vec![scenarios_dir().join(format!("commands/{cycles}.csv"))],
            models: models.to_vec(),
            reference: r#"{ type = "hydraulic", mode = "dynamic" }"#.to_string(),
            out: Some(temp_dir(&format!("replay-oil-column-{cycles}"))),
            overrides: Vec::new(),
            threads: 2,
        })
        .unwrap();
        let [lag, oil] = [&replays[0].summary, &replays[1].summary];
        assert!(
            oil.mean_relative < lag.mean_relative && oil.mean_relative < 0.035,
            "{cycles}: mean tip error {:.2} % of the reach through the oil columns, {:.2} % under the lag",
            100.0 * oil.mean_relative,
            100.0 * lag.mean_relative
        );
        let bucket = |s: &hexopt::report::ComparisonSummary| s.mean_share("bucket").expect("the bucket's share");
        assert!(
            bucket(oil) < 0.5 * bucket(lag),
            "{cycles}: the bucket's share {:.3} m through the oil columns, {:.3} m under the lag",
            bucket(oil),
            bucket(lag)
        );
    }
}

#[test]
fn the_oil_columns_refuse_tables_without_them_and_a_lag_setting_naming_the_keys() {
    let (dir, _) = copy_of_the_shipped_tables("oil-column-refusals");
    // The boom's table as an older hexopt wrote it, without its oil column.
    let boom = dir.join("boom.json");
    let mut table: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&boom).unwrap()).unwrap();
    table["oil_column"] = serde_json::Value::Null;
    std::fs::write(&boom, table.to_string()).unwrap();
    let build = |actuator: String| {
        let path = scenarios_dir().join("excavator_swing_dump.toml");
        let set = Override::parse(&format!("machine.actuator={actuator}")).unwrap();
        hexopt::load_scenario_with(&path, &[set]).map(|_| ()).unwrap_err().to_string()
    };
    let e = build(format!(r#"{{ type = "lwr", tables = {:?}, take_up = "oil_column" }}"#, dir.display().to_string()));
    assert!(e.contains("take_up") && e.contains("boom.json") && e.contains("oil column"), "{e}");
    // An oil column that no cylinder has is refused on reading, under either take-up.
    table["oil_column"] = serde_json::json!({
        "cap_area": 0.0286, "annulus_area": 0.0247, "dead_volume": 0.002, "bulk_modulus": -1.0e9, "friction": 5000.0,
        "cushion_length": 0.03, "cushion_speed": 0.05
    });
    std::fs::write(&boom, table.to_string()).unwrap();
    let e = build(format!(r#"{{ type = "lwr", tables = {:?} }}"#, dir.display().to_string()));
    assert!(e.contains("boom.json") && e.contains("`oil_column`") && e.contains("above 0"), "{e}");
    // So is a cushion whose groove passes nothing.
    table["oil_column"]["bulk_modulus"] = serde_json::json!(1.0e9);
    table["oil_column"]["cushion_speed"] = serde_json::json!(0.0);
    std::fs::write(&boom, table.to_string()).unwrap();
    let e = build(format!(r#"{{ type = "lwr", tables = {:?} }}"#, dir.display().to_string()));
    assert!(e.contains("boom.json") && e.contains("cushion speed finite and above 0"), "{e}");
    let e = build(
        r#"{ type = "lwr", tables = "tables/excavator_25t", take_up = "oil_column", stick_take_up_for_swing = 0.06 }"#
            .to_string(),
    );
    assert!(e.contains("stick_take_up_for_swing") && e.contains("\"lag\" only"), "{e}");
}

#[test]
fn the_learned_machine_replays_the_loading_cycles_near_the_dynamic_mode() {
    // The validation chapter's figures: the operator's three loading cycles, open loop, through
    // the learned model and through the dynamic mode (the testbed's stand-in), with the bucket
    // full throughout and with the load dumped at the truck (there the swing table seeing the
    // stick's spool come up as slowly as the stick itself is at speed strayed 9 %). The stick
    // strays least when its table's load holds the other links' accelerations: a bucket snapped
    // out to dump pulls on the stick that carries it (without them its share of the tip error was
    // 0.36 m, with them 0.13 m).
    use hexopt::commands::{CompareCommand, compare};
    for cycles in ["loading_cycles", "loading_cycles_dumping"] {
        let replay = compare(&CompareCommand {
            scenario: scenarios_dir().join("excavator_swing_dump.toml"),
            commands: vec![scenarios_dir().join(format!("commands/{cycles}.csv"))],
            models: vec![r#"{ type = "lwr", tables = "tables/excavator_25t" }"#.to_string()],
            reference: r#"{ type = "hydraulic", mode = "dynamic" }"#.to_string(),
            out: Some(temp_dir(&format!("replay-dynamic-{cycles}"))),
            overrides: Vec::new(),
            threads: 2,
        })
        .unwrap()
        .remove(0);
        assert!(
            replay.summary.mean_relative < 0.06,
            "{cycles}: mean tip error {:.1} % of the reach",
            100.0 * replay.summary.mean_relative
        );
        if cycles == "loading_cycles" {
            let stick = replay.summary.mean_share("stick").expect("the stick's share");
            assert!(stick < 0.2, "the stick's mean share of the tip error: {stick:.3} m");
        }
    }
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
        // The learned step works out its own loads (`needs_loads` is false).
        let (mut force, mut displacement) = (vec![0.0; 4], vec![0.0; 4]);
        let input = ActuatorStep { commands: &[0.011, 0.0, 0.0, 0.0], loads: None, linkage, dt: 0.02 };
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

/// The learned machine of `excavator_swing_dump` with a bucket payload of `payload` kg.
fn learned_machine(payload: f64) -> hexopt::core::simulate::Machine {
    machine_with(LEARNED, payload)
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
    format!(r#"machine.actuator={{ type = "lwr", tables = "tables/excavator_25t", stick_take_up_for_swing = {time} }}"#)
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

#[test]
fn a_learned_cylinder_whose_spool_is_closed_holds_whatever_its_pump_partner_does() {
    // The closed spool blocks the cylinder's ports: its table's fit, smoothed across the dead
    // band, must not creep it. The boom held while the bucket moves at full lever either way, the
    // bucket while the boom does, the stick while the swing does; empty and full. Under the lag
    // the trapped oil is stiff, and the cylinder does not move at all.
    for payload in [0.0, 2000.0] {
        let mut machine = learned_machine(payload);
        for pose in working_poses() {
            for (commands, held) in held_while_partner_moves() {
                let states = learned_steps(&mut machine, &pose, commands, 40);
                let drift = (states.last().unwrap().q[held] - pose[held]).abs();
                assert!(
                    drift == 0.0,
                    "pose {pose:?}, {payload} kg, spools {commands:?}: joint {held} moved {drift} rad"
                );
            }
        }
    }
}

#[test]
fn through_its_oil_column_a_closed_cylinder_gives_no_more_than_the_dynamic_modes_oil() {
    // The same motions through the oil columns: the cylinder whose spool is closed rides on the
    // oil it traps, and gives under its partner's pull (up to 4 degrees of a full bucket when the
    // lowering boom lands on its stop) about as far as the dynamic mode's oil gives: within twice
    // as far and half a degree (the learned boom lands on its stop at once, the dynamic mode's on
    // its cushion), never creeping on as a leaking column would.
    let oil = r#"machine.actuator={ type = "lwr", tables = "tables/excavator_25t", take_up = "oil_column" }"#;
    let dynamic = r#"machine.actuator={ type = "hydraulic", mode = "dynamic" }"#;
    let margin = 0.5f64.to_radians();
    for payload in [0.0, 2000.0] {
        let (mut learned, mut reference) = (machine_with(oil, payload), machine_with(dynamic, payload));
        for pose in working_poses().into_iter().step_by(2) {
            for (commands, held) in held_while_partner_moves() {
                let drift = |states: Vec<hexopt::core::MachineState>| {
                    states.iter().map(|s| (s.q[held] - pose[held]).abs()).fold(0.0, f64::max)
                };
                let (given, gives) = (
                    drift(learned_steps(&mut learned, &pose, commands, 40)),
                    drift(steps_from_rest(&mut reference, &pose, commands, 40)),
                );
                assert!(
                    given <= 2.0 * gives + margin,
                    "pose {pose:?}, {payload} kg, spools {commands:?}: joint {held} gave {:.2} deg, the dynamic mode's {:.2}",
                    given.to_degrees(),
                    gives.to_degrees()
                );
            }
        }
    }
}

#[test]
fn a_learned_cylinder_driven_to_its_stroke_end_is_slowed_by_its_cushion_and_still_gets_there() {
    // Each cylinder at full lever towards either stroke end, under both take-ups, from poses over
    // the working range: over the last of its travel the piston never runs faster than its
    // cushion's groove lets the oil out at the line relief's pressure, and the cushion still lets
    // it through to its end where the dynamic mode's piston gets there.
    use hexopt::core::traits::OilColumn;
    use hexopt::plugins::actuators::lwr::{Table, TableKind};
    let folder = scenarios_dir().join("tables/excavator_25t");
    let dynamic = r#"machine.actuator={ type = "hydraulic", mode = "dynamic" }"#;
    for payload in [0.0, 2000.0] {
        let mut reference = machine_with(dynamic, payload);
        let linkage = reference.linkage.clone();
        let travel = linkage.actuator_travel();
        for take_up in ["lag", "oil_column"] {
            let set = format!(
                r#"machine.actuator={{ type = "lwr", tables = "tables/excavator_25t", take_up = "{take_up}" }}"#
            );
            let mut learned = machine_with(&set, payload);
            for kind in TableKind::CYLINDERS {
                let j = kind.joint();
                let oil: OilColumn = Table::read(&kind.path_in(&folder), kind).unwrap().oil_column.unwrap();
                let [closed, stroke] = travel[j].unwrap();
                for pose in working_poses().into_iter().step_by(5) {
                    for lever in [0.011, -0.011] {
                        let mut commands = [0.0; 4];
                        commands[j] = lever;
                        let (mut length, mut dlength) = (vec![0.0; 4], vec![0.0; 4]);
                        let mut cushioned = 0;
                        // Each step's velocity against the cushion's bound where the step began.
                        let mut at_end = |states: &[hexopt::core::MachineState], check: bool| {
                            let mut before = pose.clone();
                            states
                                .iter()
                                .position(|s| {
                                    assert!(linkage.actuator_geometry(&before, &mut length, &mut dlength));
                                    let [least, greatest] = oil.cushioned_rates(length[j] - closed, stroke);
                                    assert!(linkage.actuator_geometry(&s.q, &mut length, &mut dlength));
                                    let rate = dlength[j] * s.qd[j];
                                    if check && (least.is_finite() || greatest.is_finite()) {
                                        cushioned += 1;
                                        assert!(
                                            rate >= least - 1e-3 * least.abs().min(1.0)
                                                && rate <= greatest + 1e-3 * greatest.min(1.0),
                                            "{take_up}, {payload} kg, {} at {:.1} deg, lever {lever}: the piston ran at \
                                             {rate:.3} m/s, its cushion lets [{least:.3}, {greatest:.3}] through",
                                            kind.name(),
                                            s.q[j].to_degrees()
                                        );
                                    }
                                    before.clone_from(&s.q);
                                    let extension = length[j] - closed;
                                    extension.min(stroke - extension) < 0.002
                                })
                                .unwrap_or(states.len())
                        };
                        let learned_end = at_end(&learned_steps(&mut learned, &pose, commands, 150), true);
                        let reference_end = at_end(&steps_from_rest(&mut reference, &pose, commands, 150), false);
                        assert!(
                            reference_end >= 100 || learned_end < 150,
                            "{take_up}, {payload} kg, {} from {pose:?}, lever {lever}: the dynamic mode's piston came \
                             within 2 mm of its end after {reference_end} steps, the learned one not in 150",
                            kind.name()
                        );
                        assert!(cushioned > 0 || learned_end == 150, "{}: never in a cushion", kind.name());
                    }
                }
            }
        }
    }
}

/// Spool commands with one cylinder's spool closed (inside the valve's 1 mm dead band) while the
/// joint sharing its pump moves at full lever either way, and that cylinder's joint: the boom
/// held while the bucket moves, the bucket while the boom does, the stick while the swing does.
fn held_while_partner_moves() -> Vec<([f64; 4], usize)> {
    let closed = 0.0004;
    [-0.011, 0.011]
        .into_iter()
        .flat_map(|lever| {
            [([0.0, closed, 0.0, lever], 1), ([0.0, lever, 0.0, -closed], 3), ([lever, 0.0, closed, 0.0], 2)]
        })
        .collect()
}

#[test]
fn the_learned_swing_gets_more_of_its_pump_while_the_stick_takes_up_its_flow() {
    // Both levers opened at once from rest: while the stick is still coming up to its speed it
    // draws less of pump 2's flow, the pump stays at a higher pressure and the swing accelerates
    // faster than once the stick runs at its steady velocity (the dynamic mode's behaviour at the
    // start of every return swing). Seen over the stick's own response time, the boost lasts
    // past the first steps.
    let mut machine = machine_with(&stick_take_up_for_swing(&format!("{:?}", stick_response_time())), 2000.0);
    for pose in working_poses().into_iter().step_by(5) {
        let states = learned_steps(&mut machine, &pose, [-0.011, 0.0, -0.009, 0.0], 40);
        let acceleration = |k: usize| (states[k + 1].qd[0] - states[k].qd[0]) / 0.02;
        let early = acceleration(1).abs();
        let late = acceleration(30).abs();
        assert!(early > late, "pose {pose:?}: swing acceleration {early} rad/s² at first, {late} later");
    }
}

#[test]
fn the_learned_swing_responds_the_same_turning_either_way() {
    // The swing circuit is the same both ways, so the swing table is odd in the swing's spool and
    // speed and the stick table even: mirrored motions are trained alongside the recorded ones.
    use hexopt::plugins::actuators::lwr::{Table, TableKind};
    let folder = scenarios_dir().join("tables/excavator_25t");
    for (kind, sign) in [(TableKind::Swing, -1.0), (TableKind::Stick, 1.0)] {
        let table = Table::read(&kind.path_in(&folder), kind).unwrap();
        let axes = &table.grid.axes;
        let n: Vec<usize> = axes.iter().map(|a| a.nodes).collect();
        for d in [0, 3] {
            assert!(
                (axes[d].node(0) + axes[d].node(n[d] - 1)).abs() < 1e-9,
                "{}: axis {d} is not symmetric",
                kind.name()
            );
        }
        let index = |i: [usize; 4]| ((i[0] * n[1] + i[1]) * n[2] + i[2]) * n[3] + i[3];
        let mut worst = 0.0f64;
        for i0 in 0..n[0] {
            for i1 in 0..n[1] {
                for i2 in 0..n[2] {
                    for i3 in 0..n[3] {
                        let here = f64::from(table.grid.values[index([i0, i1, i2, i3])]);
                        let mirror = f64::from(table.grid.values[index([n[0] - 1 - i0, i1, i2, n[3] - 1 - i3])]);
                        worst = worst.max((here - sign * mirror).abs());
                    }
                }
            }
        }
        assert!(worst < 1e-3 * table.output_rms, "{}: mirrored nodes differ by up to {worst}", kind.name());
    }
}

#[test]
fn over_other_loading_cycles_the_learned_machine_strays_little_more_than_its_teacher() {
    // Twenty sequences like the operator's, every lever's timing, duration and level drawn
    // afresh (the chapter's "Other cycles"): replayed open loop against the dynamic mode, the
    // learned model's median tip error is within a point and a half of the reach of its
    // steady-state teacher's, and under 6 %; and the steady state taking its cylinders up with
    // their pumps' pressure rising is nearer the dynamic mode than the default on every one.
    use hexopt::commands::{CompareCommand, compare, varied_loading_cycles};
    let dir = temp_dir("varied-cycles");
    let cycles = dir.join("cycles");
    std::fs::create_dir_all(&cycles).unwrap();
    for seed in 101..121 {
        std::fs::write(cycles.join(format!("cycles_{seed}.csv")), varied_loading_cycles(seed)).unwrap();
    }
    // The folder's twenty sequences in one comparison: each sequence's three models in order.
    let all = compare(&CompareCommand {
        scenario: scenarios_dir().join("excavator_swing_dump.toml"),
        commands: vec![cycles],
        models: vec![
            r#"{ type = "lwr", tables = "tables/excavator_25t" }"#.to_string(),
            r#"{ type = "hydraulic" }"#.to_string(),
            r#"{ type = "hydraulic", take_up = "stalled_pressure" }"#.to_string(),
        ],
        reference: r#"{ type = "hydraulic", mode = "dynamic" }"#.to_string(),
        out: Some(dir.join("compare")),
        overrides: Vec::new(),
        threads: 2,
    })
    .unwrap();
    assert_eq!(all.len(), 60);
    let (mut learned, mut teacher) = (Vec::new(), Vec::new());
    for (seed, models) in (101..121).zip(all.chunks(3)) {
        assert_eq!(models[0].summary.commands, format!("cycles_{seed}.csv"));
        learned.push(models[0].summary.mean_relative);
        teacher.push(models[1].summary.mean_relative);
        assert!(
            models[2].summary.mean_relative < models[1].summary.mean_relative,
            "cycles {seed}: rising pressure {:.2} %, steady pressure {:.2} % of the reach",
            100.0 * models[2].summary.mean_relative,
            100.0 * models[1].summary.mean_relative
        );
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        0.5 * (v[v.len() / 2 - 1] + v[v.len() / 2])
    };
    let (learned, teacher) = (median(&mut learned), median(&mut teacher));
    assert!(
        learned < 0.06 && learned - teacher < 0.015,
        "median tip error: learned {:.1} %, steady state {:.1} % of the reach",
        100.0 * learned,
        100.0 * teacher
    );
}

#[test]
fn each_lever_alone_moves_its_joint_about_as_far_through_the_learned_model_as_through_the_dynamic_mode() {
    // The chapter's elementary motions of one lever: through the learned model that joint moves
    // the way its lever says, within 15 % (and a degree) of the dynamic mode's travel, and the
    // others hold.
    use hexopt::commands::{CompareCommand, compare};
    let elementary = [
        ("swing", 0),
        ("swing_half_lever", 0),
        ("boom_up", 1),
        ("boom_down", 1),
        ("stick_out", 2),
        ("stick_out_half_lever", 2),
        ("stick_in", 2),
        ("bucket_dump", 3),
    ];
    let joints = ["swing", "boom", "stick", "bucket"];
    for (name, moved) in elementary {
        let out = temp_dir(&format!("elementary-{name}"));
        compare(&CompareCommand {
            scenario: scenarios_dir().join("excavator_swing_dump.toml"),
            commands: vec![scenarios_dir().join(format!("commands/elementary/{name}.csv"))],
            models: vec![r#"{ type = "lwr", tables = "tables/excavator_25t" }"#.to_string()],
            reference: r#"{ type = "hydraulic", mode = "dynamic" }"#.to_string(),
            out: Some(out.clone()),
            overrides: Vec::new(),
            threads: 2,
        })
        .unwrap();
        let csv = std::fs::read_to_string(out.join("comparison.csv")).unwrap();
        let travel = |column: String| {
            let values = csv_column(&csv, &column);
            values[values.len() - 1] - values[0]
        };
        let reference = travel(format!("{}_reference", joints[moved]));
        let learned = travel(format!("{}_model", joints[moved]));
        assert!(
            learned * reference > 0.0 && (learned - reference).abs() <= 0.15 * reference.abs() + 1.0,
            "{name}: the {} moved {learned:.1}° through the learned model, {reference:.1}° through the dynamic mode",
            joints[moved]
        );
        for (j, joint) in joints.iter().enumerate().filter(|(j, _)| *j != moved) {
            let held = travel(format!("{joint}_model"));
            assert!(held.abs() < 0.5, "{name}: the {joint} (joint {j}) moved {held:.2}° with its lever closed");
        }
    }
}

#[test]
fn the_swing_sees_the_sticks_spool_come_up_as_fast_as_the_scenario_says() {
    // `stick_take_up_for_swing` is the time with which the swing table sees the stick's spool
    // come up. Unset, it is the default's: given as that time, the rollout is the same to the
    // bit, and given as the stick table's own response time, it is another rollout.
    use hexopt::plugins::actuators::lwr::DEFAULT_STICK_TAKE_UP_FOR_SWING;
    let stick = stick_response_time();
    let rollout = |actuator: &str| {
        let path = scenarios_dir().join("excavator_swing_dump.toml");
        let scenario = hexopt::load_scenario_with(&path, &[Override::parse(actuator).unwrap()]).unwrap();
        scenario.evaluator().unwrap().rollout(None).unwrap().clone()
    };
    let default = rollout(LEARNED);
    let same = rollout(&stick_take_up_for_swing(&format!("{DEFAULT_STICK_TAKE_UP_FOR_SWING:?}")));
    assert!(default.q == same.q && default.force == same.force, "the default's own time changed the rollout");
    let own = rollout(&stick_take_up_for_swing(&format!("{stick:?}")));
    assert!(default.q != own.q, "the stick's own time {stick} s gave the default's rollout");
    // Seen as commanded, the stick opened with the swing from rest draws its steady share of
    // pump 2 at once, and the swing, left less of the pump, accelerates less than while the stick
    // takes it up over its own response time: the swing's speed after 0.1 s falls at most poses (the table's torque need not
    // fall with the stick's spool everywhere: with the stick drawn in to −125° and the bucket at
    // 0° the taken-up spool's is the lower). The stick's own first step is the same either way:
    // the setting is only what the swing table sees.
    let mut commanded = machine_with(&stick_take_up_for_swing("0.0"), 2000.0);
    let mut taken_up = machine_with(&stick_take_up_for_swing(&format!("{stick:?}")), 2000.0);
    let poses: Vec<Vec<f64>> = working_poses().into_iter().step_by(5).collect();
    let mut slower = 0;
    for pose in &poses {
        let a = learned_steps(&mut commanded, pose, [-0.011, 0.0, -0.009, 0.0], 5);
        let b = learned_steps(&mut taken_up, pose, [-0.011, 0.0, -0.009, 0.0], 5);
        slower += usize::from(a[4].qd[0].abs() < b[4].qd[0].abs());
        assert!(a[0].qd[2] == b[0].qd[2], "pose {pose:?}: the stick's first step moved with the setting");
    }
    assert!(4 * slower >= 3 * poses.len(), "the swing slower as commanded at {slower} of {} poses", poses.len());
}

#[test]
fn a_stick_take_up_for_swing_outside_0_to_10_s_is_refused_naming_the_key() {
    let path = scenarios_dir().join("excavator_swing_dump.toml");
    for bad in ["-0.1", "10.5", "nan", "inf"] {
        let set = stick_take_up_for_swing(bad);
        let error =
            hexopt::load_scenario_with(&path, &[Override::parse(&set).unwrap()]).err().expect("refused").to_string();
        for part in ["excavator_swing_dump.toml", "`machine.actuator.stick_take_up_for_swing`", "must lie in [0, 10]"] {
            assert!(error.contains(part), "{bad}: `{part}` missing from: {error}");
        }
    }
}
