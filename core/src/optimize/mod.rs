//! Running an optimizer: the problem wrapper that counts evaluations and keeps the best point
//! ever seen, the executor, and observers.

mod executor;
mod observer;
mod problem;

pub use executor::{Outcome, minimize};
pub use observer::{History, Observer, Observers, StepRecord};
pub use problem::Problem;
