//! A second, independent method for the toy task's least time: direct shooting of a command
//! stream on a smoothed model, replayed through the exact one.
//!
//! The commands are held over N equal intervals of a duration T, then the goal is commanded. For
//! a given T, the commands that bring the smoothed continuous model (the coupling's switch and
//! saturation replaced by smooth functions, integrated by RK4) closest to the goal at T are found
//! by projected gradient descent in the box of joint limits; T is bisected for the shortest
//! duration at which that distance is zero. The stream found is then replayed through the model's
//! own exact-lag steps at the simulator's step, commanding it exactly as the `temporal` search
//! space would: its time to goal there is what a real command program achieves, an upper bound
//! on the least time. It shares nothing with the dynamic program or the lower bound.

use super::{FirstOrderTwoJoint, lag};

/// Intervals of the command stream.
pub const INTERVALS: usize = 24;
/// The smoothed model aims this far inside the goal tolerance, so the exact replay lands in it.
const AIM: f64 = 0.98;

/// A command stream and what its replay achieved.
#[derive(Debug, Clone)]
pub struct Shot {
    /// Interval length, s.
    pub interval_s: f64,
    /// Commands (swing, stick; rad), one pair per interval.
    pub commands: Vec<[f64; 2]>,
    /// Time to goal of the replay through the exact model, s (infinite if it did not arrive).
    pub replayed_s: f64,
}

impl FirstOrderTwoJoint {
    /// The smoothed model's state after `commands` held over intervals of `h` s, from `start`.
    fn shoot_smoothed(&self, start: [f64; 2], commands: &[[f64; 2]], h: f64) -> [f64; 2] {
        let c = &self.config;
        let rate = |x: [f64; 2], u: [f64; 2]| {
            let swing_speed = (u[0] - x[0]) / self.swing_tau(x[1]);
            let moving_in = ((x[1] - u[1]) / 0.01).tanh();
            let s = (swing_speed * swing_speed + 1e-6).sqrt() / self.swing_speed_max;
            let saturated = s / (1.0 + s.powi(8)).powf(0.125);
            let tau_st = c.stick_tau + c.stick_tau_coupling * moving_in * saturated;
            [swing_speed, (u[1] - x[1]) / tau_st]
        };
        let sub = (h / 0.01).ceil().max(1.0) as usize;
        let dt = h / sub as f64;
        let mut x = start;
        for &u in commands {
            for _ in 0..sub {
                let k1 = rate(x, u);
                let k2 = rate([x[0] + 0.5 * dt * k1[0], x[1] + 0.5 * dt * k1[1]], u);
                let k3 = rate([x[0] + 0.5 * dt * k2[0], x[1] + 0.5 * dt * k2[1]], u);
                let k4 = rate([x[0] + dt * k3[0], x[1] + dt * k3[1]], u);
                for d in 0..2 {
                    x[d] += dt / 6.0 * (k1[d] + 2.0 * k2[d] + 2.0 * k3[d] + k4[d]);
                }
            }
        }
        x
    }

    /// How far the smoothed model ends outside the aimed band around the goal, per joint (rad).
    fn miss(&self, start: [f64; 2], goal: [f64; 2], tolerance: [f64; 2], commands: &[[f64; 2]], h: f64) -> [f64; 2] {
        let x = self.shoot_smoothed(start, commands, h);
        [0, 1].map(|d| {
            let off = x[d] - goal[d];
            off.signum() * (off.abs() - AIM * tolerance[d]).max(0.0)
        })
    }

    /// Projected Gauss–Newton (Levenberg–Marquardt) on the miss over the commands, from
    /// `commands`: the least-norm step that zeroes the linearized miss, clipped into the joint
    /// limits. Returns the miss's norm at the end.
    fn descend(&self, start: [f64; 2], goal: [f64; 2], tolerance: [f64; 2], commands: &mut [[f64; 2]], h: f64) -> f64 {
        let limits = [[self.swing.min, self.swing.max], [self.stick.min, self.stick.max]];
        let norm = |r: [f64; 2]| (r[0] * r[0] + r[1] * r[1]).sqrt();
        let mut r = self.miss(start, goal, tolerance, commands, h);
        let mut damping = 1e-6;
        let n = commands.len();
        let mut jacobian = vec![[[0.0; 2]; 2]; n];
        for _ in 0..40 {
            if norm(r) == 0.0 {
                break;
            }
            let eps = 1e-6;
            for i in 0..n {
                for d in 0..2 {
                    let keep = commands[i][d];
                    // Step inward from a limit so the difference stays inside the box.
                    let e = if keep + eps > limits[d][1] { -eps } else { eps };
                    commands[i][d] = keep + e;
                    let shifted = self.miss(start, goal, tolerance, commands, h);
                    commands[i][d] = keep;
                    jacobian[i][d] = [(shifted[0] - r[0]) / e, (shifted[1] - r[1]) / e];
                }
            }
            // The least-norm step over the free commands: a command at a limit that the step
            // would push further out is held (an active set, refined twice).
            let mut improved = false;
            for _ in 0..20 {
                let mut free = vec![[true; 2]; n];
                let mut step = vec![[0.0; 2]; n];
                for _ in 0..3 {
                    let mut jjt = [[damping, 0.0], [0.0, damping]];
                    for (row, f) in jacobian.iter().zip(&free) {
                        for (col, &is_free) in row.iter().zip(f) {
                            if is_free {
                                for a in 0..2 {
                                    for b in 0..2 {
                                        jjt[a][b] += col[a] * col[b];
                                    }
                                }
                            }
                        }
                    }
                    let det = jjt[0][0] * jjt[1][1] - jjt[0][1] * jjt[1][0];
                    let y = [(jjt[1][1] * r[0] - jjt[0][1] * r[1]) / det, (jjt[0][0] * r[1] - jjt[1][0] * r[0]) / det];
                    let mut changed = false;
                    for i in 0..n {
                        for d in 0..2 {
                            let j = jacobian[i][d];
                            step[i][d] = if free[i][d] { -(j[0] * y[0] + j[1] * y[1]) } else { 0.0 };
                            let at_low = commands[i][d] <= limits[d][0] && step[i][d] < 0.0;
                            let at_high = commands[i][d] >= limits[d][1] && step[i][d] > 0.0;
                            if free[i][d] && (at_low || at_high) {
                                free[i][d] = false;
                                changed = true;
                            }
                        }
                    }
                    if !changed {
                        break;
                    }
                }
                let trial: Vec<[f64; 2]> = commands
                    .iter()
                    .zip(&step)
                    .map(|(u, s)| [0, 1].map(|d| (u[d] + s[d]).clamp(limits[d][0], limits[d][1])))
                    .collect();
                let rt = self.miss(start, goal, tolerance, &trial, h);
                if norm(rt) < norm(r) {
                    commands.copy_from_slice(&trial);
                    r = rt;
                    damping = (damping * 0.3).max(1e-12);
                    improved = true;
                    break;
                }
                damping *= 10.0;
            }
            if !improved {
                break;
            }
        }
        norm(r)
    }

    /// Replays `commands` (intervals of `h`, then the goal) through the exact model at steps of
    /// `dt`, as the simulator does: the time to goal once the goal is commanded and every joint
    /// is within its tolerance.
    fn replay(
        &self,
        start: [f64; 2],
        goal: [f64; 2],
        tolerance: [f64; 2],
        commands: &[[f64; 2]],
        h: f64,
        dt: f64,
    ) -> f64 {
        let (mut x, mut swing_speed) = (start, 0.0);
        let horizon = 4.0 * h * commands.len() as f64 + 20.0;
        let mut t = 0.0;
        let mut k = 0usize;
        while t <= horizon {
            let interval = (t / h + 1e-9).floor() as usize;
            let final_active = interval >= commands.len();
            if final_active && (0..2).all(|d| (x[d] - goal[d]).abs() <= tolerance[d]) {
                return t;
            }
            let u = if final_active { goal } else { commands[interval] };
            let u = [u[0].clamp(self.swing.min, self.swing.max), u[1].clamp(self.stick.min, self.stick.max)];
            let tau_sw = self.swing_tau(x[1]);
            let tau_st = self.stick_tau(x[1], u[1], swing_speed);
            let (swing, speed) = lag(x[0], u[0], tau_sw, dt);
            let (stick, _) = lag(x[1], u[1], tau_st, dt);
            (x, swing_speed) = ([swing, stick], speed);
            k += 1;
            t = k as f64 * dt;
        }
        f64::INFINITY
    }

    /// The shortest command stream of `INTERVALS` intervals the shooting finds, with a duration
    /// between `from` and `to` s, replayed at steps of `dt`.
    pub fn shoot(&self, start: [f64; 2], goal: [f64; 2], tolerance: [f64; 2], from: f64, to: f64, dt: f64) -> Shot {
        // First guesses, bang-bang: the swing to its far limit, the stick fully in and then
        // fully out, switching at one of a few fractions of the duration.
        let far = if goal[0] >= start[0] { self.swing.max } else { self.swing.min };
        let guess = |switch: f64| -> Vec<[f64; 2]> {
            (0..INTERVALS)
                .map(|i| {
                    [far, if (i as f64 + 0.5) < switch * INTERVALS as f64 { self.stick.min } else { self.stick.max }]
                })
                .collect()
        };
        // The commands the shooting finds to arrive by `duration` on the smoothed model, and
        // their replay's time to goal.
        let attempt = |duration: f64| -> Option<(Vec<[f64; 2]>, f64)> {
            let h = duration / INTERVALS as f64;
            [0.5, 0.6, 0.7, 0.4, 0.8].into_iter().find_map(|switch| {
                let mut commands = guess(switch);
                if self.descend(start, goal, tolerance, &mut commands, h) > 0.0 {
                    return None;
                }
                let replayed = self.replay(start, goal, tolerance, &commands, h, dt);
                replayed.is_finite().then_some((commands, replayed))
            })
        };
        let mut best: Option<Shot> = None;
        let mut keep = |commands: Vec<[f64; 2]>, replayed_s: f64, duration: f64| {
            if best.as_ref().is_none_or(|b| replayed_s < b.replayed_s) {
                best = Some(Shot { interval_s: duration / INTERVALS as f64, commands, replayed_s });
            }
        };
        // Up from the lower bound in steps of 3% to the first duration that arrives, then bisect.
        let (mut lo, mut hi) = (from, from);
        loop {
            hi = (hi * 1.03).min(to);
            if let Some((commands, replayed)) = attempt(hi) {
                keep(commands, replayed, hi);
                break;
            }
            if hi >= to {
                return Shot { interval_s: to / INTERVALS as f64, commands: guess(0.5), replayed_s: f64::INFINITY };
            }
            lo = hi;
        }
        for _ in 0..10 {
            let mid = 0.5 * (lo + hi);
            match attempt(mid) {
                Some((commands, replayed)) => {
                    keep(commands, replayed, mid);
                    hi = mid;
                }
                None => lo = mid,
            }
        }
        best.expect("the first attempt arrived")
    }
}
