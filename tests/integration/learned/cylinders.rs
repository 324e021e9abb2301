//! The learned cylinders step by step: a closed spool holds, the oil columns hold no more than
//! the dynamic mode's oil and refuse tables without them, and the end cushions slow a piston.

use hexopt::core::scenario::Override;

use super::*;
use crate::support::scenarios_dir;

#[test]
fn the_oil_columns_refuse_tables_without_them_and_a_lag_setting_naming_the_keys() {
    let (dir, _) = copy_of_the_shipped_tables("oil-column-refusals");
    // The boom's table as an older hexopt wrote it, without its oil column.
    let boom = dir.join("boom.json");
    let mut table: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&boom).unwrap()).unwrap();
    table["oil_column"] = serde_json::Value::Null;
    std::fs::write(&boom, table.to_string()).unwrap();
    let build = |actuator: String| {
        let path = scenarios_dir().join("excavator_swing_dump.toml");
        let set = Override::parse(&format!("machine.actuator={actuator}")).unwrap();
        hexopt::load_scenario_with(&path, &[set]).map(|_| ()).unwrap_err().to_string()
    };
    let e = build(format!(r#"{{ type = "lwr", tables = {:?}, take_up = "oil_column" }}"#, dir.display().to_string()));
    assert!(e.contains("take_up") && e.contains("boom.json") && e.contains("oil column"), "{e}");
    // An oil column that no cylinder has is refused on reading, under either take-up.
    table["oil_column"] = serde_json::json!({
        "cap_area": 0.0286, "annulus_area": 0.0247, "dead_volume": 0.002, "bulk_modulus": -1.0e9, "friction": 5000.0,
        "cushion_length": 0.03, "cushion_speed": 0.05
    });
    std::fs::write(&boom, table.to_string()).unwrap();
    let e = build(format!(r#"{{ type = "lwr", tables = {:?} }}"#, dir.display().to_string()));
    assert!(e.contains("boom.json") && e.contains("`oil_column`") && e.contains("above 0"), "{e}");
    // So is a cushion whose groove passes nothing.
    table["oil_column"]["bulk_modulus"] = serde_json::json!(1.0e9);
    table["oil_column"]["cushion_speed"] = serde_json::json!(0.0);
    std::fs::write(&boom, table.to_string()).unwrap();
    let e = build(format!(r#"{{ type = "lwr", tables = {:?} }}"#, dir.display().to_string()));
    assert!(e.contains("boom.json") && e.contains("cushion speed finite and above 0"), "{e}");
    let e = build(
        r#"{ type = "lwr", tables = "tables/excavator_25t", take_up = "oil_column", stick_take_up_for_swing = 0.06 }"#
            .to_string(),
    );
    assert!(e.contains("stick_take_up_for_swing") && e.contains("\"lag\" only"), "{e}");
}

#[test]
fn a_learned_cylinder_whose_spool_is_closed_holds_whatever_its_pump_partner_does() {
    // The closed spool blocks the cylinder's ports: its table's fit, smoothed across the dead
    // band, must not creep it. The boom held while the bucket moves at full lever either way, the
    // bucket while the boom does, the stick while the swing does; empty and full. Under the lag
    // the trapped oil is stiff, and the cylinder does not move at all (through the oil columns,
    // the next test).
    for payload in [0.0, 2000.0] {
        let mut machine = machine_with(LEARNED_LAG, payload);
        for pose in working_poses() {
            for (commands, held) in held_while_partner_moves() {
                let states = learned_steps(&mut machine, &pose, commands, 40);
                let drift = (states.last().unwrap().q[held] - pose[held]).abs();
                assert!(
                    drift == 0.0,
                    "pose {pose:?}, {payload} kg, spools {commands:?}: joint {held} moved {drift} rad"
                );
            }
        }
    }
}

#[test]
fn through_its_oil_column_a_closed_cylinder_gives_no_more_than_the_dynamic_modes_oil() {
    // The same motions through the oil columns: the cylinder whose spool is closed rides on the
    // oil it traps, and gives under its partner's pull no more than the dynamic mode's oil gives:
    // within twice as far and half a degree, never creeping on as a leaking column would (the
    // full bucket under the boom at full lever gives up to 4.4 degrees in the dynamic mode, 1.1
    // through the columns).
    let oil = r#"machine.actuator={ type = "lwr", tables = "tables/excavator_25t", take_up = "oil_column" }"#;
    let dynamic = r#"machine.actuator={ type = "hydraulic", mode = "dynamic" }"#;
    let margin = 0.5f64.to_radians();
    for payload in [0.0, 2000.0] {
        let (mut learned, mut reference) = (machine_with(oil, payload), machine_with(dynamic, payload));
        for pose in working_poses().into_iter().step_by(2) {
            for (commands, held) in held_while_partner_moves() {
                let drift = |states: Vec<hexopt::core::MachineState>| {
                    states.iter().map(|s| (s.q[held] - pose[held]).abs()).fold(0.0, f64::max)
                };
                let (given, gives) = (
                    drift(learned_steps(&mut learned, &pose, commands, 40)),
                    drift(steps_from_rest(&mut reference, &pose, commands, 40)),
                );
                assert!(
                    given <= 2.0 * gives + margin,
                    "pose {pose:?}, {payload} kg, spools {commands:?}: joint {held} gave {:.2} deg, the dynamic mode's {:.2}",
                    given.to_degrees(),
                    gives.to_degrees()
                );
            }
        }
    }
}

#[test]
fn in_the_loading_cycles_a_closed_spool_stops_its_cylinder_on_its_oil_as_in_the_dynamic_mode() {
    // Each time the operator's lever of a cylinder closes (within the valve's 1 mm dead band) in
    // the shipped cycles, the joint goes on only as far as its trapped oil gives: over the next
    // second the learned joint goes on no more than 0.5° beyond where the dynamic mode's goes on.
    // The third curl ends with the boom against its stop and the bucket in its cushion: an arm's
    // solve that held the bucket at its cushion's speed because the free boom had pushed it there
    // let the bucket run on 2.7° with its spool closed, to its own stop, where the dynamic mode's
    // went on 0.03°. Solved within its bounds and held to its cushion's speed the learned bucket
    // went on 1.35°; pushed back by its cushion's oil, as the dynamic mode's is, it goes on 0.35°.
    // "On" is the way the lever drove the joint: a joint already falling back on its oil when the
    // lever closes (the learned bucket at that third curl's end, from its end 0.06 s sooner than
    // the dynamic mode's, falls 0.7° more, where the dynamic mode's then falls 3.3°) has not run on.
    use crate::support::{against_the_dynamic_mode, csv_column, temp_dir};
    use hexopt::commands::compare;
    for cycles in ["loading_cycles", "loading_cycles_dumping"] {
        let commands = scenarios_dir().join(format!("commands/{cycles}.csv"));
        let learned = [r#"{ type = "lwr", tables = "tables/excavator_25t" }"#];
        let out = temp_dir(&format!("closed-spools-{cycles}"));
        let replay = compare(&against_the_dynamic_mode(&format!("{cycles}.csv"), &learned, out)).unwrap().remove(0);
        let compared = std::fs::read_to_string(replay.dir.join("comparison.csv")).unwrap();
        let recorded = std::fs::read_to_string(&commands).unwrap();
        let (t, rows) = (csv_column(&compared, "t"), csv_column(&recorded, "t"));
        let mut closings = 0;
        for joint in ["boom", "stick", "bucket"] {
            let lever = csv_column(&recorded, &format!("{joint}_spool"));
            // Each row's spools are held until the next row's time.
            let row = |at: f64| rows.iter().rposition(|&r| r <= at + 1e-9);
            let closed = |at: f64| row(at).is_none_or(|i| lever[i].abs() < 1.0);
            let (reference, learned) = (
                csv_column(&compared, &format!("{joint}_reference")),
                csv_column(&compared, &format!("{joint}_model")),
            );
            for k in 1..t.len() {
                if !closed(t[k]) || closed(t[k - 1]) {
                    continue;
                }
                closings += 1;
                // The way the lever drove the joint before it closed (a spool in joint terms).
                let direction = row(t[k - 1]).map_or(1.0, |i| lever[i].signum());
                let goes_on = |q: &[f64]| {
                    (k..t.len())
                        .take_while(|&m| t[m] <= t[k] + 1.0)
                        .map(|m| direction * (q[m] - q[k]))
                        .fold(0.0, f64::max)
                };
                let (learned, reference) = (goes_on(&learned), goes_on(&reference));
                assert!(
                    learned <= reference + 0.5,
                    "{cycles}: the {joint}'s lever closed at {:.2} s, and the learned {joint} went on {learned:.2} deg, \
                     the dynamic mode's {reference:.2} deg",
                    t[k]
                );
            }
        }
        assert_eq!(
            closings, 21,
            "{cycles}: the closings of a cylinder's lever (six of the boom's, nine of the stick's, six of the bucket's)"
        );
    }
}

#[test]
fn the_shipped_boom_and_bucket_tables_read_their_teachers_velocity_at_loads_off_the_holding_ones() {
    // The oil columns read the tables at the columns' forces, which ring about the holding loads
    // as the links accelerate: the empty bucket's raised boom reaches 450 kN, where the poses of
    // training hold it with a curled bucket's pull (bucket forces below 0). Over a lattice of both
    // forces and the lever each way, each table reads its teacher's steady velocity (the pumps'
    // power unbounded, as in training) within an RMS of 3 mm/s (the boom; 1.7 as shipped) and
    // 15 mm/s (the bucket, 8.7, whose speed at a full lever halves from an over-running to a
    // resisting load, a kink the regression rounds). Tables taught at the holding loads alone read
    // 15.6 and 84 mm/s: the boom at 11 mm and 450 kN raised at 72 mm/s against the teacher's 125;
    // taught off them from motions a fixed 1.2 s, before their cylinders had settled, 2.7 and
    // 27 mm/s.
    use hexopt::plugins::actuators::lwr::{Table, TableKind};
    let folder = scenarios_dir().join("tables/excavator_25t");
    let (circuits, dlength) = teachers_circuits();
    // Each table's own spool is its first input or its second.
    for (kind, own_spool, largest) in [(TableKind::Boom, 0, 0.003), (TableKind::Bucket, 1, 0.015)] {
        let table = Table::read(&kind.path_in(&folder), kind).unwrap();
        let mut squares = Vec::new();
        for millimetres in [-11.0, -9.5, -8.0, -6.0, -4.0, 4.0, 6.0, 8.0, 9.5, 10.5, 11.0] {
            for boom_force in [150e3, 250e3, 350e3, 450e3] {
                for bucket_force in [-60e3, -20e3, 20e3, 45e3] {
                    let mut x = [0.0, 0.0, boom_force, bucket_force];
                    x[own_spool] = millimetres * 1e-3;
                    let teacher = teachers_cylinder_velocity(&circuits, &dlength, kind, &x);
                    let (learned, _) = table.grid.interpolate(&x, 0);
                    squares.push((learned - teacher).powi(2));
                }
            }
        }
        let rms = (squares.iter().sum::<f64>() / squares.len() as f64).sqrt();
        assert!(rms < largest, "{}: RMS {rms:.4} m/s from the teacher off the holding loads", table.table);
    }
}

#[test]
fn a_learned_cylinder_driven_to_its_stroke_end_is_slowed_by_its_cushion_and_still_gets_there() {
    // Each cylinder at full lever towards either stroke end, under both take-ups, from poses over
    // the working range. Under the lag, over the last of its travel the piston never runs faster
    // than its cushion's groove lets the oil out at the line relief's pressure. Through the oil
    // columns the cushion is a force, the groove's drop at the piston's rate, as in the dynamic
    // mode: at every travel left within the cushion the piston runs no faster than the dynamic
    // mode's does at that travel left and 0.1 m/s (the groove passes 0.05 m/s at the end; a
    // cushion that bounded the columns' speed instead let the bucket in at 0.45 m/s more). Either
    // way the cushion still lets the piston through to its end where the dynamic mode's gets there.
    use hexopt::core::traits::OilColumn;
    use hexopt::plugins::actuators::lwr::{Table, TableKind};
    let folder = scenarios_dir().join("tables/excavator_25t");
    let dynamic = r#"machine.actuator={ type = "hydraulic", mode = "dynamic" }"#;
    for payload in [0.0, 2000.0] {
        let mut reference = machine_with(dynamic, payload);
        let linkage = reference.linkage.clone();
        let travel = linkage.actuator_travel();
        for take_up in ["lag", "oil_column"] {
            let set = format!(
                r#"machine.actuator={{ type = "lwr", tables = "tables/excavator_25t", take_up = "{take_up}" }}"#
            );
            let mut learned = machine_with(&set, payload);
            for kind in TableKind::CYLINDERS {
                let j = kind.joint();
                let oil: OilColumn = Table::read(&kind.path_in(&folder), kind).unwrap().oil_column.unwrap();
                let [closed, stroke] = travel[j].unwrap();
                for pose in working_poses().into_iter().step_by(5) {
                    for lever in [0.011, -0.011] {
                        let mut commands = [0.0; 4];
                        commands[j] = lever;
                        let profile = |states: &[hexopt::core::MachineState]| {
                            cushion_profile(&*linkage, &oil, [closed, stroke], j, lever, &pose, states)
                        };
                        let learned_profile = profile(&learned_steps(&mut learned, &pose, commands, 150));
                        let reference_profile = profile(&steps_from_rest(&mut reference, &pose, commands, 150));
                        let case = format!("{take_up}, {payload} kg, {} from {pose:?}, lever {lever}", kind.name());
                        for &(left, rate, bound) in learned_profile.iter().filter(|s| s.2.is_finite()) {
                            if take_up == "lag" {
                                assert!(
                                    rate <= bound + 1e-3 * bound.min(1.0),
                                    "{case}: {:.1} mm from the end the piston ran at {rate:.3} m/s, its cushion \
                                     lets {bound:.3} through",
                                    left * 1e3
                                );
                            } else if let Some(reference) = rate_at(&reference_profile, left) {
                                assert!(
                                    rate <= reference + 0.1,
                                    "{case}: {:.1} mm from the end the piston ran at {rate:.3} m/s, the dynamic \
                                     mode's at {reference:.3}",
                                    left * 1e3
                                );
                            }
                        }
                        let ends = |p: &[(f64, f64, f64)]| p.last().is_some_and(|s| s.0 < 0.002);
                        assert!(
                            !ends(&reference_profile) || reference_profile.len() > 100 || ends(&learned_profile),
                            "{case}: the dynamic mode's piston came within 2 mm of its end after {} steps, the \
                             learned one not in 150",
                            reference_profile.len()
                        );
                        assert!(
                            !ends(&learned_profile) || learned_profile.iter().any(|s| s.2.is_finite()),
                            "{case}: got to its end and never in a cushion"
                        );
                    }
                }
            }
        }
    }
}

/// Each step of a cylinder's drive towards a stroke end, until 2 mm from it: the travel left to
/// that end (m), the piston's rate towards it (m/s), and the rate the cushion's groove lets
/// through at the line relief's pressure where the step began (m/s; infinite outside the
/// cushion). `j` is the joint, `lever` its spool, `travel` its cylinder's closed length and stroke.
fn cushion_profile(
    linkage: &dyn hexopt::core::traits::LinkageModel,
    oil: &hexopt::core::traits::OilColumn,
    [closed, stroke]: [f64; 2],
    j: usize,
    lever: f64,
    pose: &[f64],
    states: &[hexopt::core::MachineState],
) -> Vec<(f64, f64, f64)> {
    let (mut length, mut dlength) = (vec![0.0; 4], vec![0.0; 4]);
    let mut before = pose.to_vec();
    let mut samples = Vec::new();
    for s in states {
        assert!(linkage.actuator_geometry(&before, &mut length, &mut dlength));
        let [least, greatest] = oil.cushioned_rates(length[j] - closed, stroke);
        assert!(linkage.actuator_geometry(&s.q, &mut length, &mut dlength));
        let (extension, rate) = (length[j] - closed, dlength[j] * s.qd[j]);
        // The lever drives the piston in along a negative ∂C/∂θ's sign.
        let sample =
            if lever * dlength[j] < 0.0 { (extension, -rate, -least) } else { (stroke - extension, rate, greatest) };
        samples.push(sample);
        before.clone_from(&s.q);
        if sample.0 < 0.002 {
            break;
        }
    }
    samples
}

/// The rate of `profile` ([`cushion_profile`]) at travel `left` (m), between its samples on
/// either side; `None` where it never got there.
fn rate_at(profile: &[(f64, f64, f64)], left: f64) -> Option<f64> {
    profile.windows(2).find(|w| w[0].0 >= left && w[1].0 <= left).map(|w| {
        let share = (w[0].0 - left) / (w[0].0 - w[1].0).max(1e-12);
        w[0].1 + share * (w[1].1 - w[0].1)
    })
}

/// Spool commands with one cylinder's spool closed (inside the valve's 1 mm dead band) while the
/// joint sharing its pump moves at full lever either way, and that cylinder's joint: the boom
/// held while the bucket moves, the bucket while the boom does, the stick while the swing does.
fn held_while_partner_moves() -> Vec<([f64; 4], usize)> {
    let closed = 0.0004;
    [-0.011, 0.011]
        .into_iter()
        .flat_map(|lever| {
            [([0.0, closed, 0.0, lever], 1), ([0.0, lever, 0.0, -closed], 3), ([lever, 0.0, closed, 0.0], 2)]
        })
        .collect()
}
