//! hexopt's integration tests: one test crate, a module per area.

#![allow(clippy::float_cmp, reason = "the tests compare results bit for bit")]

mod book;
mod browser;
mod cli;
mod determinism;
mod energy;
mod force_limits;
mod fuzz;
mod hydraulics;
mod learned;
mod loading;
mod registry;
mod report;
mod scenario_errors;
mod scenario_matrix;
mod search_spaces;
mod studies;
mod support;
mod toy_task;
