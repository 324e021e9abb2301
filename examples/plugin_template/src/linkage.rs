//! Template of a `LinkageModel`: a gantry of two sliders, `x` along the ground and `y` up (hexopt's
//! world frame has y up), the tip at (x, y, 0) hanging from a beam at the height of the travel.
//! Kinematics only (no dynamics): enough for position-target actuators.

use hexopt::core::BuildError;
use hexopt::core::model::{Joint, JointKind};
use hexopt::core::traits::{LinkageConfig, LinkageModel};
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

/// REQUIRED: the configuration, plain serde data; `deny_unknown_fields` makes a misspelt key an
/// error, and every field has its default.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct XyGantryConfig {
    /// YOURS: the travel of each slider, m.
    #[serde(default = "default_travel")]
    pub travel: f64,
}

fn default_travel() -> f64 {
    2.0
}

impl Default for XyGantryConfig {
    fn default() -> Self {
        XyGantryConfig { travel: default_travel() }
    }
}

// REQUIRED: `plugin!` registers the plugin under one name (the scenario's `type`), with a
// one-line summary and an example table holding every key at its default.
hexopt::core::plugin! {
    name: "xy_gantry",
    summary: "Template: two sliders, x along the ground and y up; kinematics only",
    example: r#"type = "xy_gantry"
travel = 2.0   # m, of each slider
"#,
    impl LinkageConfig for XyGantryConfig {
        // REQUIRED: check every value (a range, with the key) and build the run-time object.
        fn build(&self) -> Result<Box<dyn LinkageModel>, BuildError> {
            BuildError::check_range("travel", self.travel, 0.01, 100.0)?;
            let slider = |name: &str| Joint { name: name.into(), kind: JointKind::Prismatic, min: 0.0, max: self.travel };
            Ok(Box::new(XyGantry { travel: self.travel, joints: vec![slider("x"), slider("y")] }))
        }
    }
}

/// The run-time linkage: it owns its joint table.
pub struct XyGantry {
    travel: f64,
    joints: Vec<Joint>,
}

impl LinkageModel for XyGantry {
    // REQUIRED: the joint table, the tip and the link chain. Dynamics, inverse kinematics and
    // the actuator map have defaults that say "not supported".
    fn joints(&self) -> &[Joint] {
        &self.joints
    }

    fn tip(&self, q: &[f64]) -> Point3<f64> {
        Point3::new(q[0], q[1], 0.0)
    }

    fn link_points(&self, q: &[f64], out: &mut Vec<Point3<f64>>) {
        out.clear();
        out.extend([Point3::new(q[0], self.travel, 0.0), self.tip(q)]);
    }
}
