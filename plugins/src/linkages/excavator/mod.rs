//! `excavator`: the linkage of a 25 t excavator (proposal Sec 6, Eq. 4–5): swing about the vertical
//! axis, boom, stick and bucket in the swinging plane; forward and inverse kinematics, the
//! cylinder map with the bucket's four-bar, joint limits derived from the cylinder strokes, and
//! rigid-body dynamics with a payload. Parameters: `book/src/reference/machine_data.md` (the
//! OpenHydraulics excavator, BSD-3, and Caterpillar 320/325 sheets); see `parameters.rs`.

mod dynamics;
mod geometry;
mod kinematics;
mod parameters;

use hexopt_core::traits::{IkSolution, KinematicsError, LinkageConfig, LinkageDynamics, LinkageModel, TipAxis};
use hexopt_core::{BuildError, Joint, MachineState};
use nalgebra::{DMatrix, Point3};
use serde::{Deserialize, Serialize};

pub use dynamics::{Arm, Body, Plane, Turns};
pub use geometry::{BucketLinkage, JointCylinder};
pub use kinematics::TipOrientation;
pub use parameters::{BOOM_STROKE, BUCKET_STROKE, STICK_STROKE};
use parameters::{BOOM_WINDOW, BUCKET_WINDOW, STICK_WINDOW, joint_range};

/// Configuration of the excavator linkage; the rest of the machine is in `parameters.rs`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ExcavatorConfig {
    /// Swing limits, deg.
    pub swing_limits: [f64; 2],
    /// Bucket mass, kg.
    pub bucket_mass: f64,
    /// Bucket pivot to tip, m.
    pub bucket_tip: f64,
    /// Payload mass, kg.
    pub payload_mass: f64,
    /// Payload centre in the bucket frame, m.
    pub payload_position: [f64; 2],
    /// Swing motor turns per swing turn.
    pub swing_gear_ratio: f64,
    /// What a tip knot's fourth coordinate fixes.
    pub tip_orientation: TipOrientation,
}

impl Default for ExcavatorConfig {
    fn default() -> Self {
        ExcavatorConfig {
            swing_limits: [-180.0, 180.0],
            bucket_mass: 900.0,
            bucket_tip: 1.45,
            payload_mass: 0.0,
            payload_position: [0.9, -0.45],
            swing_gear_ratio: 106.0,
            tip_orientation: TipOrientation::Pitch,
        }
    }
}

impl ExcavatorConfig {
    /// The run-time linkage (checked).
    pub fn excavator(&self) -> Result<Excavator, BuildError> {
        let [lo, hi] = self.swing_limits;
        if !(lo.is_finite() && hi.is_finite() && lo < hi && hi - lo <= 720.0) {
            return Err(BuildError::new(
                "swing_limits",
                format!("must be [min, max] with min < max within 720 deg, got {:?}", self.swing_limits),
            ));
        }
        // A 20–25 t machine's bucket is 0.5–1.5 t and its rated lift a few tonnes: 10 t is past
        // anything the class carries.
        BuildError::check_positive("bucket_mass", self.bucket_mass)?;
        BuildError::check_range("bucket_mass", self.bucket_mass, 0.0, 5000.0)?;
        BuildError::check_range("bucket_tip", self.bucket_tip, 0.3, 3.0)?;
        BuildError::check_range("payload_mass", self.payload_mass, 0.0, 10_000.0)?;
        if !self.payload_position.iter().all(|v| v.is_finite() && v.abs() < 3.0) {
            return Err(BuildError::new(
                "payload_position",
                format!("must be two numbers within 3 m of the pivot, got {:?}", self.payload_position),
            ));
        }
        BuildError::check_range("swing_gear_ratio", self.swing_gear_ratio, 10.0, 1000.0)?;
        let arm = parameters::arm(self);
        let (boom, stick, bucket) =
            (parameters::boom_cylinder(), parameters::stick_cylinder(), parameters::bucket_linkage());
        let range = |name: &str, r: Option<[f64; 2]>| {
            r.ok_or_else(|| {
                BuildError::new("type", format!("the {name} cylinder's stroke does not map to a joint range"))
            })
        };
        let boom_range = range("boom", joint_range(|t| Some(boom.length(t).0), BOOM_STROKE, BOOM_WINDOW))?;
        let stick_range = range("stick", joint_range(|t| Some(stick.length(t).0), STICK_STROKE, STICK_WINDOW))?;
        let bucket_range =
            range("bucket", joint_range(|t| bucket.length(t).map(|l| l.0), BUCKET_STROKE, BUCKET_WINDOW))?;
        let joint = |name: &str, [a, b]: [f64; 2]| Joint {
            name: name.into(),
            kind: hexopt_core::JointKind::Revolute,
            min: a,
            max: b,
        };
        Ok(Excavator {
            joints: vec![
                Joint::revolute_deg("swing", lo, hi),
                joint("boom", boom_range),
                joint("stick", stick_range),
                joint("bucket", bucket_range),
            ],
            arm,
            boom,
            stick,
            bucket,
            gear_ratio: self.swing_gear_ratio,
            orientation: self.tip_orientation,
        })
    }
}

hexopt_core::plugin! {
    name: "excavator",
    summary: "A 25 t excavator: swing, boom, stick, bucket; kinematics, cylinder map and rigid-body dynamics",
    example: r#"type = "excavator"
swing_limits = [-180.0, 180.0]    # deg
bucket_mass = 900.0               # kg (assumption for a 1.1 m3 bucket)
bucket_tip = 1.45                 # m, bucket pivot to tip (assumption)
payload_mass = 0.0                # kg: 0 empty, about 1000 half, 2000 full (1.1 m3 of soil)
payload_position = [0.9, -0.45]   # m, in the bucket frame (pivot origin, x toward the tip)
swing_gear_ratio = 106.0          # motor turns per swing turn (assumption)
tip_orientation = "pitch"         # a tip knot's 4th coordinate: "pitch" (bucket from horizontal) or "bucket" (its joint angle)
"#,
    impl LinkageConfig for ExcavatorConfig {
        fn build(&self) -> Result<Box<dyn LinkageModel>, BuildError> {
            Ok(Box::new(self.excavator()?))
        }

        fn without_payload(&self) -> Option<Box<dyn LinkageConfig>> {
            Some(Box::new(ExcavatorConfig { payload_mass: 0.0, ..self.clone() }))
        }
    }
}

/// The excavator linkage at run time.
pub struct Excavator {
    joints: Vec<Joint>,
    /// Geometry and bodies.
    pub arm: Arm,
    boom: JointCylinder,
    stick: JointCylinder,
    bucket: BucketLinkage,
    gear_ratio: f64,
    orientation: TipOrientation,
}

impl Excavator {
    /// Cylinder lengths (m; the swing: motor angle, rad) and ∂C/∂θ at q. The bucket's is NaN
    /// where its four-bar cannot close (outside the joint range).
    pub fn actuators(&self, q: &[f64]) -> ([f64; 4], [f64; 4]) {
        self.actuators_turned(q[0], [sin_cos(q[1]), sin_cos(q[2]), sin_cos(q[3])])
    }

    /// [`Excavator::actuators`] at swing angle `swing` with the planar joints turned by `own`
    /// (see [`Turns::own`]).
    fn actuators_turned(&self, swing: f64, own: [(f64, f64); 3]) -> ([f64; 4], [f64; 4]) {
        let (b, db) = self.boom.length_turned(own[0]);
        let (s, ds) = self.stick.length_turned(own[1]);
        let (k, dk) = self.bucket.length_turned(own[2]).unwrap_or((f64::NAN, f64::NAN));
        ([self.gear_ratio * swing, b, s, k], [self.gear_ratio, db, ds, dk])
    }
}

impl LinkageModel for Excavator {
    fn joints(&self) -> &[Joint] {
        &self.joints
    }

    fn tip(&self, q: &[f64]) -> Point3<f64> {
        Point3::from(self.arm.tip(q))
    }

    /// Ground, swing bearing, boom pivot, stick pivot, bucket pivot, tip.
    fn link_points(&self, q: &[f64], out: &mut Vec<Point3<f64>>) {
        let pose = self.arm.pose(q);
        out.clear();
        out.push(Point3::origin());
        out.extend(pose.joint.iter().map(|p| Point3::from(*p)));
        out.push(Point3::from(pose.tip));
    }

    fn tip_axes(&self) -> Vec<TipAxis> {
        kinematics::tip_axes(self)
    }

    fn tip_coordinates(&self, q: &[f64], out: &mut Vec<f64>) {
        kinematics::coordinates(self, q, out);
    }

    fn inverse_kinematics(&self, coordinates: &[f64], hint: &[f64]) -> Result<IkSolution, KinematicsError> {
        kinematics::inverse(self, coordinates, hint)
    }

    fn dynamics(&self, q: &[f64], qd: &[f64]) -> Option<LinkageDynamics> {
        let mass: DMatrix<f64> = self.arm.mass_matrix(q);
        let (bias, gravity) = self.arm.bias_and_gravity(q, qd);
        Some(LinkageDynamics { mass, bias, gravity })
    }

    /// From the closed form ([`Arm::mass_matrix_closed_form`]).
    fn mass_matrix(&self, q: &[f64], out: &mut [f64]) -> bool {
        if out.len() != 16 {
            return false;
        }
        for (row, m) in out.chunks_mut(4).zip(self.arm.mass_matrix_closed_form(q)) {
            row.copy_from_slice(&m);
        }
        true
    }

    fn actuator_geometry(&self, q: &[f64], length: &mut [f64], dlength: &mut [f64]) -> bool {
        let (l, d) = self.actuators(q);
        length.copy_from_slice(&l);
        dlength.copy_from_slice(&d);
        true
    }

    /// The swing motor turns without end; the cylinders run from closed to fully out.
    fn actuator_travel(&self) -> Vec<Option<[f64; 2]>> {
        vec![None, Some(BOOM_STROKE), Some(STICK_STROKE), Some(BUCKET_STROKE)]
    }

    /// Cylinder forces (N) and swing motor torque (N·m) that hold the current state with no
    /// joint acceleration: τ = V(q, q̇) + G(q), mapped through τ = f·∂C/∂θ.
    fn actuator_loads(&self, state: &MachineState, out: &mut [f64]) -> bool {
        if [state.q.len(), state.qd.len(), out.len()].iter().any(|&n| n != 4) {
            return false;
        }
        let (_, dl) = self.actuators(&state.q);
        let tau = self.arm.holding_at(&self.arm.plane(&state.q), &state.qd);
        forces_from_torques(&tau, &dl, out);
        true
    }

    /// The joints' sines and cosines taken once for the cylinder map and the inverse-dynamics
    /// pass.
    fn actuator_geometry_and_loads(
        &self,
        state: &MachineState,
        length: &mut [f64],
        dlength: &mut [f64],
        loads: &mut [f64],
    ) -> bool {
        if [state.q.len(), state.qd.len(), length.len(), dlength.len(), loads.len()].iter().any(|&n| n != 4) {
            return false;
        }
        let turns = Turns::at(&state.q);
        let (l, dl) = self.actuators_turned(state.q[0], turns.own);
        let tau = self.arm.holding_at(&self.arm.plane_at(&turns.body), &state.qd);
        length.copy_from_slice(&l);
        dlength.copy_from_slice(&dl);
        forces_from_torques(&tau, &dl, loads);
        true
    }

    /// One inverse-dynamics pass: τ = M(q)·q̈ + V(q, q̇) + G(q). Refuses (`false`, `out`
    /// untouched) any slice that does not hold the four joints.
    fn actuator_loads_accelerating(&self, state: &MachineState, qdd: &[f64], dlength: &[f64], out: &mut [f64]) -> bool {
        if [state.q.len(), state.qd.len(), qdd.len(), dlength.len(), out.len()].iter().any(|&n| n != 4) {
            return false;
        }
        let tau = self.arm.inverse_dynamics(&state.q, &state.qd, qdd, 1.0);
        forces_from_torques(&tau, dlength, out);
        true
    }
}

/// The sine and the cosine of `angle`, by the `libm` crate's port of musl's `sincos`: within an
/// ulp of the platform's, and a third faster than glibc's, which saves and restores the rounding
/// mode on every call (the linkage takes seven a step of the learned model).
fn sin_cos(angle: f64) -> (f64, f64) {
    libm::sincos(angle)
}

/// Each actuator's force (the swing motor's torque) from its joint's torque, through
/// τ = f·∂C/∂θ with `dlength` the ∂C/∂θ of the actuator map, into `out`.
fn forces_from_torques(tau: &[f64; 4], dlength: &[f64], out: &mut [f64]) {
    for ((force, torque), rate) in out.iter_mut().zip(tau).zip(dlength) {
        *force = torque / rate;
    }
}

#[cfg(test)]
mod tests;
