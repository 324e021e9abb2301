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
fn cycles(rng: &mut Rng) -> (Vec<Movement>, f64) {
    let mut movements = Vec::new();
    let mut start = 0.0;
    for _ in 0..3 {
        let stretch = rng.random_range(0.8..1.25);
        let mut end: f64 = 0.0;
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
        start = (start + CYCLE * stretch).max(end) + rng.random_range(0.0..0.8);
    }
    (movements, start + 0.5)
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
/// (`t` and `<joint>_spool` columns in mm, every 50 ms).
pub fn varied_loading_cycles(seed: u64) -> String {
    let (movements, end) = cycles(&mut seeded(seed));
    let mut text = String::from("t,swing_spool,boom_spool,stick_spool,bucket_spool\n");
    let step = 0.05;
    for k in 0..=(end / step).ceil() as usize {
        let t = k as f64 * step;
        let spools: Vec<String> = (0..4).map(|j| format!("{:.3}", spool(&movements, j, t))).collect();
        // Writing to a String cannot fail.
        let _ = writeln!(text, "{t:.2},{}", spools.join(","));
    }
    text
}
