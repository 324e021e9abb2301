//! `time`: the time to reach the goal (proposal Sec 7.2), interpolated inside the step in which the
//! goal is reached. A rollout that does not reach the goal within the horizon costs the horizon
//! plus a penalty that grows with how far it ended from the goal and how much of its command
//! program it had still to go through, so the cost stays continuous and still points an
//! optimizer toward the goal; one that collides with an obstacle of the task has not done it
//! either, and costs more the deeper it went.

use hexopt_core::error::BuildError;
use hexopt_core::simulate::Rollout;
use hexopt_core::traits::{BuildContext, CostContext, CostTerm, CostTermConfig, program_metrics};
use serde::{Deserialize, Serialize};

/// Configuration of the time term.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeConfig {
    /// Seconds added per display unit still to go at the horizon: the worst joint's distance
    /// outside the goal tolerance plus the path through the program's remaining targets.
    #[serde(default = "default_unreached_penalty")]
    pub unreached_penalty: f64,
    /// Seconds added per metre of the deepest penetration when a link enters one of the task's
    /// obstacles (such a rollout has not done the task), so that the cost points out of it.
    #[serde(default = "default_collision_penalty")]
    pub collision_penalty: f64,
}

fn default_collision_penalty() -> f64 {
    10.0
}

fn default_unreached_penalty() -> f64 {
    0.1
}

hexopt_core::plugin! {
    name: "time",
    summary: "Time to reach the goal, s; horizon plus a distance penalty when it is not reached",
    example: r#"type = "time"
weight = 1.0
unreached_penalty = 0.1   # s per deg (per m) still to go when the horizon ends the rollout
collision_penalty = 10.0  # s per m of the deepest penetration, when a link enters an obstacle of the task
"#,
    impl CostTermConfig for TimeConfig {
        fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn CostTerm>, BuildError> {
            BuildError::check_range("unreached_penalty", self.unreached_penalty, 0.0, 1e3)?;
            BuildError::check_range("collision_penalty", self.collision_penalty, 0.0, 1e4)?;
            Ok(Box::new(TimeToGoal {
                unreached_penalty: self.unreached_penalty,
                collision_penalty: self.collision_penalty,
            }))
        }
    }
}

/// The time term at run time.
pub struct TimeToGoal {
    unreached_penalty: f64,
    collision_penalty: f64,
}

impl CostTerm for TimeToGoal {
    fn evaluate(&self, rollout: &Rollout, _ctx: &CostContext<'_>) -> f64 {
        if let Some(t) = rollout.time_to_goal {
            t
        } else {
            let depth = rollout.collision.as_ref().map_or(0.0, |c| c.depth);
            rollout.horizon
                + self.unreached_penalty
                    * (rollout.final_goal_excess + rollout.program_metric(program_metrics::REMAINING))
                + self.collision_penalty * depth
        }
    }
}
