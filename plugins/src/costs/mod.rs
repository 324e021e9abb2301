//! `CostTerm` plugins (proposal Sec 7.2, Eq. 7–10).

pub mod energy;
pub mod kinematic_limit;
pub mod obstacle;
pub mod peak_power;
pub mod spillage;
pub mod time;
