//! `Controller` plugins.

pub mod position_target;
