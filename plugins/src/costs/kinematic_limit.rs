//! `kinematic_limit`: the proposal's kinematic limit factor K (Eq. 9): 1 when the path leaves the
//! workspace, 0 otherwise. The workspace is the joint limits (positions and commanded targets),
//! the reachable set of spatial knots (a knot outside it is replaced by the nearest reachable
//! point, and the distance counts) and, optionally, the ground under the tip. `mode = "depth"`
//! grades it instead by the deepest violation (display units for joints, m for knots and the
//! ground), so that an optimizer sees which way is out.

use hexopt_core::error::BuildError;
use hexopt_core::simulate::Rollout;
use hexopt_core::traits::{BuildContext, CostContext, CostTerm, CostTermConfig, program_metrics};
use serde::{Deserialize, Serialize};

/// How the violation is scored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitMode {
    /// 1 when anything is violated, else 0 (proposal Eq. 9).
    Indicator,
    /// The deepest violation: display units for joints, m for the ground.
    Depth,
}

/// Configuration of the kinematic limit term.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KinematicLimitConfig {
    /// Indicator or depth.
    #[serde(default = "default_mode")]
    pub mode: LimitMode,
    /// Height the tip must stay above, m (no ground check when absent).
    #[serde(default)]
    pub ground_height: Option<f64>,
}

fn default_mode() -> LimitMode {
    LimitMode::Indicator
}

hexopt_core::plugin! {
    name: "kinematic_limit",
    summary: "Proposal Eq. 9: 1 when the path leaves the workspace (joint limits, unreachable knots, ground), or how far",
    example: r#"type = "kinematic_limit"
weight = 1.0
mode = "indicator"      # "indicator" (proposal Eq. 9: 0 or 1) or "depth" (deepest violation)
# ground_height = 0.0   # m; when set, the tip must stay above it
"#,
    impl CostTermConfig for KinematicLimitConfig {
        fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn CostTerm>, BuildError> {
            if let Some(h) = self.ground_height {
                // The ground is near the machine's base: within 100 m of it.
                BuildError::check_range("ground_height", h, -100.0, 100.0)?;
            }
            Ok(Box::new(KinematicLimit { mode: self.mode, ground_height: self.ground_height }))
        }
    }
}

/// The kinematic limit term at run time.
pub struct KinematicLimit {
    mode: LimitMode,
    ground_height: Option<f64>,
}

impl KinematicLimit {
    /// The deepest violation along the rollout (0 when none).
    pub fn deepest_violation(&self, rollout: &Rollout, ctx: &CostContext<'_>) -> f64 {
        let n = ctx.linkage.joints().len();
        let mut worst: f64 = 0.0;
        for series in [&rollout.q, &rollout.target] {
            for (i, &v) in series.iter().enumerate() {
                let joint = &ctx.linkage.joints()[i % n];
                let outside = (joint.min - v).max(v - joint.max).max(0.0);
                worst = worst.max(joint.to_display(outside));
            }
        }
        worst = worst.max(rollout.program_metric(program_metrics::INFEASIBILITY));
        if let Some(ground) = self.ground_height {
            for k in 0..rollout.len() {
                let tip = ctx.linkage.tip(rollout.q_at(k));
                worst = worst.max(ground - tip.y);
            }
        }
        worst
    }
}

impl CostTerm for KinematicLimit {
    fn evaluate(&self, rollout: &Rollout, ctx: &CostContext<'_>) -> f64 {
        let depth = self.deepest_violation(rollout, ctx);
        match self.mode {
            LimitMode::Indicator => f64::from(u8::from(depth > 1e-9)),
            LimitMode::Depth => depth,
        }
    }
}
