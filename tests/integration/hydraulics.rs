//! The hydraulic model through whole simulations: the seed's two coupling tests, in both modes.

use hexopt::core::scenario::Override;

use super::support::scenarios_dir;

/// Simulates commanding the goal at once in `mode` and returns the samples as (t, q, qd).
fn direct(name: &str, mode: &str) -> (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let path = scenarios_dir().join(format!("{name}.toml"));
    let overrides = [Override::parse(&format!("machine.actuator.mode=\"{mode}\"")).unwrap()];
    let scenario = hexopt::load_scenario_with(&path, &overrides).unwrap();
    let mut evaluator = scenario.evaluator();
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
    boom_waits_for_the_bucket("dynamic");
}

#[test]
fn test_2_the_swing_speeds_up_once_the_stick_stops() {
    swing_speeds_up_once_the_stick_stops("steady_state");
    swing_speeds_up_once_the_stick_stops("dynamic");
}
