//! `ActuatorModel` plugins.

pub mod first_order_two_joint;
pub mod hydraulic;
pub mod ideal_joints;
mod line_relief;
pub mod lwr;

use hexopt_core::error::BuildError;
use hexopt_core::traits::BuildContext;

/// Checks that the linkage is an excavator's swing, boom, stick and bucket, which `model` (the
/// hydraulic model, the learned tables) drives.
fn require_excavator(ctx: &BuildContext<'_>, model: &str) -> Result<(), BuildError> {
    let names: Vec<&str> = ctx.linkage.joints().iter().map(|j| j.name.as_str()).collect();
    if names == ["swing", "boom", "stick", "bucket"] {
        Ok(())
    } else {
        Err(BuildError::new(
            "type",
            format!(
                "{model} needs an excavator's swing, boom, stick and bucket; linkage `{}` has {}",
                ctx.linkage_name,
                names.join(", ")
            ),
        ))
    }
}
