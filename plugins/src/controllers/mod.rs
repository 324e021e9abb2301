//! `Controller` plugins.

pub mod joint_servo;
pub mod position_target;
pub mod replay;
pub mod spool_p;
