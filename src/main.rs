//! The `hexopt` command line (the contract the README and the book's output reference state).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use hexopt::commands::{self, EvalOptions, KnotStudy, RunCommand, SimulateCommand};
use hexopt::say;
use hexopt_core::HexoptError;
use hexopt_core::scenario::Override;

/// Optimal motions for power-limited hydraulic robots.
#[derive(Parser)]
#[command(name = "hexopt", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Override a scenario value before it is checked: `--set search.knots=3`,
    /// `--set optimizer.inner.cooling=0.5`, `--set 'search={ type = "temporal" }'` (TOML values).
    #[arg(long = "set", global = true, value_name = "KEY=VALUE")]
    set: Vec<String>,
}

#[derive(Subcommand)]
enum Command {
    /// Optimize a scenario; writes result.json, best.csv, initial.csv, direct.csv and SVG plots.
    Run {
        /// The scenario file (not with --resume).
        #[arg(required_unless_present = "resume", conflicts_with = "resume")]
        scenario: Option<PathBuf>,
        /// Continue the interrupted run in this result directory from its checkpoint; it ends
        /// with the result the uninterrupted run would have had.
        #[arg(long, value_name = "DIR", conflicts_with_all = ["out", "seed", "budget"])]
        resume: Option<PathBuf>,
        /// Output directory [default: results/<scenario name>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Seed of the optimizer's generator (replaces the scenario's).
        #[arg(long)]
        seed: Option<u64>,
        /// Cost evaluations the optimizer may spend (replaces the scenario's).
        #[arg(long)]
        budget: Option<usize>,
        /// No progress bar and no summary.
        #[arg(long)]
        quiet: bool,
        /// Also bracket the task's least possible time (`hexopt bound`, its estimate's grid
        /// spacing in deg) and report the best time against its proven lower bound.
        #[arg(long, num_args = 0..=1, default_missing_value = "1.0")]
        bound: Option<f64>,
        /// Threads that evaluate a population's points at once (CMA-ES's generations); the
        /// result is the same with any number.
        #[arg(long, default_value_t = 1)]
        threads: usize,
    },
    /// Read search vectors from stdin (one per line) and write one cost per line.
    Eval {
        /// The scenario file.
        scenario: PathBuf,
        /// Write each evaluation (cost, time, reached, terms) as a JSON object.
        #[arg(long)]
        json: bool,
        /// Threads that evaluate the lines waiting together (a population sent at once); a driver
        /// that waits for each answer is answered at once, and the answers are the same with any
        /// number.
        #[arg(long, default_value_t = 1)]
        threads: usize,
    },
    /// Simulate one rollout without optimizing; writes trajectory.csv, trajectory.svg and
    /// report.html (the motion in 3-D).
    Simulate {
        /// The scenario file.
        scenario: PathBuf,
        /// Search vector in unit-box coordinates (numbers separated by commas or spaces)
        /// [default: the scenario's initial point].
        #[arg(long)]
        vector: Option<String>,
        /// Command the goal at once instead.
        #[arg(long)]
        direct: bool,
        /// Simulate the task's operator strategy (`[task.operator]`) instead.
        #[arg(long, conflicts_with_all = ["vector", "direct"])]
        operator: bool,
        /// Drive the machine open loop with a recorded spool sequence: a CSV with `t` (s) and
        /// `<joint>_spool` (mm) columns, as a trajectory.csv has (replaces the controller), and
        /// optionally `loaded` (1 or 0: whether the bucket holds its payload); replayed to its last
        /// time, or on to the scenario's horizon where that is later
        #[arg(long, value_name = "FILE.csv", conflicts_with = "vector")]
        commands: Option<PathBuf>,
        /// Output directory [default: results/<scenario name>].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// The task's time-optimal limit, computed independently of the search (JSON on stdout).
    Bound {
        /// The scenario file.
        scenario: PathBuf,
        /// Grid spacing of the dynamic program, deg.
        #[arg(long, default_value_t = 0.5)]
        resolution: f64,
    },
    /// The linkage's mass matrix, bias, torques and actuator map at one state (JSON, SI units).
    Dynamics {
        /// The scenario file (its linkage is used).
        scenario: PathBuf,
        /// Joint positions, deg, comma-separated in joint order.
        #[arg(long, allow_hyphen_values = true)]
        q: String,
        /// Joint velocities, deg/s [default: 0].
        #[arg(long, allow_hyphen_values = true)]
        qd: Option<String>,
        /// Joint accelerations, deg/s² [default: 0].
        #[arg(long, allow_hyphen_values = true)]
        qdd: Option<String>,
    },
    /// Rebuild a result directory's plots and `report.html` (simulating its motions again).
    Report {
        /// The result directory of a complete run.
        dir: PathBuf,
    },
    /// Draw the machine at the task's start, its goals and extra poses among the obstacles, in a
    /// side and a top view (SVG).
    Draw {
        /// The scenario file.
        scenario: PathBuf,
        /// An extra pose, deg, comma-separated in joint order (repeatable).
        #[arg(long, allow_hyphen_values = true)]
        pose: Vec<String>,
        /// The SVG file to write.
        #[arg(long, default_value = "arm.svg")]
        out: PathBuf,
    },
    /// Fit the learned actuator model's tables (`lwr`) to the analytic hydraulic model's motions
    /// (or to recorded logs) and write them into a folder.
    Train {
        /// The scenario whose machine is trained: its linkage, and its hydraulic model (or the
        /// default one) as the teacher.
        scenario: PathBuf,
        /// The folder for boom.json, bucket.json, stick.json and swing.json.
        #[arg(long)]
        out: PathBuf,
        /// Train from recorded logs instead (CSV in hexopt's trajectory columns: t, and per
        /// joint <joint>, <joint>_vel, <joint>_spool, <joint>_force).
        #[arg(long = "from-log", value_name = "FILE.csv", num_args = 1..)]
        from_log: Vec<PathBuf>,
        /// Bucket payloads of the teacher's motions, kg (empty, half and full).
        #[arg(long, value_delimiter = ',', default_value = "0,1000,2000")]
        payloads: Vec<f64>,
        /// Seed of the teacher's random poses [default: the scenario's].
        #[arg(long)]
        seed: Option<u64>,
        /// Threads that fit the tables side by side (the same tables with any number).
        #[arg(long, default_value_t = 1)]
        threads: usize,
        /// The hydraulic model's mode the teacher's motions run in: `steady_state` (fast, the
        /// proposal's) or `dynamic` (pressures as states, transients and all; slower).
        #[arg(long, value_enum, default_value = "steady_state")]
        teacher: Teacher,
        /// The teacher's motions for every spool pair and payload, each from its own pose: more
        /// bring the tables nearer their teacher and narrow their scatter over training seeds,
        /// and take longer (12: about a minute on two threads; 48: three to four).
        #[arg(long, default_value_t = hexopt::plugins::actuators::lwr::DEFAULT_MOTIONS, conflicts_with = "from_log")]
        motions: usize,
        /// Each motion loads the cylinders, beyond what holds its pose, with a constant force
        /// drawn within this share of each one's larger line relief either way: the loads a
        /// link's acceleration puts on its cylinder, at which the oil columns read the tables
        /// (0: the holding loads alone).
        #[arg(long = "load-spread", default_value_t = hexopt::plugins::actuators::lwr::DEFAULT_LOAD_SPREAD, conflicts_with = "from_log")]
        load_spread: f64,
        /// Write each table without its samples, its grid alone (read with `lookup = "grid"`,
        /// the default): a fraction of the file, for large trainings.
        #[arg(long = "grid-only")]
        grid_only: bool,
    },
    /// Replay recorded spool sequences through a model and through a reference model of the same
    /// machine, and write how far the model's tip strays (comparison.csv, joint_responses.svg,
    /// joint_tip_errors.svg, tip_error.svg, and report.html: both replays side by side in 3-D; and
    /// summary.csv, a row a sequence and model).
    Compare {
        /// The scenario (its machine).
        scenario: PathBuf,
        /// The spool sequence: a CSV with `t` (s) and `<joint>_spool` (mm) columns, and optionally
        /// `loaded` (1 or 0: whether the bucket holds its payload). Give it again for more
        /// sequences, or give a folder for every .csv in it: each sequence is written into its own
        /// folder under --out, named for its file, and the figures over all of them are printed.
        #[arg(long, value_name = "FILE.csv", required = true)]
        commands: Vec<PathBuf>,
        /// The model's [machine.actuator] table as inline TOML [default: the scenario's]. Give it
        /// again for more models, each measured against one replay of the reference and written
        /// into its own folder under --out (model_1, model_2, ...).
        #[arg(long)]
        model: Vec<String>,
        /// The reference's [machine.actuator] table as inline TOML.
        #[arg(long, default_value = r#"{ type = "hydraulic", mode = "dynamic" }"#)]
        reference: String,
        /// Output directory [default: results/<scenario name>/compare].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Threads: with two or more, the replays (every sequence's reference and models) run side
        /// by side (the same result with any number).
        #[arg(long, default_value_t = 1)]
        threads: usize,
    },
    /// Check scenario files: parse, build every plugin, evaluate the initial point.
    Validate {
        /// The scenario files.
        #[arg(required = true)]
        scenarios: Vec<PathBuf>,
        /// Threads that check files side by side (the lines come in the files' order).
        #[arg(long, default_value_t = 1)]
        threads: usize,
    },
    /// Studies over a scenario.
    Study {
        #[command(subcommand)]
        study: Study,
    },
    /// List the registered plugins, or show one plugin's example table.
    Plugins {
        /// A plugin's name.
        name: Option<String>,
        /// Print the book's plugin reference (Markdown) instead.
        #[arg(long, conflicts_with = "name")]
        markdown: bool,
    },
}

/// The studies.
#[derive(Subcommand)]
enum Study {
    /// Optimize for each knot count (proposal Fig. 32 and 33): CSV, JSON and two SVG plots.
    Knots {
        /// The scenario file (its search space's `knots`, or `steps`, is varied).
        scenario: PathBuf,
        /// First knot count.
        #[arg(long, default_value_t = 1)]
        from: usize,
        /// Last knot count.
        #[arg(long, default_value_t = 25)]
        to: usize,
        /// Continue the interrupted study (same arguments) from its checkpoint in the output
        /// directory; the knot counts it finished are kept.
        #[arg(long)]
        resume: bool,
        #[command(flatten)]
        runs: StudyRuns,
    },
    /// Optimize for each value of one scenario key (a design parameter): the optimal cycle time
    /// and engine energy against it (CSV, JSON and two SVG plots).
    Design {
        /// The scenario file.
        scenario: PathBuf,
        /// The scenario key to vary, as `--set` takes it (`machine.actuator.power.engine_power`).
        #[arg(long)]
        param: String,
        /// Its values, comma-separated TOML values (`90e3,125e3,160e3`).
        #[arg(long)]
        values: String,
        #[command(flatten)]
        runs: StudyRuns,
    },
    /// Combine the shard files of the studies in a directory into the files an unsharded study
    /// writes.
    Merge {
        /// The study's output directory, holding every shard's file.
        dir: PathBuf,
    },
}

/// The teacher's mode, as `hexopt train --teacher` names it.
#[derive(Clone, Copy, clap::ValueEnum)]
#[value(rename_all = "snake_case")]
enum Teacher {
    /// Steady state.
    SteadyState,
    /// The dynamic mode.
    Dynamic,
}

/// How every optimization of a study runs, and where the study goes.
#[derive(clap::Args)]
struct StudyRuns {
    /// Seed of every optimization.
    #[arg(long)]
    seed: Option<u64>,
    /// Evaluation budget of every optimization.
    #[arg(long)]
    budget: Option<usize>,
    /// Output directory [default: results/<scenario name>/<study>].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Run only shard I of N (the study's items I, I + N, …): writes `<study>.shard-I-of-N.json`,
    /// which `hexopt study merge` combines with the other shards'.
    #[arg(long, value_name = "I/N", value_parser = commands::Shard::parse)]
    shard: Option<commands::Shard>,
    /// Threads that evaluate a population's points at once in each optimization.
    #[arg(long, default_value_t = 1)]
    threads: usize,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // The first Ctrl-C ends a run with its best point so far, written as a complete result; a
    // second one stops at once (results are written atomically, so a folder holds a whole
    // result or none).
    let installed = ctrlc::set_handler(|| {
        use std::sync::atomic::Ordering;
        if !commands::GRACEFUL.load(Ordering::Relaxed) || commands::INTERRUPT.swap(true, Ordering::Relaxed) {
            std::process::exit(130);
        }
        eprintln!("\ninterrupted: writing the best results so far (Ctrl-C again to stop at once)");
    });
    if let Err(e) = installed {
        eprintln!("warning: no Ctrl-C handler ({e}); an interrupt will lose the run in progress");
    }
    let overrides = match cli.set.iter().map(|s| Override::parse(s)).collect::<Result<Vec<_>, _>>() {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    match execute(cli.command, &overrides) {
        // An interrupted run wrote its best results so far; say so to scripts too.
        Ok(()) if commands::INTERRUPT.load(std::sync::atomic::Ordering::Relaxed) => ExitCode::from(130),
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

#[allow(clippy::needless_pass_by_value, reason = "a map_err adapter takes the error by value")]
fn text_of(e: HexoptError) -> String {
    e.to_string()
}

fn execute(command: Command, overrides: &[Override]) -> Result<(), String> {
    let text = |e: HexoptError| e.to_string();
    let load = |path: &std::path::Path| hexopt::load_scenario_with(path, overrides).map_err(text);
    match command {
        Command::Run { scenario, resume, out, seed, budget, quiet, bound, threads } => {
            let (scenario, out, resume) = match (scenario, resume) {
                (_, Some(dir)) => {
                    if !overrides.is_empty() {
                        return Err("--resume continues a run as it was: --set is not allowed with it".into());
                    }
                    (load(&dir.join("scenario.resolved.toml"))?, Some(dir), true)
                }
                (Some(path), None) => (load(&path)?, out, false),
                (None, None) => return Err("give a scenario file, or --resume DIR".into()),
            };
            commands::run(&scenario, &RunCommand { out, seed, budget, quiet, bound, resume, threads }).map_err(text)?;
        }
        Command::Eval { scenario, json, threads } => {
            let scenario = load(&scenario)?;
            let stdin = std::io::BufReader::new(std::io::stdin());
            let stdout = std::io::stdout().lock();
            commands::eval(&scenario, EvalOptions { json, threads }, stdin, stdout).map_err(text)?;
        }
        Command::Simulate { scenario, vector, direct, operator, commands: recorded, out } => {
            let replay = recorded.is_some();
            let (scenario, direct) = match recorded {
                Some(file) => {
                    // The replay runs on to the scenario's own horizon after a shorter file, so
                    // that the machine comes to rest; a longer file is replayed to its end.
                    let own_horizon = hexopt::scenario_file_with(&scenario, overrides).map_err(text)?.task.horizon;
                    let all = commands::replay_overrides(&file, overrides, own_horizon)
                        .map_err(|e| format!("--commands: {e}"))?;
                    (hexopt::load_scenario_with(&scenario, &all).map_err(text)?, true)
                }
                None => (load(&scenario)?, direct),
            };
            let (evaluation, dir) =
                commands::simulate(&scenario, &SimulateCommand { vector, direct, operator, replay, out })
                    .map_err(text)?;
            let time = if evaluation.reached {
                format!("goal reached in {:.3} s", evaluation.time_s)
            } else {
                "goal not reached".into()
            };
            say!("{}: cost {:.4}, {time}; trajectory in {}", scenario.name(), evaluation.cost, dir.display());
        }
        Command::Train {
            scenario,
            out,
            from_log,
            payloads,
            seed,
            threads,
            teacher,
            motions,
            load_spread,
            grid_only,
        } => {
            let command = commands::TrainCommand {
                scenario,
                out: out.clone(),
                logs: from_log,
                payloads,
                seed,
                overrides: overrides.to_vec(),
                threads,
                teacher: match teacher {
                    Teacher::SteadyState => commands::TeacherMode::SteadyState,
                    Teacher::Dynamic => commands::TeacherMode::Dynamic,
                },
                motions,
                load_spread,
                grid_only,
            };
            let clock = std::time::Instant::now();
            let tables = commands::train(&command).map_err(text)?;
            for t in &tables {
                say!(
                    "{:<7} {:>5} samples  leave-one-out RMS {:.4} {} (output RMS {:.4}); grid vs regression {:.4}",
                    t.table,
                    t.sample_count(),
                    t.leave_one_out_rms,
                    t.output.unit,
                    t.output_rms,
                    t.grid_rms
                );
            }
            say!("tables in {} ({:.1} s)", out.display(), clock.elapsed().as_secs_f64());
        }
        Command::Compare { scenario, commands: file, model, reference, out, threads } => {
            let command = commands::CompareCommand {
                scenario,
                commands: file,
                models: model,
                reference,
                out,
                overrides: overrides.to_vec(),
                threads,
            };
            let comparisons = commands::compare(&command).map_err(text)?;
            // Each line names its sequence where there are several, and its model where there are
            // several (one comparison a sequence and model, the sequences' models in order).
            let several_sequences = comparisons.iter().any(|c| c.summary.commands != comparisons[0].summary.commands);
            let several_models = command.models.len() > 1;
            for c in &comparisons {
                let sequence = if several_sequences { format!("{}: ", c.summary.commands) } else { String::new() };
                let model = if several_models { format!("{}: ", c.summary.model) } else { String::new() };
                let label = sequence + &model;
                say!(
                    "{label}tip error: mean {:.3} m ({:.1}% of the mean distance from the boom foot), worst {:.3} m (at worst {:.1}% of that sample's distance); in {}",
                    c.summary.mean_error,
                    100.0 * c.summary.mean_relative,
                    c.summary.worst_error,
                    100.0 * c.summary.worst_relative,
                    c.dir.display()
                );
                let shares: Vec<String> =
                    c.summary.joints.iter().map(|s| format!("{} {:.3} m", s.joint, s.mean)).collect();
                say!("{label}each joint's mean share of it: {}", shares.join(", "));
            }
            if several_sequences {
                for over in commands::over_sequences(&comparisons) {
                    let label = if several_models { format!("{}: ", over.model) } else { String::new() };
                    say!(
                        "{label}over the {} sequences: the mean tip error {:.2}% of the mean distance from the boom foot on average (median {:.2}%), from {:.1}% ({}) to {:.1}% ({}); at worst {:.1}% of a sample's distance ({})",
                        over.sequences,
                        100.0 * over.mean_relative,
                        100.0 * over.median_relative,
                        100.0 * over.least.1,
                        over.least.0,
                        100.0 * over.greatest.1,
                        over.greatest.0,
                        100.0 * over.worst.1,
                        over.worst.0
                    );
                }
            }
        }
        Command::Bound { scenario, resolution } => {
            let scenario = load(&scenario)?;
            let limit = commands::bound(&scenario, resolution).map_err(text)?;
            say!("{}", serde_json::to_string_pretty(&limit.report).map_err(|e| e.to_string())?);
        }
        Command::Dynamics { scenario, q, qd, qdd } => {
            let scenario = load(&scenario)?;
            let report = commands::dynamics(&scenario, &q, qd.as_deref(), qdd.as_deref()).map_err(text)?;
            say!("{}", serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?);
        }
        Command::Report { dir } => {
            let path = commands::report(&dir).map_err(text)?;
            say!("report in {}", path.display());
        }
        Command::Draw { scenario, pose, out } => {
            let scenario = load(&scenario)?;
            // The start, then each segment's goal (the goal of a point-to-point task).
            let mut poses = vec![("start".to_string(), scenario.task.start.clone())];
            if scenario.task.segments.is_empty() {
                poses.push(("goal".to_string(), scenario.task.goal.clone()));
            }
            poses.extend(scenario.task.segments.iter().map(|s| (s.name.clone(), s.goal.clone())));
            for text in &pose {
                poses.push((
                    format!("({text})"),
                    commands::parse_joint_values(&scenario, "--pose", text).map_err(text_of)?,
                ));
            }
            hexopt::plot::plot_arm(&out, scenario.linkage.as_ref(), &poses, &scenario.task.obstacles).map_err(text)?;
            say!("drawing in {}", out.display());
        }
        Command::Validate { scenarios, threads } => {
            let mut failed = 0;
            for line in commands::validate(&scenarios, overrides, threads).map_err(text)? {
                match line {
                    Ok(ok) => say!("{ok}"),
                    Err(e) => {
                        failed += 1;
                        eprintln!("error: {e}");
                    }
                }
            }
            if failed > 0 {
                return Err(format!("{failed} of {} scenario files are invalid", scenarios.len()));
            }
        }
        Command::Study {
            study: Study::Design { scenario, param, values, runs: StudyRuns { seed, budget, out, shard, threads } },
        } => {
            let values = commands::parse_values(&values).map_err(text)?;
            let study = commands::DesignStudy {
                scenario,
                overrides: overrides.to_vec(),
                param,
                values,
                seed,
                budget,
                out,
                shard,
                threads,
            };
            let (rows, dir) = commands::design_study(&study, |r| {
                eprintln!(
                    "{} = {}: best {:.4} ({}), {} evaluations",
                    study.param,
                    r.value,
                    r.cost,
                    if r.reached { format!("{:.3} s", r.time_s) } else { "not reached".into() },
                    r.evaluations
                );
            })
            .map_err(text)?;
            if let Some(s) = shard {
                say!(
                    "shard {}/{} in {}; `hexopt study merge {}` once every shard is done",
                    s.index,
                    s.count,
                    dir.display(),
                    dir.display()
                );
            } else {
                for r in rows.iter().filter(|r| r.motion_from.is_some()) {
                    say!(
                        "{} = {}: the motion optimized at {} is better here ({:.4}, {}) than its own ({:.4})",
                        study.param,
                        r.value,
                        r.motion_from.as_deref().unwrap_or_default(),
                        r.cost,
                        if r.reached { format!("{:.3} s", r.time_s) } else { "not reached".into() },
                        r.optimized_cost
                    );
                }
                say!("study in {}", dir.display());
            }
        }
        Command::Study { study: Study::Merge { dir } } => {
            let merged = commands::merge_studies(&dir).map_err(text)?;
            say!("merged {} in {}", merged.join(", "), dir.display());
        }
        Command::Study {
            study: Study::Knots { scenario, from, to, resume, runs: StudyRuns { seed, budget, out, shard, threads } },
        } => {
            let study = KnotStudy {
                scenario,
                overrides: overrides.to_vec(),
                from,
                to,
                seed,
                budget,
                out,
                resume,
                shard,
                threads,
            };
            let (_, law, dir) = commands::knot_study(&study, |r| {
                eprintln!(
                    "knots {:>3}: best {:.4} ({}), {} evaluations in {:.2} s",
                    r.knots,
                    r.cost,
                    if r.reached { format!("{:.3} s", r.time_s) } else { "not reached".into() },
                    r.evaluations,
                    r.wall_s
                );
            })
            .map_err(text)?;
            if let Some(law) = law {
                say!("computation time ~ {:.4} * L^{:.2}", law.factor, law.exponent);
            }
            say!("study in {}", dir.display());
        }
        Command::Plugins { markdown: true, .. } => hexopt::say::text(format_args!("{}", commands::plugins_markdown())),
        Command::Plugins { name, .. } => hexopt::say::text(format_args!("{}", commands::plugins(name.as_deref())?)),
    }
    Ok(())
}
