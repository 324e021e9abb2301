//! The hydraulic model through whole simulations: the seed's two coupling tests.

use super::support::shipped;

/// Simulates commanding the goal at once and returns the rollout's samples as (t, q, qd) rows.
fn direct(name: &str) -> (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let scenario = shipped(name);
    let mut evaluator = scenario.evaluator();
    let r = evaluator.rollout(None).unwrap().clone();
    let rows = |flat: &[f64]| (0..r.len()).map(|k| flat[k * r.joints..(k + 1) * r.joints].to_vec()).collect::<Vec<_>>();
    (r.t.clone(), rows(&r.q), rows(&r.qd))
}

#[test]
fn test_1_the_boom_waits_for_the_bucket() {
    // Boom (joint 1) and bucket (joint 3) commanded together at full spool.
    let (t, q, qd) = direct("coupling_boom_bucket");
    let bucket_done = (0..t.len()).find(|&k| qd[k][3].abs() < 1e-3 && k > 5).expect("the bucket stops");
    let bucket_peak = qd.iter().map(|v| v[3].abs()).fold(0.0, f64::max);
    // While the bucket moves at more than half its top speed (its spool full open).
    let boom_speed_while_bucket_moves =
        (1..bucket_done).filter(|&k| qd[k][3].abs() > 0.5 * bucket_peak).map(|k| qd[k][1].abs()).fold(0.0, f64::max);
    let boom_speed_after = (bucket_done..t.len()).map(|k| qd[k][1].abs()).fold(0.0, f64::max);
    assert!(
        boom_speed_while_bucket_moves < 0.5 * boom_speed_after,
        "{boom_speed_while_bucket_moves} vs {boom_speed_after} rad/s"
    );
    assert!(q[bucket_done][3] - q[0][3] > 1.0, "the bucket did move first");
    assert!(q.last().unwrap()[1] - q[0][1] > 0.5, "and then the boom");
}

#[test]
fn test_2_the_swing_speeds_up_once_the_stick_stops() {
    // Swing (joint 0) and stick (joint 2) commanded together.
    let (t, _, qd) = direct("coupling_swing_stick");
    let stick_done = (1..t.len()).find(|&k| qd[k][2].abs() < 1e-3 && k > 5).expect("the stick stops");
    let accel = |a: usize, b: usize| (qd[b][0] - qd[a][0]) / (t[b] - t[a]);
    let during = accel(1, stick_done);
    let after = accel(stick_done, (stick_done + 25).min(t.len() - 1));
    assert!(
        during > 0.0 && after > 2.0 * during,
        "swing acceleration {during} rad/s² with the stick moving, {after} after"
    );
}
