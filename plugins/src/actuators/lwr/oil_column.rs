//! The learned cylinders' oil columns (`take_up = "oil_column"`): each cylinder's oil is a spring
//! between the flow its table passes and its piston, and the arm's links move under those springs'
//! forces through the full mass matrix. A cylinder comes up to speed as its oil compresses and
//! its link's inertia gives way, a closed spool holds its link on trapped oil, and a link that
//! loads another (a full bucket snapped in at the end of a stick) moves it as far as that one's
//! oil gives, as in the dynamic mode.

use hexopt_core::traits::OilColumn;

use super::bounded_solve::solve_within;

/// The cylinder joints (boom, stick, bucket) in the order the arm's solve takes them.
const ARM: [usize; 3] = [1, 2, 3];

/// One cylinder joint's oil column and its travel.
#[derive(Debug, Clone, Copy)]
pub(super) struct Column {
    /// The cylinder as an oil column.
    pub oil: OilColumn,
    /// The cylinder's closed pin-to-pin length and its stroke, m.
    pub travel: [f64; 2],
}

/// What the tables say the oil does at each column's present force (cylinder terms; the swing's
/// entries unused).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Flows {
    /// The velocity the flow the valve passes would give the piston, m/s: the table's steady
    /// velocity at the column's force.
    pub velocity: [f64; 4],
    /// Its slope along that force, m/s per N (at most 0: more load, less flow).
    pub slope: [f64; 4],
}

/// The arm as a step of the oil columns finds it.
pub(super) struct Arm<'a> {
    /// The mass matrix, joint order.
    pub mass: &'a [[f64; 4]; 4],
    /// Each actuator's length and ∂C/∂θ.
    pub length: &'a [f64; 4],
    pub dlength: &'a [f64; 4],
    /// The loads that hold the linkage at the state, N.
    pub holding: &'a [f64; 4],
    /// The joints' velocities at the step's start, rad/s.
    pub velocity: [f64; 4],
    /// The swing's acceleration over the last step, rad/s²: its reaction on the arm.
    pub swing_acceleration: f64,
    /// The least and the greatest velocity each joint may take, rad/s: 0 towards a stop it is
    /// against, the cushion's speed near a stroke end, unbounded elsewhere.
    pub velocity_bounds: &'a [[f64; 2]; 4],
    /// Each cylinder's line reliefs, N: its column's force stays within them.
    pub force_limits: &'a [[f64; 2]; 4],
}

/// The cylinders' oil columns and the forces they stand at.
pub(super) struct OilColumns {
    columns: [Option<Column>; 4],
    /// Each column's force, N; `None` until a rollout's first step sets it to the holding loads
    /// (the machine starts at rest on its oil).
    force: Option<[f64; 4]>,
}

impl OilColumns {
    /// The columns of the cylinder joints (joint order; `None` for the swing).
    pub(super) fn new(columns: &[Option<Column>; 4]) -> OilColumns {
        OilColumns { columns: *columns, force: None }
    }

    /// A new rollout: the columns take up the holding loads at its first step.
    pub(super) fn reset(&mut self) {
        self.force = None;
    }

    /// Each column's force, N: the holding loads `holding` before a rollout's first step.
    pub(super) fn forces(&self, holding: &[f64; 4]) -> [f64; 4] {
        self.force.unwrap_or(*holding)
    }

    /// One step of `dt` (s), backward Euler on the columns' forces and the arm's velocities
    /// together: each column's force F′ = F + dt·k·(v_flow(F′) − v′), its flow linear in F′ about
    /// F, and M·(q̇′ − q̇)/dt = D·(F′ − F_hold) − c·D²·q̇′ − M_swing·q̈_swing over the arm's joints,
    /// with D the cylinders' ∂C/∂θ and c their friction, within the joints' velocity bounds (a
    /// stop, a cushion's speed; [`solve_within`]: the system is the least of a convex
    /// quadratic). Returns the joints' new velocities (rad/s; the swing's entry 0) and the
    /// columns' new forces, within their line reliefs, which the columns take on
    /// [`OilColumns::commit`]; `None` where the arm's system is singular.
    pub(super) fn solve(&self, flows: &Flows, arm: &Arm<'_>, dt: f64) -> Option<([f64; 4], [f64; 4])> {
        let force = self.forces(arm.holding);
        // F′ = a + b·v′ for each column.
        let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
        let mut friction = [0.0; 4];
        for j in ARM {
            let column = self.columns[j]?;
            let [closed, stroke] = column.travel;
            let k = column.oil.stiffness(arm.length[j] - closed, stroke);
            let implicit = 1.0 - dt * k * flows.slope[j];
            a[j] = (force[j] + dt * k * (flows.velocity[j] - flows.slope[j] * force[j])) / implicit;
            b[j] = -dt * k / implicit;
            friction[j] = column.oil.friction;
        }
        let mut matrix = nalgebra::Matrix3::<f64>::zeros();
        let mut rhs = nalgebra::Vector3::<f64>::zeros();
        for (r, &j) in ARM.iter().enumerate() {
            let d = arm.dlength[j];
            for (c, &k) in ARM.iter().enumerate() {
                matrix[(r, c)] = arm.mass[j][k] / dt;
                rhs[r] += arm.mass[j][k] * arm.velocity[k] / dt;
            }
            matrix[(r, r)] += d * d * (friction[j] - b[j]);
            rhs[r] += d * (a[j] - arm.holding[j]) - arm.mass[j][0] * arm.swing_acceleration;
        }
        // A joint driven beyond a bound is held at it, where the others, moving as they then
        // would, still drive it there.
        let bounds: [[f64; 2]; 3] = std::array::from_fn(|i| arm.velocity_bounds[ARM[i]]);
        let velocity = solve_within(&matrix, &rhs, &bounds)?;
        let (mut qd, mut forces) = ([0.0; 4], force);
        for (i, &j) in ARM.iter().enumerate() {
            qd[j] = velocity[i];
            let [least, greatest] = arm.force_limits[j];
            forces[j] = (a[j] + b[j] * arm.dlength[j] * velocity[i]).clamp(least, greatest);
        }
        Some((qd, forces))
    }

    /// The columns stand at `forces` (N), where a step has ended.
    pub(super) fn commit(&mut self, forces: [f64; 4]) {
        self.force = Some(forces);
    }
}

impl Flows {
    /// The power the flows draw where the columns stand at `after` (N), having stood at `before`
    /// when the tables were read: each flow along its slope to its column's new force, at that
    /// force; what a flow gives back (its force against it) is not drawn from the pumps, W.
    pub(super) fn power_at(&self, before: &[f64; 4], after: &[f64; 4]) -> f64 {
        ARM.iter().map(|&j| (after[j] * (self.velocity[j] + self.slope[j] * (after[j] - before[j]))).max(0.0)).sum()
    }

    /// Every cylinder's flow, and its slope, cut to `share` of it.
    pub(super) fn cut(&mut self, share: f64) {
        for j in ARM {
            self.velocity[j] *= share;
            self.slope[j] *= share;
        }
    }
}
