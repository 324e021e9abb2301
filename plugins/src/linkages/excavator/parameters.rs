//! The 25 t machine's numbers, from `book/src/reference/machine_data.md`: the OpenHydraulics
//! excavator's linkage, bodies and cylinder pins (`Examples/Excavator`, BSD-3, a 20–25 t class
//! machine), with the assumptions the data sheet names (bucket mass and inertia, tip length,
//! payload) marked as such. Lengths in m, masses in kg, inertias in kg·m² about the centre of
//! mass.

use nalgebra::Vector3;

use super::ExcavatorConfig;
use super::dynamics::{Arm, Body};
use super::geometry::{BucketLinkage, JointCylinder, stroke_range};

/// Boom cylinder: fully closed pin-to-pin length and stroke, m (two cylinders in parallel).
pub const BOOM_STROKE: [f64; 2] = [2.48, 1.25];
/// Stick cylinder: closed length and stroke, m.
pub const STICK_STROKE: [f64; 2] = [2.26, 1.64];
/// Bucket cylinder: closed length and stroke, m.
pub const BUCKET_STROKE: [f64; 2] = [2.30, 0.9];

/// Boom cylinder: base on the carriage (from the boom pivot), rod pin on the boom.
pub fn boom_cylinder() -> JointCylinder {
    JointCylinder { base: [0.819, -0.725], joint: [0.0, 0.0], rod: [2.85, 1.18] }
}

/// Stick cylinder: base on the boom (boom coordinates from its pivot), rod pin on the stick
/// (from the stick pivot, at 7.11 m along the boom).
pub fn stick_cylinder() -> JointCylinder {
    JointCylinder { base: [4.22, 1.33], joint: [7.11, 0.0], rod: [-0.920, 0.217] }
}

/// Bucket cylinder and four-bar (stick coordinates from the stick pivot): the links of the
/// OpenHydraulics JointRRR, rRod1 = (0.62, 0.36) from the stick's link pin and rRod2 =
/// (−0.67, 0.07) from the bucket's pin at (0.52, 0.07) in the bucket frame.
pub fn bucket_linkage() -> BucketLinkage {
    BucketLinkage {
        base: [0.49, 0.96],
        link_pin: [2.97, 0.13],
        pivot: [3.654, 0.0],
        bucket_pin: [0.52, 0.07],
        link1: 0.62f64.hypot(0.36),
        link2: 0.67f64.hypot(0.07),
    }
}

/// Where each joint's range is looked for (deg): the boom above and below the horizontal, the
/// stick folding under the boom (negative angles, the data sheet's convention), the bucket all
/// round. A cylinder's length repeats on the far side of its pins, so the window picks the
/// machine's side.
pub const BOOM_WINDOW: [f64; 2] = [-90.0, 90.0];
/// See [`BOOM_WINDOW`].
pub const STICK_WINDOW: [f64; 2] = [-180.0, 0.0];
/// See [`BOOM_WINDOW`].
pub const BUCKET_WINDOW: [f64; 2] = [-180.0, 180.0];

/// The joint range within `window` (deg) over which a cylinder of `[closed, stroke]` moves
/// from closed to fully extended.
pub fn joint_range(
    length: impl Fn(f64) -> Option<f64>,
    [closed, stroke]: [f64; 2],
    [lo, hi]: [f64; 2],
) -> Option<[f64; 2]> {
    stroke_range(length, lo.to_radians(), hi.to_radians(), closed, closed + stroke)
}

/// Geometry and bodies. The bucket's inertia is the source's placeholder scaled with the mass,
/// as the data sheet says; its centre of mass (0.5, −0.6) is given from the bucket body frame,
/// which sits at (0.52, 0.07) from the pivot.
pub fn arm(config: &ExcavatorConfig) -> Arm {
    let bucket_scale = config.bucket_mass / 50.0;
    Arm {
        bearing: Vector3::new(0.0, 1.70, 0.0),
        boom_pivot: Vector3::new(-0.164, 1.428, 0.0),
        boom_length: 7.11,
        stick_length: 3.654,
        bucket_length: config.bucket_tip,
        bodies: [
            Body::new(11312.161, [-2.555, 1.169], [9667.0, 34850.0, 30686.0, -3756.0]),
            Body::new(1307.0, [3.44, 0.65], [390.5, 7803.0, 8060.0, -150.1]),
            Body::new(700.5, [1.176, 0.296], [130.4, 2110.0, 2191.0, -214.0]),
            Body::new(
                config.bucket_mass,
                [0.52 + 0.5, 0.07 - 0.6],
                [0.1304, 2.11, 2.191, -0.214].map(|i| i * bucket_scale),
            ),
            Body::new(config.payload_mass, config.payload_position, [0.0; 4]),
        ],
    }
}
