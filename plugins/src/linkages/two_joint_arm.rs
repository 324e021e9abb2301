//! `two_joint_arm`: the proposal's two-joint robot (Fig. 27: the excavator with boom and bucket
//! fixed): swing about the vertical axis and stick in the swinging plane, kinematics only.

use hexopt_core::traits::{IkSolution, KinematicsError, LinkageConfig, LinkageModel, TipAxis};
use hexopt_core::{BuildError, Joint};
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

/// Configuration of the two-joint arm. Lengths from the 25 t machine of
/// `book/src/reference/machine_data.md` (OpenHydraulics excavator).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TwoJointArmConfig {
    /// Swing limits, deg.
    pub swing_limits: [f64; 2],
    /// Stick limits, deg (angle from the boom axis; negative folds the stick under the boom).
    pub stick_limits: [f64; 2],
    /// Boom pivot (reach, height) relative to the swing axis at ground level, m.
    pub boom_pivot: [f64; 2],
    /// Boom pivot to stick pivot, m.
    pub boom_length: f64,
    /// Fixed boom angle above the horizontal, deg.
    pub boom_angle: f64,
    /// Stick pivot to the tip, m.
    pub stick_length: f64,
}

impl Default for TwoJointArmConfig {
    fn default() -> Self {
        TwoJointArmConfig {
            swing_limits: [-30.0, 210.0],
            stick_limits: [-150.0, -30.0],
            boom_pivot: [-0.164, 3.128],
            boom_length: 7.11,
            boom_angle: 30.0,
            stick_length: 3.654,
        }
    }
}

fn check_limits(key: &str, limits: [f64; 2]) -> Result<(), BuildError> {
    if limits.iter().all(|v| v.is_finite()) && limits[0] < limits[1] {
        Ok(())
    } else {
        Err(BuildError::new(key, format!("must be [min, max] with min < max, got {limits:?}")))
    }
}

hexopt_core::plugin! {
    name: "two_joint_arm",
    summary: "Swing and stick of an excavator with boom and bucket fixed (proposal Fig. 27); kinematics only",
    example: r#"type = "two_joint_arm"
swing_limits = [-30.0, 210.0]   # deg
stick_limits = [-150.0, -30.0]  # deg, relative to the boom axis
boom_pivot = [-0.164, 3.128]    # m, (reach, height) from the swing axis at ground level
boom_length = 7.11              # m
boom_angle = 30.0               # deg, fixed
stick_length = 3.654            # m
"#,
    impl LinkageConfig for TwoJointArmConfig {
        fn build(&self) -> Result<Box<dyn LinkageModel>, BuildError> {
            check_limits("swing_limits", self.swing_limits)?;
            check_limits("stick_limits", self.stick_limits)?;
            BuildError::check_positive("boom_length", self.boom_length)?;
            BuildError::check_positive("stick_length", self.stick_length)?;
            BuildError::check_range("boom_angle", self.boom_angle, -90.0, 90.0)?;
            if !self.boom_pivot.iter().all(|v| v.is_finite()) {
                return Err(BuildError::new("boom_pivot", "must be two finite numbers"));
            }
            let mut arm = TwoJointArm {
                joints: vec![
                    Joint::revolute_deg("swing", self.swing_limits[0], self.swing_limits[1]),
                    Joint::revolute_deg("stick", self.stick_limits[0], self.stick_limits[1]),
                ],
                boom_pivot: self.boom_pivot,
                boom_angle: self.boom_angle.to_radians(),
                stick_length: self.stick_length,
                reach_range: [0.0; 2],
                stick_pivot: [0.0; 2],
            };
            let (sin, cos) = arm.boom_angle.sin_cos();
            arm.stick_pivot = [self.boom_pivot[0] + self.boom_length * cos, self.boom_pivot[1] + self.boom_length * sin];
            arm.reach_range = arm.reach_over_stick_range();
            Ok(Box::new(arm))
        }
    }
}

/// The two-joint arm at run time.
pub struct TwoJointArm {
    joints: Vec<Joint>,
    boom_pivot: [f64; 2],
    boom_angle: f64,
    stick_length: f64,
    /// Least and greatest horizontal reach of the tip over the stick's range, m.
    reach_range: [f64; 2],
    /// The stick pivot (reach, height), m: fixed, since the boom is.
    stick_pivot: [f64; 2],
}

impl TwoJointArm {
    /// Horizontal reach of the tip (from the swing axis) at stick angle `stick`, m.
    fn reach(&self, stick: f64) -> f64 {
        self.planar_points(stick)[3][0]
    }

    fn reach_over_stick_range(&self) -> [f64; 2] {
        let stick = &self.joints[1];
        (0..=1000)
            .map(|i| self.reach(stick.from_unit(f64::from(i) / 1000.0)))
            .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], r| [lo.min(r), hi.max(r)])
    }

    /// The stick angle inside its limits whose reach is `reach`, closest to `hint`.
    fn stick_for_reach(&self, reach: f64, hint: f64) -> Option<f64> {
        let c = (reach - self.stick_pivot[0]) / self.stick_length;
        if !(-1.0..=1.0).contains(&c) {
            return None;
        }
        let a = c.acos();
        let joint = &self.joints[1];
        let tau = std::f64::consts::TAU;
        [-self.boom_angle + a, -self.boom_angle - a]
            .into_iter()
            .flat_map(|s| [s - tau, s, s + tau])
            .filter(|s| *s >= joint.min - 1e-12 && *s <= joint.max + 1e-12)
            .map(|s| joint.clamp(s))
            .min_by(|a, b| (a - hint).abs().total_cmp(&(b - hint).abs()))
    }

    /// Points of the arm in its swinging plane, (reach, height): ground, boom pivot, stick
    /// pivot, tip.
    fn planar_points(&self, stick: f64) -> [[f64; 2]; 4] {
        let [r0, h0] = self.boom_pivot;
        let [r1, h1] = self.stick_pivot;
        let (sin, cos) = (self.boom_angle + stick).sin_cos();
        [[0.0, 0.0], [r0, h0], [r1, h1], [r1 + self.stick_length * cos, h1 + self.stick_length * sin]]
    }

    /// The world point of a planar (reach, height) point for swing angle `swing`: y up, swing
    /// counter-clockwise seen from above, 0 along +x.
    fn to_world(swing: f64, [r, h]: [f64; 2]) -> Point3<f64> {
        let (sin, cos) = swing.sin_cos();
        Point3::new(r * cos, h, -r * sin)
    }

    /// The swing angles worth trying for a tip request along (x, z): the one pointing at it
    /// when it lies inside the swing limits, otherwise both limits.
    fn swing_candidates(&self, x: f64, z: f64) -> Vec<f64> {
        let joint = &self.joints[0];
        let tau = std::f64::consts::TAU;
        let heading = (-z).atan2(x);
        match [heading - tau, heading, heading + tau].into_iter().find(|s| *s >= joint.min && *s <= joint.max) {
            Some(s) => vec![s],
            None => vec![joint.min, joint.max],
        }
    }

    /// The joint positions along swing `swing` whose tip is nearest to (x, z), and that distance.
    fn nearest_along(&self, swing: f64, x: f64, z: f64, hint: f64) -> (f64, f64) {
        // The nearest point on the ray at this swing angle: the projection, clamped to the reach.
        let reach = (x * swing.cos() - z * swing.sin()).clamp(self.reach_range[0], self.reach_range[1]);
        let stick = self.stick_for_reach(reach, hint).unwrap_or_else(|| {
            // Numerical edge of the range: the stick limit with the nearer reach.
            let j = &self.joints[1];
            if (self.reach(j.min) - reach).abs() <= (self.reach(j.max) - reach).abs() { j.min } else { j.max }
        });
        let tip = self.tip(&[swing, stick]);
        (stick, (tip.x - x).hypot(tip.z - z))
    }
}

impl LinkageModel for TwoJointArm {
    fn joints(&self) -> &[Joint] {
        &self.joints
    }

    fn tip(&self, q: &[f64]) -> Point3<f64> {
        Self::to_world(q[0], self.planar_points(q[1])[3])
    }

    fn link_points(&self, q: &[f64], out: &mut Vec<Point3<f64>>) {
        out.clear();
        out.extend(self.planar_points(q[1]).into_iter().map(|p| Self::to_world(q[0], p)));
    }

    /// The arm has two degrees of freedom, so a spatial knot sets the tip's horizontal position
    /// (x, z); its height follows from the stick. The box bounds the reachable ring segment.
    fn tip_axes(&self) -> Vec<TipAxis> {
        let swing = &self.joints[0];
        let (mut x, mut z) = ([f64::INFINITY, f64::NEG_INFINITY], [f64::INFINITY, f64::NEG_INFINITY]);
        for i in 0..=720 {
            let s = swing.from_unit(f64::from(i) / 720.0);
            for r in self.reach_range {
                let (px, pz) = (r * s.cos(), -r * s.sin());
                x = [x[0].min(px), x[1].max(px)];
                z = [z[0].min(pz), z[1].max(pz)];
            }
        }
        vec![TipAxis { name: "x", min: x[0], max: x[1] }, TipAxis { name: "z", min: z[0], max: z[1] }]
    }

    fn tip_coordinates(&self, q: &[f64], out: &mut Vec<f64>) {
        let tip = self.tip(q);
        out.clear();
        out.extend([tip.x, tip.z]);
    }

    fn inverse_kinematics(&self, coordinates: &[f64], hint: &[f64]) -> Result<IkSolution, KinematicsError> {
        let &[x, z] = coordinates else {
            return Err(KinematicsError::WrongLength { expected: 2, got: coordinates.len() });
        };
        let (swing, (stick, residual)) = self
            .swing_candidates(x, z)
            .into_iter()
            .map(|swing| (swing, self.nearest_along(swing, x, z, hint[1])))
            .min_by(|a, b| a.1.1.total_cmp(&b.1.1))
            .expect("at least one candidate");
        Ok(IkSolution { q: vec![swing, stick], residual })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tip_swings_about_the_vertical_axis_at_constant_reach_and_height() {
        let arm = TwoJointArmConfig::default().build().unwrap();
        let a = arm.tip(&[0.0, (-90f64).to_radians()]);
        let b = arm.tip(&[std::f64::consts::FRAC_PI_2, (-90f64).to_radians()]);
        assert!((a.y - b.y).abs() < 1e-12);
        assert!(((a.x * a.x + a.z * a.z).sqrt() - (b.x * b.x + b.z * b.z).sqrt()).abs() < 1e-12);
        // A quarter turn counter-clockwise seen from above takes +x to -z.
        assert!(b.x.abs() < 1e-9 && b.z < 0.0 && a.x > 0.0);
    }

    proptest::proptest! {
        #[test]
        fn inverse_kinematics_round_trips_forward_kinematics(u in 0.0f64..=1.0, v in 0.0f64..=1.0) {
            let arm = TwoJointArmConfig::default().build().unwrap();
            let q = [arm.joints()[0].from_unit(u), arm.joints()[1].from_unit(v)];
            let mut c = Vec::new();
            arm.tip_coordinates(&q, &mut c);
            let ik = arm.inverse_kinematics(&c, &[0.0, -1.5]).unwrap();
            proptest::prop_assert!(ik.residual < 1e-9, "{}", ik.residual);
            proptest::prop_assert!((ik.q[0] - q[0]).abs() < 1e-9 && (ik.q[1] - q[1]).abs() < 1e-9, "{:?} vs {:?}", ik.q, q);
        }

        #[test]
        fn an_unreachable_request_gets_the_nearest_reachable_point(x in -12.0f64..12.0, z in -12.0f64..12.0) {
            let arm = TwoJointArmConfig::default().build().unwrap();
            let ik = arm.inverse_kinematics(&[x, z], &[0.0, -1.5]).unwrap();
            for (q, j) in ik.q.iter().zip(arm.joints()) {
                proptest::prop_assert!(*q >= j.min - 1e-12 && *q <= j.max + 1e-12);
            }
            let tip = arm.tip(&ik.q);
            proptest::prop_assert!(((tip.x - x).hypot(tip.z - z) - ik.residual).abs() < 1e-9);
            // No sampled reachable point is nearer than the one returned.
            for i in 0..=24 {
                for k in 0..=12 {
                    let q = [arm.joints()[0].from_unit(f64::from(i) / 24.0), arm.joints()[1].from_unit(f64::from(k) / 12.0)];
                    let p = arm.tip(&q);
                    proptest::prop_assert!((p.x - x).hypot(p.z - z) >= ik.residual - 1e-6);
                }
            }
        }
    }

    #[test]
    fn stick_in_shortens_the_reach() {
        let arm = TwoJointArmConfig::default().build().unwrap();
        let reach = |stick: f64| arm.tip(&[0.0, stick.to_radians()]).x;
        assert!(reach(-150.0) < reach(-90.0) && reach(-90.0) < reach(-30.0));
    }
}
