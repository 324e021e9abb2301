//! Template of a `CostTerm`: the total travel of one joint, so that a scenario can trade time for
//! less motion back and forth. The core applies the table's `weight`; a term computes only its
//! value.

use hexopt::core::BuildError;
use hexopt::core::simulate::Rollout;
use hexopt::core::traits::{BuildContext, CostContext, CostTerm, CostTermConfig};
use serde::{Deserialize, Serialize};

/// REQUIRED: the configuration (the keys of the `[[costs]]` table besides `weight`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointTravelConfig {
    /// YOURS: the joint whose travel is counted.
    pub joint: String,
}

hexopt::core::plugin! {
    name: "joint_travel",
    summary: "Template: total travel of one joint, display units",
    example: r#"type = "joint_travel"
weight = 0.01      # per display unit (deg or m) of travel
joint = "stick"    # a joint of the linkage
"#,
    impl CostTermConfig for JointTravelConfig {
        // REQUIRED: check the values and build the term; errors name the key.
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn CostTerm>, BuildError> {
            let names: Vec<&str> = ctx.linkage.joints().iter().map(|j| j.name.as_str()).collect();
            let index = names.iter().position(|n| *n == self.joint).ok_or_else(|| {
                BuildError::new("joint", format!("no joint `{}`; the linkage has {}", self.joint, names.join(", ")))
            })?;
            Ok(Box::new(JointTravel { index }))
        }
    }
}

/// The run-time term.
pub struct JointTravel {
    index: usize,
}

impl CostTerm for JointTravel {
    // REQUIRED: the term's value for a rollout, before weighting.
    /// Σ |Δq| along the rollout, in display units (degrees for a revolute joint).
    fn evaluate(&self, rollout: &Rollout, ctx: &CostContext<'_>) -> f64 {
        let joint = &ctx.linkage.joints()[self.index];
        let q: Vec<f64> = rollout.series(&rollout.q, self.index).collect();
        q.windows(2).map(|w| joint.to_display((w[1] - w[0]).abs())).sum()
    }
}
