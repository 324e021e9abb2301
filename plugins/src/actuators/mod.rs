//! `ActuatorModel` plugins.

pub mod first_order_two_joint;
pub mod hydraulic;
pub mod ideal_joints;
pub mod lwr;
