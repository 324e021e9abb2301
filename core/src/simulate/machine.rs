//! A machine: a linkage, an actuator model and a controller, checked to fit together.

use std::sync::Arc;

use crate::error::BuildError;
use crate::traits::{ActuatorModel, Controller, LinkageModel};

/// The closed-loop machine model of proposal Fig. 20.
pub struct Machine {
    /// The links.
    pub linkage: Arc<dyn LinkageModel>,
    /// The actuators.
    pub actuator: Box<dyn ActuatorModel>,
    /// The low-level controllers.
    pub controller: Box<dyn Controller>,
    /// The linkage without its payload, for a task's segments that run empty (`None`: the same
    /// linkage throughout).
    pub unloaded: Option<Arc<dyn LinkageModel>>,
}

impl Machine {
    /// Puts the parts together; fails when the controller sends a command kind the actuator
    /// model does not take.
    pub fn new(
        linkage: Arc<dyn LinkageModel>,
        actuator: Box<dyn ActuatorModel>,
        controller: Box<dyn Controller>,
    ) -> Result<Self, BuildError> {
        if controller.command_kind() != actuator.command_kind() {
            return Err(BuildError::new(
                "machine.controller",
                format!(
                    "this controller sends {:?} commands but the actuator model takes {:?} commands",
                    controller.command_kind(),
                    actuator.command_kind()
                ),
            ));
        }
        Ok(Machine { linkage, actuator, controller, unloaded: None })
    }

    /// The machine with `unloaded` as its linkage in the segments that run empty.
    #[must_use]
    pub fn with_unloaded(self, unloaded: Arc<dyn LinkageModel>) -> Self {
        Machine { unloaded: Some(unloaded), ..self }
    }

    /// The linkage of a segment that is `loaded` or not.
    pub fn linkage_for(&self, loaded: bool) -> &Arc<dyn LinkageModel> {
        if loaded { &self.linkage } else { self.unloaded.as_ref().unwrap_or(&self.linkage) }
    }

    /// The number of joints.
    pub fn joint_count(&self) -> usize {
        self.linkage.joints().len()
    }
}
