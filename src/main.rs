//! The `hexopt` command line (DESIGN.md's contract).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use hexopt::commands::{self, EvalOptions, RunCommand, SimulateCommand};
use hexopt_core::HexoptError;

/// Optimal motions for power-limited hydraulic robots.
#[derive(Parser)]
#[command(name = "hexopt", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Optimize a scenario; writes result.json, best.csv, initial.csv, direct.csv and SVG plots.
    Run {
        /// The scenario file.
        scenario: PathBuf,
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
        /// Also compute the task's time-optimal limit (grid spacing in deg) and report the best
        /// time as a ratio to it.
        #[arg(long, num_args = 0..=1, default_missing_value = "1.0")]
        bound: Option<f64>,
    },
    /// Read search vectors from stdin (one per line) and write one cost per line.
    Eval {
        /// The scenario file.
        scenario: PathBuf,
        /// Write each evaluation (cost, time, reached, terms) as a JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Simulate one rollout without optimizing; writes trajectory.csv and trajectory.svg.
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
    /// Check scenario files: parse, build every plugin, evaluate the initial point.
    Validate {
        /// The scenario files.
        #[arg(required = true)]
        scenarios: Vec<PathBuf>,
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

fn main() -> ExitCode {
    match execute(Cli::parse().command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn execute(command: Command) -> Result<(), String> {
    let text = |e: HexoptError| e.to_string();
    match command {
        Command::Run { scenario, out, seed, budget, quiet, bound } => {
            let scenario = hexopt::load_scenario(&scenario).map_err(text)?;
            commands::run(&scenario, &RunCommand { out, seed, budget, quiet, bound }).map_err(text)?;
        }
        Command::Eval { scenario, json } => {
            let scenario = hexopt::load_scenario(&scenario).map_err(text)?;
            let stdin = std::io::stdin().lock();
            let stdout = std::io::stdout().lock();
            commands::eval(&scenario, EvalOptions { json }, stdin, stdout).map_err(text)?;
        }
        Command::Simulate { scenario, vector, direct, out } => {
            let scenario = hexopt::load_scenario(&scenario).map_err(text)?;
            let (evaluation, dir) =
                commands::simulate(&scenario, &SimulateCommand { vector, direct, out }).map_err(text)?;
            let time = if evaluation.reached {
                format!("goal reached in {:.3} s", evaluation.time_s)
            } else {
                "goal not reached".into()
            };
            println!("{}: cost {:.4}, {time}; trajectory in {}", scenario.name(), evaluation.cost, dir.display());
        }
        Command::Bound { scenario, resolution } => {
            let scenario = hexopt::load_scenario(&scenario).map_err(text)?;
            let limit = commands::bound(&scenario, resolution).map_err(text)?;
            println!("{}", serde_json::to_string_pretty(&limit).map_err(|e| e.to_string())?);
        }
        Command::Validate { scenarios } => {
            let mut failed = 0;
            for line in commands::validate(&scenarios) {
                match line {
                    Ok(ok) => println!("{ok}"),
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
        Command::Plugins { markdown: true, .. } => print!("{}", commands::plugins_markdown()),
        Command::Plugins { name, .. } => print!("{}", commands::plugins(name.as_deref())?),
    }
    Ok(())
}
