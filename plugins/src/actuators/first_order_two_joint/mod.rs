//! `first_order_two_joint`: the proposal's toy model (Sec 7.4, Eq. 11–12), exactly as the book's chapter
//! specifies it. Each joint follows its position target as a first-order lag whose time constant
//! depends on the other joint:
//!
//! - swing: τ_sw·θ̇ + θ = θ_cmd, τ_sw = τ_in + (τ_out − τ_in)·(φ − φ_min)/(φ_max − φ_min)
//!   (the stick's reach sets the swing inertia);
//! - stick: τ_st·φ̇ + φ = φ_cmd, τ_st = τ_0 + c·d·min(|θ̇|/ω_max, 1), d = +1 moving in
//!   (φ_cmd < φ), −1 moving out (the centrifugal force helps the stick out).
//!
//! Each step freezes the time constants at the start of the step and advances the lag exactly:
//! q(t+dt) = q_cmd + (q − q_cmd)·exp(−dt/τ), which is stable for any step and exact for constant
//! time constants.

use hexopt_core::traits::{
    ActuatorConfig, ActuatorModel, ActuatorOutput, ActuatorStep, BuildContext, CommandKind, LimitBracket, StepResult,
    TimeLimit,
};
use hexopt_core::{BuildError, Joint, MachineState};
use serde::{Deserialize, Serialize};

mod lower_bound;
mod shooting;
mod time_optimal;

pub use time_optimal::TimeOptimalLimit;

/// Configuration of the toy model; defaults are the proposal's.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FirstOrderTwoJointConfig {
    /// Swing time constant with the stick fully in, s.
    pub swing_tau_stick_in: f64,
    /// Swing time constant with the stick fully out, s.
    pub swing_tau_stick_out: f64,
    /// Stick time constant with the swing at rest, s.
    pub stick_tau: f64,
    /// Added to the stick time constant moving in (subtracted moving out) at full swing speed, s.
    pub stick_tau_coupling: f64,
    /// Swing speed at which the coupling is full, deg/s.
    pub swing_speed_max: f64,
}

impl Default for FirstOrderTwoJointConfig {
    fn default() -> Self {
        FirstOrderTwoJointConfig {
            swing_tau_stick_in: 1.0,
            swing_tau_stick_out: 2.0,
            stick_tau: 0.4,
            stick_tau_coupling: 0.2,
            swing_speed_max: 90.0,
        }
    }
}

hexopt_core::plugin! {
    name: "first_order_two_joint",
    summary: "The proposal's two-joint toy model: first-order swing and stick with coupled time constants (Eq. 11-12)",
    example: r#"type = "first_order_two_joint"
swing_tau_stick_in = 1.0    # s, swing time constant with the stick fully in
swing_tau_stick_out = 2.0   # s, with the stick fully out
stick_tau = 0.4             # s, stick time constant with the swing at rest
stick_tau_coupling = 0.2    # s, added moving in (taken off moving out) at full swing speed
swing_speed_max = 90.0      # deg/s, swing speed of full coupling
"#,
    impl ActuatorConfig for FirstOrderTwoJointConfig {
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn ActuatorModel>, BuildError> {
            // Time constants of 1 ms to 100 s, and a full-coupling swing speed up to 3600°/s.
            BuildError::check_range("swing_tau_stick_in", self.swing_tau_stick_in, 1e-3, 100.0)?;
            BuildError::check_range("swing_tau_stick_out", self.swing_tau_stick_out, 1e-3, 100.0)?;
            BuildError::check_range("stick_tau", self.stick_tau, 1e-3, 100.0)?;
            BuildError::check_range("swing_speed_max", self.swing_speed_max, 1e-3, 3600.0)?;
            if !(self.stick_tau_coupling.is_finite() && self.stick_tau_coupling.abs() < self.stick_tau) {
                return Err(BuildError::new(
                    "stick_tau_coupling",
                    format!(
                        "must be finite with |value| < stick_tau = {}, got {}",
                        self.stick_tau, self.stick_tau_coupling
                    ),
                ));
            }
            if ctx.linkage.joints().len() != 2 {
                return Err(BuildError::new(
                    "type",
                    format!(
                        "the two-joint model needs a linkage with two joints (swing, stick); `{}` has {}",
                        ctx.linkage_name,
                        ctx.linkage.joints().len()
                    ),
                ));
            }
            Ok(Box::new(self.model(ctx.linkage.joints())))
        }

        fn time_optimal_limit(&self, ctx: &BuildContext<'_>, resolution: f64) -> Option<Result<TimeLimit, BuildError>> {
            Some(self.build(ctx).and_then(|_| {
                BuildError::check_range("resolution", resolution, 0.05, 10.0)?;
                let limit = self.model(ctx.linkage.joints()).time_optimal(ctx.task, resolution, ctx.time_step);
                let bracket = LimitBracket {
                    lower_bound_s: limit.lower_bound_s,
                    achieved_s: limit.achieved_s,
                    estimate_s: limit.estimate_s,
                };
                let report = serde_json::to_value(&limit).map_err(|e| BuildError::new("type", e.to_string()))?;
                Ok(TimeLimit { bracket, report })
            }))
        }
    }
}

impl FirstOrderTwoJointConfig {
    /// The run-time model for a (swing, stick) joint table (unchecked; see `build`).
    pub fn model(&self, joints: &[Joint]) -> FirstOrderTwoJoint {
        FirstOrderTwoJoint {
            config: self.clone(),
            swing: joints[0].clone(),
            stick: joints[1].clone(),
            swing_speed_max: self.swing_speed_max.to_radians(),
        }
    }
}

/// The toy model at run time.
pub struct FirstOrderTwoJoint {
    config: FirstOrderTwoJointConfig,
    swing: Joint,
    stick: Joint,
    swing_speed_max: f64,
}

impl FirstOrderTwoJoint {
    /// Swing time constant at stick position `stick`, s.
    pub fn swing_tau(&self, stick: f64) -> f64 {
        let c = &self.config;
        let out = (stick - self.stick.min) / self.stick.range();
        c.swing_tau_stick_in + (c.swing_tau_stick_out - c.swing_tau_stick_in) * out
    }

    /// Stick time constant moving from `stick` to `target` at swing speed `swing_speed`, s.
    pub fn stick_tau(&self, stick: f64, target: f64, swing_speed: f64) -> f64 {
        let c = &self.config;
        let direction = if target < stick { 1.0 } else { -1.0 };
        c.stick_tau + c.stick_tau_coupling * direction * (swing_speed.abs() / self.swing_speed_max).min(1.0)
    }
}

/// Advances a first-order lag toward `target` exactly for a constant time constant `tau`;
/// returns the new position and velocity.
fn lag(q: f64, target: f64, tau: f64, dt: f64) -> (f64, f64) {
    let next = target + (q - target) * (-dt / tau).exp();
    (next, (target - next) / tau)
}

impl ActuatorModel for FirstOrderTwoJoint {
    fn command_kind(&self) -> CommandKind {
        CommandKind::PositionTarget
    }

    fn reset(&mut self, _state: &MachineState) {}

    fn step(&mut self, input: &ActuatorStep<'_>, state: &mut MachineState, _: &mut ActuatorOutput<'_>) -> StepResult {
        let swing_cmd = self.swing.clamp(input.commands[0]);
        let stick_cmd = self.stick.clamp(input.commands[1]);
        let (swing, stick, swing_speed) = (state.q[0], state.q[1], state.qd[0]);
        let tau_sw = self.swing_tau(stick);
        let tau_st = self.stick_tau(stick, stick_cmd, swing_speed);
        (state.q[0], state.qd[0]) = lag(swing, swing_cmd, tau_sw, input.dt);
        (state.q[1], state.qd[1]) = lag(stick, stick_cmd, tau_st, input.dt);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexopt_core::Task;
    use hexopt_core::traits::{LinkageConfig, LinkageModel};

    use crate::linkages::two_joint_arm::TwoJointArmConfig;

    /// The toy model with constant time constants (1.5 s swing) and no coupling: its optimum has
    /// a closed form, against which the bound and the estimate are tested.
    pub(super) fn uncoupled() -> FirstOrderTwoJoint {
        let config = FirstOrderTwoJointConfig {
            swing_tau_stick_in: 1.5,
            swing_tau_stick_out: 1.5,
            stick_tau_coupling: 0.0,
            ..Default::default()
        };
        config.model(TwoJointArmConfig::default().build().unwrap().joints())
    }

    fn model(config: &FirstOrderTwoJointConfig) -> (Box<dyn LinkageModel>, Box<dyn ActuatorModel>) {
        let linkage = TwoJointArmConfig::default().build().unwrap();
        let task = Task::positional(vec![0.0; 2], vec![0.0; 2], 0.01, 10.0);
        let ctx = BuildContext::new(linkage.as_ref(), "two_joint_arm", &task, 0.01, std::path::Path::new("."));
        let actuator = config.build(&ctx).unwrap();
        (linkage, actuator)
    }

    fn run(
        actuator: &mut dyn ActuatorModel,
        linkage: &dyn LinkageModel,
        state: &mut MachineState,
        cmd: [f64; 2],
        dt: f64,
        steps: usize,
    ) {
        let (mut f, mut d) = ([0.0; 2], [0.0; 2]);
        for _ in 0..steps {
            let input = ActuatorStep { commands: &cmd, loads: None, linkage, dt };
            actuator.step(&input, state, &mut ActuatorOutput { force: &mut f, displacement: &mut d }).unwrap();
        }
    }

    #[test]
    fn with_constant_time_constants_it_is_the_closed_form_exponential() {
        // Coupling off: both lags have constant time constants, so the response must match
        // q(t) = q_cmd + (q0 − q_cmd)·exp(−t/τ) whatever the step.
        let config =
            FirstOrderTwoJointConfig { swing_tau_stick_out: 1.0, stick_tau_coupling: 0.0, ..Default::default() };
        let (linkage, mut actuator) = model(&config);
        for dt in [0.001, 0.01, 0.1] {
            let mut state = MachineState::at_rest(&[0.0, (-90f64).to_radians()]);
            let cmd = [180f64.to_radians(), (-40f64).to_radians()];
            let steps = (3.0 / dt) as usize;
            run(actuator.as_mut(), linkage.as_ref(), &mut state, cmd, dt, steps);
            let t = steps as f64 * dt;
            let swing = cmd[0] * (1.0 - (-t / 1.0).exp());
            let stick = cmd[1] + ((-90f64).to_radians() - cmd[1]) * (-t / 0.4).exp();
            assert!((state.q[0] - swing).abs() < 1e-12, "dt {dt}: {} vs {swing}", state.q[0]);
            assert!((state.q[1] - stick).abs() < 1e-12);
            assert!((state.qd[0] - (cmd[0] - swing) / 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn commanding_the_goal_at_once_takes_about_6_75_s() {
        let (linkage, mut actuator) = model(&FirstOrderTwoJointConfig::default());
        let mut state = MachineState::at_rest(&[0.0, (-90f64).to_radians()]);
        let dt = 0.001;
        let mut t = 0.0;
        while (state.q[0] - std::f64::consts::PI).abs() > 2f64.to_radians() {
            let stick = state.q[1];
            run(actuator.as_mut(), linkage.as_ref(), &mut state, [std::f64::consts::PI, stick], dt, 1);
            t += dt;
        }
        // τ_sw = 1.5 s at stick −90°: t = 1.5·ln(180/2) = 6.75 s.
        assert!((t - 1.5 * 90f64.ln()).abs() < 2.0 * dt, "{t}");
    }

    #[test]
    fn time_constants_span_the_proposals_ranges() {
        let linkage = TwoJointArmConfig::default().build().unwrap();
        let m = FirstOrderTwoJointConfig::default().model(linkage.joints());
        let (in_, out) = ((-150f64).to_radians(), (-30f64).to_radians());
        assert!((m.swing_tau(in_) - 1.0).abs() < 1e-12 && (m.swing_tau(out) - 2.0).abs() < 1e-12);
        let full = 90f64.to_radians();
        assert!((m.stick_tau(out, in_, full) - 0.6).abs() < 1e-12, "moving in at full swing speed");
        assert!((m.stick_tau(in_, out, -full) - 0.2).abs() < 1e-12, "moving out at full swing speed");
        assert!((m.stick_tau(in_, out, 3.0 * full) - 0.2).abs() < 1e-12, "saturates");
        assert!((m.stick_tau(in_, out, 0.0) - 0.4).abs() < 1e-12);
    }
}
