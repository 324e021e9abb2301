//! `joint_knots`: the proposal's joint-space knots (Sec 7.1.1, Fig. 24). The search vector holds n
//! knots, each a position of every joint in unit-box coordinates (0 = the joint's minimum,
//! 1 = its maximum). Each joint advances through its knots on its own: it moves on to its next
//! knot once it is within the knot tolerance of the current one, and to the goal after the last.
//! With `tolerance_range` set, each knot's tolerance for each joint is a search coordinate too.

use hexopt_core::error::{BuildError, SimulationError};
use hexopt_core::traits::{
    BuildContext, CommandProgram, LinkageModel, SearchSpace, SearchSpaceConfig, program_metrics,
};
use hexopt_core::{Joint, MachineState};
use serde::{Deserialize, Serialize};

use super::unit_vector;

/// Configuration of joint-space knots.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JointKnotsConfig {
    /// Number of intermediate knots.
    pub knots: usize,
    /// Distance to a knot at which a joint moves on, display units.
    pub knot_tolerance: f64,
    /// When set, the tolerance of each knot and joint is a search coordinate in this range
    /// (display units), starting from `knot_tolerance`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance_range: Option<[f64; 2]>,
}

impl Default for JointKnotsConfig {
    fn default() -> Self {
        JointKnotsConfig { knots: 1, knot_tolerance: 2.0, tolerance_range: None }
    }
}

hexopt_core::plugin! {
    name: "joint_knots",
    summary: "Knots in joint space, each joint advancing through its own knots (proposal Fig. 24)",
    example: r#"type = "joint_knots"
knots = 1               # intermediate knots between start and goal
knot_tolerance = 2.0    # deg (m for prismatic joints): a joint moves on within this of its knot
# tolerance_range = [0.5, 45.0]  # deg; when set, each knot's tolerance per joint is searched too,
#                                # starting from knot_tolerance
"#,
    impl SearchSpaceConfig for JointKnotsConfig {
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn SearchSpace>, BuildError> {
            unit_vector::check_knot_count("knots", self.knots)?;
            BuildError::check_positive("knot_tolerance", self.knot_tolerance)?;
            if let Some(range) = self.tolerance_range {
                unit_vector::check_range("tolerance_range", range, true)?;
            }
            Ok(Box::new(JointKnots {
                knots: self.knots,
                joints: ctx.linkage.joints().to_vec(),
                tolerance: self.knot_tolerance,
                tolerance_range: self.tolerance_range,
                start: ctx.task.start.clone(),
                goal: ctx.task.goal.clone(),
            }))
        }
    }
}

/// Joint-space knots at run time.
pub struct JointKnots {
    knots: usize,
    joints: Vec<Joint>,
    /// Knot tolerance, display units (the initial one when searched).
    tolerance: f64,
    tolerance_range: Option<[f64; 2]>,
    start: Vec<f64>,
    goal: Vec<f64>,
}

impl SearchSpace for JointKnots {
    fn dimension(&self) -> usize {
        let per_knot = if self.tolerance_range.is_some() { 2 } else { 1 };
        per_knot * self.knots * self.joints.len()
    }

    fn coordinate_names(&self) -> Vec<String> {
        let names = |what: &'static str| {
            (1..=self.knots).flat_map(move |k| self.joints.iter().map(move |j| format!("knot{k}.{}{what}", j.name)))
        };
        let mut all: Vec<String> = names("").collect();
        if self.tolerance_range.is_some() {
            all.extend(names("_tolerance"));
        }
        all
    }

    /// The knots evenly spaced on the straight joint-space line from start to goal, with the
    /// configured tolerance.
    fn initial_point(&self) -> Vec<f64> {
        let mut v: Vec<f64> = (1..=self.knots)
            .flat_map(|k| {
                let q = unit_vector::along_line(&self.start, &self.goal, k as f64 / (self.knots + 1) as f64);
                unit_vector::to_unit(&self.joints, &q)
            })
            .collect();
        if let Some(range) = self.tolerance_range {
            v.extend(std::iter::repeat_n(unit_vector::unscale(self.tolerance, range), self.knots * self.joints.len()));
        }
        v
    }

    fn decode(&self, v: &[f64], _linkage: &dyn LinkageModel) -> Result<Box<dyn CommandProgram>, SimulationError> {
        unit_vector::check(v, self.dimension())?;
        let n = self.joints.len();
        let positions = self.knots * n;
        let mut targets: Vec<f64> =
            v[..positions].iter().enumerate().map(|(i, &u)| self.joints[i % n].from_unit(u)).collect();
        targets.extend_from_slice(&self.goal);
        let tolerance = (0..positions)
            .map(|i| {
                let display = match self.tolerance_range {
                    Some(range) => unit_vector::scale(v[positions + i], range),
                    None => self.tolerance,
                };
                self.joints[i % n].from_display(display)
            })
            .collect();
        Ok(Box::new(KnotProgram { joints: n, knots: self.knots, targets, tolerance, next: vec![0; n] }))
    }
}

/// The command program of one search vector: each joint's own index into its knots.
pub struct KnotProgram {
    joints: usize,
    knots: usize,
    /// `knots + 1` rows of joint targets (SI), the goal last.
    targets: Vec<f64>,
    /// `knots` rows of per-joint tolerances (SI).
    tolerance: Vec<f64>,
    next: Vec<usize>,
}

impl CommandProgram for KnotProgram {
    fn update(&mut self, state: &MachineState, _linkage: &dyn LinkageModel, target: &mut [f64]) -> bool {
        let mut all_final = true;
        for (j, target) in target.iter_mut().enumerate().take(self.joints) {
            let knot = |k: usize| self.targets[k * self.joints + j];
            while self.next[j] < self.knots
                && (state.q[j] - knot(self.next[j])).abs() <= self.tolerance[self.next[j] * self.joints + j]
            {
                self.next[j] += 1;
            }
            *target = knot(self.next[j]);
            all_final &= self.next[j] == self.knots;
        }
        all_final
    }

    fn metrics(&self, state: &MachineState, joints: &[Joint], out: &mut Vec<(&'static str, f64)>) {
        let knot = |k: usize, j: usize| self.targets[k * self.joints + j];
        let remaining = (0..self.joints)
            .filter(|&j| self.next[j] < self.knots)
            .map(|j| {
                let ahead = (self.next[j]..self.knots).map(|k| (knot(k + 1, j) - knot(k, j)).abs()).sum::<f64>();
                joints[j].to_display((state.q[j] - knot(self.next[j], j)).abs() + ahead)
            })
            .sum();
        out.push((program_metrics::REMAINING, remaining));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linkages::two_joint_arm::TwoJointArmConfig;
    use hexopt_core::Task;
    use hexopt_core::traits::LinkageConfig;
    use proptest::prelude::*;

    fn space(knots: usize) -> (Box<dyn LinkageModel>, Box<dyn SearchSpace>) {
        let linkage = TwoJointArmConfig::default().build().unwrap();
        let task = Task::positional(
            vec![0.0, (-90f64).to_radians()],
            vec![std::f64::consts::PI, (-90f64).to_radians()],
            2f64.to_radians(),
            20.0,
        );
        let ctx = BuildContext::new(linkage.as_ref(), "two_joint_arm", &task, 0.01, std::path::Path::new("."));
        let space = JointKnotsConfig { knots, knot_tolerance: 2.0, tolerance_range: None }.build(&ctx).unwrap();
        (linkage, space)
    }

    #[test]
    fn initial_knots_are_evenly_spaced_on_the_straight_line() {
        let (linkage, space) = space(3);
        let joints = linkage.joints();
        let v = space.initial_point();
        let swing: Vec<f64> = v.iter().step_by(2).map(|&u| joints[0].to_display(joints[0].from_unit(u))).collect();
        for (k, s) in swing.iter().enumerate() {
            assert!((s - 45.0 * (k + 1) as f64).abs() < 1e-9, "{swing:?}");
        }
        assert!(
            v.iter().skip(1).step_by(2).all(|&u| (joints[1].to_display(joints[1].from_unit(u)) + 90.0).abs() < 1e-9)
        );
    }

    #[test]
    fn each_joint_advances_on_its_own_within_the_knot_tolerance() {
        let (linkage, space) = space(2);
        let j = linkage.joints();
        let knot = |swing: f64, stick: f64| [j[0].to_unit(swing.to_radians()), j[1].to_unit(stick.to_radians())];
        let v: Vec<f64> = [knot(60.0, -140.0), knot(120.0, -50.0)].concat();
        let mut program = space.decode(&v, linkage.as_ref()).unwrap();
        let mut target = [0.0; 2];
        let deg = |a: f64, b: f64| MachineState { t: 0.0, q: vec![a.to_radians(), b.to_radians()], qd: vec![0.0; 2] };

        assert!(!program.update(&deg(0.0, -90.0), linkage.as_ref(), &mut target));
        assert!((target[0].to_degrees() - 60.0).abs() < 1e-9 && (target[1].to_degrees() + 140.0).abs() < 1e-9);
        // The swing is 1.9° short of knot 1: it moves on; the stick is 2.1° short: it stays.
        program.update(&deg(58.1, -137.9), linkage.as_ref(), &mut target);
        assert!((target[0].to_degrees() - 120.0).abs() < 1e-9 && (target[1].to_degrees() + 140.0).abs() < 1e-9);
        // The stick reaches knot 1 later and moves on to knot 2; only then are both on their
        // last knot, and once both pass it the goal becomes the target and the program says so.
        assert!(!program.update(&deg(90.0, -139.0), linkage.as_ref(), &mut target));
        assert!((target[0].to_degrees() - 120.0).abs() < 1e-9 && (target[1].to_degrees() + 50.0).abs() < 1e-9);
        assert!(program.update(&deg(121.0, -51.0), linkage.as_ref(), &mut target));
        assert!((target[0].to_degrees() - 180.0).abs() < 1e-9 && (target[1].to_degrees() + 90.0).abs() < 1e-9);
    }

    #[test]
    fn out_of_box_vectors_are_rejected_with_a_reason() {
        let (linkage, space) = space(1);
        let l = linkage.as_ref();
        assert!(matches!(space.decode(&[0.5, 1.5], l), Err(SimulationError::Decode { .. })));
        assert!(matches!(space.decode(&[0.5], l), Err(SimulationError::Decode { .. })));
        assert!(space.decode(&[0.5, f64::NAN], l).is_err());
    }

    proptest! {
        #[test]
        fn every_target_lies_inside_the_joint_limits(v in proptest::collection::vec(0.0f64..=1.0, 6), a in 0.0f64..1.0, b in 0.0f64..1.0) {
            let (linkage, space) = space(3);
            let j = linkage.joints();
            let mut program = space.decode(&v, linkage.as_ref()).unwrap();
            let mut target = [0.0; 2];
            let state = MachineState { t: 0.0, q: vec![j[0].from_unit(a), j[1].from_unit(b)], qd: vec![0.0; 2] };
            program.update(&state, linkage.as_ref(), &mut target);
            for (t, joint) in target.iter().zip(j) {
                prop_assert!(*t >= joint.min - 1e-12 && *t <= joint.max + 1e-12);
            }
        }
    }
}
