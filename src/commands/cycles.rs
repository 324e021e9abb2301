//! Loading cycles like the shipped operator's (`scenarios/commands/loading_cycles.csv`), every
//! lever's timing, duration and level drawn afresh: command files on which to measure a model
//! other than the one validation sequence (the learned-model chapter's "Other cycles"; the
//! `varied_loading_cycles` example writes them).

use std::fmt::Write as _;

use hexopt_core::rng::{Rng, seeded};
use rand::RngExt;

/// One lever movement of the shipped cycle's first cycle: the joint (swing, boom, stick, bucket),
/// when its 0.3 s ramp starts (s from the cycle's start), how long the lever is held (s) and at
/// what spool (mm).
const TEMPLATE: [(usize, f64, f64, f64); 11] = [
    (1, 0.0, 2.6, 11.0),  // boom up
    (0, 0.6, 2.8, 11.0),  // swing toward the truck
    (2, 1.8, 1.2, 7.0),   // stick out a little
    (0, 4.0, 0.4, -9.0),  // swing braked
    (3, 4.2, 0.8, -11.0), // bucket opened to dump
    (2, 4.4, 0.8, 9.0),   // stick out to dump
    (0, 6.2, 2.8, -11.0), // swing back
    (1, 6.4, 1.6, -9.0),  // boom lowered
    (2, 6.6, 2.2, -9.0),  // stick drawn in
    (3, 8.0, 1.0, 11.0),  // bucket curled for the next dig
    (0, 9.6, 0.4, 9.0),   // swing braked
];

/// A lever's ramp time, s.
const RAMP: f64 = 0.3;
/// The spool stroke, mm.
const STROKE: f64 = 11.0;
/// The shipped cycle's length, s.
const CYCLE: f64 = 11.5;
/// The template's movement that opens the bucket to dump.
const DUMP: usize = 4;
/// How long after the dump lever is fully open the load has left (the shipped dumping cycle's
/// 0.4 s: the bucket halfway through its turn), s.
const DUMPED_AFTER: f64 = 0.4;

/// A lever movement placed in time.
struct Movement {
    joint: usize,
    start: f64,
    hold: f64,
    level: f64,
}

/// Three cycles from `rng`: the whole cycle stretched by 0.8 to 1.25, each movement shifted by up
/// to a quarter second, held 0.6 to 1.4 times as long, its level 0.65 to 1 times the template's
/// (a full lever anywhere from 7 to 11 mm); the next cycle starts once this one's levers are back.
/// Returns the movements, the end and each cycle's start and time its load has left.
fn cycles(rng: &mut Rng) -> (Vec<Movement>, f64, Vec<[f64; 2]>) {
    let mut movements = Vec::new();
    let mut loads = Vec::new();
    let mut start = 0.0;
    for _ in 0..3 {
        let stretch = rng.random_range(0.8..1.25);
        let mut end: f64 = 0.0;
        let first = movements.len();
        for &(joint, at, hold, level) in &TEMPLATE {
            let at = (start + at * stretch + rng.random_range(-0.25..0.25)).max(start);
            let hold = (hold * rng.random_range(0.6..1.4)).max(0.1);
            let size = if level.abs() < STROKE {
                level.abs() * rng.random_range(0.65..1.0)
            } else {
                rng.random_range(7.0..STROKE)
            };
            movements.push(Movement { joint, start: at, hold, level: size.copysign(level) });
            end = end.max(at + hold + 2.0 * RAMP);
        }
        let dump: &Movement = &movements[first + DUMP];
        loads.push([start, dump.start + RAMP + DUMPED_AFTER]);
        start = (start + CYCLE * stretch).max(end) + rng.random_range(0.0..0.8);
    }
    (movements, start + 0.5, loads)
}

/// The spool of `joint` at `t`, mm: each movement a trapezoid (ramp up, hold, ramp down).
fn spool(movements: &[Movement], joint: usize, t: f64) -> f64 {
    let sum: f64 = movements
        .iter()
        .filter(|m| m.joint == joint)
        .map(|m| {
            let s = t - m.start;
            if s < 0.0 || s > m.hold + 2.0 * RAMP {
                0.0
            } else if s < RAMP {
                m.level * s / RAMP
            } else if s <= RAMP + m.hold {
                m.level
            } else {
                m.level * (1.0 - (s - RAMP - m.hold) / RAMP)
            }
        })
        .sum();
    sum.clamp(-STROKE, STROKE)
}

/// Three loading cycles like the shipped operator's, drawn with `seed`: a command file's text
/// (`t` and `<joint>_spool` columns in mm, every 50 ms), the bucket full throughout.
pub fn varied_loading_cycles(seed: u64) -> String {
    write_cycles(seed, false)
}

/// The cycles of [`varied_loading_cycles`] with a `loaded` column: the load leaves 0.4 s after
/// each dump lever is fully open and is back when the next cycle starts at the dig (as
/// `scenarios/commands/loading_cycles_dumping.csv` has it).
pub fn varied_loading_cycles_dumping(seed: u64) -> String {
    write_cycles(seed, true)
}

/// The command file of the cycles drawn with `seed`, with the `loaded` column if `dumping`.
fn write_cycles(seed: u64, dumping: bool) -> String {
    let (movements, end, loads) = cycles(&mut seeded(seed));
    let mut text = String::from("t,swing_spool,boom_spool,stick_spool,bucket_spool");
    text.push_str(if dumping { ",loaded\n" } else { "\n" });
    let step = 0.05;
    // Times compared as the file writes them, to the hundredth of a second.
    let written = |x: f64| (x * 100.0).round();
    for k in 0..=(end / step).ceil() as usize {
        let t = k as f64 * step;
        let spools: Vec<String> = (0..4).map(|j| format!("{:.3}", spool(&movements, j, t))).collect();
        // Writing to a String cannot fail.
        let _ = write!(text, "{t:.2},{}", spools.join(","));
        if dumping {
            // Loaded from a cycle's start until its load has left.
            let cycle = loads.iter().rposition(|[start, _]| written(*start) <= written(t)).unwrap_or(0);
            let _ = write!(text, ",{}", u8::from(written(t) < written(loads[cycle][1])));
        }
        text.push('\n');
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dumping_cycles_are_the_same_levers_with_the_load_leaving_at_each_dump() {
        for seed in [101, 102, 250] {
            let (plain, dumping) = (varied_loading_cycles(seed), varied_loading_cycles_dumping(seed));
            let (plain, dumping): (Vec<&str>, Vec<&str>) = (plain.lines().collect(), dumping.lines().collect());
            assert_eq!(plain.len(), dumping.len());
            assert_eq!(dumping[0], format!("{},loaded", plain[0]));
            let mut loaded = Vec::new();
            for (p, d) in plain[1..].iter().zip(&dumping[1..]) {
                let (levers, flag) = d.rsplit_once(',').unwrap();
                assert_eq!(*p, levers, "seed {seed}: the same levers");
                let bucket: f64 = levers.rsplit(',').next().unwrap().parse().unwrap();
                loaded.push((flag == "1", bucket));
            }
            assert!(loaded[0].0 && !loaded[loaded.len() - 1].0, "seed {seed}: loaded at the start, empty at the end");
            let dumps: Vec<f64> = loaded.windows(2).filter(|w| w[0].0 && !w[1].0).map(|w| w[1].1).collect();
            let digs = loaded.windows(2).filter(|w| !w[0].0 && w[1].0).count();
            assert_eq!((dumps.len(), digs), (3, 2), "seed {seed}: three dumps, the load back twice");
            // The load leaves with the bucket's lever open to dump.
            assert!(dumps.iter().all(|&b| b < -1.0), "seed {seed}: bucket spools at the dumps {dumps:?}");
        }
    }
}
