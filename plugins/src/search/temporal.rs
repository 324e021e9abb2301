//! `temporal`: a command stream discretized in time (proposal Sec 7.1.2, Fig. 25): n steps of
//! length T, each holding one position command per joint, then the goal held. The proposal's
//! drawback is that the duration n·T must be chosen before the search; here the step length is
//! itself a search coordinate (in `step_length_range`), so the search chooses the duration: a
//! stream that ends sooner is simply another point of the space. With
//! `search_step_length = false` the step length is fixed.

use hexopt_core::error::{BuildError, SimulationError};
use hexopt_core::traits::{BuildContext, CommandProgram, LinkageModel, SearchSpace, SearchSpaceConfig};
use hexopt_core::{Joint, MachineState};
use serde::{Deserialize, Serialize};

use super::unit_vector;

/// Configuration of the temporal command stream.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TemporalConfig {
    /// Number of steps n.
    pub steps: usize,
    /// Step length T, s (the initial one when it is searched).
    pub step_length: f64,
    /// Make T a search coordinate.
    pub search_step_length: bool,
    /// The range of a searched T, s.
    pub step_length_range: [f64; 2],
}

impl Default for TemporalConfig {
    fn default() -> Self {
        TemporalConfig { steps: 4, step_length: 1.0, search_step_length: true, step_length_range: [0.1, 3.0] }
    }
}

impl TemporalConfig {
    fn searched_range(&self) -> Option<[f64; 2]> {
        self.search_step_length.then_some(self.step_length_range)
    }
}

hexopt_core::plugin! {
    name: "temporal",
    summary: "A command stream of n time steps, then the goal; the step length is searched too (proposal Fig. 25)",
    example: r#"type = "temporal"
steps = 4                          # commands in the stream, each held for one step
step_length = 1.0                  # s: the initial step length (the fixed one when not searched)
search_step_length = true          # make the step length a search coordinate ...
step_length_range = [0.1, 3.0]     # s: ... in this range
"#,
    impl SearchSpaceConfig for TemporalConfig {
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn SearchSpace>, BuildError> {
            unit_vector::check_knot_count("steps", self.steps)?;
            BuildError::check_positive("step_length", self.step_length)?;
            if let Some(range) = self.searched_range() {
                unit_vector::check_range("step_length_range", range, true)?;
                if !(range[0]..=range[1]).contains(&self.step_length) {
                    return Err(BuildError::new(
                        "step_length",
                        format!("the initial step length {} s must lie in step_length_range {range:?}", self.step_length),
                    ));
                }
            }
            Ok(Box::new(Temporal {
                config: self.clone(),
                joints: ctx.linkage.joints().to_vec(),
                start: ctx.task.start.clone(),
                goal: ctx.task.goal.clone(),
            }))
        }
    }
}

/// The temporal command stream at run time.
pub struct Temporal {
    config: TemporalConfig,
    joints: Vec<Joint>,
    start: Vec<f64>,
    goal: Vec<f64>,
}

impl SearchSpace for Temporal {
    fn dimension(&self) -> usize {
        self.config.steps * self.joints.len() + usize::from(self.config.search_step_length)
    }

    fn coordinate_names(&self) -> Vec<String> {
        let mut names: Vec<String> = (1..=self.config.steps)
            .flat_map(|k| self.joints.iter().map(move |j| format!("step{k}.{}", j.name)))
            .collect();
        if self.config.search_step_length {
            names.push("step_length".into());
        }
        names
    }

    /// Commands stepping evenly along the straight joint-space line, the last one the goal, at
    /// the configured step length.
    fn initial_point(&self) -> Vec<f64> {
        let n = self.config.steps;
        let mut v: Vec<f64> = (1..=n)
            .flat_map(|k| {
                unit_vector::to_unit(
                    &self.joints,
                    &unit_vector::along_line(&self.start, &self.goal, k as f64 / n as f64),
                )
            })
            .collect();
        if let Some(range) = self.config.searched_range() {
            v.push(unit_vector::unscale(self.config.step_length, range));
        }
        v
    }

    fn decode(&self, v: &[f64], _linkage: &dyn LinkageModel) -> Result<Box<dyn CommandProgram>, SimulationError> {
        unit_vector::check(v, self.dimension())?;
        let n = self.joints.len();
        let commands = self.config.steps * n;
        let step_length = match self.config.searched_range() {
            Some(range) => unit_vector::scale(v[commands], range),
            None => self.config.step_length,
        };
        let mut targets: Vec<f64> =
            v[..commands].iter().enumerate().map(|(i, &u)| self.joints[i % n].from_unit(u)).collect();
        targets.extend_from_slice(&self.goal);
        Ok(Box::new(CommandStream { joints: n, steps: self.config.steps, step_length, targets }))
    }
}

/// The command program of one temporal search vector.
pub struct CommandStream {
    joints: usize,
    steps: usize,
    step_length: f64,
    /// `steps + 1` rows of joint targets (SI), the goal last.
    targets: Vec<f64>,
}

impl CommandProgram for CommandStream {
    fn update(&mut self, state: &MachineState, _linkage: &dyn LinkageModel, target: &mut [f64]) -> bool {
        // A small slack keeps a step boundary that falls on a sample from flickering with rounding.
        let k = ((state.t + 1e-9) / self.step_length).floor() as usize;
        let k = k.min(self.steps);
        target.copy_from_slice(&self.targets[k * self.joints..(k + 1) * self.joints]);
        k == self.steps
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linkages::two_joint_arm::TwoJointArmConfig;
    use hexopt_core::Task;
    use hexopt_core::traits::LinkageConfig;

    #[test]
    fn the_stream_holds_each_command_for_one_step_then_the_goal() {
        let linkage = TwoJointArmConfig::default().build().unwrap();
        let task = Task::positional(vec![0.0, -1.5], vec![3.0, -1.5], 0.03, 20.0);
        let ctx = BuildContext::new(linkage.as_ref(), "two_joint_arm", &task, 0.01, std::path::Path::new("."));
        let space =
            TemporalConfig { steps: 2, step_length: 1.0, search_step_length: true, step_length_range: [0.5, 2.5] }
                .build(&ctx)
                .unwrap();
        assert_eq!(space.dimension(), 5);
        // T = 0.5 + 0.25·2 = 1.0 s.
        let mut program = space.decode(&[1.0, 0.0, 0.0, 1.0, 0.25], linkage.as_ref()).unwrap();
        let j = linkage.joints();
        let mut target = [0.0; 2];
        let near = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12;
        let at = |t: f64| MachineState { t, q: vec![0.0, -1.5], qd: vec![0.0; 2] };
        assert!(!program.update(&at(0.0), linkage.as_ref(), &mut target));
        assert!(near(target, [j[0].max, j[1].min]), "{target:?}");
        assert!(!program.update(&at(0.99), linkage.as_ref(), &mut target));
        assert!(!program.update(&at(1.0), linkage.as_ref(), &mut target));
        assert!(near(target, [j[0].min, j[1].max]), "{target:?}");
        assert!(program.update(&at(2.0), linkage.as_ref(), &mut target));
        assert!(near(target, [3.0, -1.5]));
    }
}
