//! `obstacle`: the proposal's obstacle factor (Eq. 8), O = 1 when the path collides with a fixed
//! obstacle, checked on the tip and on every link segment the linkage exposes, at every
//! simulation step. A flat 0-or-1 penalty gives an optimizer no direction out of a collision, a
//! risk the proposal names; `mode = "depth"` scores instead how deep the path reaches into any
//! obstacle (m, the deepest point along the whole path), plus `margin` of clearance wanted.

use hexopt_core::error::BuildError;
use hexopt_core::simulate::Rollout;
use hexopt_core::traits::{BuildContext, CostContext, CostTerm, CostTermConfig};
use serde::{Deserialize, Serialize};

/// How a collision is scored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObstacleMode {
    /// 1 when any link comes within the margin of an obstacle, else 0 (proposal Eq. 8).
    Indicator,
    /// The deepest penetration along the path, m (0 when clear by the margin).
    Depth,
}

/// Configuration of the obstacle term.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleConfig {
    /// Indicator or depth.
    #[serde(default = "default_mode")]
    pub mode: ObstacleMode,
    /// Clearance wanted, m.
    #[serde(default)]
    pub margin: f64,
}

fn default_mode() -> ObstacleMode {
    ObstacleMode::Depth
}

hexopt_core::plugin! {
    name: "obstacle",
    summary: "Proposal Eq. 8: 1 when the links touch an obstacle, or the deepest penetration (m) along the path",
    example: r#"type = "obstacle"
weight = 1.0
mode = "depth"    # "indicator" (proposal Eq. 8: 0 or 1) or "depth" (deepest penetration, m)
margin = 0.0      # m of clearance wanted: closer than this counts as penetration
"#,
    impl CostTermConfig for ObstacleConfig {
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn CostTerm>, BuildError> {
            BuildError::check_range("margin", self.margin, 0.0, 10.0)?;
            if ctx.task.obstacles.is_empty() {
                return Err(BuildError::new(
                    "type",
                    "the obstacle term has no obstacle to check: add [[task.obstacles]] tables (shape = \"box\" or \"sphere\")",
                ));
            }
            Ok(Box::new(ObstacleTerm { mode: self.mode, margin: self.margin }))
        }
    }
}

/// The obstacle term at run time.
pub struct ObstacleTerm {
    mode: ObstacleMode,
    margin: f64,
}

impl ObstacleTerm {
    /// The least signed distance between the path's links and any obstacle, m (negative when
    /// the path goes inside), where it is below the margin; otherwise some value at or above
    /// the margin (segments that cannot come that close are not measured).
    pub fn clearance(&self, rollout: &Rollout, ctx: &CostContext<'_>) -> f64 {
        let mut computed = Vec::new();
        let mut least = self.margin;
        for k in 0..rollout.len() {
            // The simulator records the link points where the task has obstacles.
            let points = if rollout.link_count > 0 {
                rollout.links_at(k)
            } else {
                ctx.linkage.link_points(rollout.q_at(k), &mut computed);
                &computed
            };
            for segment in points.windows(2) {
                let (a, b) = (&segment[0], &segment[1]);
                for obstacle in &ctx.task.obstacles {
                    // A bound above zero also bounds any penetration: such a segment can only
                    // matter when it could come closer than the least distance found so far.
                    if obstacle.bounding_distance(a, b) <= least.max(0.0) {
                        least = least.min(obstacle.segment_distance(a, b));
                    }
                }
            }
        }
        least
    }
}

impl CostTerm for ObstacleTerm {
    fn evaluate(&self, rollout: &Rollout, ctx: &CostContext<'_>) -> f64 {
        let depth = (self.margin - self.clearance(rollout, ctx)).max(0.0);
        match self.mode {
            ObstacleMode::Indicator => f64::from(u8::from(depth > 0.0)),
            ObstacleMode::Depth => depth,
        }
    }
}
