//! `ideal_joints`: a placeholder actuator model until the hydraulic and learned models land:
//! each joint follows its position target as a first-order lag whose speed saturates at the
//! joint's maximum, independently of the others (no power limit, no coupling). Where the
//! linkage has dynamics and an actuator map, the model reports actuator forces from inverse
//! dynamics, τ = M(q)q̈ + V + G mapped through τ = f·∂C/∂θ, and actuator displacements, so
//! the `energy` term applies.

use hexopt_core::error::SimulationError;
use hexopt_core::traits::{
    ActuatorChannels, ActuatorConfig, ActuatorModel, ActuatorOutput, ActuatorStep, BuildContext, CommandKind,
    StepResult,
};
use hexopt_core::{BuildError, Joint, MachineState};
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// Configuration of the ideal joints.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IdealJointsConfig {
    /// Largest speed of each joint, display units per second.
    pub max_speed: Vec<f64>,
    /// Speed per unit of position error, 1/s.
    pub gain: f64,
}

impl Default for IdealJointsConfig {
    fn default() -> Self {
        IdealJointsConfig { max_speed: vec![67.8, 8.9, 19.0, 38.0], gain: 2.0 }
    }
}

hexopt_core::plugin! {
    name: "ideal_joints",
    summary: "Placeholder: velocity-limited first-order joints, no coupling; forces from inverse dynamics",
    example: r#"type = "ideal_joints"
max_speed = [67.8, 8.9, 19.0, 38.0]   # deg/s per joint (excavator: swing 11.3 rpm; full strokes in 8, 6.5, 3.5 s)
gain = 2.0                            # 1/s: speed per unit of position error, below the limit
"#,
    impl ActuatorConfig for IdealJointsConfig {
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn ActuatorModel>, BuildError> {
            BuildError::check_positive("gain", self.gain)?;
            if self.max_speed.len() != ctx.linkage.joints().len() {
                return Err(BuildError::new(
                    "max_speed",
                    format!(
                        "has {} values but linkage `{}` has {} joints",
                        self.max_speed.len(),
                        ctx.linkage_name,
                        ctx.linkage.joints().len()
                    ),
                ));
            }
            for (i, v) in self.max_speed.iter().enumerate() {
                BuildError::check_positive(&format!("max_speed[{i}]"), *v)?;
            }
            let n = ctx.linkage.joints().len();
            let (mut l, mut d) = (vec![0.0; n], vec![0.0; n]);
            let has_forces = ctx.linkage.actuator_geometry(&ctx.task.start, &mut l, &mut d)
                && ctx.linkage.dynamics(&ctx.task.start, &vec![0.0; n]).is_some();
            Ok(Box::new(IdealJoints {
                joints: ctx.linkage.joints().to_vec(),
                max_speed: self.max_speed.iter().zip(ctx.linkage.joints()).map(|(v, j)| j.from_display(*v)).collect(),
                gain: self.gain,
                has_forces,
                length: l,
                dlength: d,
                previous_qd: vec![0.0; n],
            }))
        }
    }
}

/// The ideal joints at run time.
pub struct IdealJoints {
    joints: Vec<Joint>,
    max_speed: Vec<f64>,
    gain: f64,
    has_forces: bool,
    length: Vec<f64>,
    dlength: Vec<f64>,
    previous_qd: Vec<f64>,
}

impl ActuatorModel for IdealJoints {
    fn command_kind(&self) -> CommandKind {
        CommandKind::PositionTarget
    }

    fn channels(&self) -> ActuatorChannels {
        ActuatorChannels { force: self.has_forces, displacement: self.has_forces, power: false }
    }

    fn reset(&mut self, state: &MachineState) {
        self.previous_qd.clear();
        self.previous_qd.extend_from_slice(&state.qd);
    }

    fn step(&mut self, input: &ActuatorStep<'_>, state: &mut MachineState, out: &mut ActuatorOutput<'_>) -> StepResult {
        for (j, joint) in self.joints.iter().enumerate() {
            let target = joint.clamp(input.commands[j]);
            let speed = (self.gain * (target - state.q[j])).clamp(-self.max_speed[j], self.max_speed[j]);
            // Never step past the target.
            let step = speed * input.dt;
            let step = if (target - state.q[j]).abs() < step.abs() { target - state.q[j] } else { step };
            state.q[j] = joint.clamp(state.q[j] + step);
            state.qd[j] = step / input.dt;
        }
        if self.has_forces {
            let qdd: DVector<f64> = DVector::from_iterator(
                state.qd.len(),
                state.qd.iter().zip(&self.previous_qd).map(|(a, b)| (a - b) / input.dt),
            );
            let dynamics = input.linkage.dynamics(&state.q, &state.qd).ok_or_else(|| SimulationError::Diverged {
                t: state.t,
                reason: "the linkage stopped providing dynamics".into(),
            })?;
            let tau = dynamics.mass * qdd + dynamics.bias;
            input.linkage.actuator_geometry(&state.q, &mut self.length, &mut self.dlength);
            for j in 0..tau.len() {
                out.force[j] = tau[j] / self.dlength[j];
                out.displacement[j] = self.length[j];
            }
        }
        self.previous_qd.copy_from_slice(&state.qd);
        Ok(())
    }
}
