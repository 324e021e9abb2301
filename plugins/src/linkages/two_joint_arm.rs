//! `two_joint_arm`: the seed's two-joint robot (Fig. 27: the excavator with boom and bucket
//! fixed): swing about the vertical axis and stick in the swinging plane, kinematics only.

use hexopt_core::traits::{LinkageConfig, LinkageModel};
use hexopt_core::{BuildError, Joint};
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

register_plugin!(
    Linkage,
    "two_joint_arm",
    "Swing and stick of an excavator with boom and bucket fixed (seed Fig. 27); kinematics only",
    r#"type = "two_joint_arm"
swing_limits = [-30.0, 210.0]   # deg
stick_limits = [-150.0, -30.0]  # deg, relative to the boom axis
boom_pivot = [-0.164, 3.128]    # m, (reach, height) from the swing axis at ground level
boom_length = 7.11              # m
boom_angle = 30.0               # deg, fixed
stick_length = 3.654            # m
"#
);

/// Configuration of the two-joint arm. Lengths from the 25 t machine of
/// `shared/data/excavator-25t.md` (OpenHydraulics excavator).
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

#[typetag::serde(name = "two_joint_arm")]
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
        Ok(Box::new(TwoJointArm {
            joints: vec![
                Joint::revolute_deg("swing", self.swing_limits[0], self.swing_limits[1]),
                Joint::revolute_deg("stick", self.stick_limits[0], self.stick_limits[1]),
            ],
            boom_pivot: self.boom_pivot,
            boom_length: self.boom_length,
            boom_angle: self.boom_angle.to_radians(),
            stick_length: self.stick_length,
        }))
    }
}

/// The two-joint arm at run time.
pub struct TwoJointArm {
    joints: Vec<Joint>,
    boom_pivot: [f64; 2],
    boom_length: f64,
    boom_angle: f64,
    stick_length: f64,
}

impl TwoJointArm {
    /// Points of the arm in its swinging plane, (reach, height): ground, boom pivot, stick
    /// pivot, tip.
    fn planar_points(&self, stick: f64) -> [[f64; 2]; 4] {
        let [r0, h0] = self.boom_pivot;
        let (r1, h1) = (r0 + self.boom_length * self.boom_angle.cos(), h0 + self.boom_length * self.boom_angle.sin());
        let a = self.boom_angle + stick;
        let (r2, h2) = (r1 + self.stick_length * a.cos(), h1 + self.stick_length * a.sin());
        [[0.0, 0.0], [r0, h0], [r1, h1], [r2, h2]]
    }

    /// The world point of a planar (reach, height) point for swing angle `swing`: y up, swing
    /// counter-clockwise seen from above, 0 along +x.
    fn to_world(swing: f64, [r, h]: [f64; 2]) -> Point3<f64> {
        Point3::new(r * swing.cos(), h, -r * swing.sin())
    }
}

impl LinkageModel for TwoJointArm {
    fn name(&self) -> &str {
        "two_joint_arm"
    }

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

    #[test]
    fn stick_in_shortens_the_reach() {
        let arm = TwoJointArmConfig::default().build().unwrap();
        let reach = |stick: f64| arm.tip(&[0.0, stick.to_radians()]).x;
        assert!(reach(-150.0) < reach(-90.0) && reach(-90.0) < reach(-30.0));
    }
}
