//! Output files: trajectory CSV text and atomic writes.

mod atomic;
mod trajectory_csv;

pub use atomic::write_text;
pub use trajectory_csv::trajectory_csv;
