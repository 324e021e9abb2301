//! `joint_servo`: the machine's joint position controllers in state-space form (proposal Fig. 20),
//! each joint's spool from its position error and velocity. Each joint is steered to a desired
//! velocity that the error allows: v* = sign(e)·min(k·|e|, √(2·a·|e|)), proportional near the
//! target and, farther out, the speed from which the joint can still stop at the target at the
//! deceleration a. The spool is g·(v* − q̇) plus an integral of that term, inside the spool's
//! stroke. So the swing is braked early enough that it stops at the target: its deceleration is
//! that of the relief-limited braking torque over the largest swing inertia of the task's start
//! and goal poses (with the payload), taken with a safety margin; a swing faster than v* gets the
//! spool reversed, and the motor, driven against it, brakes at its relief. On the approach the
//! integral carries a cylinder's spool to the open-centre valve's metering edge; within a band of
//! the goal (`hold_band`, off by default) it can be released, so that the spool closes and holds
//! the joint.

use hexopt_core::MachineState;
use hexopt_core::error::BuildError;
use hexopt_core::traits::{BuildContext, CommandKind, Controller, ControllerConfig};
use serde::{Deserialize, Serialize};

/// Configuration of the joint servos (display units: degrees for revolute joints).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JointServoConfig {
    /// Desired speed per unit of position error near the target, 1/s, per joint.
    pub position_gain: Vec<f64>,
    /// Spool per unit of speed error, mm per display unit per second, per joint.
    pub velocity_gain: Vec<f64>,
    /// Rate at which the spool integrates the speed-error term, 1/s, per joint: an open-centre
    /// valve passes less pressure at part stroke, and a heavy boom near its target stalls
    /// without it.
    pub integral_gain: Vec<f64>,
    /// The deceleration each joint plans to stop at, display units per s²; 0 for a joint whose
    /// deceleration comes from `swing_brake_torque` and the linkage's inertia (the first).
    pub deceleration: Vec<f64>,
    /// The swing's braking torque, N·m.
    pub swing_brake_torque: f64,
    /// The share of the computed deceleration the profile plans for.
    pub brake_margin: f64,
    /// Full spool stroke, mm.
    pub stroke: f64,
    /// The spools' own time constant, s: each follows its command with this first-order lag, as
    /// a pilot-operated spool does (without it the servos limit-cycle at the sample rate near a
    /// stop); 0 moves it within the step.
    pub spool_lag: f64,
    /// Within this distance of the task's goal (display units, per joint, below the goal
    /// tolerance; 0: never) a joint's integral is released: its spool leaves the valve's metering
    /// edge, where the integral held it on the approach, and closes, and the closed spool holds
    /// the joint on its trapped oil. Held at the edge, where the flow rises steeply with the
    /// spool, the servo can make the arm ring on its oil.
    pub hold_band: Vec<f64>,
    /// The time constant of that release, s (0: at once).
    pub hold_release: f64,
}

impl Default for JointServoConfig {
    fn default() -> Self {
        JointServoConfig {
            position_gain: vec![1.5, 2.0, 2.0, 2.0],
            velocity_gain: vec![2.0, 0.5, 0.3, 0.15],
            integral_gain: vec![0.0, 2.0, 2.0, 2.0],
            deceleration: vec![0.0, 40.0, 60.0, 120.0],
            swing_brake_torque: 74_000.0,
            brake_margin: 0.7,
            stroke: 11.0,
            spool_lag: 0.05,
            hold_band: vec![0.0; 4],
            hold_release: 0.1,
        }
    }
}

hexopt_core::plugin! {
    name: "joint_servo",
    summary: "Joint position controllers with velocity feedback; the swing braked to stop at its target",
    example: r#"type = "joint_servo"
position_gain = [1.5, 2.0, 2.0, 2.0]       # 1/s: desired speed per unit of error near the target
velocity_gain = [2.0, 0.5, 0.3, 0.15]      # mm of spool per deg/s of speed error
integral_gain = [0.0, 2.0, 2.0, 2.0]       # 1/s: how fast the spool integrates that term (holds a load the valve's open centre lets sag)
deceleration = [0.0, 40.0, 60.0, 120.0]    # deg/s2 each joint can stop at; 0: from the swing's braking torque
swing_brake_torque = 74000.0               # N m: the swing's relief-limited braking torque (CAT 320 sheet)
brake_margin = 0.7                         # share of that deceleration the profile plans for
stroke = 11.0                              # mm, full spool stroke
spool_lag = 0.05                           # s: the spools' time constant, a pilot-operated spool's (0: within the step; the servos then chatter near a stop)
hold_band = [0.0, 0.0, 0.0, 0.0]           # deg: within this of the goal a joint's integral is released, so its spool closes and holds it (0: never)
hold_release = 0.1                         # s: the time constant of that release (0: at once)
"#,
    impl ControllerConfig for JointServoConfig {
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Controller>, BuildError> {
            let joints = ctx.linkage.joints();
            for (key, values) in [
                ("position_gain", &self.position_gain),
                ("velocity_gain", &self.velocity_gain),
                ("integral_gain", &self.integral_gain),
                ("deceleration", &self.deceleration),
                ("hold_band", &self.hold_band),
            ] {
                if values.len() != joints.len() {
                    return Err(BuildError::new(
                        key,
                        format!("has {} values but the linkage has {} joints", values.len(), joints.len()),
                    ));
                }
            }
            for (i, joint) in joints.iter().enumerate() {
                BuildError::check_range(&format!("position_gain[{i}]"), self.position_gain[i], 1e-3, 100.0)?;
                BuildError::check_range(&format!("velocity_gain[{i}]"), self.velocity_gain[i], 1e-3, 1e3)?;
                BuildError::check_range(&format!("integral_gain[{i}]"), self.integral_gain[i], 0.0, 100.0)?;
                BuildError::check_range(&format!("deceleration[{i}]"), self.deceleration[i], 0.0, 1e5)?;
                BuildError::check_range(&format!("hold_band[{i}]"), self.hold_band[i], 0.0, 1e3)?;
                let tolerance = ctx.task.goal_tolerance[i];
                if joint.from_display(self.hold_band[i]) >= tolerance {
                    return Err(BuildError::new(
                        format!("hold_band[{i}]"),
                        format!(
                            "{} is not below the task's goal tolerance {}: a joint released within it may come to rest there, short of the goal",
                            self.hold_band[i],
                            joint.to_display(tolerance)
                        ),
                    ));
                }
            }
            BuildError::check_range("swing_brake_torque", self.swing_brake_torque, 1.0, 1e8)?;
            BuildError::check_range("brake_margin", self.brake_margin, 0.05, 1.0)?;
            BuildError::check_range("stroke", self.stroke, 0.1, 100.0)?;
            BuildError::check_range("spool_lag", self.spool_lag, 0.0, 10.0)?;
            BuildError::check_range("hold_release", self.hold_release, 0.0, 10.0)?;
            let mut deceleration = Vec::with_capacity(joints.len());
            for (i, joint) in joints.iter().enumerate() {
                let a = if self.deceleration[i] > 0.0 {
                    joint.from_display(self.deceleration[i])
                } else {
                    // From the braking torque over the largest inertia of the task's poses: its
                    // start, its segments' goals and its goal.
                    let task = ctx.task;
                    let inertia = std::iter::once(&task.start)
                        .chain(task.segments.iter().map(|s| &s.goal))
                        .chain(std::iter::once(&task.goal))
                        .filter_map(|q| ctx.linkage.dynamics(q, &vec![0.0; q.len()]).map(|d| d.mass[(i, i)]))
                        .fold(0.0, f64::max);
                    if inertia <= 0.0 {
                        return Err(BuildError::new(
                            format!("deceleration[{i}]"),
                            format!(
                                "0 asks for the deceleration from the braking torque, and linkage `{}` has no dynamics: give it",
                                ctx.linkage_name
                            ),
                        ));
                    }
                    self.swing_brake_torque / inertia
                };
                deceleration.push(self.brake_margin * a);
            }
            Ok(Box::new(JointServo {
                position_gain: self.position_gain.clone(),
                // mm per display unit per second → m per SI unit per second.
                velocity_gain: self.velocity_gain.iter().zip(joints).map(|(g, j)| g * 1e-3 / j.from_display(1.0)).collect(),
                integral_gain: self.integral_gain.clone(),
                integral: vec![0.0; joints.len()],
                spool: vec![0.0; joints.len()],
                spool_lag: self.spool_lag,
                deceleration,
                stroke: self.stroke * 1e-3,
                goal: ctx.task.goal.clone(),
                hold_band: self.hold_band.iter().zip(joints).map(|(b, j)| j.from_display(*b)).collect(),
                hold_release: self.hold_release,
                shares: None,
            }))
        }
    }
}

/// The joint servos at run time (SI).
pub struct JointServo {
    position_gain: Vec<f64>,
    velocity_gain: Vec<f64>,
    integral_gain: Vec<f64>,
    /// Each joint's integrated spool, m (inside the stroke).
    integral: Vec<f64>,
    /// Each spool's position, m, where it lags its command.
    spool: Vec<f64>,
    /// The spools' time constant, s (0: none).
    spool_lag: f64,
    deceleration: Vec<f64>,
    stroke: f64,
    /// The task's goal, SI: a joint whose target it is releases its integral near it.
    goal: Vec<f64>,
    /// The band about the goal within which the integral is released, SI.
    hold_band: Vec<f64>,
    /// The release's time constant, s.
    hold_release: f64,
    /// The step the shares are for (the scenario's, so the exponentials are taken once).
    shares: Option<StepShares>,
}

/// What a step of length `dt` does to the lagging spools and to a released integral.
#[derive(Clone, Copy)]
struct StepShares {
    dt: f64,
    /// The share of the way to its command a lagging spool covers in the step.
    lag: f64,
    /// The share of a released integral that is left after the step.
    kept: f64,
}

impl JointServo {
    /// The desired velocity at position error `error` for joint `j`.
    fn desired_velocity(&self, j: usize, error: f64) -> f64 {
        let e = error.abs();
        error.signum() * (self.position_gain[j] * e).min((2.0 * self.deceleration[j] * e).sqrt())
    }
}

impl Controller for JointServo {
    fn command_kind(&self) -> CommandKind {
        CommandKind::Spool
    }

    fn reset(&mut self) {
        self.integral.iter_mut().for_each(|i| *i = 0.0);
        self.spool.iter_mut().for_each(|i| *i = 0.0);
    }

    fn command(&mut self, target: &[f64], state: &MachineState, dt: f64, out: &mut [f64]) {
        // Both exact for first-order lags held over `dt`.
        let shares = match self.shares {
            Some(shares) if shares.dt.to_bits() == dt.to_bits() => shares,
            _ => {
                let decay = |tau: f64| if tau > 0.0 { (-dt / tau).exp() } else { 0.0 };
                let shares = StepShares { dt, lag: 1.0 - decay(self.spool_lag), kept: decay(self.hold_release) };
                self.shares = Some(shares);
                shares
            }
        };
        for (j, o) in out.iter_mut().enumerate() {
            let error = target[j] - state.q[j];
            let wanted = self.desired_velocity(j, error);
            let proportional = self.velocity_gain[j] * (wanted - state.qd[j]);
            if target[j].to_bits() == self.goal[j].to_bits() && error.abs() < self.hold_band[j] {
                self.integral[j] *= shares.kept;
            }
            // The integral stops where the spool saturates (no wind-up).
            self.integral[j] =
                (self.integral[j] + self.integral_gain[j] * proportional * dt).clamp(-self.stroke, self.stroke);
            let commanded = (proportional + self.integral[j]).clamp(-self.stroke, self.stroke);
            *o = if self.spool_lag > 0.0 {
                self.spool[j] += shares.lag * (commanded - self.spool[j]);
                self.spool[j]
            } else {
                commanded
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn servo() -> JointServo {
        JointServo {
            position_gain: vec![1.5],
            velocity_gain: vec![0.1],
            integral_gain: vec![0.0],
            integral: vec![0.0],
            spool: vec![0.0],
            spool_lag: 0.0,
            deceleration: vec![0.25],
            stroke: 0.011,
            goal: vec![0.0],
            hold_band: vec![0.0],
            hold_release: 0.1,
            shares: None,
        }
    }

    proptest! {
        #[test]
        fn the_desired_speed_lets_the_joint_stop_at_the_target(error in -3.0f64..3.0) {
            let s = servo();
            let v = s.desired_velocity(0, error);
            // Toward the target, and no faster than the speed it can stop from in that distance.
            prop_assert!(v * error >= 0.0);
            prop_assert!(v * v <= 2.0 * 0.25 * error.abs() + 1e-12);
            prop_assert!(v.abs() <= 1.5 * error.abs() + 1e-12);
        }

        #[test]
        fn a_lagging_spool_moves_part_way_to_its_command_and_stays_in_the_stroke(
            lag in 0.001f64..1.0, dt in 0.001f64..0.1, error in -3.0f64..3.0, speed in -2.0f64..2.0,
        ) {
            let (mut at_once, mut lagging) = (servo(), JointServo { spool_lag: lag, ..servo() });
            let state = MachineState { t: 0.0, q: vec![0.0], qd: vec![speed] };
            let (mut wanted, mut got) = ([0.0], [0.0]);
            at_once.command(&[error], &state, dt, &mut wanted);
            lagging.command(&[error], &state, dt, &mut got);
            // From rest at 0, the first step covers 1 - exp(-dt/lag) of the way, no more.
            let share = 1.0 - (-dt / lag).exp();
            prop_assert!((got[0] - share * wanted[0]).abs() <= 1e-15);
            prop_assert!(got[0].abs() <= 0.011 && got[0] * wanted[0] >= 0.0);
        }

        #[test]
        fn within_its_hold_band_of_the_goal_a_joint_releases_its_integral_and_nowhere_else(
            integral in -0.011f64..0.011, error in -0.02f64..0.02, dt in 0.001f64..0.1, release in 0.0f64..1.0,
            off_goal in proptest::bool::ANY,
        ) {
            // No proportional or integrating term, so the spool is the integral alone.
            let mut s = JointServo {
                velocity_gain: vec![0.0],
                integral: vec![integral],
                hold_band: vec![0.01],
                hold_release: release,
                ..servo()
            };
            let target = if off_goal { 0.5 } else { 0.0 };
            let state = MachineState { t: 0.0, q: vec![target - error], qd: vec![0.0] };
            let mut spool = [0.0];
            s.command(&[target], &state, dt, &mut spool);
            let kept = if release > 0.0 { (-dt / release).exp() } else { 0.0 };
            let expected = if !off_goal && error.abs() < 0.01 { integral * kept } else { integral };
            prop_assert!((spool[0] - expected).abs() <= 1e-15, "{} against {}", spool[0], expected);
        }

        #[test]
        fn a_joint_faster_than_it_can_stop_from_gets_the_spool_reversed(error in 0.01f64..3.0, excess in 0.01f64..1.0) {
            let mut s = servo();
            let speed = (2.0 * 0.25 * error).sqrt() + excess;
            let mut out = [0.0];
            let state = MachineState { t: 0.0, q: vec![0.0], qd: vec![speed] };
            s.command(&[error], &state, 0.01, &mut out);
            prop_assert!(out[0] < 0.0 && out[0] >= -0.011);
        }
    }
}
