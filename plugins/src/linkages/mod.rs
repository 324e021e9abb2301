//! `LinkageModel` plugins.

pub mod excavator;
pub mod two_joint_arm;
