//! The command-line contract (the README's and the book's), through the real binary.

use std::io::Write;
use std::process::{Command, Stdio};

use super::support::{csv_column, report_in, scenarios_dir, shipped, temp_dir};

fn hexopt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hexopt"))
}

/// What `command` printed, having checked that it succeeded.
fn stdout_of(command: &mut Command) -> String {
    let out = command.output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn default_scenario() -> std::path::PathBuf {
    scenarios_dir().join("two_joint_swing.toml")
}

/// `hexopt eval` (with `flags`) of the default scenario, every stream piped.
fn spawn_eval(flags: &[&str]) -> std::process::Child {
    hexopt()
        .arg("eval")
        .args(flags)
        .arg(default_scenario())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// `hexopt eval` of the default scenario fed `input`, to its end.
fn eval_output(flags: &[&str], input: &str) -> std::process::Output {
    let mut child = spawn_eval(flags);
    child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    child.wait_with_output().unwrap()
}

/// `hexopt simulate SCENARIO ARGS... --out DIR`, which must succeed; its standard output.
fn simulate_into(dir: &std::path::Path, scenario: &std::path::Path, args: &[&std::ffi::OsStr]) -> String {
    let out = hexopt().arg("simulate").arg(scenario).args(args).arg("--out").arg(dir).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// `hexopt run` of the default scenario at `seed` and `budget` into `dir`, quietly.
fn run_default(seed: u64, budget: usize, dir: &std::path::Path) -> std::process::Output {
    let (seed, budget) = (seed.to_string(), budget.to_string());
    let scenario = default_scenario();
    let args = ["run", scenario.to_str().unwrap(), "--seed", &seed, "--budget", &budget, "--quiet", "--out"];
    hexopt().args(args).arg(dir).output().unwrap()
}

#[test]
fn an_annealing_run_draws_its_cooling_curve() {
    let dir = temp_dir("cooling");
    let scenario = scenarios_dir().join("two_joint_swing_annealing.toml");
    let args = ["run", scenario.to_str().unwrap(), "--budget", "600", "--quiet", "--out"];
    assert!(hexopt().args(args).arg(&dir).output().unwrap().status.success());
    assert!(dir.join("cooling_curve.svg").metadata().is_ok_and(|m| m.len() > 0), "no cooling curve");
}

#[test]
fn run_writes_every_result_file() {
    let dir = temp_dir("run");
    assert!(run_default(1, 600, &dir).status.success());
    // The toy model has no spools, pumps or engine, so it has no actuator or machine plot; CMA-ES
    // has no temperature, so no cooling curve.
    let conditional = [hexopt::commands::CHECKPOINT, "actuators.svg", "machine.svg", "cooling_curve.svg"];
    for file in hexopt::commands::OUTPUT_FILES.iter().filter(|f| !conditional.contains(f)) {
        let path = dir.join(file);
        assert!(path.metadata().is_ok_and(|m| m.len() > 0), "{file} missing");
    }
    assert!(!dir.join("machine.svg").exists(), "a model without pumps gets no machine plot");
    assert!(!dir.join("actuators.svg").exists(), "a model without spools gets no actuator plot");
    assert!(!dir.join("cooling_curve.svg").exists(), "an optimizer without a temperature gets no cooling curve");
    assert!(!dir.join(hexopt::commands::CHECKPOINT).exists(), "a finished run removes its checkpoint");
    let result: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("result.json")).unwrap()).unwrap();
    for key in ["scenario", "optimizer", "seed", "evaluations", "wall_s", "initial", "best", "direct", "history"] {
        assert!(result.get(key).is_some(), "result.json lacks `{key}`");
    }
    for record in ["initial", "best", "direct"] {
        for key in ["cost", "time_s", "reached", "vector", "terms"] {
            assert!(result[record].get(key).is_some(), "result.json `{record}` lacks `{key}`");
        }
    }
    assert_eq!(result["seed"], 1);
    assert!(result["evaluations"].as_u64().unwrap() <= 600);
    let svg = std::fs::read_to_string(dir.join("joint_paths.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("swing"), "the plot has its labels");
}

#[test]
fn trajectory_csv_has_the_documented_columns() {
    let dir = temp_dir("simulate");
    simulate_into(&dir, &default_scenario(), &[]);
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), "t,swing,swing_vel,swing_cmd,stick,stick_vel,stick_cmd,tip_x,tip_y,tip_z");
    let first: Vec<f64> = lines.next().unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(first.len(), 10);
    assert_eq!((first[0], first[1], first[4]), (0.0, 0.0, -90.0), "starts at the task's start, in degrees");
    assert!(dir.join("trajectory.svg").exists());
}

#[test]
fn simulate_writes_a_report_that_draws_the_trajectory_it_wrote() {
    let dir = temp_dir("simulate-report");
    let cycles = scenarios_dir().join("commands/loading_cycles.csv");
    let printed = simulate_into(
        &dir,
        &scenarios_dir().join("excavator_swing_dump.toml"),
        &["--commands".as_ref(), cycles.as_ref()],
    );
    let drawn = report_in(&dir);
    assert_eq!(drawn.names, ["replay"]);
    assert!(drawn.labels[0].starts_with("recorded commands"), "{:?}", drawn.labels);
    // Every frame's tip where trajectory.csv has it, to the millimetre the page rounds to, and
    // the frames to the rollout's end.
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let (t, x, y, z) =
        (csv_column(&csv, "t"), csv_column(&csv, "tip_x"), csv_column(&csv, "tip_y"), csv_column(&csv, "tip_z"));
    for (k, at) in drawn.t.iter().enumerate() {
        let row = t.iter().position(|s| (s - at).abs() < 1e-3).unwrap_or_else(|| panic!("no row at {at} s"));
        let tip = drawn.tips[0][k];
        for (drawn, written) in tip.iter().zip([x[row], y[row], z[row]]) {
            assert!((drawn - written).abs() <= 6e-4, "at {at} s the page draws the tip at {tip:?}");
        }
    }
    assert!((drawn.t[drawn.t.len() - 1] - t[t.len() - 1]).abs() < 1e-3);
    // The summary's row is the printed evaluation's.
    let cost = printed.split("cost ").nth(1).and_then(|r| r.split(',').next()).unwrap();
    assert!(drawn.summary.contains("<tr data-motion=\"replay\"><td>recorded commands</td>"));
    assert!(drawn.summary.contains(&format!("<td>{cost}</td>")), "the summary lacks the cost {cost}");
    let page = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(page.contains("Spool commands, joint velocities and cylinder lengths"), "the report shows the spools");
    // A model without spools simulated into the same folder: the earlier plot of spools goes, and
    // the new report does not show it.
    simulate_into(&dir, &default_scenario(), &[]);
    assert!(!dir.join("actuators.svg").exists(), "the earlier simulation's plot of spools is left");
    let page = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(!page.contains("Spool commands, joint velocities and cylinder lengths"));
    assert_eq!(report_in(&dir).names, ["initial"]);
}

#[test]
fn eval_answers_each_line_in_order_with_the_libraries_cost() {
    let vectors: Vec<[f64; 2]> = (0..50).map(|i| [(f64::from(i) * 0.37) % 1.0, (f64::from(i) * 0.11) % 1.0]).collect();
    let input: String =
        vectors.iter().fold(String::new(), |s, v| s + &format!("{} {}\n", v[0], v[1])).replace("0.5 ", "0.5, ");
    let mut evaluator = shipped("two_joint_swing").evaluator().unwrap();
    // One thread, or three sharing the lines that wait together: the same answers, in order.
    for flags in [&[][..], &["--threads", "3"][..]] {
        let out = eval_output(flags, &input);
        assert!(out.status.success());
        let costs: Vec<f64> = String::from_utf8(out.stdout).unwrap().lines().map(|l| l.parse().unwrap()).collect();
        assert_eq!(costs.len(), vectors.len());
        for (cost, v) in costs.iter().zip(&vectors) {
            assert_eq!(cost.to_bits(), evaluator.cost(v).to_bits(), "{flags:?}");
        }
    }
}

#[test]
fn eval_with_threads_answers_a_driver_that_waits_for_each_answer() {
    let mut child = spawn_eval(&["--threads", "2"]);
    let mut stdin = child.stdin.take().unwrap();
    let mut stdout = std::io::BufReader::new(child.stdout.take().unwrap());
    let mut evaluator = shipped("two_joint_swing").evaluator().unwrap();
    for i in 0..5 {
        let v = [0.1 * f64::from(i), 0.3];
        writeln!(stdin, "{} {}", v[0], v[1]).unwrap();
        stdin.flush().unwrap();
        let mut line = String::new();
        std::io::BufRead::read_line(&mut stdout, &mut line).unwrap();
        assert_eq!(line.trim().parse::<f64>().unwrap().to_bits(), evaluator.cost(&v).to_bits());
    }
    drop(stdin);
    assert!(child.wait().unwrap().success());
}

#[test]
fn eval_json_writes_each_term() {
    let out = eval_output(&["--json"], "0.1,0.0\n");
    let line: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(line["terms"]["time"].as_f64().unwrap() > 0.0);
    assert_eq!(line["terms"]["kinematic_limit"].as_f64(), Some(0.0));
}

#[test]
fn eval_rejects_a_bad_line_naming_it() {
    for (input, says) in [
        ("0.5 0.5\n0.5\n", "line 2: expected 2 numbers"),
        ("0.5 x\n", "line 1: `x` is not a number"),
        ("0.5 1.5\n", "outside the unit box"),
    ] {
        for flags in [&[][..], &["--threads", "2"][..]] {
            let out = eval_output(flags, input);
            assert!(!out.status.success());
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert!(stderr.contains(says), "{flags:?}: {stderr}");
        }
    }
}

#[test]
fn validate_accepts_the_shipped_scenarios_and_rejects_a_broken_one() {
    let out = hexopt().arg("validate").args(super::support::shipped_scenarios()).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // Side by side on two threads: the same lines in the files' order.
    let two = hexopt().args(["validate", "--threads", "2"]).args(super::support::shipped_scenarios()).output().unwrap();
    assert!(two.status.success() && two.stdout == out.stdout, "{}", String::from_utf8_lossy(&two.stdout));
    let dir = temp_dir("validate");
    let broken = dir.join("broken.toml");
    std::fs::write(&broken, std::fs::read_to_string(default_scenario()).unwrap().replace("knots = 1", "knots = -1"))
        .unwrap();
    let out = hexopt().arg("validate").arg(&broken).output().unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("broken.toml") && stderr.contains("search.knots"), "{stderr}");
}

#[test]
fn plugins_lists_every_plugin_and_shows_an_example() {
    let out = hexopt().arg("plugins").output().unwrap();
    let listing = String::from_utf8(out.stdout).unwrap();
    hexopt::plugins::link();
    for d in hexopt::core::registry::plugins() {
        assert!(listing.contains(d.name) && listing.contains(d.summary), "{}", d.name);
    }
    let out = hexopt().args(["plugins", "annealing"]).output().unwrap();
    assert!(String::from_utf8(out.stdout).unwrap().contains("cooling = 0.7"));
    let out = hexopt().args(["plugins", "anealing"]).output().unwrap();
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("annealing"));
}

#[test]
fn dynamics_prints_the_documented_json_in_si_units() {
    let scenario = scenarios_dir().join("excavator_swing_dump.toml");
    let out = hexopt()
        .arg("dynamics")
        .arg(&scenario)
        .args(["--q", "10,20,-80,30", "--qd", "5,0,0,0", "--qdd", "0,10,0,0"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "joints",
        "mass_matrix",
        "bias",
        "gravity",
        "tau",
        "actuator_length",
        "actuator_dlength_dtheta",
        "actuator_force",
        "tip",
    ] {
        assert!(r.get(key).is_some(), "missing `{key}`");
    }
    let v = |key: &str, i: usize| r[key][i].as_f64().unwrap();
    // τ = M·q̈ + bias with q̈ = 10°/s² on the boom only.
    for i in 0..4 {
        let expected = r["mass_matrix"][i][1].as_f64().unwrap() * 10f64.to_radians() + v("bias", i);
        assert!((v("tau", i) - expected).abs() < 1e-6 * expected.abs().max(1.0));
        assert!(
            (v("actuator_force", i) - v("tau", i) / v("actuator_dlength_dtheta", i)).abs()
                < 1e-6 * v("actuator_force", i).abs().max(1.0)
        );
    }
    // The stick cylinder at −80° is 2.969 m long with dL/dθ = −0.943 m/rad (data sheet).
    assert!((v("actuator_length", 2) - 2.969).abs() < 1e-3 && (v("actuator_dlength_dtheta", 2) + 0.943).abs() < 1e-3);
    assert_eq!(r["joints"][0], "swing");
}

#[test]
fn dynamics_and_bound_refuse_models_that_lack_them_naming_the_model() {
    let out = hexopt().arg("dynamics").arg(default_scenario()).args(["--q", "0,-90"]).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("linkage `two_joint_arm` has no dynamics"));
    let out = hexopt()
        .arg("dynamics")
        .arg(scenarios_dir().join("excavator_swing_dump.toml"))
        .args(["--q", "0,-90"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("expected 4 values (swing, boom, stick, bucket), got 2"));
    let out = hexopt().arg("bound").arg(scenarios_dir().join("excavator_swing_dump.toml")).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("`hydraulic` has no time-optimal limit"));
}

#[test]
fn overrides_change_a_run_and_bad_ones_are_refused() {
    let dir = temp_dir("set");
    let status = hexopt()
        .args([
            "run",
            default_scenario().to_str().unwrap(),
            "--quiet",
            "--budget",
            "200",
            "--set",
            "search.knots=3",
            "--out",
        ])
        .arg(&dir)
        .status()
        .unwrap();
    assert!(status.success());
    let result: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("result.json")).unwrap()).unwrap();
    assert_eq!(result["coordinates"].as_array().unwrap().len(), 6);
    let resolved = std::fs::read_to_string(dir.join("scenario.resolved.toml")).unwrap();
    assert!(resolved.contains("knots = 3"), "the override is recorded");
    let out = hexopt()
        .args(["validate", default_scenario().to_str().unwrap(), "--set", "search.knots=zero"])
        .output()
        .unwrap();
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("not a TOML value"));
}

#[test]
fn the_budget_is_a_hard_limit_even_below_the_initial_simplex() {
    // Five knots: a 10-dimensional simplex needs 11 evaluations before its first step.
    let scenario = scenarios_dir().join("two_joint_swing_simplex.toml");
    for budget in [0u64, 1, 4] {
        let dir = temp_dir(&format!("budget-{budget}"));
        let out = hexopt()
            .args(["run", scenario.to_str().unwrap(), "--set", "search.knots=5", "--quiet", "--budget"])
            .arg(budget.to_string())
            .arg("--out")
            .arg(&dir)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let result: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("result.json")).unwrap()).unwrap();
        assert!(result["evaluations"].as_u64().unwrap() <= budget, "budget {budget}: {}", result["evaluations"]);
        assert_eq!(result["budget"], budget);
    }
}

/// result.json without its wall-clock field.
fn result_without_wall_clock(dir: &std::path::Path) -> serde_json::Value {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("result.json")).unwrap()).unwrap();
    v.as_object_mut().unwrap().remove("wall_s");
    v
}

#[test]
fn rerunning_the_resolved_scenario_repeats_the_run_with_its_command_line_overrides() {
    let first = temp_dir("resolved-first");
    let out = run_default(3, 700, &first);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let resolved: toml::Table = std::fs::read_to_string(first.join("scenario.resolved.toml")).unwrap().parse().unwrap();
    assert_eq!(resolved["seed"].as_integer(), Some(3));
    assert_eq!(resolved["budget"].as_integer(), Some(700));
    let again = temp_dir("resolved-again");
    let out = hexopt()
        .arg("run")
        .arg(first.join("scenario.resolved.toml"))
        .args(["--quiet", "--out"])
        .arg(&again)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(result_without_wall_clock(&first), result_without_wall_clock(&again));
}

#[test]
fn a_scenario_name_is_an_identifier_never_a_path() {
    let text = std::fs::read_to_string(default_scenario()).unwrap();
    for name in ["../../escaped", "/tmp/absolute", "a/b", ".hidden", ""] {
        let broken = text.replacen("name = \"two_joint_swing\"", &format!("name = \"{name}\""), 1);
        let dir = temp_dir("bad-name");
        let path = dir.join("scenario.toml");
        std::fs::write(&path, broken).unwrap();
        let out = hexopt()
            .args(["run", path.to_str().unwrap(), "--quiet", "--budget", "5"])
            .current_dir(&dir)
            .output()
            .unwrap();
        if name.is_empty() {
            // An empty name falls back to the file stem.
            assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
            continue;
        }
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && stderr.contains("at `name`"), "{name}: {stderr}");
        assert!(!dir.join("escaped").exists() && !std::path::Path::new("/tmp/absolute").exists());
    }
}

#[test]
fn an_unwritable_output_folder_is_refused_before_any_work() {
    // A folder that exists and that no one, root included, may write into.
    let out = hexopt()
        .args(["run", default_scenario().to_str().unwrap(), "--quiet", "--out", "/proc/self"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && stderr.contains("/proc/self"), "{stderr}");
    assert!(!stderr.contains("result.json"), "refused before the run, not when writing its results: {stderr}");
}

#[test]
fn dynamics_and_draw_refuse_non_finite_values_and_poses_outside_the_joint_limits() {
    let excavator = scenarios_dir().join("excavator_swing_dump.toml");
    let cases: [(&str, &[&str], &str); 5] = [
        ("dynamics", &["--q", "NaN,0,-90,30"], "--q"),
        ("dynamics", &["--q", "0,80,-90,30"], "boom"),
        ("dynamics", &["--q", "0,0,-90,30", "--qd", "inf,0,0,0"], "--qd"),
        ("draw", &["--pose", "0,0,-300,30"], "stick"),
        ("draw", &["--pose", "0,0,-90,1e400"], "bucket"),
    ];
    for (command, args, names) in cases {
        let mut run = hexopt();
        run.arg(command).arg(&excavator).args(args);
        if command == "draw" {
            run.arg("--out").arg(temp_dir("refuse-pose").join("arm.svg"));
        }
        let out = run.output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{command} {args:?} was accepted: {}", String::from_utf8_lossy(&out.stdout));
        assert!(stderr.contains(names), "{command} {args:?}: {stderr}");
    }
}

/// Runs `command`, sends it SIGINT (Ctrl-C) after `delay_ms`, and waits for it to end.
fn interrupted(command: &mut Command, delay_ms: u64) -> std::process::ExitStatus {
    let mut child = command.stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
    std::thread::sleep(std::time::Duration::from_millis(delay_ms));
    let _ = Command::new("kill").args(["-INT", &child.id().to_string()]).status();
    child.wait().unwrap()
}

#[test]
fn an_interrupted_run_leaves_a_complete_result_and_resumes_to_the_uninterrupted_one() {
    let scenario = scenarios_dir().join("two_joint_swing_spatial.toml");
    let args = ["--seed", "2", "--budget", "8000", "--quiet"];
    let whole = temp_dir("interrupt-whole");
    assert!(hexopt().arg("run").arg(&scenario).args(args).arg("--out").arg(&whole).status().unwrap().success());
    let expected = result_without_wall_clock(&whole);
    for (i, delay_ms) in [30u64, 150, 400].into_iter().enumerate() {
        let dir = temp_dir(&format!("interrupt-{i}"));
        let status = interrupted(hexopt().arg("run").arg(&scenario).args(args).arg("--out").arg(&dir), delay_ms);
        // A complete, valid result directory, or none.
        if dir.join("result.json").exists() {
            let result = result_without_wall_clock(&dir);
            for file in ["best.csv", "initial.csv", "direct.csv", "scenario.resolved.toml", "joint_paths.svg"] {
                assert!(dir.join(file).metadata().unwrap().len() > 0, "after {delay_ms} ms: {file} missing");
            }
            if result["termination"] != "interrupted" {
                assert!(status.success(), "it finished before the interrupt");
                assert_eq!(result, expected);
                continue;
            }
            assert_eq!(status.code(), Some(130), "after {delay_ms} ms");
        }
        let started = dir.join("scenario.resolved.toml").exists() && dir.join(hexopt::commands::CHECKPOINT).exists();
        let out = hexopt().args(["run", "--quiet", "--resume"]).arg(&dir).output().unwrap();
        if !started {
            // Interrupted before the run had started: nothing to resume, and the error says which
            // file is missing.
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert!(
                !out.status.success() && (stderr.contains("checkpoint") || stderr.contains("resolved")),
                "{stderr}"
            );
            continue;
        }
        assert!(out.status.success(), "after {delay_ms} ms: {}", String::from_utf8_lossy(&out.stderr));
        assert_eq!(result_without_wall_clock(&dir), expected, "after {delay_ms} ms");
        assert!(!dir.join(hexopt::commands::CHECKPOINT).exists(), "a finished run keeps no checkpoint");
    }
}

#[test]
fn messages_blame_the_right_place_in_a_user_s_words() {
    let scenario = default_scenario();
    let stderr = |args: &[&str]| {
        let out = hexopt().args(args).output().unwrap();
        assert!(!out.status.success(), "{args:?} was accepted");
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let path = scenario.to_str().unwrap();
    let e = stderr(&["bound", path, "--resolution", "0"]);
    assert!(e.contains("--resolution") && !e.contains("machine.actuator"), "{e}");
    // The teacher's motions are the analytic model's: logs have none to set.
    let e = stderr(&["train", path, "--out", "unused", "--from-log", "a.csv", "--motions", "4"]);
    assert!(e.contains("--motions") && e.contains("--from-log"), "{e}");
    // An override's error shows no snippet of a file the user never wrote.
    let e = stderr(&["validate", path, "--set", "nosuch.key=1"]);
    assert!(e.contains("at `nosuch`") && !e.contains(" | "), "{e}");
    // Serde's Rust type names are not the user's words.
    for (set, key) in [("machine=3", "machine"), ("budget=-3", "budget")] {
        let e = stderr(&["validate", path, "--set", set]);
        assert!(e.contains(&format!("at `{key}`")), "{e}");
        assert!(!e.contains("struct") && !e.contains("usize") && !e.contains("MachineSection"), "{e}");
    }
    // A misspelt key inside a plugin's table is not shown at the table's header.
    let dir = temp_dir("inner-key");
    let file = dir.join("scenario.toml");
    let annealing = scenarios_dir().join("two_joint_swing_annealing.toml");
    std::fs::write(&file, std::fs::read_to_string(annealing).unwrap().replacen("polish = true", "polsh = true", 1))
        .unwrap();
    let e = stderr(&["validate", file.to_str().unwrap()]);
    assert!(e.contains("at `optimizer.inner.polsh`") && !e.contains("[optimizer]"), "{e}");
}

#[test]
fn eval_skips_blank_lines_refuses_empty_values_and_stops_quietly_when_its_reader_does() {
    let run = |input: &str| eval_output(&[], input);
    let out = run("0.13 0.0\n\n   \n0.13,0.0\n");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 2);
    let out = run(",,0.5,0.5\n");
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("empty value"));
    // A reader that closes early (`| head -1`): no error, no "Broken pipe".
    let mut child = spawn_eval(&[]);
    let mut stdin = child.stdin.take().unwrap();
    let mut stdout = child.stdout.take().unwrap();
    let mut first = [0u8; 4];
    stdin.write_all(b"0.13 0.0\n").unwrap();
    std::io::Read::read_exact(&mut stdout, &mut first).unwrap();
    drop(stdout);
    for _ in 0..200 {
        if stdin.write_all(b"0.13 0.0\n").is_err() {
            break;
        }
    }
    drop(stdin);
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && !stderr.contains("Broken pipe"), "{stderr}");
}

/// knot_study.csv without its wall-clock column.
fn study_rows(dir: &std::path::Path) -> Vec<String> {
    let csv = std::fs::read_to_string(dir.join("knot_study.csv")).unwrap();
    csv.lines()
        .map(|l| l.split(',').enumerate().filter(|(i, _)| *i != 6).map(|(_, f)| f).collect::<Vec<_>>().join(","))
        .collect()
}

#[test]
fn an_interrupted_study_keeps_its_finished_rows_and_resumes_to_the_whole_study() {
    let scenario = default_scenario();
    let args = ["--from", "1", "--to", "4", "--seed", "1", "--budget", "2500"];
    let whole = temp_dir("study-whole");
    let status = hexopt().args(["study", "knots"]).arg(&scenario).args(args).arg("--out").arg(&whole).output().unwrap();
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
    let expected = study_rows(&whole);
    assert_eq!(expected.len(), 5);
    for (i, delay_ms) in [120u64, 400].into_iter().enumerate() {
        let dir = temp_dir(&format!("study-cut-{i}"));
        interrupted(hexopt().args(["study", "knots"]).arg(&scenario).args(args).arg("--out").arg(&dir), delay_ms);
        if !dir.join(hexopt::commands::STUDY_CHECKPOINT).exists() {
            continue; // interrupted before its first row, or after its last
        }
        let out = hexopt()
            .args(["study", "knots"])
            .arg(&scenario)
            .args(args)
            .arg("--out")
            .arg(&dir)
            .arg("--resume")
            .output()
            .unwrap();
        assert!(out.status.success(), "after {delay_ms} ms: {}", String::from_utf8_lossy(&out.stderr));
        assert_eq!(study_rows(&dir), expected, "after {delay_ms} ms");
        assert!(!dir.join(hexopt::commands::STUDY_CHECKPOINT).exists());
    }
}

#[test]
fn a_recorded_spool_sequence_replays_the_motion_it_was_recorded_from() {
    let scenario = scenarios_dir().join("coupling_swing_stick.toml");
    let (original, replayed) = (temp_dir("replay-orig"), temp_dir("replay-again"));
    simulate_into(&original, &scenario, &["--direct".as_ref()]);
    let recorded = original.join("trajectory.csv");
    simulate_into(&replayed, &scenario, &["--commands".as_ref(), recorded.as_ref()]);
    let rows = |dir: &std::path::Path| -> Vec<Vec<f64>> {
        let text = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let columns: Vec<usize> =
            ["swing", "boom", "stick", "bucket"].iter().map(|c| header.iter().position(|h| h == c).unwrap()).collect();
        lines
            .map(|l| {
                let f: Vec<f64> = l.split(',').map(|v| v.parse().unwrap()).collect();
                columns.iter().map(|&c| f[c]).collect()
            })
            .collect()
    };
    let (a, b) = (rows(&original), rows(&replayed));
    assert_eq!(a.len(), b.len());
    // Open loop, from spools recorded to 10⁻⁴ mm: the same motion to within 10⁻³ °.
    let worst = a.iter().zip(&b).flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs())).fold(0.0, f64::max);
    assert!(worst < 1e-3, "{worst}°");
    // A file without a joint's spool column is refused, naming the file and the column.
    let broken = temp_dir("replay-broken").join("commands.csv");
    std::fs::write(&broken, "t,swing_spool\n0,11\n").unwrap();
    let out = hexopt().arg("simulate").arg(&scenario).arg("--commands").arg(&broken).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && stderr.contains("commands.csv") && stderr.contains("`boom_spool`"), "{stderr}");
}

#[test]
fn a_replay_runs_to_its_command_files_last_time_unless_the_horizon_is_set() {
    // The shipped loading cycles run 34.5 s; the swing-to-dump scenario's horizon is 30 s. The
    // replay plays the whole file (and the settle time after it), and a horizon given with
    // --set still cuts it short.
    let scenario = scenarios_dir().join("excavator_swing_dump.toml");
    let recorded = scenarios_dir().join("commands").join("loading_cycles.csv");
    let last_t = |dir: &std::path::Path| {
        let text = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
        *csv_column(&text, "t").last().unwrap()
    };
    let whole = temp_dir("replay-whole");
    simulate_into(&whole, &scenario, &["--commands".as_ref(), recorded.as_ref()]);
    assert!(last_t(&whole) >= 34.5, "the replay stopped at {} s", last_t(&whole));
    let cut = temp_dir("replay-cut");
    simulate_into(
        &cut,
        &scenario,
        &["--commands".as_ref(), recorded.as_ref(), "--set".as_ref(), "task.horizon=10".as_ref()],
    );
    assert!(last_t(&cut) < 11.0, "with a 10 s horizon the replay ran to {} s", last_t(&cut));
}

#[test]
fn a_recorded_loading_cycle_replays_with_its_load_dumped_where_it_was() {
    // Set II's operator cycle picks its load up and dumps it at the truck; its trajectory says when
    // the bucket held the payload, and replayed through the swing-to-dump scenario (the same
    // machine, one segment, loaded throughout by its task) the load leaves where it left.
    let (original, replayed) = (temp_dir("replay-cycle"), temp_dir("replay-cycle-again"));
    simulate_into(&original, &scenarios_dir().join("loading_set2.toml"), &["--operator".as_ref()]);
    let text = std::fs::read_to_string(original.join("trajectory.csv")).unwrap();
    let loaded = csv_column(&text, "loaded");
    assert!(loaded.contains(&0.0) && loaded.contains(&1.0), "the cycle carries its load part of the way");
    let recorded = original.join("trajectory.csv");
    simulate_into(
        &replayed,
        &scenarios_dir().join("excavator_swing_dump.toml"),
        &["--commands".as_ref(), recorded.as_ref(), "--set".as_ref(), "task.horizon=30.0".as_ref()],
    );
    let again = std::fs::read_to_string(replayed.join("trajectory.csv")).unwrap();
    let mut worst: f64 = 0.0;
    for joint in ["swing", "boom", "stick", "bucket"] {
        let (a, b) = (csv_column(&text, joint), csv_column(&again, joint));
        assert!(b.len() >= a.len(), "the replay covers the recording");
        worst = a.iter().zip(&b).map(|(p, q)| (p - q).abs()).fold(worst, f64::max);
    }
    // Carried throughout, the loaded return would stray by tens of degrees.
    assert!(worst < 1e-3, "{worst}°");
    assert_eq!(csv_column(&again, "loaded")[..loaded.len()], loaded[..]);
}

/// `hexopt draw` of `scenario` (a file stem), as SVG text.
fn drawing(scenario: &str) -> String {
    let out = temp_dir(&format!("draw-{scenario}")).join("arm.svg");
    let run = hexopt()
        .arg("draw")
        .arg(scenarios_dir().join(format!("{scenario}.toml")))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    std::fs::read_to_string(out).unwrap()
}

#[test]
fn every_drawing_shows_its_scenarios_obstacles_in_both_views() {
    let free = drawing("two_joint_swing");
    // The free scenario: the ground in the side view, and nothing else filled.
    assert_eq!(free.matches("<polygon").count(), 1, "the free scenario draws only the ground");
    for path in super::support::shipped_scenarios() {
        let stem = path.file_stem().unwrap().to_str().unwrap().to_string();
        let scenario = shipped(&stem);
        if scenario.task.obstacles.is_empty() {
            continue;
        }
        let svg = drawing(&stem);
        assert_ne!(svg, free);
        for obstacle in &scenario.task.obstacles {
            let hexopt::core::model::Obstacle::Box { name, .. } = obstacle else { continue };
            // Named in both views' legends.
            assert!(svg.matches(&format!("\n{name}\n")).count() >= 2, "{stem}: `{name}` is not in both legends");
        }
        // Each obstacle filled in both views (boxes far out are cut to the machine's
        // surroundings, never dropped when they are in reach), and the ground once.
        let filled = svg.matches("<polygon").count();
        assert!(filled > scenario.task.obstacles.len(), "{stem}: {filled} filled regions");
    }
}

#[test]
fn compare_prints_each_models_tip_error_and_joint_shares_as_its_files_hold_them() {
    // Two models against one replay of the reference: each gets a line of the tip error's
    // figures and a line of each joint's mean share, named by the model, and the shares are the
    // means of the joint's column in that model's comparison.csv.
    let dir = temp_dir("cli-compare");
    let models = [r#"{ type = "lwr", tables = "tables/excavator_25t" }"#, r#"{ type = "hydraulic" }"#];
    let stdout = stdout_of(
        hexopt()
            .arg("compare")
            .arg(scenarios_dir().join("excavator_swing_dump.toml"))
            .arg("--commands")
            .arg(scenarios_dir().join("commands/loading_cycles.csv"))
            .args(models.iter().flat_map(|m| ["--model", m]))
            .arg("--out")
            .arg(&dir),
    );
    for (k, model) in models.iter().enumerate() {
        let csv = std::fs::read_to_string(dir.join(format!("model_{}", k + 1)).join("comparison.csv")).unwrap();
        let mean = |column: &str| {
            let values = csv_column(&csv, column);
            values.iter().sum::<f64>() / values.len() as f64
        };
        let tip = stdout.lines().find(|l| l.starts_with(&format!("{model}: tip error: mean "))).expect("a tip line");
        assert!(tip.contains(&format!("mean {:.3} m", mean("tip_error"))), "{tip}");
        let shares =
            stdout.lines().find(|l| l.starts_with(&format!("{model}: each joint's mean share"))).expect("a share line");
        for joint in ["swing", "boom", "stick", "bucket"] {
            let printed = format!("{joint} {:.3} m", mean(&format!("{joint}_tip_error")));
            assert!(shares.contains(&printed), "{shares} does not say {printed}");
        }
    }
}

#[test]
fn compare_over_several_sequences_names_each_and_prints_the_figures_over_them() {
    // Two sequences, `--commands` given twice: each line names its sequence, each sequence's
    // files are in a folder named for it, and a last line gives the mean over the sequences and
    // the least and the most of them, as the sequences' comparison.csv files hold them.
    let dir = temp_dir("cli-compare-sequences");
    let names = ["loading_cycles", "swing_stick"];
    let stdout = stdout_of(
        hexopt()
            .arg("compare")
            .arg(scenarios_dir().join("excavator_swing_dump.toml"))
            .args(names.iter().flat_map(|n| ["--commands".into(), scenarios_dir().join(format!("commands/{n}.csv"))]))
            .args(["--model", r#"{ type = "lwr", tables = "tables/excavator_25t" }"#])
            .args(["--reference", r#"{ type = "hydraulic" }"#])
            .arg("--out")
            .arg(&dir),
    );
    let relative: Vec<f64> = names
        .iter()
        .map(|name| {
            let csv = std::fs::read_to_string(dir.join(name).join("comparison.csv")).unwrap();
            let sum = |column: &str| csv_column(&csv, column).iter().sum::<f64>();
            sum("tip_error") / sum("reach")
        })
        .collect();
    assert!(dir.join("summary.csv").is_file());
    for (name, figure) in names.iter().zip(&relative) {
        let tip = stdout.lines().find(|l| l.starts_with(&format!("{name}.csv: tip error: mean "))).expect("a tip line");
        assert!(tip.contains(&format!("({:.1}% of the mean distance", 100.0 * figure)), "{tip}");
        assert!(tip.ends_with(&dir.join(name).display().to_string()), "{tip}");
        assert!(stdout.lines().any(|l| l.starts_with(&format!("{name}.csv: each joint's mean share"))));
    }
    let over = stdout.lines().find(|l| l.starts_with("over the 2 sequences: ")).expect("the line over the sequences");
    let mean = 0.5 * (relative[0] + relative[1]);
    assert!(
        over.contains(&format!(
            "{:.2}% of the mean distance from the boom foot on average (median {:.2}%)",
            100.0 * mean,
            100.0 * mean
        )),
        "{over}"
    );
    let (least, most) = if relative[0] < relative[1] { (0, 1) } else { (1, 0) };
    assert!(over.contains(&format!("from {:.1}% ({}.csv)", 100.0 * relative[least], names[least])), "{over}");
    assert!(over.contains(&format!("to {:.1}% ({}.csv)", 100.0 * relative[most], names[most])), "{over}");
}

#[test]
fn a_run_whose_reader_has_gone_away_still_finishes_and_writes_its_results() {
    // `hexopt run ... | head -1`: the reader closes the pipe, and the summary's lines have
    // nowhere to go. The run is not lost for it: it ends as it would have, its results written.
    let dir = temp_dir("cli-closed-stdout");
    let mut child = hexopt()
        .args(["run", "--seed", "1", "--budget", "200", "--out"])
        .arg(&dir)
        .arg(default_scenario())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && !stderr.contains("panicked"), "{:?}: {stderr}", out.status);
    assert!(dir.join("result.json").is_file(), "no result.json in {}", dir.display());
}
