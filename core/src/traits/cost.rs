//! `CostTerm`: one named, weighted term of the cost C = Σ λ·term (proposal Eq. 10). The core
//! owns each term's name and weight λ; a term only computes its value.

use serde::{Deserialize, Serialize};

use super::BuildContext;
use crate::error::BuildError;
use crate::model::Task;
use crate::simulate::Rollout;
use crate::traits::LinkageModel;

/// What a cost term may look at besides the rollout.
pub struct CostContext<'a> {
    /// The linkage (for its joint table, link segments and kinematics).
    pub linkage: &'a dyn LinkageModel,
    /// The task.
    pub task: &'a Task,
}

/// A cost term computed from a rollout.
///
/// # Example
///
/// A term that counts the samples a rollout took (its weight is applied by the cost function).
///
/// ```
/// use hexopt_core::simulate::Rollout;
/// use hexopt_core::traits::{CostContext, CostTerm};
///
/// struct Samples;
///
/// impl CostTerm for Samples {
///     fn evaluate(&self, rollout: &Rollout, _ctx: &CostContext<'_>) -> f64 {
///         rollout.len() as f64
///     }
/// }
/// # let _ = Samples;
/// ```
pub trait CostTerm: Send + Sync {
    /// The term's value for a rollout (before weighting).
    fn evaluate(&self, rollout: &Rollout, ctx: &CostContext<'_>) -> f64;
}

/// One `[[costs]]` table: the weight λ, which the core applies, and the term's own keys.
#[derive(Debug, Serialize, Deserialize)]
pub struct WeightedTerm {
    /// The weight λ of the term (default 1).
    #[serde(default = "unit_weight")]
    pub weight: f64,
    /// The term's `type` and its own keys.
    #[serde(flatten)]
    pub term: Box<dyn CostTermConfig>,
}

fn unit_weight() -> f64 {
    1.0
}

/// Scenario configuration of a cost term (the keys of a `[[costs]]` table besides `weight`).
#[typetag::serde(tag = "type")]
pub trait CostTermConfig: std::fmt::Debug + Send + Sync {
    /// The plugin's `type` name; [`plugin!`](crate::plugin) writes it from the registered name.
    fn name(&self) -> &'static str;

    /// Checks the values and builds the term.
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn CostTerm>, BuildError>;
}
