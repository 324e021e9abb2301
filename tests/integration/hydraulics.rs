//! The hydraulic model through whole simulations: the proposal's two coupling tests, in both
//! modes and through the learned model, and the shipped tasks settling under the joint servos.

use hexopt::core::scenario::Override;

use super::support::{scenarios_dir, shipped_with, temp_dir};

/// The proposal's tests command the joints at full lever: proportional spools that saturate until
/// 2° from the target.
const FULL_LEVER: &str = r#"machine.controller={ type = "spool_p", gain = [6.0, 6.0, 6.0, 6.0] }"#;

/// The shipped learned tables, as a scenario's actuator table (the cylinders through their oil
/// columns, by default).
pub const LEARNED: &str = r#"machine.actuator={ type = "lwr", tables = "tables/excavator_25t" }"#;

/// The shipped learned tables with the proposal's first-order lag.
pub const LEARNED_LAG: &str = r#"machine.actuator={ type = "lwr", tables = "tables/excavator_25t", take_up = "lag" }"#;

/// The joint servos releasing their integrals within half a degree of the goal.
pub const HOLD_AT_THE_GOAL: &str = "machine.controller.hold_band=[0.5, 0.5, 0.5, 0.5]";

/// The servos holding their integrals at the goal, as they do by default (`excavator_swing_dump`
/// releases them).
pub const NO_RELEASE: &str = "machine.controller.hold_band=[0.0, 0.0, 0.0, 0.0]";

/// The steady-state hydraulics with its cylinders pushed up to speed by their pumps' rising
/// pressure.
const STALLED_PRESSURE: &str = r#"machine.actuator={ type = "hydraulic", take_up = "stalled_pressure" }"#;

/// The actuator table for `mode`: `steady_state` or `dynamic` hydraulics, `stalled_pressure`
/// (the steady state taking its cylinders up to speed with their pumps' pressure rising), or
/// `lwr`, the learned model.
fn actuator(mode: &str) -> String {
    match mode {
        "lwr" => LEARNED.to_string(),
        "stalled_pressure" => STALLED_PRESSURE.to_string(),
        _ => format!(r#"machine.actuator={{ type = "hydraulic", mode = "{mode}" }}"#),
    }
}

/// Simulates commanding the goal at once at full lever in `mode` (as [`actuator`]) and returns
/// the samples as (t, q, qd).
fn direct(name: &str, mode: &str) -> (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let path = scenarios_dir().join(format!("{name}.toml"));
    let overrides = [Override::parse(&actuator(mode)).unwrap(), Override::parse(FULL_LEVER).unwrap()];
    let scenario = hexopt::load_scenario_with(&path, &overrides).unwrap();
    let mut evaluator = scenario.evaluator().unwrap();
    let r = evaluator.rollout(None).unwrap().clone();
    let rows = |flat: &[f64]| (0..r.len()).map(|k| flat[k * r.joints..(k + 1) * r.joints].to_vec()).collect::<Vec<_>>();
    (r.t.clone(), rows(&r.q), rows(&r.qd))
}

/// The first sample from which joint `j` stays within 2° of `target` (deg).
fn settled(q: &[Vec<f64>], j: usize, target: f64) -> usize {
    (0..q.len()).find(|&k| q[k..].iter().all(|v| (v[j] - target.to_radians()).abs() < 2f64.to_radians())).unwrap()
}

/// Boom (joint 1) and bucket (joint 3) commanded together at full spool: the boom's mean speed
/// while the bucket travels, and after the bucket has settled.
fn boom_waits_for_the_bucket(mode: &str) {
    let (t, q, _) = direct("coupling_boom_bucket", mode);
    // The bucket's travel: from the start until it is 90% of the way to where it settles.
    let bucket_settled = settled(&q, 3, 95.0);
    let (from, to) = (q[0][3], q[bucket_settled][3]);
    let travelling = (0..bucket_settled).find(|&k| (q[k][3] - from).abs() >= 0.9 * (to - from).abs()).unwrap();
    let during = (q[travelling][1] - q[0][1]).abs() / t[travelling];
    let end = t.len() - 1;
    let after = (q[end][1] - q[bucket_settled][1]).abs() / (t[end] - t[bucket_settled]);
    assert!((to - from).abs() > 1.0, "{mode}: the bucket moved first");
    assert!(after > 0.05, "{mode}: the boom moves once the bucket stops: {after} rad/s");
    assert!(during < 0.5 * after, "{mode}: boom {during} rad/s while the bucket moves, {after} rad/s after");
}

/// Swing (joint 0) and stick (joint 2) commanded together: the swing's mean acceleration while
/// the stick moves, and over the second after it stops.
fn swing_speeds_up_once_the_stick_stops(mode: &str) {
    let (t, q, qd) = direct("coupling_swing_stick", mode);
    let stick_done = settled(&q, 2, -50.0);
    let one_second = (stick_done..t.len()).find(|&k| t[k] >= t[stick_done] + 1.0).unwrap_or(t.len() - 1);
    let during = qd[stick_done][0] / t[stick_done];
    let after = (qd[one_second][0] - qd[stick_done][0]) / (t[one_second] - t[stick_done]);
    assert!(
        during > 0.0 && after > 2.0 * during,
        "{mode}: swing acceleration {during} rad/s² with the stick moving, {after} after"
    );
}

#[test]
fn test_1_the_boom_waits_for_the_bucket() {
    boom_waits_for_the_bucket("steady_state");
    boom_waits_for_the_bucket("stalled_pressure");
    boom_waits_for_the_bucket("dynamic");
    boom_waits_for_the_bucket("lwr");
}

#[test]
fn test_2_the_swing_speeds_up_once_the_stick_stops() {
    swing_speeds_up_once_the_stick_stops("steady_state");
    swing_speeds_up_once_the_stick_stops("stalled_pressure");
    swing_speeds_up_once_the_stick_stops("dynamic");
    swing_speeds_up_once_the_stick_stops("lwr");
}

/// The swing alone at full lever across its whole range, in `mode`: (t, swing speed, pump 2 MPa)
/// while the spool is at full stroke toward the goal.
fn swing_alone(mode: &str) -> Vec<(f64, f64, f64)> {
    let path = scenarios_dir().join("coupling_swing_stick.toml");
    let overrides: Vec<Override> = [
        format!("machine.actuator.mode=\"{mode}\""),
        "task.start=[-170.0, 20.0, -110.0, 60.0]".into(),
        "task.goal=[170.0, 20.0, -110.0, 60.0]".into(),
        r#"machine.controller={ type = "spool_p", gain = [60.0, 6.0, 6.0, 6.0] }"#.into(),
    ]
    .iter()
    .map(|s| Override::parse(s).unwrap())
    .collect();
    let scenario = hexopt::load_scenario_with(&path, &overrides).unwrap();
    let mut evaluator = scenario.evaluator().unwrap();
    let r = evaluator.rollout(None).unwrap().clone();
    let pump2 = r.extra_names.iter().position(|c| c == "pump2_pressure_MPa").unwrap();
    (0..r.len())
        .take_while(|&k| r.command[k * r.joints] > 0.0109)
        .map(|k| (r.t[k], r.qd[k * r.joints], r.extras[k * r.extra_names.len() + pump2]))
        .collect()
}

#[test]
fn the_swing_starts_at_its_relief_and_runs_at_top_speed_with_a_steady_pump_pressure() {
    for mode in ["steady_state", "dynamic"] {
        let samples = swing_alone(mode);
        // Accelerating from rest: pump 2 sits just above the 29.4 MPa swing relief.
        let starting: Vec<f64> = samples.iter().filter(|s| s.0 > 0.1 && s.0 < 2.0).map(|s| s.2).collect();
        assert!(starting.iter().all(|&p| p > 29.4 && p < 29.4 + 1.8), "{mode}: {starting:?}");
        // At top speed (from a tenth of a second after it is first within 0.1% of it, while the
        // spool is full): no jumps in the pressure.
        let top = samples.iter().map(|s| s.1).fold(0.0, f64::max);
        let arrived = samples.iter().find(|s| s.1 > 0.999 * top).unwrap().0;
        let cruising: Vec<f64> = samples.iter().filter(|s| s.0 > arrived + 0.1).map(|s| s.2).collect();
        let speeds: Vec<f64> = samples.iter().filter(|s| s.0 > arrived + 0.1).map(|s| s.1).collect();
        let mean_speed = speeds.iter().sum::<f64>() / speeds.len().max(1) as f64;
        assert!(cruising.len() >= 5, "{mode}: {} samples at top speed", cruising.len());
        let (lo, hi) = cruising.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        // The motor swallows all of pump 2's flow: the pump sits at the valve's drops, far below
        // the relief, and the steady-state mode holds it there (the dynamic mode rings as the oil
        // volumes settle, within a few MPa).
        assert!(hi < 5.0, "{mode}: pump 2 up to {hi} MPa at top speed");
        if mode == "steady_state" {
            assert!(hi - lo < 0.5, "{mode}: pump 2 between {lo} and {hi} MPa at top speed");
        }
        // The top speed is what the pump's flow allows: 214.5 L/min through 23.7 cm³/rad at 106:1.
        // (The dynamic mode overshoots it as the pressurized oil expands, and coasts down slowly
        // on the meter-out's braking: 7% above it here.)
        let ideal = 214.5e-3 / 60.0 / (74.0e3 / 106.0 / 29.4e6) / 106.0;
        let band = if mode == "steady_state" { 0.01 } else { 0.1 };
        assert!((mean_speed - ideal).abs() < band * ideal, "{mode}: top speed {mean_speed} rad/s vs {ideal}");
    }
}

/// The first time joint `j` passes `angle` (deg) upward.
fn passes(t: &[f64], q: &[Vec<f64>], j: usize, angle: f64) -> f64 {
    t[(0..q.len()).find(|&k| q[k][j] >= angle.to_radians()).expect("it gets there")]
}

#[test]
fn an_overrunning_bucket_speeds_up_as_its_inertia_allows_in_both_modes_alike() {
    // Test #1's start: the loaded bucket curls with gravity, the meter-out holding it back.
    let (td, qd, _) = direct("coupling_boom_bucket", "dynamic");
    for mode in ["steady_state", "stalled_pressure"] {
        let (ts, qs, qds) = direct("coupling_boom_bucket", mode);
        // The curl's end agrees within 5%; its first half within 30% (the dynamic mode's oil
        // springs the bucket off faster at first).
        for (angle, margin) in [(50.0, 0.3), (80.0, 0.05), (90.0, 0.05)] {
            let (a, b) = (passes(&ts, &qs, 3, angle), passes(&td, &qd, 3, angle));
            assert!((a - b).abs() <= margin * b, "{mode}: bucket past {angle}° at {a} s, dynamic at {b} s");
        }
        // No jump to the meter-out's steady speed on the first step.
        let first_step = qds[1][3].to_degrees();
        assert!(first_step < 30.0, "{mode}: {first_step} °/s after one step");
    }
}

#[test]
fn the_direct_command_of_every_hydraulic_task_settles_under_the_joint_servos_without_swing_overshoot() {
    for name in ["coupling_boom_bucket", "coupling_swing_stick", "excavator_swing_dump", "excavator_truck_loading"] {
        for mode in ["steady_state", "stalled_pressure", "dynamic"] {
            let scenario =
                shipped_with(name, &[actuator(mode), r#"machine.controller={ type = "joint_servo" }"#.to_string()]);
            let task = scenario.task.clone();
            let mut evaluator = scenario.evaluator().unwrap();
            let r = evaluator.rollout(None).unwrap().clone();
            // Settled at the goal: reached, or, where the straight motion runs through an
            // obstacle of the task (the truck, in dynamic mode), at rest there all the same.
            let last = r.len() - 1;
            let at_rest = task.settle_ratio(r.q_at(last), &r.qd[last * r.joints..(last + 1) * r.joints]) <= 1.0;
            assert!(r.reached || (r.collision.is_some() && at_rest), "{name} {mode}: not settled");
            // The swing never passes its goal by more than the goal tolerance.
            let direction = (task.goal[0] - task.start[0]).signum();
            let overshoot = (0..r.len()).map(|k| (r.q[k * r.joints] - task.goal[0]) * direction).fold(0.0, f64::max);
            assert!(overshoot <= task.goal_tolerance[0], "{name} {mode}: the swing overshoots by {overshoot} rad");
        }
    }
}

#[test]
fn released_at_the_goal_the_dynamic_modes_cylinders_come_to_rest_on_their_closed_spools() {
    // On the approach the servos' integrals carry the spools to the valves' metering edges;
    // released within the hold band, they close, and the trapped oil holds each cylinder. Left at
    // an edge (the servos' default), the spool stays where the flow rises steeply with it, and a
    // servo can make the arm ring on its oil there.
    let final_spools = |name: &str, servo: &str| {
        let overrides = [actuator("dynamic"), servo.to_string()];
        let mut evaluator = shipped_with(name, &overrides).evaluator().unwrap();
        let r = evaluator.rollout(None).unwrap().clone();
        assert!(r.reached, "{name}, servo {servo}: not reached");
        let last = r.len() - 1;
        (1..4).map(|j| r.command[last * r.joints + j].abs() * 1e3).collect::<Vec<f64>>()
    };
    let mut widest_unreleased: f64 = 0.0;
    for name in ["coupling_boom_bucket", "coupling_swing_stick", "excavator_swing_dump", "excavator_truck_loading"] {
        let released = final_spools(name, HOLD_AT_THE_GOAL);
        assert!(released.iter().all(|&mm| mm < 5.0), "{name}: the cylinders' spools at rest {released:?} mm");
        widest_unreleased = final_spools(name, NO_RELEASE).into_iter().fold(widest_unreleased, f64::max);
    }
    assert!(widest_unreleased > 8.0, "unreleased, no spool is left at its metering edge: {widest_unreleased} mm");
}

/// How often joint `j`'s velocity reverses by more than `step` (SI) in consecutive samples: a
/// servo chattering at the sample rate.
fn reversals(r: &hexopt::core::Rollout, j: usize, step: f64) -> usize {
    let v: Vec<f64> = r.series(&r.qd, j).collect();
    v.windows(3)
        .filter(|w| (w[1] - w[0]).abs() > step && (w[2] - w[1]).abs() > step && (w[1] - w[0]) * (w[2] - w[1]) < 0.0)
        .count()
}

#[test]
fn a_spool_lag_keeps_the_bucket_servo_from_chattering_at_the_dead_band() {
    // The truck task's initial motion: with spools that move within a step, the bucket stops in
    // a limit cycle at the sample rate (its spool at the dead band's edge, the steady-state valve
    // answering at once); a 50 ms spool lag, a pilot-operated spool's, damps it.
    let path = scenarios_dir().join("excavator_truck_loading.toml");
    let rollout = |lag: &str| {
        let scenario = hexopt::load_scenario_with(
            &path,
            &[Override::parse(&format!("machine.controller.spool_lag={lag}")).unwrap()],
        )
        .unwrap();
        let mut evaluator = scenario.evaluator().unwrap();
        let x0 = evaluator.search().initial_point();
        evaluator.rollout(Some(&x0)).unwrap().clone()
    };
    let three_degrees = 3f64.to_radians();
    let (at_once, lagging) = (rollout("0.0"), rollout("0.05"));
    assert!(
        reversals(&at_once, 3, three_degrees) > 20,
        "the chatter this guards against is gone: {}",
        reversals(&at_once, 3, three_degrees)
    );
    assert!(lagging.reached);
    for j in 0..4 {
        assert_eq!(reversals(&lagging, j, three_degrees), 0, "joint {j} chatters with a 50 ms spool lag");
    }
}

#[test]
fn with_its_pumps_pressure_rising_the_steady_state_replays_the_loading_cycles_nearer_the_dynamic_mode() {
    // Pushed at the steady state's own pump pressure, the loaded boom creeps up to speed at every
    // lift (1.8° behind the dynamic mode a second into the first); pushed by the pressure its
    // pump rises to while the boom takes less than its flow, it lifts with the dynamic mode.
    use crate::support::against_the_dynamic_mode;
    use hexopt::commands::compare;
    let models = [r#"{ type = "hydraulic" }"#, r#"{ type = "hydraulic", take_up = "stalled_pressure" }"#];
    let replays = compare(&against_the_dynamic_mode("loading_cycles.csv", &models, temp_dir("take-up"))).unwrap();
    let (steady, stalled) = (replays[0].summary.mean_relative, replays[1].summary.mean_relative);
    assert!(stalled < 0.033, "rising pressure: mean tip error {:.2} % of the reach", 100.0 * stalled);
    assert!(
        stalled < 0.75 * steady,
        "rising pressure {:.2} %, steady pressure {:.2} %",
        100.0 * stalled,
        100.0 * steady
    );
    let boom = |k: usize| replays[k].summary.mean_share("boom").expect("the boom's share");
    assert!(boom(1) < 0.5 * boom(0), "the boom's share: {:.3} m rising, {:.3} m steady", boom(1), boom(0));
    // The same levers with the load leaving at each dump and back at the next dig (the file's
    // `loaded` column): the lighter return swings keep the rising pressure nearer still.
    let dumping =
        compare(&against_the_dynamic_mode("loading_cycles_dumping.csv", &models, temp_dir("take-up-dumping"))).unwrap();
    let (steady, stalled) = (dumping[0].summary.mean_relative, dumping[1].summary.mean_relative);
    assert!(
        stalled < 0.03 && stalled < 0.5 * steady,
        "dumping its load: rising pressure {:.2} %, steady pressure {:.2} % of the reach",
        100.0 * stalled,
        100.0 * steady
    );
}

#[test]
fn the_dynamic_mode_refuses_a_take_up_naming_the_key() {
    let path = scenarios_dir().join("excavator_swing_dump.toml");
    let set =
        Override::parse(r#"machine.actuator={ type = "hydraulic", mode = "dynamic", take_up = "stalled_pressure" }"#);
    let Err(error) = hexopt::load_scenario_with(&path, &[set.unwrap()]) else {
        panic!("a dynamic take-up was accepted")
    };
    let message = error.to_string();
    assert!(message.contains("machine.actuator.take_up") && message.contains("steady_state"), "{message}");
}
