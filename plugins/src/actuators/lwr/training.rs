//! Training data and fitting: motions of a teacher model (the analytic hydraulics, slowly enough
//! to stay near its steady state) or recorded logs, turned into each table's samples, and the
//! tables fitted to them (proposal Sec 6.2.1, "Data Collection").

use hexopt_core::MachineState;
use hexopt_core::traits::{ActuatorModel, ActuatorOutput, ActuatorStep, LinkageModel};
use rand::RngExt;

use super::grid::{Axis, Grid, Warp};
use super::regression::{Regression, choose_parameters, rms};
use super::table::{Channel, Features, Provenance, Samples, Table, TableKind, VERSION};

/// A recorded motion, in SI units and joint order (swing, boom, stick, bucket): row `k` holds the
/// state at `t[k]`, the spool command applied from it and the actuator loads of the step that led
/// to it (hexopt's trajectory CSV, row by row).
#[derive(Debug, Clone, Default)]
pub struct Trajectory {
    /// Times, s.
    pub t: Vec<f64>,
    /// Joint positions, rad.
    pub q: Vec<[f64; 4]>,
    /// Joint velocities, rad/s.
    pub qd: Vec<[f64; 4]>,
    /// Spool commands in joint terms, m.
    pub spool: Vec<[f64; 4]>,
    /// Actuator loads (cylinder forces, N).
    pub force: Vec<[f64; 4]>,
    /// The two pumps' pressures, Pa, where the source reports them (the teacher); empty for logs.
    pub pump_pressure: Vec<[f64; 2]>,
}

/// One sample for every table: the features of a step and what the machine did in it.
#[derive(Debug, Clone, Copy)]
pub struct Sample {
    /// The step's inputs.
    pub features: Features,
    /// Each cylinder's velocity at the end of the step, m/s (the swing's entry unused).
    pub cylinder_velocity: [f64; 4],
    /// The swing motor's torque over the step at the swing joint, N·m.
    pub swing_torque: f64,
    /// The two pumps' pressures at the end of the step, Pa (NaN where the source has none).
    pub pump_pressure: [f64; 2],
    /// Each joint's velocity at the end of the step, rad/s.
    pub joint_velocity: [f64; 4],
    /// Whether the cylinders had reached their steady velocities: the cylinder tables learn
    /// only from such samples.
    pub settled: bool,
    /// Whether the swing table learns from it.
    pub swing: bool,
    /// For a settled sample of the teacher: the time each cylinder took to reach 63 % of its
    /// steady velocity from rest, s (`None` where it did not move, and for logs).
    pub response_time: [Option<f64>; 4],
}

impl Sample {
    /// The same step with the swing turned the other way: its spool and speed reversed, and
    /// the motor's torque with them; the stick's velocity is unchanged (the swing's valve
    /// section and motor are the same both ways, and the stick sees only how much flow the motor
    /// takes).
    pub fn swing_mirrored(&self) -> Sample {
        let mut mirror = *self;
        mirror.features.spool[0] = -self.features.spool[0];
        mirror.features.swing_velocity = -self.features.swing_velocity;
        mirror.swing_torque = -self.swing_torque;
        mirror.joint_velocity[0] = -self.joint_velocity[0];
        mirror
    }

    /// What table `kind` learns from this sample.
    pub fn output(&self, kind: TableKind) -> f64 {
        match kind {
            TableKind::Swing => self.swing_torque,
            TableKind::Pump1 => self.pump_pressure[0],
            TableKind::Pump2 => self.pump_pressure[1],
            _ => self.cylinder_velocity[kind.joint()],
        }
    }
}

/// The samples of a trajectory on `linkage`: the step from row k to row k + 1 with the command
/// of row k, the forces and velocities of row k + 1 (the cylinders' loads and the swing motor's
/// torque, as hexopt's trajectory columns hold them). Steps that start or end within `margin`
/// (rad) of a joint stop, where a stop rather than the hydraulics sets the velocity, are left out.
pub fn samples_of(trajectory: &Trajectory, linkage: &dyn LinkageModel, margin: f64) -> Vec<Sample> {
    let joints = linkage.joints();
    let near_stop = |q: &[f64; 4]| (1..4).any(|j| q[j] <= joints[j].min + margin || q[j] >= joints[j].max - margin);
    let (mut length, mut dlength) = ([0.0; 4], [0.0; 4]);
    let mut out = Vec::new();
    for k in 0..trajectory.t.len().saturating_sub(1) {
        let (q0, q1) = (&trajectory.q[k], &trajectory.q[k + 1]);
        let dt = trajectory.t[k + 1] - trajectory.t[k];
        if near_stop(q0) || near_stop(q1) || dt <= 0.0 {
            continue;
        }
        if !linkage.actuator_geometry(q1, &mut length, &mut dlength) {
            continue;
        }
        let qd = &trajectory.qd[k + 1];
        out.push(Sample {
            features: Features {
                spool: trajectory.spool[k],
                force: trajectory.force[k + 1],
                swing_velocity: trajectory.qd[k][0],
            },
            cylinder_velocity: std::array::from_fn(|j| dlength[j] * qd[j]),
            joint_velocity: *qd,
            swing_torque: dlength[0] * trajectory.force[k + 1][0],
            pump_pressure: trajectory.pump_pressure.get(k + 1).copied().unwrap_or([f64::NAN; 2]),
            settled: true,
            swing: true,
            response_time: [None; 4],
        });
    }
    out
}

/// How the teacher is driven: each motion holds one pair of spools (the boom and bucket's, or
/// the swing and stick's) on the 1 mm lattice over the stroke at a random pose, from rest (the
/// swing already turning at a random speed for the swing–stick pairs), with the other pump's
/// spools anywhere in `other_pump` of their stroke; `motions` motions for every spool pair, each
/// cylinder loaded beyond what holds the pose with a constant force drawn within `load_spread` of
/// its larger line relief. The pose is held through the motion, as if it were made infinitely
/// slowly, so that the cylinders reach the steady velocities the tables map while the swing runs
/// through its acceleration. A motion runs `steps` steps of `dt`, a boom–bucket motion on until
/// both cylinders have settled (their velocities change by less than `settle_tolerance` in a
/// step), at most `most_steps`: the cylinder tables learn from its last step. A swing–stick
/// motion stops at `steps`: its stick's steady velocity moves with the swing's speed, and held on
/// it would learn the stick at the swing's final speeds alone, not at those a swing braking or
/// coming up to speed meets (the shipped full cycle replayed 2.9 % of the reach from the dynamic
/// mode so, 2.2 % without). The swing table learns from one step drawn from `swing_window` (one
/// sample per motion and table: more from one motion would be near-duplicates, which
/// leave-one-out cross-validation rewards with a kernel too narrow to generalise: with three a
/// motion, the swing table's search all but dropped the stick's spool).
#[derive(Debug, Clone)]
pub struct MotionPlan {
    /// Spool stroke each way, m.
    pub stroke: f64,
    /// Motions per spool pair and payload, each from its own pose.
    pub motions: usize,
    /// The least steps a motion runs.
    pub steps: usize,
    /// The most steps a boom–bucket motion runs while its cylinders settle.
    pub most_steps: usize,
    /// A boom–bucket motion's cylinders have settled when neither velocity changes by more than
    /// this in a step, m/s.
    pub settle_tolerance: f64,
    /// Step length, s.
    pub dt: f64,
    /// The swing table learns from one step of each swing–stick motion, drawn from these
    /// (first and last).
    pub swing_window: [usize; 2],
    /// The fastest the swing turns at the start of a swing–stick motion, rad/s.
    pub swing_speed: f64,
    /// How far the other pump's spools move in a motion, as a share of the stroke.
    pub other_pump: f64,
    /// Each motion's cylinders carry, beyond the loads that hold the pose, a constant load drawn
    /// within this share of their larger line relief either way.
    pub load_spread: f64,
}

/// The teacher's motions per spool pair and payload unless `hexopt train --motions` says.
pub const DEFAULT_MOTIONS: usize = 12;

/// The share of each cylinder's larger line relief within which a motion's extra load is drawn
/// unless `hexopt train --load-spread` says.
pub const DEFAULT_LOAD_SPREAD: f64 = 0.2;

impl Default for MotionPlan {
    fn default() -> Self {
        MotionPlan {
            stroke: 0.011,
            motions: DEFAULT_MOTIONS,
            steps: 60,
            most_steps: 250,
            settle_tolerance: 1e-5,
            dt: 0.02,
            swing_window: [10, 59],
            swing_speed: 1.2,
            other_pump: 1.0,
            load_spread: DEFAULT_LOAD_SPREAD,
        }
    }
}

/// The teacher's motions on `linkage` (one payload): every boom–bucket and every swing–stick
/// spool pair of `plan`, each from a random pose drawn with `rng`. Returns the kept samples of
/// the boom–bucket motions (for the boom and bucket tables) and of the swing–stick motions with
/// their mirror images (for the stick and swing tables).
pub fn teacher_samples(
    teacher: &mut dyn ActuatorModel,
    linkage: &dyn LinkageModel,
    plan: &MotionPlan,
    rng: &mut hexopt_core::Rng,
) -> Result<[Vec<Sample>; 2], String> {
    let joints = linkage.joints();
    let millimetres = (plan.stroke * 1000.0).round() as i64;
    let mut by_pair = [Vec::new(), Vec::new()];
    let limits = teacher.force_limits();
    for (pair, samples) in [[1, 3], [0, 2]].into_iter().zip(&mut by_pair) {
        for a in -millimetres..=millimetres {
            for (b, _) in (-millimetres..=millimetres).flat_map(|b| (0..plan.motions).map(move |m| (b, m))) {
                // Each motion's spools somewhere in their millimetre cell, not on its centre:
                // samples on a lattice would share their spools with the motions from other
                // poses, and leave-one-out cross-validation would never see a spool it was not
                // fitted to (and reward a kernel too narrow to reach the next millimetre).
                let mut spool = [0.0; 4];
                // The other pump's spools anywhere in their stroke: the pumps share the engine's
                // power, so what one pump's functions do depends on the other's load.
                for joint in (0..4).filter(|j| !pair.contains(j)) {
                    spool[joint] = plan.other_pump * plan.stroke * (2.0 * rng.random::<f64>() - 1.0);
                }
                for (joint, mm) in [(pair[0], a), (pair[1], b)] {
                    let within = mm as f64 + rng.random::<f64>() - 0.5;
                    spool[joint] = (within / 1000.0).clamp(-plan.stroke, plan.stroke);
                }
                let pose: Vec<f64> = joints
                    .iter()
                    .map(|j| {
                        let margin = 0.1 * (j.max - j.min);
                        j.min + margin + rng.random::<f64>() * (j.max - j.min - 2.0 * margin)
                    })
                    .collect();
                let mut state = MachineState::at_rest(&pose);
                let mut swing_step = None;
                if pair[0] == 0 {
                    state.qd[0] = plan.swing_speed * (2.0 * rng.random::<f64>() - 1.0);
                    swing_step = Some(rng.random_range(plan.swing_window[0]..=plan.swing_window[1]));
                }
                // The cylinders' loads off the holding ones: the oil columns read the tables at
                // their forces, which ring about the holding loads as the links accelerate (on
                // the boom by ±150 to ±250 kN in the shipped loading cycles), and a table taught
                // at the holding loads alone knew nothing there (the empty bucket's boom at 360 kN
                // raised a quarter slower than its teacher). The cylinders only: joint 0 is the
                // swing's motor, whose load the tables do not read.
                let extra: [f64; 4] = std::array::from_fn(|j| match limits.as_ref().and_then(|l| l.get(j)) {
                    Some(&[least, greatest]) if j > 0 && plan.load_spread > 0.0 => {
                        plan.load_spread * least.abs().max(greatest.abs()) * (2.0 * rng.random::<f64>() - 1.0)
                    }
                    _ => 0.0,
                });
                let (trajectory, settled) = drive(teacher, linkage, state, spool, extra, pair, plan)?;
                let mut kept = samples_of(&trajectory, linkage, 0.0);
                if let Some((k, last)) = settled.and_then(|k| Some((k, kept.get_mut(k)?))) {
                    last.response_time = response_times(&trajectory.qd, k, plan.dt);
                }
                samples.extend(
                    kept.into_iter()
                        .enumerate()
                        .filter(|(i, _)| swing_step == Some(*i) || settled == Some(*i))
                        .map(|(i, s)| Sample { settled: settled == Some(i), swing: swing_step == Some(i), ..s }),
                );
            }
        }
    }
    // The swing circuit is symmetric, so every swing–stick motion also teaches its mirror image:
    // the tables learn the same response turning either way, instead of two estimates of it
    // from different poses, whose difference carried an out-and-back cycle's swings apart.
    let mirrored: Vec<Sample> = by_pair[1].iter().map(Sample::swing_mirrored).collect();
    by_pair[1].extend(mirrored);
    Ok(by_pair)
}

/// The index of a trajectory's last step (its last sample in [`samples_of`]).
fn last_step(trajectory: &Trajectory) -> usize {
    trajectory.t.len().saturating_sub(2)
}

/// The time each joint's velocity took to reach 63 % of its velocity at row `settled` + 1 (one
/// time constant of a first-order response), s; `None` for a joint that hardly moved.
fn response_times(qd: &[[f64; 4]], settled: usize, dt: f64) -> [Option<f64>; 4] {
    std::array::from_fn(|j| {
        let last = qd.get(settled + 1)?[j];
        if last.abs() < 1e-3 {
            return None;
        }
        let k = qd.iter().position(|v| v[j] * last.signum() >= 0.63 * last.abs())?;
        Some(k as f64 * dt)
    })
}

/// The proposal's serial scheme (Sec 6.2.2) with the teacher as the actuator model: `spool`
/// held from `state` for `plan.steps` steps, the pose held, each actuator loaded with `extra` (N)
/// beyond the loads that hold it there; a motion of the boom and bucket (`pair`) on until both
/// have settled, at most `plan.most_steps` (where the other pump swings the upper structure, the
/// cylinders' loads keep changing with its speed). Returns the motion and, unless a relief cut it
/// short, the index of its last step, whose sample the cylinder tables learn. A loaded link comes
/// up to its steady speed through its inertia against its valve's orifices, a heavy one at a
/// wide-open valve over a second or more: at a fixed 1.2 s the boom's samples at full lever fell
/// 4 % short of their teacher's steady state, and the tables learned a slow full-lever raise.
/// The motion ends early, without a sample for the cylinder tables, where a cylinder's load
/// passes what its trapped oil holds (the teacher's force limits): the line relief gives way
/// there and the held pose has no steady state to learn (its samples would teach a closed spool
/// that moves, and a yielding link held at its pose speeds up without end).
fn drive(
    teacher: &mut dyn ActuatorModel,
    linkage: &dyn LinkageModel,
    mut state: MachineState,
    spool: [f64; 4],
    extra: [f64; 4],
    pair: [usize; 2],
    plan: &MotionPlan,
) -> Result<(Trajectory, Option<usize>), String> {
    let n = linkage.joints().len();
    let (mut loads, mut force, mut displacement) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let channels = teacher.extra_channels();
    let channel =
        |name: &str| channels.iter().position(|c| c == name).ok_or_else(|| format!("the teacher reports no `{name}`"));
    let (p1, p2) = (channel("pump1_pressure_MPa")?, channel("pump2_pressure_MPa")?);
    let mut extras = vec![0.0; channels.len()];
    teacher.reset(&state);
    let loads_at = |state: &MachineState, loads: &mut Vec<f64>| {
        linkage.actuator_loads(state, loads);
        for (load, extra) in loads.iter_mut().zip(extra) {
            *load += extra;
        }
    };
    loads_at(&state, &mut loads);
    let pose = state.q.clone();
    let mut trajectory = Trajectory::default();
    let record = |t: &mut Trajectory, s: &MachineState, f: &[f64], e: &[f64]| {
        t.t.push(s.t);
        t.q.push(std::array::from_fn(|j| s.q[j]));
        t.qd.push(std::array::from_fn(|j| s.qd[j]));
        t.spool.push(spool);
        t.force.push(std::array::from_fn(|j| f[j]));
        t.pump_pressure.push([e[p1] * 1e6, e[p2] * 1e6]);
    };
    record(&mut trajectory, &state, &loads, &extras);
    let limits = teacher.force_limits();
    let holdable =
        |loads: &[f64]| limits.as_ref().is_none_or(|l| (1..n).all(|j| (l[j][0]..=l[j][1]).contains(&loads[j])));
    // The pair's ∂C/∂θ at the held pose, to measure its cylinders' settling in cylinder terms.
    let (mut length, mut dlength) = ([0.0; 4], [0.0; 4]);
    if !linkage.actuator_geometry(&pose, &mut length, &mut dlength) {
        return Err("the linkage has no actuator map at a training pose".into());
    }
    let settles = !pair.contains(&0);
    let most = if settles { plan.most_steps.max(plan.steps) } else { plan.steps };
    for k in 0..most {
        loads_at(&state, &mut loads);
        if !holdable(&loads) {
            return Ok((trajectory, None));
        }
        let before: [f64; 4] = std::array::from_fn(|j| state.qd[j]);
        let input = ActuatorStep { commands: &spool, loads: Some(&loads), linkage, dt: plan.dt };
        let mut out = ActuatorOutput { force: &mut force, displacement: &mut displacement };
        teacher.step(&input, &mut state, &mut out).map_err(|e| e.to_string())?;
        state.q.copy_from_slice(&pose);
        state.t = (k + 1) as f64 * plan.dt;
        // The cylinders' loads and the swing motor's torque, as a trajectory's columns hold them.
        loads[0] = force[0];
        teacher.extras(&mut extras);
        record(&mut trajectory, &state, &loads, &extras);
        let settled = pair.iter().all(|&j| (dlength[j] * (state.qd[j] - before[j])).abs() < plan.settle_tolerance);
        if k + 1 >= plan.steps && (!settles || settled) {
            break;
        }
    }
    let last = last_step(&trajectory);
    Ok((trajectory, Some(last)))
}

/// The values of input `d` at fractions `at` of the sorted data.
fn percentiles(inputs: &[Vec<f64>], d: usize, at: [f64; 2]) -> [f64; 2] {
    let mut values: Vec<f64> = inputs.iter().map(|x| x[d]).collect();
    values.sort_by(f64::total_cmp);
    at.map(|f| values[((values.len() - 1) as f64 * f).round() as usize])
}

/// Table `kind` fitted to `samples`: the regression's parameters by leave-one-out
/// cross-validation, then tabulated on the grid. `force_limits` are the teacher's limits of the
/// actuator the table moves (`ActuatorModel::force_limits`), which a cylinder's table keeps.
pub fn fit_table(
    kind: TableKind,
    samples: &[Sample],
    trained_from: Provenance,
    force_limits: Option<[f64; 2]>,
) -> Result<Table, String> {
    // The pump 2's pressure learns from the swing's samples, where the swing's speed runs
    // through its acceleration; pump 1's from the boom's, at the cylinders' steady velocities.
    let samples: Vec<&Sample> = samples
        .iter()
        .filter(|s| if matches!(kind, TableKind::Swing | TableKind::Pump2) { s.swing } else { s.settled })
        .filter(|s| s.output(kind).is_finite())
        .collect();
    if samples.len() < 50 {
        return Err(format!("table `{}` has {} samples; it needs at least 50", kind.name(), samples.len()));
    }
    let dims = kind.inputs().len();
    let mut x = [0.0; 4];
    let mut inputs = Vec::with_capacity(samples.len());
    let mut outputs = Vec::with_capacity(samples.len());
    for s in &samples {
        kind.inputs_of(&s.features, &mut x);
        // Stored as the file stores them, so that a table read back predicts what it predicted.
        inputs.push(x[..dims].iter().map(|v| f64::from(*v as f32)).collect::<Vec<f64>>());
        outputs.push(f64::from(s.output(kind) as f32));
    }
    let neighbours = 40;
    // The search scores every third point of the default training (of a large set; a small one,
    // every point): on every ninth, the choices moved with the training poses and one seed's
    // tables strayed twice as far in the replayed loading cycles. A training of more motions is
    // scored on as many points, so that its search takes the same time.
    let per_default = trained_from.motions.map_or(1, |m| m.div_ceil(DEFAULT_MOTIONS).max(1));
    let stride = if samples.len() >= 3_000 { 3 * per_default } else { 1 };
    let (parameters, leave_one_out_rms) = choose_parameters(&inputs, &outputs, neighbours, stride);
    let regression = Regression::new(&inputs, &outputs, parameters.clone());
    let range =
        |d: usize| inputs.iter().fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], x| [lo.min(x[d]), hi.max(x[d])]);
    // The grid spans the spools' whole stroke and the middle 98 % of the other inputs: a few
    // extreme loads would otherwise stretch its cells over ground the machine rarely covers.
    // The teacher's valve's dead band; logs, which do not say, none.
    let dead_band = trained_from.pump_control.as_ref().map_or(0.0, |c| c.dead_band);
    let axes: Vec<Axis> = (0..dims)
        .map(|d| {
            let r = if d < 2 { range(d) } else { percentiles(&inputs, d, [0.01, 0.99]) };
            let hi = if r[1] > r[0] { r[1] } else { r[0] + 1.0 };
            let half = r[0].abs().max(hi.abs());
            match kind.grid_warp(d, half, dead_band) {
                Warp::Linear => Axis::spanning(r[0], hi, kind.grid_nodes(r, d)),
                // Symmetric about 0 with an odd node count, so that 0 is a node.
                warp => Axis::warped(-half, half, kind.grid_nodes(r, d) | 1, warp),
            }
        })
        .collect();
    let grid = Grid::tabulate(axes, |x| regression.predict(x));
    let grid_rms = rms(&inputs.iter().map(|x| grid.interpolate(x, 0).0 - regression.predict(x)).collect::<Vec<_>>());
    let channel =
        |(name, unit): (&str, &str), [min, max]: [f64; 2]| Channel { name: name.into(), unit: unit.into(), min, max };
    let output_range = outputs.iter().fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], y| [lo.min(*y), hi.max(*y)]);
    let mut times: Vec<f64> = samples.iter().filter_map(|s| s.response_time[kind.joint()]).collect();
    times.sort_by(f64::total_cmp);
    let response_time = if kind.is_cylinder() { times.get(times.len() / 2).copied().unwrap_or(0.0) } else { 0.0 };
    let mut speeds: Vec<f64> = samples.iter().map(|s| s.joint_velocity[kind.joint()].abs()).collect();
    speeds.sort_by(f64::total_cmp);
    let joint_speed_limit = speeds[((speeds.len() - 1) as f64 * 0.99).round() as usize].max(1e-3);
    let mut table = Table {
        format: super::table::FORMAT.into(),
        version: VERSION,
        table: kind.name().into(),
        inputs: kind.inputs().iter().enumerate().map(|(d, &c)| channel(c, range(d))).collect(),
        output: channel(kind.output(), output_range),
        parameters,
        leave_one_out_rms,
        output_rms: rms(&outputs),
        grid_rms,
        joint_speed_limit,
        response_time,
        force_limits: force_limits.filter(|_| kind.is_cylinder()),
        oil_column: None,
        motor_oil: None,
        closed_band: None,
        trained_from,
        samples: Some(Samples {
            inputs: inputs.iter().map(|x| x.iter().map(|v| *v as f32).collect()).collect(),
            outputs: outputs.iter().map(|v| *v as f32).collect(),
        }),
        grid,
    };
    table.closed_band = Some(table.closed_band_of_samples(kind));
    Ok(table)
}
