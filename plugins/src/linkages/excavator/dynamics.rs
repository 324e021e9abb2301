//! Rigid-body dynamics of the four joints (proposal Eq. 4): M(q)q̈ + V(q, q̇) + G(q) = τ, by
//! Newton–Euler in the world frame. The swing turns the whole upper structure about the vertical
//! axis, so its inertia grows with the arm's reach: the coupling the proposal's toy model imitates.

use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};

/// Gravity, m/s², along −y.
pub const GRAVITY: f64 = 9.81;

/// One rigid body: mass, centre of mass and inertia about it, in its own frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// kg.
    pub mass: f64,
    /// Centre of mass in the body frame, m.
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass, body frame, kg·m².
    pub inertia: Matrix3<f64>,
}

impl Body {
    /// A body from the data sheet's columns (Modelica's I_11, I_22, I_33, I_21).
    pub fn new(mass: f64, com: [f64; 2], [i11, i22, i33, i21]: [f64; 4]) -> Self {
        Body {
            mass,
            com: Vector3::new(com[0], com[1], 0.0),
            inertia: Matrix3::new(i11, i21, 0.0, i21, i22, 0.0, 0.0, 0.0, i33),
        }
    }
}

/// The machine's geometry and bodies.
#[derive(Debug, Clone, PartialEq)]
pub struct Arm {
    /// Ground to the swing bearing, m.
    pub bearing: Vector3<f64>,
    /// Swing bearing to the boom pivot, carriage frame, m.
    pub boom_pivot: Vector3<f64>,
    /// Boom pivot to stick pivot, m.
    pub boom_length: f64,
    /// Stick pivot to bucket pivot, m.
    pub stick_length: f64,
    /// Bucket pivot to the tip, m.
    pub bucket_length: f64,
    /// Upper carriage, boom, stick, bucket, payload (a point mass in the bucket's frame).
    pub bodies: [Body; 5],
}

/// Positions and orientations at one configuration.
#[derive(Debug, Clone)]
pub struct Pose {
    /// World rotation of each body (carriage, boom, stick, bucket; the payload shares the
    /// bucket's).
    pub rotation: [Rotation3<f64>; 4],
    /// Joint origins: swing bearing, boom pivot, stick pivot, bucket pivot, m.
    pub joint: [Vector3<f64>; 4],
    /// Centres of mass of the five bodies, m.
    pub com: [Vector3<f64>; 5],
    /// The tip, m.
    pub tip: Vector3<f64>,
    /// The planar joints' common axis in the world (normal to the arm's plane).
    pub planar_axis: Vector3<f64>,
}

/// The body each of the five bodies hangs on (the payload rides in the bucket).
const FRAME_OF: [usize; 5] = [0, 1, 2, 3, 3];

impl Arm {
    /// Forward kinematics at q = (swing, boom, stick, bucket).
    pub fn pose(&self, q: &[f64]) -> Pose {
        // The carriage turns about y by the swing, each arm body about the carriage's z by the
        // sum of its planar joints: R = Ry(q0)·Rz(a), written out.
        let (s0, c0) = q[0].sin_cos();
        let carriage = Rotation3::from_matrix_unchecked(Matrix3::new(c0, 0.0, s0, 0.0, 1.0, 0.0, -s0, 0.0, c0));
        let planar = |a: f64| {
            let (sa, ca) = a.sin_cos();
            Rotation3::from_matrix_unchecked(Matrix3::new(c0 * ca, -c0 * sa, s0, sa, ca, 0.0, -s0 * ca, s0 * sa, c0))
        };
        let rotation = [carriage, planar(q[1]), planar(q[1] + q[2]), planar(q[1] + q[2] + q[3])];
        let x = Vector3::x();
        let p0 = self.bearing;
        let p1 = p0 + carriage * self.boom_pivot;
        let p2 = p1 + rotation[1] * (x * self.boom_length);
        let p3 = p2 + rotation[2] * (x * self.stick_length);
        let joint = [p0, p1, p2, p3];
        let com = std::array::from_fn(|b| joint[FRAME_OF[b]] + rotation[FRAME_OF[b]] * self.bodies[b].com);
        Pose {
            rotation,
            joint,
            com,
            tip: p3 + rotation[3] * (x * self.bucket_length),
            planar_axis: carriage * Vector3::z(),
        }
    }

    /// Angular velocity and acceleration of the four frames, and the linear velocity and
    /// acceleration of the five centres of mass.
    #[allow(clippy::type_complexity)]
    fn motion(
        pose: &Pose,
        qd: &[f64],
        qdd: &[f64],
    ) -> ([Vector3<f64>; 4], [Vector3<f64>; 4], [Vector3<f64>; 5], [Vector3<f64>; 5]) {
        let y = Vector3::y();
        let z = pose.planar_axis;
        let w0 = y * qd[0];
        let a0 = y * qdd[0];
        let mut omega = [w0; 4];
        let mut alpha = [a0; 4];
        let (mut rate, mut accel) = (0.0, 0.0);
        for k in 1..4 {
            rate += qd[k];
            accel += qdd[k];
            omega[k] = w0 + z * rate;
            // The planar axis turns with the carriage: d/dt (rate·z) = accel·z + rate·(ω0 × z).
            alpha[k] = a0 + z * accel + w0.cross(&z) * rate;
        }
        // Joint origins: the bearing is fixed; each next origin rides on the previous body.
        let mut v_joint = [Vector3::zeros(); 4];
        let mut a_joint = [Vector3::zeros(); 4];
        for k in 1..4 {
            let r = pose.joint[k] - pose.joint[k - 1];
            let (w, a) = (omega[k - 1], alpha[k - 1]);
            v_joint[k] = v_joint[k - 1] + w.cross(&r);
            a_joint[k] = a_joint[k - 1] + a.cross(&r) + w.cross(&w.cross(&r));
        }
        let mut v_com = [Vector3::zeros(); 5];
        let mut a_com = [Vector3::zeros(); 5];
        for b in 0..5 {
            let f = FRAME_OF[b];
            let r = pose.com[b] - pose.joint[f];
            v_com[b] = v_joint[f] + omega[f].cross(&r);
            a_com[b] = a_joint[f] + alpha[f].cross(&r) + omega[f].cross(&omega[f].cross(&r));
        }
        (omega, alpha, v_com, a_com)
    }

    /// Inverse dynamics τ(q, q̇, q̈), with gravity scaled by `gravity` (1 or 0).
    pub fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64], gravity: f64) -> [f64; 4] {
        let pose = self.pose(q);
        self.inverse_dynamics_at(&pose, qd, qdd, gravity)
    }

    fn inverse_dynamics_at(&self, pose: &Pose, qd: &[f64], qdd: &[f64], gravity: f64) -> [f64; 4] {
        let (omega, alpha, _, a_com) = Self::motion(pose, qd, qdd);
        let g = Vector3::new(0.0, -GRAVITY * gravity, 0.0);
        // Each body's force and moment about its centre of mass.
        let wrench: [(Vector3<f64>, Vector3<f64>); 5] = std::array::from_fn(|b| {
            let body = &self.bodies[b];
            let f = FRAME_OF[b];
            let force = (a_com[b] - g) * body.mass;
            // Euler's equation in the body's frame, where its inertia is constant, turned back
            // to the world: R·(I·Rᵀα + Rᵀω × I·Rᵀω).
            let r = pose.rotation[f].matrix();
            let (w, a) = (r.tr_mul(&omega[f]), r.tr_mul(&alpha[f]));
            let moment = r * (body.inertia * a + w.cross(&(body.inertia * w)));
            (force, moment)
        });
        // Joint k carries every body outboard of it: the moment of their wrenches about the
        // joint, along its axis. The carriage (body 0) is outboard of the swing only.
        let axis = [Vector3::y(), pose.planar_axis, pose.planar_axis, pose.planar_axis];
        std::array::from_fn(|k| {
            let first = if k == 0 { 0 } else { k };
            (first..5)
                .filter(|&b| FRAME_OF[b] >= k)
                .map(|b| {
                    let (force, moment) = wrench[b];
                    axis[k].dot(&(moment + (pose.com[b] - pose.joint[k]).cross(&force)))
                })
                .sum()
        })
    }

    /// The mass matrix M(q), column by column from inverse dynamics with unit accelerations.
    pub fn mass_matrix(&self, q: &[f64]) -> DMatrix<f64> {
        let pose = self.pose(q);
        let zero = [0.0; 4];
        let mut m = DMatrix::zeros(4, 4);
        for i in 0..4 {
            let mut e = [0.0; 4];
            e[i] = 1.0;
            let column = self.inverse_dynamics_at(&pose, &zero, &e, 0.0);
            for (j, v) in column.iter().enumerate() {
                m[(j, i)] = *v;
            }
        }
        // Symmetric by construction up to rounding; make it exactly so.
        (&m + m.transpose()) * 0.5
    }

    /// V(q, q̇) + G(q) and G(q).
    pub fn bias_and_gravity(&self, q: &[f64], qd: &[f64]) -> (DVector<f64>, DVector<f64>) {
        let pose = self.pose(q);
        let zero = [0.0; 4];
        let bias = self.inverse_dynamics_at(&pose, qd, &zero, 1.0);
        let gravity = self.inverse_dynamics_at(&pose, &zero, &zero, 1.0);
        (DVector::from_row_slice(&bias), DVector::from_row_slice(&gravity))
    }

    /// The mass matrix M(q) in closed form, kg·m²: Mⱼₖ sums over the bodies both joints move
    /// each one's (Rᵀaⱼ)·I·(Rᵀaₖ) plus its mass times (rⱼ × aⱼ)·(rₖ × aₖ), rⱼ its centre's offset
    /// from joint j (the composite-rigid-body form of Jᵀ·M·J); the same as inverse dynamics with a
    /// unit acceleration of each joint in turn, at a fraction of its cost.
    pub fn mass_matrix_closed_form(&self, q: &[f64]) -> [[f64; 4]; 4] {
        let pose = self.pose(q);
        let axis = |j: usize| if j == 0 { Vector3::y() } else { pose.planar_axis };
        let mut m = [[0.0; 4]; 4];
        for ((body, &moved), com) in self.bodies.iter().zip(&FRAME_OF).zip(&pose.com) {
            // The swing's axis and the planar joints' common one, in the body's frame: the
            // rotational part takes two products with the inertia, not one per pair of joints.
            let rotation = pose.rotation[moved].matrix();
            let own = [rotation.tr_mul(&Vector3::y()), rotation.tr_mul(&pose.planar_axis)];
            let spun = [body.inertia * own[0], body.inertia * own[1]];
            let arm: [Vector3<f64>; 4] = std::array::from_fn(|j| (com - pose.joint[j]).cross(&axis(j)));
            for j in 0..=moved {
                for k in j..=moved {
                    let v = own[j.min(1)].dot(&spun[k.min(1)]) + body.mass * arm[j].dot(&arm[k]);
                    m[j][k] += v;
                    if k != j {
                        m[k][j] += v;
                    }
                }
            }
        }
        m
    }

    /// Kinetic energy from the bodies' own velocities, J (independent of the mass matrix).
    pub fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        let pose = self.pose(q);
        let (omega, _, v_com, _) = Self::motion(&pose, qd, &[0.0; 4]);
        (0..5)
            .map(|b| {
                let body = &self.bodies[b];
                let f = FRAME_OF[b];
                let r = pose.rotation[f].matrix();
                let inertia = r * body.inertia * r.transpose();
                0.5 * body.mass * v_com[b].norm_squared() + 0.5 * omega[f].dot(&(inertia * omega[f]))
            })
            .sum()
    }

    /// Potential energy of gravity, J, zero at ground level.
    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        let pose = self.pose(q);
        (0..5).map(|b| self.bodies[b].mass * GRAVITY * pose.com[b].y).sum()
    }
}
