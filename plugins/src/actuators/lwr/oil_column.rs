//! The learned cylinders' oil columns (`take_up = "oil_column"`): each cylinder's oil is a spring
//! between the flow its table passes and its piston, and the arm's links move under those springs'
//! forces through the full mass matrix. A cylinder comes up to speed as its oil compresses and
//! its link's inertia gives way, a closed spool holds its link on trapped oil, and a link that
//! loads another (a full bucket snapped in at the end of a stick) moves it as far as that one's
//! oil gives, and a piston running into an end cushion meets the drop of the oil its groove lets
//! out, as in the dynamic mode.

use hexopt_core::traits::OilColumn;

use super::bounded_solve::solve_within;

/// The cylinder joints (boom, stick, bucket) in the order the arm's solve takes them.
const ARM: [usize; 3] = [1, 2, 3];

/// The most Newton steps on the line reliefs and the cushions in a step, and the change in the
/// joints' velocities (rad/s) within which they stand.
const NEWTON_ITERATIONS: usize = 8;
const NEWTON_TOLERANCE: f64 = 1e-9;

/// The θ of the θ-method the columns are stepped with: the step's new piston rate's share of
/// the rate that compresses a column, and the column's new force's share of the force that moves
/// its link (1 would be backward Euler). At a 20 ms step backward Euler takes 61 % off a 2.5 Hz
/// oil spring's swing every period, where the dynamic mode's rings on: a held full bucket sprung
/// by the swing's stop swung ±25 kN against the dynamic mode's ±50 kN, and fell open at the dump
/// 0.05 s early. At 0.8 the spring loses 44 % a period, and one too stiff for the step is still
/// damped by three quarters a step ((1 − θ)/θ). Below about 0.7 a bucket held by its servo on the
/// edge of its valve's dead band rings on its oil (at 0.65, ±8°/s at 8 Hz through Test #1's boom
/// raise, which then settles 2.2 s late). (Chosen on the replays against the dynamic mode and the
/// direct commands: the book's learned-model chapter.)
pub const OIL_COLUMN_THETA: f64 = 0.8;

/// A column's force over a step as a line in its piston's rate: `at_rest + along_rate · rate`
/// (N, N·s/m).
#[derive(Debug, Clone, Copy, Default)]
struct ColumnLine {
    at_rest: f64,
    along_rate: f64,
}

impl ColumnLine {
    /// The force at a piston `rate` (m/s), N.
    fn at(&self, rate: f64) -> f64 {
        self.at_rest + self.along_rate * rate
    }

    /// The force that moves the link over the step, the column having stood at `before` (N):
    /// θ·F′ + (1 − θ)·F.
    fn on_the_link(&self, before: f64) -> ColumnLine {
        ColumnLine {
            at_rest: OIL_COLUMN_THETA * self.at_rest + (1.0 - OIL_COLUMN_THETA) * before,
            along_rate: OIL_COLUMN_THETA * self.along_rate,
        }
    }
}

/// What a step of the oil columns finds (joint order).
pub(super) struct ArmStep {
    /// The joints' new velocities, rad/s (the swing's 0).
    pub velocity: [f64; 4],
    /// The columns' new forces, within their line reliefs, which the columns take on
    /// [`OilColumns::commit`], N (the swing's entry as the columns stood, unused).
    pub force: [f64; 4],
}

/// One cylinder joint's oil column and its travel.
#[derive(Debug, Clone, Copy)]
pub(super) struct Column {
    /// The cylinder as an oil column.
    pub oil: OilColumn,
    /// The cylinder's closed pin-to-pin length and its stroke, m.
    pub travel: [f64; 2],
}

impl Column {
    /// The force of its end cushions on its piston over a step of `dt` (s) at the piston's
    /// `rate` (m/s, positive extending) from extension `extension` (m), N, and its slope along
    /// the rate, N·s/m. A cushion's groove is sized to pass `cushion_speed` at the line relief's
    /// pressure at the end and widens back to the cushion's length; its oil's drop rises with the
    /// square of its flow, so a piston moving towards that end meets the end's relief force
    /// (`relief`, the least and the greatest force) times (rate / groove rate)², the groove taken
    /// where the step ends (backward Euler: the piston may cross most of a cushion
    /// in a step).
    fn cushion_push(&self, extension: f64, rate: f64, dt: f64, relief: &[f64; 2]) -> (f64, f64) {
        let oil = &self.oil;
        let [_, stroke] = self.travel;
        let length = oil.cushion_length;
        // The travel left to the end the piston heads for, its speed towards it, that end's
        // relief force and the force's sign.
        let (left, speed, force, sign) =
            if rate < 0.0 { (extension, -rate, relief[1], 1.0) } else { (stroke - extension, rate, -relief[0], -1.0) };
        let left_after = left - dt * speed;
        if length <= 0.0 || left_after >= length || speed == 0.0 {
            return (0.0, 0.0);
        }
        // The groove's rate at the step's end is cushion_speed / narrowing.
        let narrowing = 1.0 - left_after.max(0.0) / length;
        let scale = force / (oil.cushion_speed * oil.cushion_speed);
        let push = scale * speed * speed * narrowing * narrowing;
        let narrowing_slope = if left_after > 0.0 { dt / length } else { 0.0 };
        let along_speed =
            scale * (2.0 * speed * narrowing * narrowing + 2.0 * speed * speed * narrowing * narrowing_slope);
        // Along the rate: d(speed)/d(rate) is −sign.
        (sign * push, -along_speed)
    }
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
    /// against, unbounded elsewhere.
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

    /// One step of `dt` (s), the θ-method ([`OIL_COLUMN_THETA`]) on the columns' forces and the arm's
    /// velocities together: each column's force F′ = F + dt·k·(v_flow(F′) − θ·v′ − (1 − θ)·v)
    /// (k both chambers' springs, or the loaded chamber's alone where the load overruns the flow,
    /// v the piston's rate), its flow linear in F′ about F and the force within its line reliefs
    /// (which pass the rest of the flow), and
    /// M·(q̇′ − q̇)/dt = D·(θ·F′ + (1 − θ)·F + F_cushion − F_hold) − c·D²·q̇′ − M_swing·q̈_swing over
    /// the arm's joints, with D the cylinders' ∂C/∂θ, c their friction and F_cushion the end
    /// cushions' push at the step's end ([`Column::cushion_push`]), within the joints' velocity
    /// bounds (a stop;
    /// [`solve_within`]: each linear system is the least of a convex quadratic). The reliefs and
    /// the cushions make the system piecewise smooth; Newton's method takes it from the velocities
    /// without them. `None` where the arm's system is singular.
    pub(super) fn solve(&self, flows: &Flows, arm: &Arm<'_>, dt: f64) -> Option<ArmStep> {
        let force = self.forces(arm.holding);
        // F′ = a + b·v′ for each column, short of its reliefs (the arm's order).
        let mut lines = [ColumnLine::default(); 3];
        let mut friction = [0.0; 3];
        for (i, &j) in ARM.iter().enumerate() {
            let column = self.columns[j]?;
            let [closed, stroke] = column.travel;
            // A load that overruns its column (its force against the flow) leaves the chamber
            // the flow fills at the make-up valve's floor: only the loaded chamber springs.
            let extension = arm.length[j] - closed;
            let k = if force[j] * flows.velocity[j] < 0.0 {
                column.oil.overrun_stiffness(extension, stroke, force[j])
            } else {
                column.oil.stiffness(extension, stroke)
            };
            let implicit = 1.0 - dt * k * flows.slope[j];
            let rate = arm.dlength[j] * arm.velocity[j];
            let compressing = flows.velocity[j] - flows.slope[j] * force[j] - (1.0 - OIL_COLUMN_THETA) * rate;
            lines[i] = ColumnLine {
                at_rest: (force[j] + dt * k * compressing) / implicit,
                along_rate: -dt * k * OIL_COLUMN_THETA / implicit,
            };
            friction[i] = column.oil.friction;
        }
        // The links' inertia and friction, which every linearisation shares.
        let mut inertia = nalgebra::Matrix3::<f64>::zeros();
        let mut momentum = nalgebra::Vector3::<f64>::zeros();
        for (r, &j) in ARM.iter().enumerate() {
            let d = arm.dlength[j];
            for (c, &k) in ARM.iter().enumerate() {
                inertia[(r, c)] = arm.mass[j][k] / dt;
                momentum[r] += arm.mass[j][k] * arm.velocity[k] / dt;
            }
            inertia[(r, r)] += d * d * friction[r];
            momentum[r] -= d * arm.holding[j] + arm.mass[j][0] * arm.swing_acceleration;
        }
        // A joint driven beyond a bound is held at it, where the others, moving as they then
        // would, still drive it there.
        let bounds: [[f64; 2]; 3] = std::array::from_fn(|i| arm.velocity_bounds[ARM[i]]);
        let solve_on = |pieces: &[ColumnLine; 3]| {
            let (mut matrix, mut rhs) = (inertia, momentum);
            for (i, &j) in ARM.iter().enumerate() {
                let d = arm.dlength[j];
                matrix[(i, i)] -= d * d * pieces[i].along_rate;
                rhs[i] += d * pieces[i].at_rest;
            }
            solve_within(&matrix, &rhs, &bounds)
        };
        let mut velocity = solve_on(&std::array::from_fn(|i| lines[i].on_the_link(force[ARM[i]])))?;
        for _ in 0..NEWTON_ITERATIONS {
            let (pieces, off_the_line) = self.linearised(&lines, &force, arm, dt, &velocity)?;
            if !off_the_line {
                break;
            }
            let next = solve_on(&pieces)?;
            let converged = (next - velocity).amax() < NEWTON_TOLERANCE;
            velocity = next;
            if converged {
                break;
            }
        }
        let mut step = ArmStep { velocity: [0.0; 4], force };
        for (i, &j) in ARM.iter().enumerate() {
            let [least, greatest] = arm.force_limits[j];
            step.velocity[j] = velocity[i];
            step.force[j] = lines[i].at(arm.dlength[j] * velocity[i]).clamp(least, greatest);
        }
        Some(step)
    }

    /// The force that moves each arm joint's link, as one line in its piston's rate about the
    /// joints' velocities `at` (rad/s): its column's new force on its `lines` (the arm's order),
    /// or the relief's constant force where the line passes a relief, taken with the force it
    /// stood at `before` ([`ColumnLine::on_the_link`]), plus the cushion push's tangent where the
    /// piston is in a cushion; and whether any joint is off its column's line there.
    fn linearised(
        &self,
        lines: &[ColumnLine; 3],
        before: &[f64; 4],
        arm: &Arm<'_>,
        dt: f64,
        at: &nalgebra::Vector3<f64>,
    ) -> Option<([ColumnLine; 3], bool)> {
        let mut pieces = [ColumnLine::default(); 3];
        let mut off_the_line = false;
        for (i, &j) in ARM.iter().enumerate() {
            let rate = arm.dlength[j] * at[i];
            let [least, greatest] = arm.force_limits[j];
            let f = lines[i].at(rate);
            let mut piece = lines[i];
            if !(least..=greatest).contains(&f) {
                piece = ColumnLine { at_rest: f.clamp(least, greatest), along_rate: 0.0 };
                off_the_line = true;
            }
            piece = piece.on_the_link(before[j]);
            let column = self.columns[j]?;
            let (push, slope) = column.cushion_push(arm.length[j] - column.travel[0], rate, dt, &arm.force_limits[j]);
            if push != 0.0 {
                piece.at_rest += push - slope * rate;
                piece.along_rate += slope;
                off_the_line = true;
            }
            pieces[i] = piece;
        }
        Some((pieces, off_the_line))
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

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    /// The shipped machine's bucket cylinder: its oil, its closed length and stroke, and its line
    /// reliefs (N).
    fn bucket() -> (Column, [f64; 2]) {
        let oil = OilColumn {
            cap_area: 0.0133,
            annulus_area: 0.0092,
            dead_volume: 0.002,
            bulk_modulus: 1.0e9,
            friction: 5.0e3,
            cushion_length: 0.03,
            cushion_speed: 0.05,
        };
        let relief = 34.3e6;
        (Column { oil, travel: [1.5, 1.2] }, [-oil.annulus_area * relief, oil.cap_area * relief])
    }

    proptest! {
        #[test]
        fn a_cushion_pushes_against_the_piston_as_its_grooves_drop_at_the_steps_end(
            extension in 0.0f64..1.2,
            rate in -0.8f64..0.8,
            dt in 0.001f64..0.04,
        ) {
            let (column, relief) = bucket();
            let (push, slope) = column.cushion_push(extension, rate, dt, &relief);
            // Against the motion, never driving it; harder the faster (a damper's slope).
            prop_assert!(push * rate <= 0.0 && slope <= 0.0);
            // Only where the step ends within a cushion of the end the piston heads for.
            let left = if rate < 0.0 { extension } else { 1.2 - extension };
            let after = left - dt * rate.abs();
            prop_assert_eq!(push != 0.0, after < 0.03 && rate != 0.0, "left {} after {}", left, after);
            if push != 0.0 {
                // The groove's quadratic drop: the end's relief force at the groove's rate there.
                let groove = 0.05 / (1.0 - after.max(0.0) / 0.03);
                let end = if rate < 0.0 { relief[1] } else { relief[0] };
                prop_assert!((push - end * (rate / groove).powi(2)).abs() <= 1e-9 * push.abs());
                // Its slope is the push's own along the rate (a central difference).
                let h = 1e-7;
                let (up, _) = column.cushion_push(extension, rate + h, dt, &relief);
                let (down, _) = column.cushion_push(extension, rate - h, dt, &relief);
                if after - h * dt > 0.0 && after + h * dt < 0.03 && rate.abs() > 2.0 * h {
                    let numeric = (up - down) / (2.0 * h);
                    prop_assert!((slope - numeric).abs() <= 1e-4 * slope.abs().max(1.0), "{} against {}", slope, numeric);
                }
            }
        }
    }

    /// The bucket alone (the boom and the stick held at a stop each way) through its column, with
    /// its cushions or without, at extension `extension`, its column's flow `flow` (m/s) and force
    /// `force` (N), from rest.
    fn bucket_step(cushioned: bool, extension: f64, flow: f64, force: f64) -> ArmStep {
        let (mut column, relief) = bucket();
        if !cushioned {
            column.oil.cushion_length = 0.0;
        }
        let columns = [None, Some(column), Some(column), Some(column)];
        let mut oil = OilColumns::new(&columns);
        oil.commit([0.0, 0.0, 0.0, force]);
        let mass = [[1.0e5, 0.0, 0.0, 0.0], [0.0, 4.0e5, 0.0, 0.0], [0.0, 0.0, 1.0e5, 0.0], [0.0, 0.0, 0.0, 3.0e3]];
        let length = [0.0, 2.0, 2.0, 1.5 + extension];
        let dlength = [1.0, 0.3, 0.3, 0.3];
        let holding = [0.0; 4];
        let held = [0.0, 0.0];
        let bounds = [[f64::NEG_INFINITY, f64::INFINITY], held, held, [f64::NEG_INFINITY, f64::INFINITY]];
        let limits = [relief; 4];
        let arm = Arm {
            mass: &mass,
            length: &length,
            dlength: &dlength,
            holding: &holding,
            velocity: [0.0; 4],
            swing_acceleration: 0.0,
            velocity_bounds: &bounds,
            force_limits: &limits,
        };
        let flows = Flows { velocity: [0.0, 0.0, 0.0, flow], slope: [0.0; 4] };
        oil.solve(&flows, &arm, 0.02).unwrap()
    }

    proptest! {
        #[test]
        fn a_column_springs_on_both_chambers_unless_its_load_overruns_the_flow(
            extension in 0.05f64..1.15,
            flow in 0.01f64..0.6,
            share in 0.01f64..0.5,
            pulls in proptest::bool::ANY,
        ) {
            // The bucket extending on its flow from rest, pushed out by its load (overrunning: the
            // column pulls against the flow) or held back by it (the flow drives the load). Its
            // force moves over the step by dt·k·(flow − θ·piston rate), k the rod side's spring alone
            // while the load overruns (the cap side, filling, stands at the make-up valve's
            // floor), both chambers' springs while the flow drives.
            let (column, relief) = bucket();
            let force = share * if pulls { relief[0] } else { relief[1] };
            let step = bucket_step(false, extension, flow, force);
            let oil = &column.oil;
            let k = if pulls { oil.overrun_stiffness(extension, 1.2, force) } else { oil.stiffness(extension, 1.2) };
            let moved = 0.02 * k * (flow - OIL_COLUMN_THETA * 0.3 * step.velocity[3]);
            let within = relief[0] < step.force[3] && step.force[3] < relief[1];
            prop_assume!(within);
            prop_assert!(
                (step.force[3] - force - moved).abs() <= 1e-9 * (force.abs() + moved.abs() + 1.0),
                "moved {} against {}", step.force[3] - force, moved
            );
            // The two chambers' springs make up the column's.
            let both = oil.overrun_stiffness(extension, 1.2, 1.0) + oil.overrun_stiffness(extension, 1.2, -1.0);
            prop_assert!((both - oil.stiffness(extension, 1.2)).abs() <= 1e-9 * both);
        }
    }

    proptest! {
        #[test]
        fn a_column_stands_within_its_reliefs_and_a_cushion_only_slows_its_piston(
            extension in 0.0f64..1.2,
            flow in -0.6f64..0.6,
            share in -0.99f64..0.99,
        ) {
            let (_, relief) = bucket();
            let force = if share < 0.0 { -share * relief[0] } else { share * relief[1] };
            let step = bucket_step(true, extension, flow, force);
            prop_assert!(relief[0] <= step.force[3] && step.force[3] <= relief[1]);
            // The bucket's momentum over the step is what its column's force, θ of where it comes
            // to stand within the reliefs and the rest of where it stood, and its cushion's push
            // give it: M·v/dt = D·(θ·F′ + (1 − θ)·F + push) − c·D²·v.
            let (column, _) = bucket();
            let (d, v) = (0.3, step.velocity[3]);
            let (push, _) = column.cushion_push(extension, d * v, 0.02, &relief);
            let moving = OIL_COLUMN_THETA * step.force[3] + (1.0 - OIL_COLUMN_THETA) * force;
            let residual = 3.0e3 * v / 0.02 - d * (moving + push) + 5.0e3 * d * d * v;
            prop_assert!(residual.abs() <= 1e-6 * (d * moving.abs() + d * push.abs() + 1.0), "{}", residual);
            // Without its cushions the piston runs at least as fast towards the nearer end, and
            // as fast away from it.
            let free = bucket_step(false, extension, flow, force);
            let towards = |v: f64| if extension < 0.6 { -v } else { v };
            let (with, without) = (towards(step.velocity[3]), towards(free.velocity[3]));
            prop_assert!(with <= without.max(0.0) + 1e-12, "{} against {}", with, without);
            if without <= 0.0 {
                prop_assert!((with - without).abs() <= 1e-12);
            }
        }
    }
}
