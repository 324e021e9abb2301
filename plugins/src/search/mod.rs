//! `SearchSpace` plugins.

pub mod joint_knots;
