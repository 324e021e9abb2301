//! What every model shares: the joint table, the machine state and the task.

mod joint;
mod obstacle;
mod state;
mod task;

pub use joint::{Joint, JointKind};
pub use obstacle::Obstacle;
pub use state::MachineState;
pub use task::Task;
