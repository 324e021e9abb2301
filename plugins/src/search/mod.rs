//! `SearchSpace` plugins: the proposal's three ways to turn a search vector into commands
//! (Sec 7.1): knots in joint space, knots in tip space, and a command stream in time.

pub mod joint_knots;
pub mod spatial_knots;
pub mod temporal;
mod unit_vector;
