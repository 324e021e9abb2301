//! Speed of the toy model: one rollout (as a multiple of real time), 1000 evaluations (what
//! `hexopt eval` does with 1000 lines), and one full optimization of the default scenario.
//!
//! `cargo bench --bench rollout`; the real-time multiple is printed after criterion's table.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use hexopt::core::optimize::History;
use hexopt::core::run::{RunOptions, optimize};
use hexopt::core::scenario::Override;
use support::least_taking_turns;

mod support;

fn default_scenario() -> hexopt::core::Scenario {
    hexopt::load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/two_joint_swing.toml")).unwrap()
}

fn rollouts(c: &mut Criterion) {
    let scenario = default_scenario();
    let mut evaluator = scenario.evaluator().unwrap();
    let x0 = evaluator.search().initial_point();
    let best = [0.1296, 0.0];
    c.bench_function("toy rollout: initial point (11.5 s simulated)", |b| b.iter(|| evaluator.cost(black_box(&x0))));
    c.bench_function("toy rollout: optimized point (6.0 s simulated)", |b| b.iter(|| evaluator.cost(black_box(&best))));
    let vectors: Vec<[f64; 2]> =
        (0..1000).map(|i| [(f64::from(i) * 0.618_034) % 1.0, (f64::from(i) * 0.414_214) % 1.0]).collect();
    c.bench_function("1000 evaluations of spread-out vectors", |b| {
        b.iter(|| vectors.iter().map(|v| evaluator.cost(black_box(v))).sum::<f64>());
    });
    real_time_multiple(&mut evaluator, &x0);
}

/// Simulated seconds per second of computation on one core, over repeated rollouts of `v` (the
/// least of five timings).
fn real_time_multiple(evaluator: &mut hexopt::core::Evaluator, v: &[f64]) {
    let simulated = evaluator.evaluate(v).time_s;
    let runs = 2000;
    let wall = least_of_five(|| {
        for _ in 0..runs {
            black_box(evaluator.cost(black_box(v)));
        }
    });
    println!(
        "toy rollout: {:.0}x real time ({} rollouts of {simulated:.2} s simulated in {wall:.3} s)",
        f64::from(runs) * simulated / wall,
        runs
    );
}

/// The obstacle term's price: the obstacle scenario's initial point with and without it.
fn obstacle_checks(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/two_joint_obstacle.toml");
    let with = hexopt::load_scenario(&path).unwrap();
    let time_only = Override::parse(r#"costs=[{ type = "time" }]"#).unwrap();
    let without = hexopt::load_scenario_with(&path, &[time_only]).unwrap();
    let x0 = with.search.initial_point();
    let mut group = c.benchmark_group("obstacle scenario, initial point (15.7 s simulated)");
    let (mut a, mut b) = (without.evaluator().unwrap(), with.evaluator().unwrap());
    group.bench_function("time term only", |bench| bench.iter(|| a.cost(black_box(&x0))));
    group.bench_function("time + obstacle depth + kinematic limit", |bench| bench.iter(|| b.cost(black_box(&x0))));
    group.finish();
}

/// The least wall time of five runs of `work`, s: a shared machine only ever slows a timing down.
fn least_of_five(mut work: impl FnMut()) -> f64 {
    least_taking_turns(5, 1, |_| work())[0]
}

/// The three actuator models of the complete machine on one task: the swing–stick coupling test's
/// direct command under the joint servos, through the learned tables, the analytic hydraulics in
/// steady state and in dynamic mode (and the steady state with its cylinders taken up by their
/// pumps' rising pressure, and the learned model with its cylinders following their tables with
/// the proposal's lag instead of stepped through their oil columns). Each is timed as a search
/// evaluates a motion: the rollout and its cost terms (the tip path, which only outputs and some
/// cost terms ask for, is left out). Each model's speed against real time (its least time over
/// fifteen interleaved rounds), and the learned model's speed-up over the other two, measured in
/// this one run.
fn machine_models(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/coupling_swing_stick.toml");
    let models = [
        ("lwr", r#"machine.actuator={ type = "lwr", tables = "tables/excavator_25t" }"#, 500),
        ("steady_state", r#"machine.actuator.mode="steady_state""#, 50),
        ("dynamic", r#"machine.actuator.mode="dynamic""#, 3),
        ("steady_state, stalled_pressure take-up", r#"machine.actuator.take_up="stalled_pressure""#, 50),
        (
            "lwr, lag take-up",
            r#"machine.actuator={ type = "lwr", tables = "tables/excavator_25t", take_up = "lag" }"#,
            500,
        ),
    ];
    let mut timed = Vec::new();
    for (name, set, runs) in models {
        let scenario = hexopt::load_scenario_with(&path, &[Override::parse(set).unwrap()]).unwrap();
        let mut evaluator = scenario.evaluator().unwrap();
        let simulated = evaluator.rollout(None).unwrap().t.last().copied().unwrap_or(0.0);
        let mut group = c.benchmark_group("machine model rollout, swing and stick together");
        group.sample_size(10);
        group.bench_function(name, |b| b.iter(|| black_box(evaluator.evaluate_direct())));
        group.finish();
        timed.push((name, runs, simulated, scenario.file.machine.time_step, evaluator));
    }
    // The three models' batches take turns, fifteen rounds, each model's least time kept.
    let walls = least_taking_turns(15, timed.len(), |i| {
        let (_, runs, _, _, evaluator) = &mut timed[i];
        for _ in 0..*runs {
            black_box(evaluator.evaluate_direct());
        }
    });
    let mut real_time = Vec::new();
    for ((name, runs, simulated, time_step, _), wall) in timed.iter().zip(&walls) {
        let multiple = f64::from(*runs) * simulated / wall;
        println!(
            "machine model {name}: {multiple:.0}x real time ({runs} rollouts of {simulated:.2} s simulated in {wall:.3} s, {:.2} us a step)",
            1e6 * wall / f64::from(*runs) / (simulated / time_step)
        );
        real_time.push(multiple);
    }
    println!(
        "machine model lwr: {:.1}x faster than steady_state, {:.0}x faster than dynamic",
        real_time[0] / real_time[1],
        real_time[0] / real_time[2]
    );
    println!(
        "machine model lwr: {:.1}x faster than steady_state with the stalled_pressure take-up ({:.2}x the default take-up's time)",
        real_time[0] / real_time[3],
        real_time[1] / real_time[3]
    );
    println!(
        "machine model lwr with the lag take-up: {:.1}x faster than steady_state, {:.0}x faster than dynamic ({:.2}x the oil columns' time)",
        real_time[4] / real_time[1],
        real_time[4] / real_time[2],
        real_time[0] / real_time[4]
    );
    // The parts: one actuator step of each model alone, and the linkage loads every model needs.
    // The learned step works out its own loads (with the links' accelerations) and ignores those
    // passed in, so its figure includes them; the analytic modes' do not.
    let mut per_step = Vec::new();
    for (name, set, _) in models {
        let scenario = hexopt::load_scenario_with(&path, &[Override::parse(set).unwrap()]).unwrap();
        let mut machine = scenario.machine().unwrap();
        let start = hexopt::core::MachineState::at_rest(&scenario.task.start);
        let mut loads = vec![0.0; 4];
        machine.linkage.actuator_loads(&start, &mut loads);
        let commands = [0.011, 0.0, 0.011, 0.0];
        let (mut force, mut displacement) = (vec![0.0; 4], vec![0.0; 4]);
        let steps = if name == "dynamic" { 200 } else { 20_000 };
        let wall = least_of_five(|| {
            for _ in 0..steps {
                let mut state = start.clone();
                let input = hexopt::core::traits::ActuatorStep {
                    commands: &commands,
                    loads: Some(&loads),
                    linkage: machine.linkage.as_ref(),
                    dt: scenario.file.machine.time_step,
                };
                let mut out =
                    hexopt::core::traits::ActuatorOutput { force: &mut force, displacement: &mut displacement };
                machine.actuator.step(&input, &mut state, &mut out).unwrap();
                black_box(&state);
            }
        });
        per_step.push(wall / f64::from(steps));
    }
    let scenario = hexopt::load_scenario(&path).unwrap();
    let start = hexopt::core::MachineState::at_rest(&scenario.task.start);
    let mut loads = vec![0.0; 4];
    let linkage = least_of_five(|| {
        for _ in 0..20_000 {
            scenario.linkage.actuator_loads(black_box(&start), &mut loads);
            black_box(&loads);
        }
    }) / 20_000.0;
    println!(
        "actuator step alone: lwr {:.2} us (its own loads included), steady_state {:.2} us ({:.1}x), dynamic {:.1} us ({:.0}x); linkage loads {:.2} us a step",
        1e6 * per_step[0],
        1e6 * per_step[1],
        per_step[1] / per_step[0],
        1e6 * per_step[2],
        per_step[2] / per_step[0],
        1e6 * linkage
    );
}

fn full_run(c: &mut Criterion) {
    let scenario = default_scenario();
    let mut group = c.benchmark_group("optimization");
    group.sample_size(10);
    group.bench_function("run two_joint_swing (seed 1, 20000-evaluation budget)", |b| {
        b.iter(|| {
            optimize(&scenario, RunOptions { seed: Some(1), budget: None, threads: 1 }, &mut History::default())
                .unwrap()
                .result
                .best
                .cost
        });
    });
    group.finish();
}

/// The loaded swing-to-dump optimized by CMA-ES with one thread and with two, in one run: the
/// same result, and the wall-time ratio (from interleaved runs).
fn parallel_run(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/excavator_swing_dump.toml");
    let set = Override::parse(r#"optimizer={ type = "cmaes" }"#).unwrap();
    let scenario = hexopt::load_scenario_with(&path, &[set]).unwrap();
    let run = |threads| {
        let options = RunOptions { seed: Some(1), budget: Some(600), threads };
        optimize(&scenario, options, &mut History::default()).unwrap().result
    };
    let mut group = c.benchmark_group("parallel optimization");
    group.sample_size(10);
    // Whether criterion ran each: the ratio below is only worth its time when both were asked for.
    let mut ran = [false; 2];
    for (i, threads) in [1, 2].into_iter().enumerate() {
        group.bench_function(format!("excavator_swing_dump, CMA-ES, 600 evaluations, {threads} thread(s)"), |b| {
            ran[i] = true;
            b.iter(|| black_box(run(threads).best.cost));
        });
    }
    group.finish();
    if ran.contains(&false) {
        // Left out by the command line's filter.
        return;
    }
    assert_eq!(run(1).best.cost.to_bits(), run(2).best.cost.to_bits(), "the same result on two threads");
    // The ratio from one and two threads taking turns, five rounds, each one's least time.
    let least = least_taking_turns(5, 2, |i| {
        black_box(run(i + 1).best.cost);
    });
    println!(
        "parallel optimization: {:.2} s on one thread, {:.2} s on two: {:.2}x faster",
        least[0],
        least[1],
        least[0] / least[1]
    );
}

criterion_group!(benches, rollouts, obstacle_checks, machine_models, full_run, parallel_run);
criterion_main!(benches);
