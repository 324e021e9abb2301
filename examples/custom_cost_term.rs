//! A cost term written outside hexopt: the total travel of one joint, so that a scenario can
//! trade time for less swinging back and forth. Run it with
//! `cargo run --release --example custom_cost_term`.

use hexopt::core::error::BuildError;
use hexopt::core::simulate::Rollout;
use hexopt::core::traits::{BuildContext, CostContext, CostTerm, CostTermConfig};
use hexopt::core::{PluginDescriptor, PluginKind};
use serde::{Deserialize, Serialize};

// 1. The configuration: plain serde data, unknown keys rejected.
/// Configuration of the `joint_travel` term.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointTravelConfig {
    /// Weight λ.
    pub weight: f64,
    /// The joint whose travel is counted.
    pub joint: String,
}

// 2. Its `type` name (typetag) and its build step, which checks the values.
#[typetag::serde(name = "joint_travel")]
impl CostTermConfig for JointTravelConfig {
    fn weight(&self) -> f64 {
        self.weight
    }

    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn CostTerm>, BuildError> {
        let names: Vec<&str> = ctx.linkage.joints().iter().map(|j| j.name.as_str()).collect();
        let index = names.iter().position(|n| *n == self.joint).ok_or_else(|| {
            BuildError::new("joint", format!("no joint `{}`; the linkage has {}", self.joint, names.join(", ")))
        })?;
        Ok(Box::new(JointTravel { index }))
    }
}

// 3. The run-time term.
struct JointTravel {
    index: usize,
}

impl CostTerm for JointTravel {
    fn name(&self) -> &str {
        "joint_travel"
    }

    /// Σ |Δq| along the rollout, in display units (degrees).
    fn evaluate(&self, rollout: &Rollout, ctx: &CostContext<'_>) -> f64 {
        let joint = &ctx.linkage.joints()[self.index];
        let q: Vec<f64> = rollout.series(&rollout.q, self.index).collect();
        q.windows(2).map(|w| joint.to_display((w[1] - w[0]).abs())).sum()
    }
}

// 4. Its descriptor, so `hexopt plugins` and error messages know it.
inventory::submit! {
    PluginDescriptor {
        kind: PluginKind::CostTerm,
        name: "joint_travel",
        summary: "Total travel of one joint, display units",
        example: "type = \"joint_travel\"\nweight = 0.01\njoint = \"stick\"\n",
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let base = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/two_joint_swing.toml"))?;
    let text = base.replacen(
        "[optimizer]",
        "[[costs]]\ntype = \"joint_travel\"\nweight = 0.01\njoint = \"stick\"\n\n[optimizer]",
        1,
    );
    let scenario = hexopt::scenario_from_toml(&text, std::path::Path::new("joint_travel_example.toml"))?;
    let mut evaluator = scenario.evaluator()?;
    for (label, v) in [("stick pulled fully in", [0.13, 0.0]), ("stick kept at -90 deg", [0.13, 0.5])] {
        let e = evaluator.evaluate(&v);
        println!(
            "{label}: time {:.3} s, stick travel {:.1} deg, cost {:.4}",
            e.time_s, e.terms["joint_travel"], e.cost
        );
    }
    Ok(())
}
