//! `spool_p`: the machine's joint position controllers as proportional spool commands: each
//! joint's spool is opened in proportion to its position error, up to the full stroke (proposal Fig.
//! 20: individual joint controllers). The command is in joint terms (positive moves the joint
//! positively); the hydraulic model turns it into the valve's own direction.

use hexopt_core::MachineState;
use hexopt_core::error::BuildError;
use hexopt_core::traits::{BuildContext, CommandKind, Controller, ControllerConfig};
use serde::{Deserialize, Serialize};

/// Configuration of the spool controllers.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpoolPConfig {
    /// Spool opening per unit of position error, mm per display unit, per joint.
    pub gain: Vec<f64>,
    /// Full spool stroke, mm.
    pub stroke: f64,
}

impl Default for SpoolPConfig {
    fn default() -> Self {
        SpoolPConfig { gain: vec![2.0, 3.0, 2.0, 2.0], stroke: 11.0 }
    }
}

hexopt_core::plugin! {
    name: "spool_p",
    summary: "Proportional joint position controllers commanding valve spools, saturating at full stroke",
    example: r#"type = "spool_p"
gain = [2.0, 3.0, 2.0, 2.0]   # mm of spool per deg of position error, per joint
stroke = 11.0                 # mm, full spool stroke
"#,
    impl ControllerConfig for SpoolPConfig {
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Controller>, BuildError> {
            if self.gain.len() != ctx.linkage.joints().len() {
                return Err(BuildError::new(
                    "gain",
                    format!("has {} values but the linkage has {} joints", self.gain.len(), ctx.linkage.joints().len()),
                ));
            }
            for (i, g) in self.gain.iter().enumerate() {
                BuildError::check_positive(&format!("gain[{i}]"), *g)?;
            }
            BuildError::check_positive("stroke", self.stroke)?;
            // mm per display unit → m per SI unit.
            let gain = self.gain.iter().zip(ctx.linkage.joints()).map(|(g, j)| g * 1e-3 / j.from_display(1.0)).collect();
            Ok(Box::new(SpoolP { gain, stroke: self.stroke * 1e-3 }))
        }
    }
}

/// The spool controllers at run time.
pub struct SpoolP {
    gain: Vec<f64>,
    stroke: f64,
}

impl Controller for SpoolP {
    fn command_kind(&self) -> CommandKind {
        CommandKind::Spool
    }

    fn reset(&mut self) {}

    fn command(&mut self, target: &[f64], state: &MachineState, _dt: f64, out: &mut [f64]) {
        for (j, o) in out.iter_mut().enumerate() {
            *o = (self.gain[j] * (target[j] - state.q[j])).clamp(-self.stroke, self.stroke);
        }
    }
}
