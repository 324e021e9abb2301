//! Rigid-body dynamics of the four joints (proposal Eq. 4): M(q)q̈ + V(q, q̇) + G(q) = τ, by
//! Newton–Euler in the world frame. The swing turns the whole upper structure about the vertical
//! axis, so its inertia grows with the arm's reach: the coupling the proposal's toy model imitates.

use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};

use super::sin_cos;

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

/// The arm in the carriage's frame, the swing angle taken as 0: each arm body turned about z by
/// the sum of its planar joints, positions measured from the swing bearing. Gravity and the
/// swing's axis are both vertical, so everything the dynamics need is the same at any swing angle.
#[derive(Debug, Clone)]
pub struct Plane {
    /// (sin, cos) of each body frame's angle about z: the carriage's 0, then the boom's, the
    /// stick's and the bucket's.
    pub turn: [(f64, f64); 4],
    /// Joint origins: swing bearing (0), boom pivot, stick pivot, bucket pivot, m.
    pub joint: [Vector3<f64>; 4],
    /// Centres of mass of the five bodies, m.
    pub com: [Vector3<f64>; 5],
    /// The tip, m.
    pub tip: Vector3<f64>,
}

/// The sines and cosines of the arm's angles at one configuration: each arm body's angle about z
/// (the sum of its planar joints, each sum's own `sin_cos`, as the dynamics take them) and each
/// planar joint's own angle (the cylinder map turns its rod pin by it), the latter from the former
/// by the angle-difference formulas, so that three `sin_cos` calls serve both.
#[derive(Debug, Clone, Copy)]
pub struct Turns {
    /// (sin, cos) of each body frame's angle about z: the carriage's 0, then the boom's, the
    /// stick's and the bucket's.
    pub body: [(f64, f64); 4],
    /// (sin, cos) of the boom's, the stick's and the bucket's joint angles.
    pub own: [(f64, f64); 3],
}

impl Turns {
    /// The turns at q = (swing, boom, stick, bucket).
    pub fn at(q: &[f64]) -> Turns {
        let body = Turns::bodies_at(q);
        // The boom's joint angle is its body's; each next joint's is the difference of two bodies'.
        let own = std::array::from_fn(|j| {
            let ((sa, ca), (sb, cb)) = (body[j], body[j + 1]);
            if j == 0 { (sb, cb) } else { (sb * ca - cb * sa, cb * ca + sb * sa) }
        });
        Turns { body, own }
    }

    /// [`Turns::body`] at q.
    fn bodies_at(q: &[f64]) -> [(f64, f64); 4] {
        let mut body = [(0.0, 1.0); 4];
        let mut angle = 0.0;
        for k in 1..4 {
            angle += q[k];
            body[k] = sin_cos(angle);
        }
        body
    }
}

/// The carriage's rotation about y by the swing angle whose sine and cosine are `s0`, `c0`.
fn carriage(s0: f64, c0: f64) -> Rotation3<f64> {
    Rotation3::from_matrix_unchecked(Matrix3::new(c0, 0.0, s0, 0.0, 1.0, 0.0, -s0, 0.0, c0))
}

/// `v` turned about z by the angle whose (sin, cos) is `turn`.
fn about_z((s, c): (f64, f64), v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z)
}

/// `v` turned back about z by the angle whose (sin, cos) is `turn`.
fn back_about_z((s, c): (f64, f64), v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(c * v.x + s * v.y, c * v.y - s * v.x, v.z)
}

/// The body each of the five bodies hangs on (the payload rides in the bucket).
const FRAME_OF: [usize; 5] = [0, 1, 2, 3, 3];

impl Arm {
    /// The arm at q = (swing, boom, stick, bucket) in the carriage's frame (see [`Plane`]).
    pub fn plane(&self, q: &[f64]) -> Plane {
        self.plane_at(&Turns::bodies_at(q))
    }

    /// The arm in the carriage's frame with its bodies turned by `turn` (see [`Turns::body`]).
    pub fn plane_at(&self, turn: &[(f64, f64); 4]) -> Plane {
        let turn = *turn;
        let joint = self.chain(&turn);
        let com = std::array::from_fn(|b| joint[FRAME_OF[b]] + about_z(turn[FRAME_OF[b]], &self.bodies[b].com));
        Plane { turn, joint, com, tip: self.tip_of(&turn, &joint) }
    }

    /// The joint origins with the arm's bodies turned by `turn` (see [`Turns::body`]).
    fn chain(&self, turn: &[(f64, f64); 4]) -> [Vector3<f64>; 4] {
        let mut joint = [Vector3::zeros(), self.boom_pivot, Vector3::zeros(), Vector3::zeros()];
        joint[2] = joint[1] + about_z(turn[1], &(Vector3::x() * self.boom_length));
        joint[3] = joint[2] + about_z(turn[2], &(Vector3::x() * self.stick_length));
        joint
    }

    /// The tip in the carriage's frame from [`Arm::chain`]'s turns and joints.
    fn tip_of(&self, turn: &[(f64, f64); 4], joint: &[Vector3<f64>; 4]) -> Vector3<f64> {
        joint[3] + about_z(turn[3], &(Vector3::x() * self.bucket_length))
    }

    /// Forward kinematics at q = (swing, boom, stick, bucket) in the world: the carriage's
    /// frame turned about the swing bearing's vertical axis by the swing angle.
    pub fn pose(&self, q: &[f64]) -> Pose {
        let plane = self.plane(q);
        let (s0, c0) = sin_cos(q[0]);
        let carriage = carriage(s0, c0);
        // Each arm body's R = Ry(q0)·Rz(a), written out.
        let rotation = plane.turn.map(|(sa, ca)| {
            Rotation3::from_matrix_unchecked(Matrix3::new(c0 * ca, -c0 * sa, s0, sa, ca, 0.0, -s0 * ca, s0 * sa, c0))
        });
        let world = |v: &Vector3<f64>| self.bearing + carriage * v;
        Pose {
            rotation,
            joint: plane.joint.each_ref().map(world),
            com: plane.com.each_ref().map(world),
            tip: world(&plane.tip),
            planar_axis: carriage * Vector3::z(),
        }
    }

    /// The tip at q in the world, m: [`Arm::pose`]'s, without the bodies.
    pub fn tip(&self, q: &[f64]) -> Vector3<f64> {
        let turn = Turns::bodies_at(q);
        let (s0, c0) = sin_cos(q[0]);
        self.bearing + carriage(s0, c0) * self.tip_of(&turn, &self.chain(&turn))
    }

    /// Angular velocity of the four frames and linear velocity of the five centres of mass, in
    /// the world frame at `pose`.
    fn velocities(pose: &Pose, qd: &[f64]) -> ([Vector3<f64>; 4], [Vector3<f64>; 5]) {
        let w0 = Vector3::y() * qd[0];
        let mut omega = [w0; 4];
        let mut rate = 0.0;
        for k in 1..4 {
            rate += qd[k];
            omega[k] = w0 + pose.planar_axis * rate;
        }
        // Joint origins: the bearing is fixed; each next origin rides on the previous body.
        let mut v_joint = [Vector3::zeros(); 4];
        for k in 1..4 {
            v_joint[k] = v_joint[k - 1] + omega[k - 1].cross(&(pose.joint[k] - pose.joint[k - 1]));
        }
        let v_com = std::array::from_fn(|b| {
            let f = FRAME_OF[b];
            v_joint[f] + omega[f].cross(&(pose.com[b] - pose.joint[f]))
        });
        (omega, v_com)
    }

    /// Inverse dynamics τ(q, q̇, q̈), with gravity scaled by `gravity` (1 or 0): Newton–Euler in
    /// the carriage's frame. Gravity and the swing's axis are both vertical, so τ does not depend
    /// on the swing angle: the pass takes it as 0, where each arm body turns about z alone and
    /// its rotation is a plane one, and sums the bodies' wrenches from the bucket inward.
    pub fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64], gravity: f64) -> [f64; 4] {
        self.inverse_dynamics_at(&self.plane(q), qd, qdd, gravity)
    }

    /// [`Arm::inverse_dynamics`] at the arm laid out as `plane`, so that passes at one pose share it.
    pub fn inverse_dynamics_at(&self, plane: &Plane, qd: &[f64], qdd: &[f64], gravity: f64) -> [f64; 4] {
        let Plane { turn, joint, com, .. } = plane;
        // Angular velocity and acceleration of each frame: ω = (0, q̇₀, Σq̇) and, as z is carried
        // round by the swing, α = (q̇₀·Σq̇, q̈₀, Σq̈).
        let mut omega = [Vector3::new(0.0, qd[0], 0.0); 4];
        let mut alpha = [Vector3::new(0.0, qdd[0], 0.0); 4];
        let (mut rate, mut accel) = (0.0, 0.0);
        for k in 1..4 {
            rate += qd[k];
            accel += qdd[k];
            omega[k].z = rate;
            alpha[k] = Vector3::new(qd[0] * rate, qdd[0], accel);
        }
        // The joint origins' accelerations: each next origin rides on the previous body.
        let mut a_joint = [Vector3::zeros(); 4];
        for k in 1..4 {
            let r = joint[k] - joint[k - 1];
            let (w, a) = (omega[k - 1], alpha[k - 1]);
            a_joint[k] = a_joint[k - 1] + a.cross(&r) + w.cross(&w.cross(&r));
        }
        let g = Vector3::new(0.0, -GRAVITY * gravity, 0.0);
        // The wrenches of the bodies outboard of each joint, summed from the payload inward:
        // their total force and their total moment about the swing bearing.
        let (mut force_sum, mut moment_sum) = (Vector3::zeros(), Vector3::zeros());
        let mut tau = [0.0; 4];
        for (b, body) in self.bodies.iter().enumerate().rev() {
            let f = FRAME_OF[b];
            let (w, a) = (omega[f], alpha[f]);
            let r = com[b] - joint[f];
            let force = (a_joint[f] + a.cross(&r) + w.cross(&w.cross(&r)) - g) * body.mass;
            // Euler's equation in the body's frame, where its inertia is constant, turned back.
            let (w_own, a_own) = (back_about_z(turn[f], &w), back_about_z(turn[f], &a));
            let moment = about_z(turn[f], &(body.inertia * a_own + w_own.cross(&(body.inertia * w_own))));
            force_sum += force;
            moment_sum += moment + com[b].cross(&force);
            if b < 4 {
                // Body b is the innermost one joint b moves: the swing's axis is y, the others' z.
                let about = moment_sum - joint[b].cross(&force_sum);
                tau[b] = if b == 0 { about.y } else { about.z };
            }
        }
        tau
    }

    /// The joint torques that hold the arm laid out as `plane` moving at `qd` with no joint
    /// accelerations, V(q, q̇) + G(q): [`Arm::inverse_dynamics_at`] with q̈ = 0 and full gravity,
    /// to the last bit. The loads every step of the learned model and of the steady state take,
    /// so where the arm lies in its plane (see [`Arm::lies_in_its_plane`]) the pass is written out
    /// without the terms that vanish there and at q̈ = 0.
    pub fn holding_at(&self, plane: &Plane, qd: &[f64]) -> [f64; 4] {
        if !self.lies_in_its_plane() {
            return self.inverse_dynamics_at(plane, qd, &[0.0; 4], 1.0);
        }
        let Plane { turn, joint, com, .. } = plane;
        // ω = (0, q̇₀, Σq̇) and α = (q̇₀·Σq̇, 0, 0) of each frame; every offset r below has r.z = 0.
        let swing = qd[0];
        let mut rate = [0.0; 4];
        for k in 1..4 {
            rate[k] = rate[k - 1] + qd[k];
        }
        // The acceleration of a point at `r` in frame k, with r.z = 0, added to its frame
        // origin's `a`: a + α × r + ω × (ω × r), summed in that order.
        let accelerated = |k: usize, a: [f64; 3], [rx, ry]: [f64; 2]| -> [f64; 3] {
            let (wy, wz, ax) = (swing, rate[k], swing * rate[k]);
            let (ux, uy, uz) = (-(wz * ry), wz * rx, -(wy * rx));
            [a[0] + (wy * uz - wz * uy), a[1] + wz * ux, (a[2] + ax * ry) - wy * ux]
        };
        let mut a_joint = [[0.0; 3]; 4];
        for k in 1..4 {
            let r = [joint[k].x - joint[k - 1].x, joint[k].y - joint[k - 1].y];
            a_joint[k] = accelerated(k - 1, a_joint[k - 1], r);
        }
        let (mut force_sum, mut moment_sum) = ([0.0; 3], [0.0; 3]);
        let mut tau = [0.0; 4];
        for (b, body) in self.bodies.iter().enumerate().rev() {
            let f = FRAME_OF[b];
            let [cx, cy] = [com[b].x, com[b].y];
            let a = accelerated(f, a_joint[f], [cx - joint[f].x, cy - joint[f].y]);
            let m = body.mass;
            let force = [a[0] * m, (a[1] + GRAVITY) * m, a[2] * m];
            // Euler's equation in the body's frame, turned back: ω and α in the body's frame are
            // (s·q̇₀, c·q̇₀, Σq̇) and (c·αx, −s·αx, 0), its inertia has no products with z.
            let (s, c) = turn[f];
            let i = &body.inertia;
            let (wx, wy, wz) = (s * swing, c * swing, rate[f]);
            let spin = swing * rate[f];
            let (ax, ay) = (c * spin, -(s * spin));
            let (hx, hy, hz) = (i[(0, 0)] * wx + i[(0, 1)] * wy, i[(1, 0)] * wx + i[(1, 1)] * wy, i[(2, 2)] * wz);
            let own = [
                i[(0, 0)] * ax + i[(0, 1)] * ay + (wy * hz - wz * hy),
                i[(1, 0)] * ax + i[(1, 1)] * ay + (wz * hx - wx * hz),
                wx * hy - wy * hx,
            ];
            let moment = [c * own[0] - s * own[1], s * own[0] + c * own[1], own[2]];
            let about_origin = [cy * force[2], -(cx * force[2]), cx * force[1] - cy * force[0]];
            for d in 0..3 {
                force_sum[d] += force[d];
                moment_sum[d] += moment[d] + about_origin[d];
            }
            if b < 4 {
                // Body b is the innermost one joint b moves: the swing's axis is y (through the
                // bearing, the origin), the others' z.
                tau[b] = if b == 0 {
                    moment_sum[1]
                } else {
                    moment_sum[2] - (joint[b].x * force_sum[1] - joint[b].y * force_sum[0])
                };
            }
        }
        tau
    }

    /// Whether every body's centre of mass lies in the arm's plane (z = 0) with no product of
    /// inertia with z, and the boom pivot too: as the data sheet's bodies do.
    pub fn lies_in_its_plane(&self) -> bool {
        self.boom_pivot.z == 0.0
            && self.bodies.iter().all(|b| {
                let i = &b.inertia;
                b.com.z == 0.0 && [i[(0, 2)], i[(1, 2)], i[(2, 0)], i[(2, 1)]].iter().all(|&v| v == 0.0)
            })
    }

    /// The mass matrix M(q), column by column from inverse dynamics with unit accelerations.
    pub fn mass_matrix(&self, q: &[f64]) -> DMatrix<f64> {
        let plane = self.plane(q);
        let zero = [0.0; 4];
        let mut m = DMatrix::zeros(4, 4);
        for i in 0..4 {
            let mut e = [0.0; 4];
            e[i] = 1.0;
            let column = self.inverse_dynamics_at(&plane, &zero, &e, 0.0);
            for (j, v) in column.iter().enumerate() {
                m[(j, i)] = *v;
            }
        }
        // Symmetric by construction up to rounding; make it exactly so.
        (&m + m.transpose()) * 0.5
    }

    /// V(q, q̇) + G(q) and G(q).
    pub fn bias_and_gravity(&self, q: &[f64], qd: &[f64]) -> (DVector<f64>, DVector<f64>) {
        let plane = self.plane(q);
        let zero = [0.0; 4];
        let bias = self.inverse_dynamics_at(&plane, qd, &zero, 1.0);
        let gravity = self.inverse_dynamics_at(&plane, &zero, &zero, 1.0);
        (DVector::from_row_slice(&bias), DVector::from_row_slice(&gravity))
    }

    /// The mass matrix M(q) in closed form, kg·m²: Mⱼₖ sums over the bodies both joints move
    /// each one's (Rᵀaⱼ)·I·(Rᵀaₖ) plus its mass times (rⱼ × aⱼ)·(rₖ × aₖ), rⱼ its centre's offset
    /// from joint j (the composite-rigid-body form of Jᵀ·M·J); the same as inverse dynamics with a
    /// unit acceleration of each joint in turn, at a fraction of its cost. The axes are the
    /// swing's, y, and the planar joints', z, so each product is written out by component.
    pub fn mass_matrix_closed_form(&self, q: &[f64]) -> [[f64; 4]; 4] {
        let plane = self.plane(q);
        let mut m = [[0.0; 4]; 4];
        for ((body, &moved), com) in self.bodies.iter().zip(&FRAME_OF).zip(&plane.com) {
            // The swing's axis in the body's frame is u = (sin, cos, 0) of the body's turn; the
            // planar joints' is z. Their products with the inertia I:
            let (s, c) = plane.turn[moved];
            let i = &body.inertia;
            let swing_swing = i[(0, 0)] * s * s + (i[(0, 1)] + i[(1, 0)]) * s * c + i[(1, 1)] * c * c;
            let swing_planar = i[(0, 2)] * s + i[(1, 2)] * c;
            let planar_planar = i[(2, 2)];
            // rⱼ × aⱼ: about y, (−r.z, 0, r.x); about z, (r.y, −r.x, 0).
            let lever: [[f64; 3]; 4] = std::array::from_fn(|j| {
                let r = com - plane.joint[j];
                if j == 0 { [-r.z, 0.0, r.x] } else { [r.y, -r.x, 0.0] }
            });
            for (j, a) in lever.iter().enumerate().take(moved + 1) {
                for (k, b) in lever.iter().enumerate().take(moved + 1).skip(j) {
                    let rotation = match (j, k) {
                        (0, 0) => swing_swing,
                        (0, _) => swing_planar,
                        _ => planar_planar,
                    };
                    let v = rotation + body.mass * (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
                    m[j][k] += v;
                    if k != j {
                        m[k][j] += v;
                    }
                }
            }
        }
        m
    }

    /// Kinetic energy from the bodies' own velocities in the world frame, J (independent of the
    /// mass matrix and of inverse dynamics).
    pub fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> f64 {
        let pose = self.pose(q);
        let (omega, v_com) = Self::velocities(&pose, qd);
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
