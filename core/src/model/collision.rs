//! Collisions between the machine's links and the task's obstacles: a property of the task that
//! every rollout is checked against, whatever the cost terms.

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use super::Obstacle;

/// The first contact of a rollout with an obstacle, and how deep the machine went.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Collision {
    /// When a link first entered an obstacle, s.
    pub t: f64,
    /// Which obstacle (its name, or its shape).
    pub obstacle: String,
    /// Which link segment, counted from the ground (0) along the linkage's link points.
    pub link: usize,
    /// The deepest any link reached into any obstacle over the rollout, m.
    pub depth: f64,
}

/// The deepest penetration of the chain of link `points` into any of `obstacles`, with the
/// obstacle and segment, if any segment enters one.
pub fn deepest_contact(points: &[Point3<f64>], obstacles: &[Obstacle]) -> Option<(f64, usize, usize)> {
    let mut deepest: Option<(f64, usize, usize)> = None;
    for (link, segment) in points.windows(2).enumerate() {
        for (o, obstacle) in obstacles.iter().enumerate() {
            if obstacle.bounding_distance(&segment[0], &segment[1]) > 0.0 {
                continue;
            }
            let depth = obstacle.segment_penetration(&segment[0], &segment[1]);
            if depth > 0.0 && deepest.is_none_or(|(d, _, _)| depth > d) {
                deepest = Some((depth, o, link));
            }
        }
    }
    deepest
}
