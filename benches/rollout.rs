//! Speed of the toy model: one rollout (as a multiple of real time), 1000 evaluations (what
//! `hexopt eval` does with 1000 lines), and one full optimization of the default scenario.
//!
//! `cargo bench --bench rollout`; the real-time multiple is printed after criterion's table.

use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use hexopt::core::optimize::History;
use hexopt::core::run::{RunOptions, optimize};
use hexopt::core::scenario::Override;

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

/// Simulated seconds per second of computation on one core, over repeated rollouts of `v`.
fn real_time_multiple(evaluator: &mut hexopt::core::Evaluator, v: &[f64]) {
    let simulated = evaluator.evaluate(v).time_s;
    let runs = 2000;
    let clock = Instant::now();
    for _ in 0..runs {
        black_box(evaluator.cost(black_box(v)));
    }
    let wall = clock.elapsed().as_secs_f64();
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

/// The hydraulic model in both modes: one rollout of the swing–stick coupling test (its direct
/// command), and its speed against real time.
fn hydraulic_rollout(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/coupling_swing_stick.toml");
    for (mode, runs) in [("steady_state", 50), ("dynamic", 5)] {
        let set = Override::parse(&format!("machine.actuator.mode=\"{mode}\"")).unwrap();
        let scenario = hexopt::load_scenario_with(&path, &[set]).unwrap();
        let mut evaluator = scenario.evaluator().unwrap();
        let simulated = evaluator.evaluate_direct().time_s;
        let mut group = c.benchmark_group("hydraulic rollout, swing and stick together");
        group.sample_size(10);
        group.bench_function(mode, |b| b.iter(|| black_box(evaluator.rollout(None).unwrap().len())));
        group.finish();
        let clock = Instant::now();
        for _ in 0..runs {
            black_box(evaluator.rollout(None).unwrap().len());
        }
        let wall = clock.elapsed().as_secs_f64();
        println!(
            "hydraulic rollout ({mode}): {:.0}x real time ({runs} rollouts of {simulated:.2} s simulated in {wall:.3} s)",
            f64::from(runs) * simulated / wall
        );
    }
}

fn full_run(c: &mut Criterion) {
    let scenario = default_scenario();
    let mut group = c.benchmark_group("optimization");
    group.sample_size(10);
    group.bench_function("run two_joint_swing (seed 1, 20000-evaluation budget)", |b| {
        b.iter(|| {
            optimize(&scenario, RunOptions { seed: Some(1), budget: None }, &mut History::default())
                .unwrap()
                .result
                .best
                .cost
        });
    });
    group.finish();
}

criterion_group!(benches, rollouts, obstacle_checks, hydraulic_rollout, full_run);
criterion_main!(benches);
