//! `CostTerm`: one named, weighted term of the cost C = Σ λ·term (proposal Eq. 10).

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
///     fn name(&self) -> &str {
///         "samples"
///     }
///     fn evaluate(&self, rollout: &Rollout, _ctx: &CostContext<'_>) -> f64 {
///         rollout.len() as f64
///     }
/// }
/// assert_eq!(Samples.name(), "samples");
/// ```
pub trait CostTerm: Send + Sync {
    /// The term's name, as it appears in `result.json` (`time`, `energy`).
    fn name(&self) -> &str;

    /// The term's value for a rollout (before weighting).
    fn evaluate(&self, rollout: &Rollout, ctx: &CostContext<'_>) -> f64;
}

/// Scenario configuration of a cost term (one `[[costs]]` table).
#[typetag::serde(tag = "type")]
pub trait CostTermConfig: std::fmt::Debug + Send + Sync {
    /// The weight λ of this term.
    fn weight(&self) -> f64;

    /// Checks the values and builds the term.
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn CostTerm>, BuildError>;
}
