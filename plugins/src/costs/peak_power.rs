//! `peak_power`: the highest engine power along the rollout, kW, so that a scenario can ask for a
//! motion that asks less of a power-limited engine at its worst moment (the `energy` term charges
//! the whole cycle instead).

use hexopt_core::error::BuildError;
use hexopt_core::simulate::Rollout;
use hexopt_core::traits::{BuildContext, CostContext, CostTerm, CostTermConfig};
use serde::{Deserialize, Serialize};

/// Configuration of the peak-power term (it has no keys besides `weight`).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PeakPowerConfig {}

hexopt_core::plugin! {
    name: "peak_power",
    summary: "The highest engine power along the rollout, kW",
    example: r#"type = "peak_power"
weight = 0.01   # per kW of the peak
"#,
    impl CostTermConfig for PeakPowerConfig {
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn CostTerm>, BuildError> {
            match ctx.actuator {
                Some(actuator) if actuator.channels.power => Ok(Box::new(PeakPower)),
                _ => Err(BuildError::new(
                    "type",
                    "the actuator model reports no engine power: use it with `hydraulic`",
                )),
            }
        }
    }
}

/// The peak-power term at run time.
pub struct PeakPower;

impl CostTerm for PeakPower {
    fn evaluate(&self, rollout: &Rollout, _ctx: &CostContext<'_>) -> f64 {
        rollout.power.iter().fold(0.0, |peak: f64, p| peak.max(*p)) / 1000.0
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "the peak is one of the samples, bit for bit")]
mod tests {
    use super::*;
    use crate::linkages::two_joint_arm::TwoJointArmConfig;
    use hexopt_core::Task;
    use hexopt_core::traits::LinkageConfig;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn the_peak_bounds_every_sample_and_is_one_of_them(power in proptest::collection::vec(0.0f64..2e5, 1..200)) {
            let linkage = TwoJointArmConfig::default().build().unwrap();
            let task = Task::positional(vec![0.0; 2], vec![0.0; 2], 0.01, 1.0);
            let ctx = CostContext { linkage: linkage.as_ref(), task: &task };
            let rollout = Rollout { power: power.clone(), ..Rollout::default() };
            let peak = PeakPower.evaluate(&rollout, &ctx);
            prop_assert!(power.iter().all(|p| p / 1000.0 <= peak));
            prop_assert!(power.iter().any(|p| p / 1000.0 == peak));
        }
    }
}
