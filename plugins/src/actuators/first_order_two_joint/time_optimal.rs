//! The time-optimal limit of the toy task, by dynamic programming on the two-joint state,
//! independent of any search space.
//!
//! The toy model is first order, so its state is the joint positions x = (θ, φ) and
//! ẋ = f(x, u) with u = (θ_cmd, φ_cmd) any commands inside the joint limits. The least time to
//! reach the goal set G (every joint within its tolerance) solves the minimum-time
//! Hamilton–Jacobi–Bellman equation; it is computed with the semi-Lagrangian scheme
//!
//!   V(x) = min over u of [ h(x,u) + V(x + h(x,u)·f(x,u)) ],   V = 0 on G,
//!
//! on a grid of spacing Δ, where h(x,u) = Δ / max(|θ̇|, |φ̇|) moves about one cell, and V
//! between grid points is bilinear. The commands tried per joint are its two limits (full speed
//! either way), the goal, and holding still: the velocities are monotone in the commands, so a
//! time-optimal command is at a limit, or holds, or settles on the goal. Gauss–Seidel sweeps in
//! alternating directions repeat until V stops changing. As Δ shrinks V converges to the optimal
//! time; the optimal feedback, simulated with the model's own exact-lag steps, gives a motion that
//! achieves it (`policy_time_s`), so the two bracket the limit. The goal condition is the
//! simulator's without "the final target is active", a relaxation: no command program of any
//! search space can beat it.

use hexopt_core::Task;
use serde::Serialize;

use super::{FirstOrderTwoJoint, lag};

/// The least time in which any command program could do a task, for models simple enough to
/// solve (the toy model), bracketed by methods independent of the search: a proven lower bound,
/// a command program that achieves a time (an upper bound), and an estimate between them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeOptimalLimit {
    /// No command program, simulated at the scenario's time step, reaches the goal sooner, s.
    pub lower_bound_s: f64,
    /// The same bound for the model in continuous time, s.
    pub continuous_lower_bound_s: f64,
    /// How the bound is proved.
    pub lower_bound_method: String,
    /// A command program that reaches the goal in this time when simulated, s: an upper bound
    /// on the least time.
    pub achieved_s: f64,
    /// How that program was found.
    pub achieved_method: String,
    /// Its commands, held for `achieved_interval_s` each, then the goal: rows of each joint's
    /// command (display units).
    pub achieved_commands: Vec<Vec<f64>>,
    /// How long each of those commands is held, s.
    pub achieved_interval_s: f64,
    /// An estimate of the least time, s (neither bound).
    pub estimate_s: f64,
    /// The estimate's optimal feedback simulated, s.
    pub policy_time_s: f64,
    /// How the estimate was computed.
    pub estimate_method: String,
    /// Grid spacing of the estimate, display units.
    pub resolution: f64,
    /// The estimate's optimal motion: rows of t (s) and each joint (display units).
    pub path: Vec<Vec<f64>>,
}

struct Grid {
    lo: [f64; 2],
    step: f64,
    n: [usize; 2],
    v: Vec<f64>,
}

impl Grid {
    fn at(&self, i: usize, j: usize) -> f64 {
        self.v[i * self.n[1] + j]
    }

    /// Bilinear value at x, clamped into the grid.
    fn value(&self, x: [f64; 2]) -> f64 {
        let mut cell = [0usize; 2];
        let mut frac = [0.0; 2];
        for d in 0..2 {
            let s = ((x[d] - self.lo[d]) / self.step).clamp(0.0, (self.n[d] - 1) as f64);
            cell[d] = (s.floor() as usize).min(self.n[d] - 2);
            frac[d] = s - cell[d] as f64;
        }
        let [i, j] = cell;
        let [a, b] = frac;
        (1.0 - a) * ((1.0 - b) * self.at(i, j) + b * self.at(i, j + 1))
            + a * ((1.0 - b) * self.at(i + 1, j) + b * self.at(i + 1, j + 1))
    }
}

impl FirstOrderTwoJoint {
    /// Joint velocities at x under commands u (continuous time: the stick sees the swing
    /// velocity these commands give).
    fn velocity(&self, x: [f64; 2], u: [f64; 2]) -> [f64; 2] {
        let swing_speed = (u[0] - x[0]) / self.swing_tau(x[1]);
        [swing_speed, (u[1] - x[1]) / self.stick_tau(x[1], u[1], swing_speed)]
    }

    fn commands(&self, x: [f64; 2], goal: &[f64]) -> [[f64; 2]; 16] {
        let levels = |joint: &hexopt_core::Joint, here: f64, goal: f64| [joint.min, joint.max, goal, here];
        let (a, b) = (levels(&self.swing, x[0], goal[0]), levels(&self.stick, x[1], goal[1]));
        std::array::from_fn(|k| [a[k / 4], b[k % 4]])
    }

    /// The best step from x: (time to go through it, the commands).
    fn best_step(&self, grid: &Grid, x: [f64; 2], goal: &[f64]) -> (f64, [f64; 2]) {
        let mut best = (f64::INFINITY, [x[0], x[1]]);
        for u in self.commands(x, goal) {
            let f = self.velocity(x, u);
            let speed = f[0].abs().max(f[1].abs());
            if speed < 1e-12 {
                continue;
            }
            let h = grid.step / speed;
            let value = h + grid.value([x[0] + h * f[0], x[1] + h * f[1]]);
            if value < best.0 {
                best = (value, u);
            }
        }
        best
    }

    /// The value grid of the dynamic program, and the sweeps it took.
    fn value_grid(&self, task: &Task, grid_deg: f64) -> (Grid, usize) {
        let step = grid_deg.to_radians();
        let joints = [&self.swing, &self.stick];
        let n = joints.map(|j| (j.range() / step).ceil() as usize + 1);
        let lo = joints.map(|j| j.min);
        let in_goal = |x: [f64; 2]| (0..2).all(|d| (x[d] - task.goal[d]).abs() <= task.goal_tolerance[d]);
        let point = |i: usize, j: usize| {
            [(lo[0] + i as f64 * step).min(joints[0].max), (lo[1] + j as f64 * step).min(joints[1].max)]
        };
        let far = 1e6;
        let mut grid = Grid { lo, step, n, v: vec![far; n[0] * n[1]] };
        for i in 0..n[0] {
            for j in 0..n[1] {
                if in_goal(point(i, j)) {
                    grid.v[i * n[1] + j] = 0.0;
                }
            }
        }
        let mut sweeps = 0;
        loop {
            sweeps += 1;
            let mut change: f64 = 0.0;
            let (rev_i, rev_j) = (sweeps % 2 == 0, (sweeps / 2) % 2 == 0);
            for ii in 0..n[0] {
                let i = if rev_i { n[0] - 1 - ii } else { ii };
                for jj in 0..n[1] {
                    let j = if rev_j { n[1] - 1 - jj } else { jj };
                    let x = point(i, j);
                    if in_goal(x) {
                        continue;
                    }
                    let (value, _) = self.best_step(&grid, x, &task.goal);
                    let old = grid.v[i * n[1] + j];
                    if value < old {
                        change = change.max(old - value);
                        grid.v[i * n[1] + j] = value;
                    }
                }
            }
            if change < 1e-9 || sweeps >= 5000 {
                break;
            }
        }
        (grid, sweeps)
    }

    /// The least time from the task's start to its goal, bracketed: the proven lower bound, a
    /// command program found by direct shooting and replayed at the simulator's step `dt`, and
    /// the dynamic program's estimate on a grid of `grid_deg`.
    pub fn time_optimal(&self, task: &Task, grid_deg: f64, dt: f64) -> TimeOptimalLimit {
        let (grid, sweeps) = self.value_grid(task, grid_deg);
        let n = grid.n;
        let x0 = [task.start[0], task.start[1]];
        let estimate_s = grid.value(x0);
        let (policy_time_s, path) = self.follow_policy(&grid, x0, task);
        let goal = [task.goal[0], task.goal[1]];
        let tolerance = [task.goal_tolerance[0], task.goal_tolerance[1]];
        let lower_bound_s = self.lower_bound(x0, goal, tolerance, dt);
        let continuous_lower_bound_s = self.lower_bound(x0, goal, tolerance, 0.0);
        let shot = self.shoot(x0, goal, tolerance, continuous_lower_bound_s, 2.0 * policy_time_s.max(1.0), dt);
        let joints = [&self.swing, &self.stick];
        TimeOptimalLimit {
            lower_bound_s,
            continuous_lower_bound_s,
            lower_bound_method: format!(
                "relaxation: the swing at its fastest for the least reach the stick can have at each moment \
                 (its fastest lag in, and out again to the goal by the end), within one {dt} s step's stick motion, \
                 less one step for the time-to-goal interpolation"
            ),
            achieved_s: shot.replayed_s,
            achieved_method: format!(
                "direct shooting: {} commands held for equal intervals, on the smoothed model (projected Gauss-Newton, \
                 duration bisected), replayed through the exact model at {dt} s steps",
                shot.commands.len()
            ),
            achieved_commands: shot
                .commands
                .iter()
                .map(|u| (0..2).map(|d| joints[d].to_display(u[d])).collect())
                .collect(),
            achieved_interval_s: shot.interval_s,
            estimate_s,
            policy_time_s,
            estimate_method: format!(
                "dynamic programming (semi-Lagrangian, minimum-time HJB) on a {}x{} grid of {grid_deg} deg, {sweeps} sweeps",
                n[0], n[1]
            ),
            resolution: grid_deg,
            path,
        }
    }

    /// Simulates the optimal feedback with 1 ms exact-lag steps until the goal set.
    fn follow_policy(&self, grid: &Grid, x0: [f64; 2], task: &Task) -> (f64, Vec<Vec<f64>>) {
        let dt = 1e-3;
        let (mut x, mut swing_speed, mut t) = (x0, 0.0, 0.0);
        let mut path = vec![vec![0.0, x[0].to_degrees(), x[1].to_degrees()]];
        let in_goal = |x: [f64; 2]| (0..2).all(|d| (x[d] - task.goal[d]).abs() <= task.goal_tolerance[d]);
        let mut steps = 0usize;
        while !in_goal(x) && t < task.horizon {
            let (_, u) = self.best_step(grid, x, &task.goal);
            let tau_sw = self.swing_tau(x[1]);
            let tau_st = self.stick_tau(x[1], u[1], swing_speed);
            let (swing, speed) = lag(x[0], u[0], tau_sw, dt);
            let (stick, _) = lag(x[1], u[1], tau_st, dt);
            (x, swing_speed) = ([swing, stick], speed);
            t += dt;
            steps += 1;
            if steps % 10 == 0 {
                path.push(vec![t, x[0].to_degrees(), x[1].to_degrees()]);
            }
        }
        path.push(vec![t, x[0].to_degrees(), x[1].to_degrees()]);
        (t, path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuators::first_order_two_joint::FirstOrderTwoJointConfig;
    use crate::linkages::two_joint_arm::TwoJointArmConfig;
    use hexopt_core::traits::LinkageConfig;

    fn toy_task() -> Task {
        Task::positional(
            vec![0.0, (-90f64).to_radians()],
            vec![std::f64::consts::PI, (-90f64).to_radians()],
            2f64.to_radians(),
            20.0,
        )
    }

    fn model() -> FirstOrderTwoJoint {
        let linkage = TwoJointArmConfig::default().build().unwrap();
        FirstOrderTwoJointConfig::default().model(linkage.joints())
    }

    #[test]
    fn without_coupling_the_limit_is_the_closed_form_time_of_a_full_command() {
        // With constant time constants the optimum commands the swing to its limit (210°) all
        // the way: 178° of 210° takes τ·ln(210/32) with τ = 1.5 s.
        let task = toy_task();
        let m = crate::actuators::first_order_two_joint::tests::uncoupled();
        let exact = 1.5 * (210.0f64 / 32.0).ln();
        let r = m.time_optimal(&task, 1.0, 0.01);
        assert!((r.estimate_s - exact).abs() < 0.02 * exact, "{} vs {exact}", r.estimate_s);
        assert!((r.policy_time_s - exact).abs() < 0.01 * exact, "{} vs {exact}", r.policy_time_s);
        // The bracket: the proven bound below the optimum, the shot program's replay above it.
        assert!(r.lower_bound_s <= exact && r.lower_bound_s > 0.98 * exact, "{} vs {exact}", r.lower_bound_s);
        assert!(r.achieved_s >= exact - 0.01 && r.achieved_s < 1.01 * exact, "{} vs {exact}", r.achieved_s);
    }

    #[test]
    fn the_limit_converges_as_the_grid_is_refined_and_the_policy_achieves_it() {
        let task = toy_task();
        let m = model();
        let coarse = m.time_optimal(&task, 2.0, 0.01);
        let fine = m.time_optimal(&task, 1.0, 0.01);
        assert!(
            (coarse.estimate_s - fine.estimate_s).abs() < 0.03 * fine.estimate_s,
            "{} vs {}",
            coarse.estimate_s,
            fine.estimate_s
        );
        assert!(
            (fine.policy_time_s - fine.estimate_s).abs() < 0.03 * fine.estimate_s,
            "{} vs {}",
            fine.policy_time_s,
            fine.estimate_s
        );
        // Pulling the stick in beats swinging with it at −90° and a full command (τ_sw = 1.5 s).
        assert!(fine.estimate_s < 1.5 * (210.0f64 / 32.0).ln());
        // The proven bound is below the estimate and the program the shooting found; that
        // program is within 2% of the estimate.
        assert!(fine.lower_bound_s < fine.continuous_lower_bound_s && fine.continuous_lower_bound_s < fine.estimate_s);
        assert!(fine.lower_bound_s < fine.achieved_s && fine.achieved_s < 1.02 * fine.estimate_s, "{fine:?}");
    }
}
