//! Inverse kinematics of the tip: position and the bucket's pitch or angle to the four joints,
//! with both elbow branches and both swing headings tried.

use hexopt_core::traits::{IkSolution, KinematicsError, LinkageModel, TipAxis};
use serde::{Deserialize, Serialize};

use super::Excavator;

/// What the fourth tip coordinate fixes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TipOrientation {
    /// The bucket axis' angle from the horizontal, θ₁ + θ₂ + θ₃ (keeps the bucket level, say).
    Pitch,
    /// The bucket joint angle θ₃ relative to the stick.
    Bucket,
}

/// The tip space: x, y, z (m) and the bucket's pitch or angle (rad), bounded by the reach of
/// boom, stick and bucket.
pub fn tip_axes(excavator: &Excavator) -> Vec<TipAxis> {
    let a = &excavator.arm;
    let reach = a.boom_pivot.x.abs() + a.boom_length + a.stick_length + a.bucket_length;
    let top = a.bearing.y + a.boom_pivot.y + a.boom_length + a.stick_length + a.bucket_length;
    let pi = std::f64::consts::PI;
    vec![
        TipAxis { name: "x", min: -reach, max: reach },
        TipAxis { name: "y", min: -reach.min(top), max: top },
        TipAxis { name: "z", min: -reach, max: reach },
        match excavator.orientation {
            TipOrientation::Pitch => TipAxis { name: "pitch", min: -pi, max: pi / 2.0 },
            TipOrientation::Bucket => {
                let j = &excavator.joints()[3];
                TipAxis { name: "bucket", min: j.min, max: j.max }
            }
        },
    ]
}

/// The tip coordinates of q along the tip axes.
pub fn coordinates(excavator: &Excavator, q: &[f64], out: &mut Vec<f64>) {
    let tip = excavator.arm.tip(q);
    let orientation = match excavator.orientation {
        TipOrientation::Pitch => q[1] + q[2] + q[3],
        TipOrientation::Bucket => q[3],
    };
    out.clear();
    out.extend([tip.x, tip.y, tip.z, orientation]);
}

/// The smallest angle between two directions, rad.
fn angle_gap(a: f64, b: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let d = (a - b).rem_euclid(tau);
    d.min(tau - d)
}

/// The angle among `a + 2πk` inside `[lo, hi]` nearest to `hint`, if any.
fn wrap_into(a: f64, lo: f64, hi: f64, hint: f64) -> Option<f64> {
    let tau = std::f64::consts::TAU;
    (-2..=2)
        .map(|k| a + f64::from(k) * tau)
        .filter(|v| *v >= lo - 1e-12 && *v <= hi + 1e-12)
        .min_by(|x, y| (x - hint).abs().total_cmp(&(y - hint).abs()))
}

/// Joint positions putting the tip at (x, y, z) with the bucket at `pitch` (or at bucket angle
/// `pitch`, with `TipOrientation::Bucket`); when the request is
/// out of reach, the joints of the nearer elbow branch are clamped into their limits and the
/// residual is the distance between the request and where that puts the tip (m, with the
/// pitch error counted at the bucket's length).
pub fn inverse(excavator: &Excavator, c: &[f64], hint: &[f64]) -> Result<IkSolution, KinematicsError> {
    let &[x, y, z, orientation] = c else {
        return Err(KinematicsError::WrongLength { expected: 4, got: c.len() });
    };
    let a = &excavator.arm;
    let j = excavator.joints();
    let heading = if x.hypot(z) > 1e-9 { (-z).atan2(x) } else { hint[0] };
    // The tip may lie in front of the swing axis or, with the stick folded in, behind it.
    let mut candidates = Vec::with_capacity(4);
    for heading in [heading, heading + std::f64::consts::PI] {
        let swing = wrap_into(heading, j[0].min, j[0].max, hint[0]).unwrap_or_else(|| j[0].clamp(heading));
        let reach = x * swing.cos() - z * swing.sin();
        // The planar target relative to the boom pivot, and the arm from the stick pivot to it:
        // with the pitch fixed, the bucket pivot and the stick; with the bucket angle fixed, the
        // rigid stick-and-bucket from the stick pivot to the tip, at an angle `offset` to the stick.
        let (px, py) = (reach - a.boom_pivot.x, y - a.bearing.y - a.boom_pivot.y);
        let (wr, wy, l2, offset) = match excavator.orientation {
            TipOrientation::Pitch => (
                px - a.bucket_length * orientation.cos(),
                py - a.bucket_length * orientation.sin(),
                a.stick_length,
                0.0,
            ),
            TipOrientation::Bucket => {
                let bucket = j[3].clamp(orientation);
                let (vx, vy) = (a.stick_length + a.bucket_length * bucket.cos(), a.bucket_length * bucket.sin());
                (px, py, vx.hypot(vy), vy.atan2(vx))
            }
        };
        let l1 = a.boom_length;
        let cos_elbow = ((wr * wr + wy * wy - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
        for elbow in [-cos_elbow.acos(), cos_elbow.acos()] {
            let boom = wy.atan2(wr) - (l2 * elbow.sin()).atan2(l1 + l2 * elbow.cos());
            let stick = elbow - offset;
            let bucket = match excavator.orientation {
                TipOrientation::Pitch => orientation - boom - stick,
                TipOrientation::Bucket => orientation,
            };
            let q = [
                swing,
                j[1].clamp(boom),
                j[2].clamp(stick),
                wrap_into(bucket, j[3].min, j[3].max, hint[3]).unwrap_or_else(|| j[3].clamp(bucket)),
            ];
            let tip = excavator.arm.tip(&q);
            let reached = match excavator.orientation {
                TipOrientation::Pitch => q[1] + q[2] + q[3],
                TipOrientation::Bucket => q[3],
            };
            let angle_error = angle_gap(reached, orientation) * a.bucket_length;
            let residual = ((tip.x - x).powi(2) + (tip.y - y).powi(2) + (tip.z - z).powi(2)).sqrt() + angle_error;
            let distance_to_hint: f64 = q.iter().zip(hint).map(|(a, b)| (a - b).abs()).sum();
            candidates.push((q, residual, distance_to_hint));
        }
    }
    let best = candidates
        .into_iter()
        .min_by(|a, b| (a.1 > 1e-9).cmp(&(b.1 > 1e-9)).then(a.1.total_cmp(&b.1)).then(a.2.total_cmp(&b.2)))
        .expect("two candidates");
    Ok(IkSolution { q: best.0.to_vec(), residual: if best.1 < 1e-9 { 0.0 } else { best.1 } })
}
