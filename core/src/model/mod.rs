//! What every model shares: the joint table, the machine state and the task.

mod collision;
mod joint;
mod obstacle;
mod state;
mod task;

pub use collision::{Collision, deepest_contact};
pub use joint::{Joint, JointKind};
pub use obstacle::Obstacle;
pub use state::MachineState;
pub use task::{OperatorStrategy, Segment, Task};
