//! `Optimizer` plugins: downhill simplex, simulated annealing (HRSV schedule), and restarts
//! around any of them.

pub mod annealing;
pub mod restarts;
pub mod simplex;
