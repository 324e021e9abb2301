//! The loading cycles (proposal Sec 10, task Sets I and II): multi-segment tasks on the complete
//! machine, measured against the operator's strategy; and the segments' own contract (in order,
//! the load dumped at the dump, errors that name the key).

use std::path::Path;

use hexopt::core::optimize::History;
use hexopt::core::run::{RunOptions, optimize};
use hexopt::core::scenario::Override;

use super::support::{scenarios_dir, shipped};

#[test]
fn the_optimized_cycles_beat_the_operator_by_ten_percent_clear_of_the_truck_and_the_ground() {
    // Set II's CMA-ES over three seeds; Set I's annealing, slower to converge, at its own seed.
    for (name, seeds) in [("loading_set1", 1..=1), ("loading_set2", 1..=3)] {
        let scenario = shipped(name);
        let set = Override::parse(r#"machine.actuator.mode="dynamic""#).unwrap();
        let dynamic = hexopt::load_scenario_with(&scenarios_dir().join(format!("{name}.toml")), &[set]).unwrap();
        let mut evaluator = dynamic.evaluator().unwrap();
        let (operator_replayed, _) = evaluator.evaluate_operator_with_rollout().unwrap();
        assert!(operator_replayed.reached, "{name}: the operator's cycle in the dynamic mode: {operator_replayed:?}");
        let mut replays_ahead = Vec::new();
        for seed in seeds {
            let options = RunOptions { seed: Some(seed), threads: 2, ..RunOptions::default() };
            let r = optimize(&scenario, options, &mut History::default()).unwrap().result;
            let operator = r.operator.as_ref().expect("the loading sets have an operator strategy");
            assert!(operator.reached && operator.collision.is_none(), "{name}: the operator's cycle: {operator:?}");
            assert!(r.best.reached && r.best.collision.is_none(), "{name}, seed {seed}: {:?}", r.best);
            assert!(
                r.best.time_s <= 0.9 * operator.time_s,
                "{name}, seed {seed}: optimized {} s against the operator's {} s",
                r.best.time_s,
                operator.time_s
            );
            // Not only no contact: the path keeps most of the term's 0.5 m margin from every obstacle.
            assert!(r.best.terms["obstacle"] <= 0.1, "{name}, seed {seed}: {:?}", r.best.terms);
            if let Some(spill) = r.best.terms.get("spillage") {
                assert!(*spill == 0.0, "{name}, seed {seed}: the loaded bucket left its pitch band by {spill} deg");
            }
            assert!(r.best.machine["engine_energy_kJ"] > 0.0 && r.best.machine["fuel_g"] > 0.0, "{name}");
            // Replayed through the dynamic mode, the stand-in for the machine.
            let best = evaluator.evaluate(&r.best.vector);
            replays_ahead.push(best.reached && best.time_s < operator_replayed.time_s);
        }
        // An optimum can hang on a detail of the steady-state model (a knot passed as a stalled
        // joint creeps at its stop), so the claim is for most seeds, not each.
        assert!(
            2 * replays_ahead.iter().filter(|&&ahead| ahead).count() > replays_ahead.len(),
            "{name}: replayed through the dynamic mode, most optimized cycles beat the operator's {} s: {replays_ahead:?}",
            operator_replayed.time_s
        );
    }
}

#[test]
fn the_segments_run_in_order_and_the_load_leaves_when_the_dump_begins() {
    let scenario = shipped("loading_set2");
    let mut evaluator = scenario.evaluator().unwrap();
    let (e, rollout) = evaluator.evaluate_operator_with_rollout().unwrap();
    let rollout = rollout.unwrap();
    assert!(e.reached, "{e:?}");
    assert!(rollout.segment.windows(2).all(|w| w[1] == w[0] || w[1] == w[0] + 1), "segments in order");
    assert_eq!((rollout.segment[0], *rollout.segment.last().unwrap()), (0, 2));
    // The boom cylinders carry the bucket: their load falls when the load is dumped, between two
    // samples at almost the same pose.
    let k = rollout.segment.iter().position(|&s| s == 1).unwrap();
    let boom = |k: usize| rollout.force[k * rollout.joints + 1];
    assert!(boom(k + 1) < 0.9 * boom(k - 1), "boom load {} N before the dump, {} N after", boom(k - 1), boom(k + 1));
    // Reached only at rest at the last segment's goal.
    let last = rollout.len() - 1;
    for (j, g) in scenario.task.goal.iter().enumerate() {
        assert!((rollout.q[last * rollout.joints + j] - g).abs() <= scenario.task.goal_tolerance[j] + 1e-12);
        assert!(rollout.qd[last * rollout.joints + j].abs() <= scenario.task.velocity_tolerance[j] + 1e-12);
    }
}

fn error_for(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(scenarios_dir().join("loading_set2.toml")).unwrap();
    assert!(text.contains(from), "test setup: `{from}` not in loading_set2.toml");
    match hexopt::scenario_from_toml(&text.replacen(from, to, 1), &scenarios_dir().join("broken.toml")) {
        Ok(_) => panic!("`{to}` was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_wrong_segment_or_operator_names_its_key() {
    let e = error_for("goal_tolerance = 2.0", "goal_tolerance = 2.0\ngoal = [0.0, 0.0, -90.0, 0.0]");
    assert!(e.contains("task.goal") && e.contains("last segment"), "{e}");
    let e = error_for("name = \"dump\"", "name = \"to_truck\"");
    assert!(e.contains("task.segments[1].name") && e.contains("two segments"), "{e}");
    let e = error_for("[[\"boom\"], [\"swing\", \"stick\"], [\"bucket\"]]", "[[\"boom\"], [\"swing\", \"stik\"]]");
    assert!(e.contains("task.segments[0].operator.stages") && e.contains("`stik`") && e.contains("swing, boom"), "{e}");
    let e = error_for("goal = [90.0, 50.0, -95.0, -9.0]", "goal = [90.0, 50.0, -95.0, -30.0]");
    assert!(e.contains("task.segments[1].goal[3]") && e.contains("bucket"), "{e}");
    assert!(Path::new(&e.split(':').next().unwrap().to_string()).ends_with("broken.toml"), "{e}");
}

/// The shipped swing-to-dump machine (steady-state hydraulics) replaying `commands` (a file in
/// `scenarios/commands`) to its last row.
fn replayed(commands: &str) -> (hexopt::core::Scenario, hexopt::core::simulate::Rollout) {
    let file = scenarios_dir().join("commands").join(commands);
    let overrides = [hexopt::commands::replay_override(&file).unwrap(), Override::parse("task.horizon=34.5").unwrap()];
    let scenario = hexopt::load_scenario_with(&scenarios_dir().join("excavator_swing_dump.toml"), &overrides).unwrap();
    let rollout = scenario.evaluator().unwrap().rollout(None).unwrap().clone();
    (scenario, rollout)
}

#[test]
fn a_replayed_loading_cycle_drops_its_load_at_the_dump_and_picks_it_up_at_the_next_dig() {
    // The same levers, once with the bucket full throughout and once with the file's `loaded`
    // column: empty from 0.4 s after each dump lever is fully open until the next cycle starts.
    let (scenario, full) = replayed("loading_cycles.csv");
    let (_, dumping) = replayed("loading_cycles_dumping.csv");
    let empty_config = scenario.file.machine.linkage.without_payload().unwrap();
    let empty = empty_config.build().unwrap();
    let (n, dumps, digs) = (full.joints, [4.9, 16.4, 27.9], [11.5, 23.0]);
    let carried = |t: f64| {
        let last_dump = dumps.iter().filter(|&&d| d <= t + 1e-9).count();
        let last_dig = digs.iter().filter(|&&d| d <= t + 1e-9).count();
        last_dump == last_dig
    };
    // Until the first dump both replays are the same motion, bit for bit.
    let first = dumping.t.iter().position(|&t| t >= dumps[0] - 1e-9).unwrap();
    assert_eq!(full.q[..first * n], dumping.q[..first * n]);
    assert!(full.q[(first + 2) * n..(first + 3) * n] != dumping.q[(first + 2) * n..(first + 3) * n]);
    // Each step's actuator loads are what holds the linkage that carries the load then, at the
    // step's start: the empty linkage's between a dump and the next dig, the loaded one's else.
    let (mut holding_full, mut holding_empty) = (vec![0.0; n], vec![0.0; n]);
    let mut steps = [0usize; 2];
    for k in 1..dumping.t.len() {
        let state = hexopt::core::MachineState {
            t: dumping.t[k - 1],
            q: dumping.q[(k - 1) * n..k * n].to_vec(),
            qd: dumping.qd[(k - 1) * n..k * n].to_vec(),
        };
        scenario.linkage.actuator_loads(&state, &mut holding_full);
        empty.actuator_loads(&state, &mut holding_empty);
        let loaded = carried(state.t);
        let (expected, other) = if loaded { (&holding_full, &holding_empty) } else { (&holding_empty, &holding_full) };
        let boom = dumping.force[k * n + 1];
        assert!(
            (boom - expected[1]).abs() <= 1e-9 * expected[1].abs().max(1.0),
            "t = {} s: boom load {boom} N",
            state.t
        );
        // The 2 t payload hangs on the boom: its load differs by tens of kilonewtons.
        assert!(
            (boom - other[1]).abs() > 2e4,
            "t = {} s: loaded {loaded}, boom load {boom} N against {}",
            state.t,
            other[1]
        );
        steps[usize::from(loaded)] += 1;
    }
    assert!(steps[0] > 1000 && steps[1] > 500, "steps empty and loaded: {steps:?}");
}
