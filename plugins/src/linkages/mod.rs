//! `LinkageModel` plugins.

pub mod two_joint_arm;
