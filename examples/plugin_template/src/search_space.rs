//! Template of a `SearchSpace`: one via point in joint space, then the goal. A point of the unit
//! box `[0, 1]^d` (d = the number of joints) is the via point, each coordinate scaled to its
//! joint's range.

use hexopt::core::model::{Joint, MachineState};
use hexopt::core::traits::{
    BuildContext, CommandProgram, LinkageModel, SearchSpace, SearchSpaceConfig, program_metrics,
};
use hexopt::core::{BuildError, SimulationError};
use serde::{Deserialize, Serialize};

/// REQUIRED: the configuration.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViaPointConfig {
    /// YOURS: the via point counts as passed within this distance of every joint (display units).
    #[serde(default = "default_pass_tolerance")]
    pub pass_tolerance: f64,
}

fn default_pass_tolerance() -> f64 {
    0.05
}

hexopt::core::plugin! {
    name: "via_point",
    summary: "Template: one via point in joint space, then the goal",
    example: r#"type = "via_point"
pass_tolerance = 0.05   # display units: the via point is passed this close to it
"#,
    impl SearchSpaceConfig for ViaPointConfig {
        // REQUIRED: check the values against the linkage and task, and build the space.
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn SearchSpace>, BuildError> {
            BuildError::check_positive("pass_tolerance", self.pass_tolerance)?;
            let joints = ctx.linkage.joints().to_vec();
            let tolerance = joints.iter().map(|j| j.from_display(self.pass_tolerance)).collect();
            let midway = ctx.task.start.iter().zip(&ctx.task.goal).map(|(s, g)| 0.5 * (s + g)).collect();
            Ok(Box::new(ViaPoint { joints, tolerance, midway, goal: ctx.task.goal.clone() }))
        }
    }
}

/// The run-time search space.
pub struct ViaPoint {
    joints: Vec<Joint>,
    tolerance: Vec<f64>,
    midway: Vec<f64>,
    goal: Vec<f64>,
}

impl SearchSpace for ViaPoint {
    // REQUIRED: the dimension, a name per coordinate, the initial point and the decoding.
    fn dimension(&self) -> usize {
        self.joints.len()
    }

    fn coordinate_names(&self) -> Vec<String> {
        self.joints.iter().map(|j| format!("via.{}", j.name)).collect()
    }

    /// Midway between start and goal: the straight line.
    fn initial_point(&self) -> Vec<f64> {
        self.joints.iter().zip(&self.midway).map(|(j, q)| j.to_unit(*q)).collect()
    }

    fn decode(&self, v: &[f64], _linkage: &dyn LinkageModel) -> Result<Box<dyn CommandProgram>, SimulationError> {
        if v.len() != self.joints.len() || v.iter().any(|x| !(0.0..=1.0).contains(x)) {
            return Err(SimulationError::Decode { reason: format!("{v:?} is not a point of the unit box") });
        }
        let via = self.joints.iter().zip(v).map(|(j, u)| j.from_unit(*u)).collect();
        Ok(Box::new(ViaProgram { via, goal: self.goal.clone(), tolerance: self.tolerance.clone(), passed: false }))
    }
}

/// The command program of one via point.
struct ViaProgram {
    via: Vec<f64>,
    goal: Vec<f64>,
    tolerance: Vec<f64>,
    passed: bool,
}

impl CommandProgram for ViaProgram {
    // REQUIRED: the active target for the state; `true` once the final target is active.
    fn update(&mut self, state: &MachineState, _linkage: &dyn LinkageModel, target: &mut [f64]) -> bool {
        self.passed |= state.q.iter().zip(&self.via).zip(&self.tolerance).all(|((q, v), tol)| (q - v).abs() <= *tol);
        target.copy_from_slice(if self.passed { &self.goal } else { &self.via });
        self.passed
    }

    // YOURS (optional): figures the cost terms can read; `time` adds the path still to go.
    fn metrics(&self, state: &MachineState, joints: &[Joint], out: &mut Vec<(&'static str, f64)>) {
        let remaining: f64 = if self.passed {
            0.0
        } else {
            (0..joints.len())
                .map(|j| joints[j].to_display((state.q[j] - self.via[j]).abs() + (self.goal[j] - self.via[j]).abs()))
                .sum()
        };
        out.push((program_metrics::REMAINING, remaining));
    }
}
