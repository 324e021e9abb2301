//! `LinkageModel`: the machine's links: joint table, kinematics, and (where the model has it)
//! rigid-body dynamics M(q)q̈ + V(q,q̇) + G(q) = τ and the joint↔actuator map x = C(θ)
//! (proposal Eq. 4–5).

use nalgebra::{DMatrix, DVector, Point3};

use crate::error::BuildError;
use crate::model::{Joint, MachineState};

/// Why inverse kinematics gave no joint positions.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KinematicsError {
    /// This linkage has no inverse kinematics.
    #[error("the linkage has no inverse kinematics")]
    NotSupported,
    /// The request has the wrong number of coordinates.
    #[error("expected {expected} tip coordinates, got {got}")]
    WrongLength {
        /// The number of tip axes.
        expected: usize,
        /// The number given.
        got: usize,
    },
}

/// One coordinate of the tip space that spatial knots live in (proposal Sec 7.1.1, Fig. 23).
#[derive(Debug, Clone, PartialEq)]
pub struct TipAxis {
    /// Its name (`x`, `y`, `z`, `pitch`).
    pub name: &'static str,
    /// The smallest value in the workspace's bounding box (m or rad).
    pub min: f64,
    /// The largest value.
    pub max: f64,
}

/// The joint positions inverse kinematics found for a tip request.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// Joint positions, inside the joint limits.
    pub q: Vec<f64>,
    /// Distance from the requested tip coordinates to those `q` reaches: 0 when the request is
    /// reachable; otherwise `q` reaches the nearest reachable point, and this says how far off
    /// the request was (m).
    pub residual: f64,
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

/// A machine's linkage. Frames: y up, the swing about y (the book's machine data).
///
/// # Example
///
/// A minimal linkage: one slider along x, its tip at the slider's position.
///
/// ```
/// use hexopt_core::model::{Joint, JointKind};
/// use hexopt_core::traits::LinkageModel;
/// use nalgebra::Point3;
///
/// struct Slider(Vec<Joint>);
///
/// impl LinkageModel for Slider {
///     fn joints(&self) -> &[Joint] {
///         &self.0
///     }
///     fn tip(&self, q: &[f64]) -> Point3<f64> {
///         Point3::new(q[0], 0.0, 0.0)
///     }
///     fn link_points(&self, q: &[f64], out: &mut Vec<Point3<f64>>) {
///         out.clear();
///         out.extend([Point3::origin(), self.tip(q)]);
///     }
/// }
///
/// let slider = Slider(vec![Joint { name: "x".into(), kind: JointKind::Prismatic, min: 0.0, max: 2.0 }]);
/// assert_eq!(slider.tip(&[1.5]).x, 1.5);
/// assert!(slider.dynamics(&[1.5], &[0.0]).is_none(), "kinematics only unless it says otherwise");
/// ```
pub trait LinkageModel: Send + Sync {
    /// The joint table, in the order every vector of joint values uses.
    fn joints(&self) -> &[Joint];

    /// The tool tip (bucket tip) in the world frame, m.
    fn tip(&self, q: &[f64]) -> Point3<f64>;

    /// The chain of link points from the base to the tip (consecutive points bound one link
    /// segment), for collision checks and drawings. Clears `out` first.
    fn link_points(&self, q: &[f64], out: &mut Vec<Point3<f64>>);

    /// The tip coordinates that a spatial knot sets, with the workspace's bounding box; empty
    /// for a linkage without inverse kinematics. A linkage with fewer degrees of freedom than
    /// three names only the coordinates it controls (the two-joint arm: `x` and `z`).
    fn tip_axes(&self) -> Vec<TipAxis> {
        Vec::new()
    }

    /// The tip's coordinates along `tip_axes` at `q`, written into `out`.
    fn tip_coordinates(&self, _q: &[f64], out: &mut Vec<f64>) {
        out.clear();
    }

    /// Joint positions that put the tip at `coordinates` (along `tip_axes`), or at the nearest
    /// reachable point with the distance to it; `hint` picks the branch closest to it.
    fn inverse_kinematics(&self, _coordinates: &[f64], _hint: &[f64]) -> Result<IkSolution, KinematicsError> {
        Err(KinematicsError::NotSupported)
    }

    /// The equation-of-motion terms at `q`, `qd`, or `None` for a kinematics-only linkage.
    fn dynamics(&self, _q: &[f64], _qd: &[f64]) -> Option<LinkageDynamics> {
        None
    }

    /// The mass matrix M(q) into `out`, row by row (n × n entries for n joints); `false` for a
    /// kinematics-only linkage or an `out` of another length, and then `out` is untouched. The
    /// default takes it from `dynamics`; a linkage with a closed form overrides it.
    fn mass_matrix(&self, q: &[f64], out: &mut [f64]) -> bool {
        let n = self.joints().len();
        if out.len() != n * n {
            return false;
        }
        let zero = vec![0.0; q.len()];
        let Some(d) = self.dynamics(q, &zero) else {
            return false;
        };
        for (i, o) in out.iter_mut().enumerate() {
            *o = d.mass[(i / n, i % n)];
        }
        true
    }

    /// The actuator map x = C(θ) (proposal Eq. 5): each joint's actuator displacement (cylinder
    /// length, m, or motor angle, rad) into `length` and ∂C/∂θ into `dlength`. Returns `false`
    /// for a linkage without actuator geometry, and then leaves both untouched.
    fn actuator_geometry(&self, _q: &[f64], _length: &mut [f64], _dlength: &mut [f64]) -> bool {
        false
    }

    /// Each joint's actuator travel, where the actuator has ends: its displacement x = C(θ) fully
    /// closed (a cylinder's pin-to-pin length, m) and its stroke, m; `None` for a motor that turns
    /// without end. Empty for a linkage without actuator geometry.
    fn actuator_travel(&self) -> Vec<Option<[f64; 2]>> {
        Vec::new()
    }

    /// Step #1 of the proposal's serial scheme: the actuator loads (cylinder forces, motor torques)
    /// for the current state, written into `out`. Returns `false` when the linkage has no
    /// dynamics, and then `out` is untouched.
    fn actuator_loads(&self, _state: &MachineState, _out: &mut [f64]) -> bool {
        false
    }

    /// [`LinkageModel::actuator_geometry`] at `state.q` and [`LinkageModel::actuator_loads`] at
    /// `state` in one call, so that a linkage can share what both work out. Returns `false` when
    /// either does, and then leaves what that one writes untouched.
    fn actuator_geometry_and_loads(
        &self,
        state: &MachineState,
        length: &mut [f64],
        dlength: &mut [f64],
        loads: &mut [f64],
    ) -> bool {
        self.actuator_geometry(&state.q, length, dlength) && self.actuator_loads(state, loads)
    }

    /// The actuator loads that hold the current state while the joints accelerate at `qdd`:
    /// τ = M(q)·q̈ + V(q, q̇) + G(q), mapped through τ = f·∂C/∂θ with `dlength` as
    /// [`LinkageModel::actuator_geometry`] gives it at `state.q`. Returns `false` when the linkage
    /// has no dynamics, and then `out` is untouched. The default takes M and the bias from
    /// [`LinkageModel::dynamics`]; a linkage with inverse dynamics does it in one pass.
    fn actuator_loads_accelerating(&self, state: &MachineState, qdd: &[f64], dlength: &[f64], out: &mut [f64]) -> bool {
        let Some(d) = self.dynamics(&state.q, &state.qd) else {
            return false;
        };
        let tau = &d.mass * DVector::from_column_slice(qdd) + &d.bias;
        for ((o, t), dl) in out.iter_mut().zip(tau.iter()).zip(dlength) {
            *o = t / dl;
        }
        true
    }
}

/// Scenario configuration of a linkage (`[machine.linkage]`).
#[typetag::serde(tag = "type")]
pub trait LinkageConfig: std::fmt::Debug + Send + Sync {
    /// The plugin's `type` name; [`plugin!`](crate::plugin) writes it from the registered name.
    fn name(&self) -> &'static str;

    /// Checks the values and builds the model.
    fn build(&self) -> Result<Box<dyn LinkageModel>, BuildError>;

    /// The same linkage without its payload (the bucket emptied at a dump), for the segments of a
    /// task that run empty; `None` for a linkage that carries none.
    fn without_payload(&self) -> Option<Box<dyn LinkageConfig>> {
        None
    }
}
