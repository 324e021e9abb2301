//! `ActuatorModel` plugins.

pub mod first_order_two_joint;
pub mod ideal_joints;
