//! `energy`: the proposal's energy term (Eq. 7), E = Σ over actuators of ∫ F dx, from the forces
//! and displacements the actuator model reports. By default only positive work counts (a
//! hydraulic machine does not recover the energy of a lowered load); `mode = "signed"` is the
//! plain integral, `"absolute"` counts every joule moved either way. `mode = "engine"` counts
//! what the engine delivers instead, ∫ P dt: the actuators' work plus every hydraulic loss, which
//! the proposal notes its learned model could not give; it needs a model that reports engine power.

use hexopt_core::error::BuildError;
use hexopt_core::simulate::Rollout;
use hexopt_core::traits::{BuildContext, CostContext, CostTerm, CostTermConfig};
use serde::{Deserialize, Serialize};

/// Which work counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WorkMode {
    /// Only work done by the actuators (F·dx > 0).
    Positive,
    /// ∫ F dx as it is.
    Signed,
    /// ∫ |F dx|.
    Absolute,
    /// ∫ engine power dt: actuator work plus hydraulic losses.
    Engine,
}

/// Configuration of the energy term.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnergyConfig {
    /// Which work counts.
    #[serde(default = "default_mode")]
    pub mode: WorkMode,
}

fn default_mode() -> WorkMode {
    WorkMode::Positive
}

hexopt_core::plugin! {
    name: "energy",
    summary: "Proposal Eq. 7: work of the actuators, sum of the integral of F dx, J (needs actuator forces)",
    example: r#"type = "energy"
weight = 1.0
mode = "positive"   # "positive" (work done by the actuators), "signed", "absolute" or "engine"
"#,
    impl CostTermConfig for EnergyConfig {
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn CostTerm>, BuildError> {
            let actuator =
                ctx.actuator.ok_or_else(|| BuildError::new("type", "the energy term needs the actuator model"))?;
            if self.mode == WorkMode::Engine {
                if !actuator.channels.power {
                    return Err(BuildError::new(
                        "mode",
                        format!(
                            "`engine` needs the engine power, and actuator model `{}` does not report it; use the hydraulic model",
                            actuator.name
                        ),
                    ));
                }
            } else if !(actuator.channels.force && actuator.channels.displacement) {
                return Err(BuildError::new(
                    "type",
                    format!(
                        "the energy term needs actuator forces and displacements, and actuator model `{}` reports none; \
                         use an actuator model that does, or remove this term",
                        actuator.name
                    ),
                ));
            }
            Ok(Box::new(Energy { mode: self.mode }))
        }
    }
}

/// The energy term at run time.
pub struct Energy {
    mode: WorkMode,
}

impl Energy {
    /// The term's energy for a rollout, J.
    pub fn work(&self, rollout: &Rollout) -> f64 {
        match self.mode {
            WorkMode::Positive => actuator_work(rollout, |w| w.max(0.0)),
            WorkMode::Signed => actuator_work(rollout, |w| w),
            WorkMode::Absolute => actuator_work(rollout, f64::abs),
            WorkMode::Engine => (1..rollout.len())
                .map(|k| 0.5 * (rollout.power[k - 1] + rollout.power[k]) * (rollout.t[k] - rollout.t[k - 1]))
                .sum(),
        }
    }
}

/// Σ over actuators and steps of `count(F·Δx)`, with F trapezoidal over each step.
fn actuator_work(rollout: &Rollout, count: impl Fn(f64) -> f64) -> f64 {
    let n = rollout.joints;
    let mut total = 0.0;
    for k in 1..rollout.len() {
        for j in 0..n {
            let (a, b) = ((k - 1) * n + j, k * n + j);
            total += count(
                0.5 * (rollout.force[a] + rollout.force[b]) * (rollout.displacement[b] - rollout.displacement[a]),
            );
        }
    }
    total
}

impl CostTerm for Energy {
    fn evaluate(&self, rollout: &Rollout, _ctx: &CostContext<'_>) -> f64 {
        self.work(rollout)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexopt_core::traits::ActuatorChannels;

    /// One actuator pushing 1000 N over 0.5 m, then pulled back 0.5 m by the same force.
    fn rollout() -> Rollout {
        Rollout {
            joints: 1,
            t: vec![0.0, 1.0, 2.0],
            force: vec![1000.0, 1000.0, 1000.0],
            displacement: vec![0.0, 0.5, 0.0],
            channels: ActuatorChannels { force: true, displacement: true, power: true },
            power: vec![2000.0, 2000.0, 0.0],
            ..Default::default()
        }
    }

    #[test]
    fn work_is_force_times_displacement_by_mode() {
        assert!((Energy { mode: WorkMode::Positive }.work(&rollout()) - 500.0).abs() < 1e-9);
        assert!(Energy { mode: WorkMode::Signed }.work(&rollout()).abs() < 1e-9);
        assert!((Energy { mode: WorkMode::Absolute }.work(&rollout()) - 1000.0).abs() < 1e-9);
        // 2 kW for one second, then falling to 0 over the next: 3 kJ.
        assert!((Energy { mode: WorkMode::Engine }.work(&rollout()) - 3000.0).abs() < 1e-9);
    }
}
