//! The learned swing: it gets more of its pump while the stick takes up its flow, sees the
//! stick's spool come up as the scenario says, responds the same turning either way, and turns back
//! on its motor's lines' oil after a brake.

use hexopt::core::scenario::Override;

use super::*;
use crate::hydraulics::LEARNED_LAG;
use crate::support::{csv_column, scenarios_dir, temp_dir};

#[test]
fn the_learned_swing_gets_more_of_its_pump_while_the_stick_takes_up_its_flow() {
    // Both levers opened at once from rest: while the stick is still coming up to its speed it
    // draws less of pump 2's flow, the pump stays at a higher pressure and the swing accelerates
    // faster than once the stick runs at its steady velocity (the dynamic mode's behaviour at the
    // start of every return swing). Seen over the stick's own response time, the boost lasts
    // past the first steps.
    let mut machine = machine_with(&stick_take_up_for_swing(&format!("{:?}", stick_response_time())), 2000.0);
    for pose in working_poses().into_iter().step_by(5) {
        let states = learned_steps(&mut machine, &pose, [-0.011, 0.0, -0.009, 0.0], 40);
        let acceleration = |k: usize| (states[k + 1].qd[0] - states[k].qd[0]) / 0.02;
        let early = acceleration(1).abs();
        let late = acceleration(30).abs();
        assert!(early > late, "pose {pose:?}: swing acceleration {early} rad/s² at first, {late} later");
    }
}

#[test]
fn the_learned_swing_responds_the_same_turning_either_way() {
    // The swing circuit is the same both ways, so the swing table is odd in the swing's spool and
    // speed and the stick table even: mirrored motions are trained alongside the recorded ones.
    use hexopt::plugins::actuators::lwr::{Table, TableKind};
    let folder = scenarios_dir().join("tables/excavator_25t");
    for (kind, sign) in [(TableKind::Swing, -1.0), (TableKind::Stick, 1.0)] {
        let table = Table::read(&kind.path_in(&folder), kind).unwrap();
        let axes = &table.grid.axes;
        let n: Vec<usize> = axes.iter().map(|a| a.nodes).collect();
        for d in [0, 3] {
            assert!(
                (axes[d].node(0) + axes[d].node(n[d] - 1)).abs() < 1e-9,
                "{}: axis {d} is not symmetric",
                kind.name()
            );
        }
        let index = |i: [usize; 4]| ((i[0] * n[1] + i[1]) * n[2] + i[2]) * n[3] + i[3];
        let mut worst = 0.0f64;
        for i0 in 0..n[0] {
            for i1 in 0..n[1] {
                for i2 in 0..n[2] {
                    for i3 in 0..n[3] {
                        let here = f64::from(table.grid.values[index([i0, i1, i2, i3])]);
                        let mirror = f64::from(table.grid.values[index([n[0] - 1 - i0, i1, i2, n[3] - 1 - i3])]);
                        worst = worst.max((here - sign * mirror).abs());
                    }
                }
            }
        }
        assert!(worst < 1e-3 * table.output_rms, "{}: mirrored nodes differ by up to {worst}", kind.name());
    }
}

#[test]
fn the_swing_sees_the_sticks_spool_come_up_as_fast_as_the_scenario_says() {
    // `stick_take_up_for_swing` is the time with which the swing table sees the stick's spool
    // come up under the lag. Unset, it is the default's: given as that time, the rollout is the
    // same to the bit, and given as the stick table's own response time, it is another rollout.
    use hexopt::plugins::actuators::lwr::DEFAULT_STICK_TAKE_UP_FOR_SWING;
    let stick = stick_response_time();
    let rollout = |actuator: &str| {
        let path = scenarios_dir().join("excavator_swing_dump.toml");
        let scenario = hexopt::load_scenario_with(&path, &[Override::parse(actuator).unwrap()]).unwrap();
        scenario.evaluator().unwrap().rollout(None).unwrap().clone()
    };
    let default = rollout(LEARNED_LAG);
    let same = rollout(&stick_take_up_for_swing(&format!("{DEFAULT_STICK_TAKE_UP_FOR_SWING:?}")));
    assert!(default.q == same.q && default.force == same.force, "the default's own time changed the rollout");
    let own = rollout(&stick_take_up_for_swing(&format!("{stick:?}")));
    assert!(default.q != own.q, "the stick's own time {stick} s gave the default's rollout");
    // Seen as commanded, the stick opened with the swing from rest draws its steady share of
    // pump 2 at once, and the swing, left less of the pump, accelerates less than while the stick
    // takes it up over its own response time: the swing's speed after 0.1 s falls at most poses (the table's torque need not
    // fall with the stick's spool everywhere: with the stick drawn in to −125° and the bucket at
    // 0° the taken-up spool's is the lower). The stick's own first step is the same either way:
    // the setting is only what the swing table sees.
    let mut commanded = machine_with(&stick_take_up_for_swing("0.0"), 2000.0);
    let mut taken_up = machine_with(&stick_take_up_for_swing(&format!("{stick:?}")), 2000.0);
    let poses: Vec<Vec<f64>> = working_poses().into_iter().step_by(5).collect();
    let mut slower = 0;
    for pose in &poses {
        let a = learned_steps(&mut commanded, pose, [-0.011, 0.0, -0.009, 0.0], 5);
        let b = learned_steps(&mut taken_up, pose, [-0.011, 0.0, -0.009, 0.0], 5);
        slower += usize::from(a[4].qd[0].abs() < b[4].qd[0].abs());
        assert!(a[0].qd[2] == b[0].qd[2], "pose {pose:?}: the stick's first step moved with the setting");
    }
    assert!(4 * slower >= 3 * poses.len(), "the swing slower as commanded at {slower} of {} poses", poses.len());
}

#[test]
fn a_stick_take_up_for_swing_outside_0_to_10_s_is_refused_naming_the_key() {
    let path = scenarios_dir().join("excavator_swing_dump.toml");
    for bad in ["-0.1", "10.5", "nan", "inf"] {
        let set = stick_take_up_for_swing(bad);
        let error =
            hexopt::load_scenario_with(&path, &[Override::parse(&set).unwrap()]).err().expect("refused").to_string();
        for part in ["excavator_swing_dump.toml", "`machine.actuator.stick_take_up_for_swing`", "must lie in [0, 10]"] {
            assert!(error.contains(part), "{bad}: `{part}` missing from: {error}");
        }
    }
}

#[test]
fn the_shipped_swing_table_reads_a_part_open_levers_torque_as_its_teacher_does() {
    // Past 9 mm the open-centre bypass closes and the swing motor's torque, pump 2's pressure,
    // rises steeply with the lever (at 0.1 rad/s from 8.9 kN·m at 9 mm to 43 kN·m at 10 mm). The
    // swing table's grid, two nodes a millimetre along its spools, reads that rise within a tenth
    // of the teacher's torque and 2 kN·m; with a node a millimetre it read 9.8 mm at 36.4 kN·m
    // against the teacher's 29.0.
    use hexopt::plugins::actuators::hydraulic::FunctionInput;
    use hexopt::plugins::actuators::lwr::{Table, TableKind};
    let folder = scenarios_dir().join("tables/excavator_25t");
    let table = Table::read(&TableKind::Swing.path_in(&folder), TableKind::Swing).unwrap();
    let (circuits, dlength) = teachers_circuits();
    let gear = dlength[0];
    let idle = FunctionInput { spool: 0.0, load: 0.0, speed: 0.0, blocked: false };
    for millimetres in [9.0, 9.2, 9.4, 9.6, 9.8, 10.0] {
        for speed in [0.05, 0.1, 0.2] {
            let spool = millimetres * 1e-3;
            let motor = FunctionInput { spool, load: 0.0, speed: gear * speed, blocked: false };
            let teacher = circuits.steady_state(&[idle, idle, idle, motor]).functions[3].torque * gear;
            let (learned, _) = table.grid.interpolate(&[spool, 0.0, 0.0, speed], 3);
            assert!(
                (learned - teacher).abs() < 0.1 * teacher.abs() + 2000.0,
                "{millimetres} mm at {speed} rad/s: the table reads {learned:.0} N·m, the teacher {teacher:.0} N·m"
            );
        }
    }
}

#[test]
fn braked_by_its_counter_lever_the_learned_swing_turns_back_on_its_lines_oil_as_the_dynamic_mode_does() {
    // The dumping cycle's first return swing: braked with the opposite lever (9 mm) from 9.6 s and
    // let back to neutral by 10.6 s. The dynamic mode's swing, once stopped, turns back on the oil
    // its brake compressed in the motor's lines; through the oil the learned swing does too, where
    // on its steady torque (under the lag) it all but stops where it stopped. (The shipped tables
    // turn it back 0.47° against the dynamic mode's 1.22°; before they were taught at loads off the
    // holding ones, about half as far as the dynamic mode's.)
    use crate::support::against_the_dynamic_mode;
    use hexopt::commands::{CompareCommand, compare};
    let out = temp_dir("swing-turn-back");
    let turn_back = |model: &str| {
        let command = against_the_dynamic_mode("loading_cycles_dumping.csv", &[model], out.clone());
        compare(&CompareCommand { threads: 1, ..command }).unwrap();
        let csv = std::fs::read_to_string(out.join("comparison.csv")).unwrap();
        let t = csv_column(&csv, "t");
        let back = |column: &str| {
            let swing = csv_column(&csv, column);
            let within = |from: f64, to: f64| t.iter().zip(&swing).filter(move |(t, _)| (from..to).contains(*t));
            let stopped = within(9.6, 10.8).map(|(_, a)| *a).fold(f64::INFINITY, f64::min);
            let settled = within(11.3, 11.5).map(|(_, a)| *a).fold(f64::NEG_INFINITY, f64::max);
            settled - stopped
        };
        (back("swing_reference"), back("swing_model"))
    };
    let (reference, through_oil) = turn_back(r#"{ type = "lwr", tables = "tables/excavator_25t" }"#);
    let (_, steady) = turn_back(r#"{ type = "lwr", tables = "tables/excavator_25t", take_up = "lag" }"#);
    assert!(reference > 0.5, "the dynamic mode's swing turns back {reference}°");
    assert!(
        through_oil > 0.3 * reference && through_oil < 1.5 * reference,
        "the learned swing turns back {through_oil}° through its oil, the dynamic mode's {reference}°"
    );
    assert!(steady < 0.2 * reference, "on its steady torque the learned swing turns back {steady}°");
}

#[test]
fn the_swing_motors_oil_is_needed_through_the_oil_columns_and_checked_naming_the_file() {
    let (dir, _) = copy_of_the_shipped_tables("motor-oil-refusals");
    let swing = dir.join("swing.json");
    let mut table: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&swing).unwrap()).unwrap();
    let build = |take_up: &str| {
        let path = scenarios_dir().join("excavator_swing_dump.toml");
        let set = format!(r#"machine.actuator={{ type = "lwr", tables = {:?}{take_up} }}"#, dir.display().to_string());
        hexopt::load_scenario_with(&path, &[Override::parse(&set).unwrap()]).map(|_| ()).map_err(|e| e.to_string())
    };
    // The swing's table as an older hexopt wrote it, without its motor's oil: the oil columns
    // refuse it, the lag takes it.
    table.as_object_mut().unwrap().remove("motor_oil");
    std::fs::write(&swing, table.to_string()).unwrap();
    let e = build("").unwrap_err();
    assert!(e.contains("take_up") && e.contains("swing.json") && e.contains("motor's oil"), "{e}");
    assert_eq!(build(r#", take_up = "lag""#), Ok(()));
    // A motor's oil no motor has is refused on reading, under either take-up.
    table["motor_oil"] = serde_json::json!({ "displacement": 2.37e-5, "port_volume": 0.0, "pump_volume": 0.005, "pump_flow": 3.575e-3, "bulk_modulus": 1.0e9 });
    std::fs::write(&swing, table.to_string()).unwrap();
    for take_up in ["", r#", take_up = "lag""#] {
        let e = build(take_up).unwrap_err();
        assert!(e.contains("swing.json") && e.contains("`motor_oil`") && e.contains("above 0"), "{e}");
    }
}
