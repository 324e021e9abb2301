//! The learned machine on whole tasks and recorded sequences: the excavator tasks, optimized
//! motions replayed through the dynamic mode, `hexopt compare` over the loading cycles, and each
//! lever alone.

use hexopt::core::scenario::Override;

use crate::hydraulics::LEARNED;
use crate::support::{against_the_dynamic_mode, csv_column, report_in, scenarios_dir, shipped_with, temp_dir};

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

/// The swing-to-dump motion optimized through the learned model at seeds 1 to 4, each replayed
/// through the dynamic mode (sorted), with the initial motion and the direct command replayed
/// the same way, s.
fn optimized_and_replayed_in_the_dynamic_mode() -> (Vec<f64>, f64, f64) {
    use hexopt::core::optimize::History;
    use hexopt::core::run::{RunOptions, optimize};
    let learned = shipped_with("excavator_swing_dump", &[LEARNED]);
    let reference =
        shipped_with("excavator_swing_dump", &[r#"machine.actuator={ type = "hydraulic", mode = "dynamic" }"#]);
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
    replayed.sort_by(f64::total_cmp);
    (replayed, initial.unwrap(), evaluator.evaluate_direct().time_s)
}

#[test]
fn motions_optimized_through_the_learned_model_are_still_better_replayed_through_the_dynamic_mode() {
    // The scenario as shipped: its servos release their integrals within half a degree of the
    // goal, so the spools close there instead of holding the valves' metering edges, and no
    // optimized motion's arm rings on its oil at the dump pose for seconds (with the servos
    // holding them, six seeds of eight came to rest later than the unoptimized motion).
    // Every seed's motion beats the unoptimized one there, and the median the direct command.
    let (replayed, initial, direct) = optimized_and_replayed_in_the_dynamic_mode();
    let median = 0.5 * (replayed[1] + replayed[2]);
    assert!(
        replayed[3] < initial && median < direct,
        "through the dynamic mode: optimized {replayed:?} s (median {median}), initial {initial} s, direct {direct} s"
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
    // Of two sequences the median is their mean too.
    assert!((over[0].median_relative - 0.5 * (a + b)).abs() < 1e-15, "{over:?}");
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
fn the_learned_machine_replays_the_loading_cycles_near_the_dynamic_mode() {
    // The validation chapter's figures: the operator's three loading cycles, open loop, through
    // the learned model and through the dynamic mode (the testbed's stand-in), with the bucket
    // full throughout and with the load dumped at the truck (there the swing table seeing the
    // stick's spool come up as slowly as the stick itself is at speed strayed 9 %). The stick
    // strays least when its table's load holds the other links' accelerations: a bucket snapped
    // out to dump pulls on the stick that carries it (without them its share of the tip error was
    // 0.36 m, with them 0.13 m).
    use hexopt::commands::compare;
    for cycles in ["loading_cycles", "loading_cycles_dumping"] {
        let replay = compare(&against_the_dynamic_mode(
            &format!("{cycles}.csv"),
            &[r#"{ type = "lwr", tables = "tables/excavator_25t" }"#],
            temp_dir(&format!("replay-dynamic-{cycles}")),
        ))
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
fn through_their_oil_columns_the_learned_cylinders_replay_the_loading_cycles_within_3_percent() {
    // The cylinders' oil columns, the default take-up, carry what the lag cannot: a full bucket
    // curled in from the dump pulls on the stick's oil, whose give holds the bucket back as the
    // dynamic mode's does. On both cycles the shipped model's replay comes within the target, 3 %
    // of the reach, nearer the dynamic mode than the lag's, and the bucket's share of the tip error
    // falls to under half the lag's.
    use hexopt::commands::compare;
    for cycles in ["loading_cycles", "loading_cycles_dumping"] {
        let models = [
            r#"{ type = "lwr", tables = "tables/excavator_25t", take_up = "lag" }"#,
            r#"{ type = "lwr", tables = "tables/excavator_25t" }"#,
        ];
        let out = temp_dir(&format!("replay-oil-column-{cycles}"));
        let replays = compare(&against_the_dynamic_mode(&format!("{cycles}.csv"), &models, out)).unwrap();
        let [lag, oil] = [&replays[0].summary, &replays[1].summary];
        assert!(
            oil.mean_relative < lag.mean_relative && oil.mean_relative < 0.03,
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
    use hexopt::commands::compare;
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
        let learned = [r#"{ type = "lwr", tables = "tables/excavator_25t" }"#];
        compare(&against_the_dynamic_mode(&format!("elementary/{name}.csv"), &learned, out.clone())).unwrap();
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
