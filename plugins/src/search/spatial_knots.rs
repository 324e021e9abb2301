//! `spatial_knots`: knots of the tip's path in cartesian space (proposal Sec 7.1.1, Fig. 23). Each
//! knot is a point of the workspace's bounding box along the linkage's tip axes; inverse
//! kinematics turns it into joint targets, and the controller moves on to the next knot once the
//! tip is within `tip_tolerance` of the current one, every joint together. A knot outside the
//! reachable workspace is replaced by the nearest reachable point and the distance is scored by
//! the `kinematic_limit` cost term, so the optimizer is pushed back inside instead of crashing.
//!
//! Knots without velocity slow the machine down at every knot (proposal Sec 7.1.2). With
//! `knot_lead = true` each knot has one more coordinate: how far beyond the knot, along the
//! chord from the previous knot to the next, the position controllers are commanded while they
//! head for it (up to `max_lead` of the chord). A position controller passes the knot at a speed
//! that grows with that lead: the knot's velocity, expressed as position commands.

use hexopt_core::error::{BuildError, SimulationError};
use hexopt_core::traits::{
    BuildContext, CommandProgram, LinkageModel, SearchSpace, SearchSpaceConfig, TipAxis, program_metrics,
};
use hexopt_core::{Joint, MachineState};
use serde::{Deserialize, Serialize};

use super::unit_vector;

/// Configuration of tip-space knots.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpatialKnotsConfig {
    /// Number of intermediate knots.
    pub knots: usize,
    /// Distance from the tip to a knot at which the controller moves on, m.
    pub tip_tolerance: f64,
    /// Add a lead coordinate per knot.
    pub knot_lead: bool,
    /// The largest lead, a fraction of the chord between the neighbouring knots.
    pub max_lead: f64,
}

impl Default for SpatialKnotsConfig {
    fn default() -> Self {
        SpatialKnotsConfig { knots: 1, tip_tolerance: 0.25, knot_lead: false, max_lead: 0.5 }
    }
}

hexopt_core::plugin! {
    name: "spatial_knots",
    summary: "Knots of the tip path in cartesian space, through inverse kinematics (proposal Fig. 23)",
    example: r#"type = "spatial_knots"
knots = 1               # intermediate tip knots between start and goal
tip_tolerance = 0.25    # m: every joint moves on once the tip is this close to its knot
knot_lead = false       # add a lead coordinate per knot (a knot velocity for position controllers)
max_lead = 0.5          # largest lead, as a fraction of the chord from the previous knot to the next
"#,
    impl SearchSpaceConfig for SpatialKnotsConfig {
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn SearchSpace>, BuildError> {
            unit_vector::check_knot_count("knots", self.knots)?;
            BuildError::check_positive("tip_tolerance", self.tip_tolerance)?;
            BuildError::check_range("max_lead", self.max_lead, 0.0, 2.0)?;
            let axes = ctx.linkage.tip_axes();
            if axes.is_empty() {
                return Err(BuildError::new(
                    "type",
                    format!("spatial knots need inverse kinematics, and linkage `{}` has none", ctx.linkage_name),
                ));
            }
            let mut space = SpatialKnots {
                config: self.clone(),
                axes,
                joints: ctx.linkage.joints().to_vec(),
                start: ctx.task.start.clone(),
                goal: ctx.task.goal.clone(),
                initial: Vec::new(),
            };
            space.initial = space.straight_line(ctx.linkage);
            Ok(Box::new(space))
        }
    }
}

/// Tip-space knots at run time.
pub struct SpatialKnots {
    config: SpatialKnotsConfig,
    axes: Vec<TipAxis>,
    joints: Vec<Joint>,
    start: Vec<f64>,
    goal: Vec<f64>,
    initial: Vec<f64>,
}

impl SpatialKnots {
    fn per_knot(&self) -> usize {
        self.axes.len() + usize::from(self.config.knot_lead)
    }

    /// The tip positions of knots evenly spaced on the straight joint-space line (the motion of
    /// `joint_knots`' initial point, as far as tip knots can say it), without lead.
    fn straight_line(&self, linkage: &dyn LinkageModel) -> Vec<f64> {
        let mut tip = Vec::new();
        let mut v = Vec::with_capacity(self.dimension());
        for k in 1..=self.config.knots {
            let s = k as f64 / (self.config.knots + 1) as f64;
            let q = unit_vector::along_line(&self.start, &self.goal, s);
            linkage.tip_coordinates(&q, &mut tip);
            v.extend(tip.iter().zip(&self.axes).map(|(c, axis)| unit_vector::unscale(*c, [axis.min, axis.max])));
            if self.config.knot_lead {
                v.push(0.0);
            }
        }
        v
    }

    fn decode_with(&self, v: &[f64], linkage: &dyn LinkageModel) -> Result<KnotPath, SimulationError> {
        unit_vector::check(v, self.dimension())?;
        let (n, per_knot) = (self.joints.len(), self.per_knot());
        let mut knots: Vec<Vec<f64>> = Vec::with_capacity(self.config.knots + 2);
        knots.push(self.start.clone());
        let mut infeasibility = 0.0;
        for k in 0..self.config.knots {
            let request: Vec<f64> = self
                .axes
                .iter()
                .enumerate()
                .map(|(a, axis)| unit_vector::scale(v[k * per_knot + a], [axis.min, axis.max]))
                .collect();
            let solution = linkage
                .inverse_kinematics(&request, knots.last().expect("start"))
                .map_err(|e| SimulationError::Decode { reason: e.to_string() })?;
            infeasibility += solution.residual;
            knots.push(solution.q);
        }
        knots.push(self.goal.clone());
        let mut targets = Vec::with_capacity((self.config.knots + 1) * n);
        let mut reached = Vec::with_capacity(self.config.knots * self.axes.len());
        let mut tip = Vec::new();
        for k in 1..=self.config.knots {
            let lead = if self.config.knot_lead {
                v[(k - 1) * per_knot + self.axes.len()] * self.config.max_lead
            } else {
                0.0
            };
            for (j, joint) in self.joints.iter().enumerate() {
                let chord = knots[k + 1][j] - knots[k - 1][j];
                targets.push(joint.clamp(knots[k][j] + lead * chord));
            }
            linkage.tip_coordinates(&knots[k], &mut tip);
            reached.extend_from_slice(&tip);
        }
        targets.extend_from_slice(&self.goal);
        Ok(KnotPath {
            joints: n,
            knots: self.config.knots,
            targets,
            reached,
            tolerance: self.config.tip_tolerance,
            next: 0,
            tip,
            infeasibility,
        })
    }
}

impl SearchSpace for SpatialKnots {
    fn dimension(&self) -> usize {
        self.config.knots * self.per_knot()
    }

    fn coordinate_names(&self) -> Vec<String> {
        (1..=self.config.knots)
            .flat_map(|k| {
                let lead = self.config.knot_lead.then(|| format!("knot{k}.lead"));
                self.axes.iter().map(move |a| format!("knot{k}.{}", a.name)).chain(lead)
            })
            .collect()
    }

    fn initial_point(&self) -> Vec<f64> {
        self.initial.clone()
    }

    fn decode(&self, v: &[f64], linkage: &dyn LinkageModel) -> Result<Box<dyn CommandProgram>, SimulationError> {
        Ok(Box::new(self.decode_with(v, linkage)?))
    }
}

/// The command program of one tip-space search vector.
pub struct KnotPath {
    joints: usize,
    knots: usize,
    /// `knots + 1` rows of joint targets (SI), the goal last.
    targets: Vec<f64>,
    /// `knots` rows of the tip coordinates each knot reaches.
    reached: Vec<f64>,
    tolerance: f64,
    next: usize,
    tip: Vec<f64>,
    infeasibility: f64,
}

impl CommandProgram for KnotPath {
    fn update(&mut self, state: &MachineState, linkage: &dyn LinkageModel, target: &mut [f64]) -> bool {
        let axes = self.reached.len() / self.knots.max(1);
        while self.next < self.knots {
            linkage.tip_coordinates(&state.q, &mut self.tip);
            let knot = &self.reached[self.next * axes..(self.next + 1) * axes];
            let distance = self.tip.iter().zip(knot).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
            if distance > self.tolerance {
                break;
            }
            self.next += 1;
        }
        target.copy_from_slice(&self.targets[self.next * self.joints..(self.next + 1) * self.joints]);
        self.next == self.knots
    }

    fn metrics(&self, state: &MachineState, joints: &[Joint], out: &mut Vec<(&'static str, f64)>) {
        let target = |k: usize, j: usize| self.targets[k * self.joints + j];
        let remaining = if self.next >= self.knots {
            0.0
        } else {
            (0..self.joints)
                .map(|j| {
                    let ahead = (self.next..self.knots).map(|k| (target(k + 1, j) - target(k, j)).abs()).sum::<f64>();
                    joints[j].to_display((state.q[j] - target(self.next, j)).abs() + ahead)
                })
                .sum()
        };
        out.push((program_metrics::REMAINING, remaining));
        out.push((program_metrics::INFEASIBILITY, self.infeasibility));
    }
}
