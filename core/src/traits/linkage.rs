//! `LinkageModel`: the machine's links: joint table, kinematics, and (where the model has it)
//! rigid-body dynamics M(q)q̈ + V(q,q̇) + G(q) = τ and the joint↔actuator map x = C(θ)
//! (seed Eq. 4–5).

use nalgebra::{DMatrix, DVector, Point3};

use crate::error::BuildError;
use crate::model::{Joint, MachineState};

/// Why inverse kinematics gave no joint positions.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KinematicsError {
    /// This linkage has no inverse kinematics.
    #[error("linkage `{0}` has no inverse kinematics")]
    NotSupported(String),
    /// No joint positions inside the limits put the tip there.
    #[error("tip position ({x:.3}, {y:.3}, {z:.3}) m is out of reach")]
    Unreachable {
        /// Requested tip x, m.
        x: f64,
        /// Requested tip y, m.
        y: f64,
        /// Requested tip z, m.
        z: f64,
    },
}

/// The terms of the linkage's equation of motion at one state.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkageDynamics {
    /// Mass matrix M(q).
    pub mass: DMatrix<f64>,
    /// Coriolis, centrifugal and gravity terms V(q, q̇) + G(q).
    pub bias: DVector<f64>,
    /// Gravity terms G(q) alone.
    pub gravity: DVector<f64>,
}

/// A machine's linkage. Frames: y up, the swing about y (DESIGN.md).
pub trait LinkageModel: Send + Sync {
    /// The plugin name, for messages.
    fn name(&self) -> &str;

    /// The joint table, in the order every vector of joint values uses.
    fn joints(&self) -> &[Joint];

    /// The tool tip (bucket tip) in the world frame, m.
    fn tip(&self, q: &[f64]) -> Point3<f64>;

    /// The chain of link points from the base to the tip (consecutive points bound one link
    /// segment), for collision checks and drawings. Clears `out` first.
    fn link_points(&self, q: &[f64], out: &mut Vec<Point3<f64>>);

    /// Joint positions that put the tip at `tip`; `hint` picks the branch closest to it.
    fn inverse_kinematics(&self, _tip: &Point3<f64>, _hint: &[f64]) -> Result<Vec<f64>, KinematicsError> {
        Err(KinematicsError::NotSupported(self.name().to_string()))
    }

    /// The equation-of-motion terms at `q`, `qd`, or `None` for a kinematics-only linkage.
    fn dynamics(&self, _q: &[f64], _qd: &[f64]) -> Option<LinkageDynamics> {
        None
    }

    /// Step #1 of the seed's serial scheme: the actuator loads (cylinder forces, motor torques)
    /// for the current state, written into `out`. Returns `false` when the linkage has no
    /// dynamics, and then `out` is untouched.
    fn actuator_loads(&self, _state: &MachineState, _out: &mut [f64]) -> bool {
        false
    }
}

/// Scenario configuration of a linkage (`[machine.linkage]`).
#[typetag::serde(tag = "type")]
pub trait LinkageConfig: std::fmt::Debug + Send + Sync {
    /// Checks the values and builds the model.
    fn build(&self) -> Result<Box<dyn LinkageModel>, BuildError>;
}
