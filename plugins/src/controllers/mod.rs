//! `Controller` plugins.

pub mod position_target;
pub mod spool_p;
