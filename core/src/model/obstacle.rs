//! Fixed obstacles in the workspace (a truck, a pile, a wall), and how deep a link segment
//! reaches into one.

use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

/// An obstacle, in the world frame (m; y up).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum Obstacle {
    /// An axis-aligned box between two corners.
    Box {
        /// Name used in messages and results.
        #[serde(default)]
        name: String,
        /// The corner with the smallest coordinates, m.
        min: [f64; 3],
        /// The corner with the largest coordinates, m.
        max: [f64; 3],
    },
    /// A ball.
    Sphere {
        /// Name used in messages and results.
        #[serde(default)]
        name: String,
        /// Its centre, m.
        center: [f64; 3],
        /// Its radius, m.
        radius: f64,
    },
}

/// Obstacles lie within this distance of the machine's base, m: a work site, not a planet.
pub const WORKSITE: f64 = 1000.0;

impl Obstacle {
    /// Checks the shape; the message says what is allowed.
    pub fn check(&self) -> Result<(), String> {
        let on_site = |v: &f64| v.is_finite() && v.abs() <= WORKSITE;
        match self {
            Obstacle::Box { min, max, .. } => {
                if min.iter().chain(max).all(on_site) && min.iter().zip(max).all(|(a, b)| a < b) {
                    Ok(())
                } else {
                    Err(format!(
                        "a box needs corners within {WORKSITE} m of the machine with min < max on every axis, \
                         got min {min:?}, max {max:?}"
                    ))
                }
            }
            Obstacle::Sphere { center, radius, .. } => {
                if center.iter().all(on_site) && on_site(radius) && *radius > 0.0 {
                    Ok(())
                } else {
                    Err(format!(
                        "a sphere needs a centre within {WORKSITE} m of the machine and a radius in (0, {WORKSITE}] m, \
                         got {center:?}, {radius}"
                    ))
                }
            }
        }
    }

    /// Signed distance from `p` to the surface: negative inside, m.
    pub fn signed_distance(&self, p: &Point3<f64>) -> f64 {
        match self {
            Obstacle::Box { min, max, .. } => {
                let centre = Vector3::new(min[0] + max[0], min[1] + max[1], min[2] + max[2]) * 0.5;
                let half = Vector3::new(max[0] - min[0], max[1] - min[1], max[2] - min[2]) * 0.5;
                let d = (p.coords - centre).abs() - half;
                d.map(|v| v.max(0.0)).norm() + d.max().min(0.0)
            }
            Obstacle::Sphere { center, radius, .. } => (p - Point3::from(*center)).norm() - radius,
        }
    }

    /// The least signed distance of any point of the segment a–b to the obstacle, m (negative:
    /// the segment reaches that deep inside).
    pub fn segment_distance(&self, a: &Point3<f64>, b: &Point3<f64>) -> f64 {
        match self {
            Obstacle::Sphere { center, radius, .. } => {
                let c = Point3::from(*center);
                let ab = b - a;
                let t =
                    if ab.norm_squared() > 0.0 { ((c - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0) } else { 0.0 };
                (a + ab * t - c).norm() - radius
            }
            Obstacle::Box { min, max, .. } => match box_penetration(min, max, a, b) {
                Some(depth) => -depth,
                None => box_distance(min, max, a, b),
            },
        }
    }

    /// The distance between the bounding boxes of segment a–b and of the obstacle, m: a lower
    /// bound of the segment's distance to it (0 when the boxes overlap), cheap enough to skip
    /// most segments before the exact geometry.
    pub fn bounding_distance(&self, a: &Point3<f64>, b: &Point3<f64>) -> f64 {
        let (lo, hi) = match self {
            Obstacle::Box { min, max, .. } => (*min, *max),
            Obstacle::Sphere { center, radius, .. } => (center.map(|c| c - radius), center.map(|c| c + radius)),
        };
        let gap = |i: usize| (lo[i] - a[i].max(b[i])).max(a[i].min(b[i]) - hi[i]).max(0.0);
        (gap(0).powi(2) + gap(1).powi(2) + gap(2).powi(2)).sqrt()
    }

    /// How deep the segment a–b reaches into the obstacle, m (0 when it stays outside): the
    /// collision check's question, cheaper than the distance when the segment is clear.
    pub fn segment_penetration(&self, a: &Point3<f64>, b: &Point3<f64>) -> f64 {
        match self {
            Obstacle::Sphere { .. } => (-self.segment_distance(a, b)).max(0.0),
            Obstacle::Box { min, max, .. } => box_penetration(min, max, a, b).unwrap_or(0.0),
        }
    }

    /// The obstacle's name, or its shape when it has none.
    pub fn label(&self) -> &str {
        match self {
            Obstacle::Box { name, .. } | Obstacle::Sphere { name, .. } if !name.is_empty() => name,
            Obstacle::Box { .. } => "box",
            Obstacle::Sphere { .. } => "sphere",
        }
    }
}

/// The distance between segment a–b and the box [min, max], for a segment that does not enter
/// it. Its square is Σ over axes of the excess outside the box's slab, squared: piecewise
/// quadratic in the segment parameter, with pieces between the parameters at which the segment
/// crosses a face plane, so the minimum is a piece's vertex or one of its ends.
fn box_distance(min: &[f64; 3], max: &[f64; 3], a: &Point3<f64>, b: &Point3<f64>) -> f64 {
    let d = b - a;
    // The ends and at most 6 face-plane crossings: no allocation.
    let mut cuts = [0.0f64; 8];
    cuts[1] = 1.0;
    let mut count = 2;
    for i in 0..3 {
        if d[i].abs() > 1e-15 {
            for t in [(min[i] - a[i]) / d[i], (max[i] - a[i]) / d[i]] {
                if t > 0.0 && t < 1.0 {
                    cuts[count] = t;
                    count += 1;
                }
            }
        }
    }
    let cuts = &mut cuts[..count];
    cuts.sort_by(f64::total_cmp);
    let squared = |t: f64| {
        (0..3)
            .map(|i| {
                let p = a[i] + t * d[i];
                (min[i] - p).max(p - max[i]).max(0.0).powi(2)
            })
            .sum::<f64>()
    };
    let mut least = f64::INFINITY;
    for w in cuts.windows(2) {
        let (lo, hi) = (w[0], w[1]);
        let mid = 0.5 * (lo + hi);
        // On this piece each axis is below its slab, above it, or inside (no term).
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..3 {
            let p = a[i] + mid * d[i];
            let bound = if p < min[i] {
                min[i]
            } else if p > max[i] {
                max[i]
            } else {
                continue;
            };
            num -= (a[i] - bound) * d[i];
            den += d[i] * d[i];
        }
        let vertex = if den > 0.0 { (num / den).clamp(lo, hi) } else { lo };
        least = least.min(squared(lo)).min(squared(hi)).min(squared(vertex));
    }
    least.sqrt()
}

/// How deep segment a–b reaches into the box [min, max] (distance from its deepest point to
/// the nearest face), or `None` when it does not enter the box. Inside, the depth is the least of
/// the three face distances, each a tent-shaped function of the segment parameter, so its
/// maximum lies where the segment enters or leaves, at a tent's peak, or where two tents cross:
/// a handful of candidates, evaluated exactly.
fn box_penetration(min: &[f64; 3], max: &[f64; 3], a: &Point3<f64>, b: &Point3<f64>) -> Option<f64> {
    let d = b - a;
    // Slab clipping: the parameter interval inside the box.
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for i in 0..3 {
        if d[i].abs() < 1e-15 {
            if a[i] < min[i] || a[i] > max[i] {
                return None;
            }
        } else {
            let (u, v) = ((min[i] - a[i]) / d[i], (max[i] - a[i]) / d[i]);
            t0 = t0.max(u.min(v));
            t1 = t1.min(u.max(v));
        }
    }
    if t0 > t1 {
        return None;
    }
    let centre = [0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1]), 0.5 * (min[2] + max[2])];
    let half = [0.5 * (max[0] - min[0]), 0.5 * (max[1] - min[1]), 0.5 * (max[2] - min[2])];
    let depth = |t: f64| (0..3).map(|i| half[i] - (a[i] + t * d[i] - centre[i]).abs()).fold(f64::INFINITY, f64::min);
    // At most 2 ends, 3 centre crossings and 12 face-depth crossings: no allocation.
    let mut candidates = [t0; 17];
    let mut count = 2;
    candidates[1] = t1;
    let mut push = |t: f64| {
        candidates[count] = t;
        count += 1;
    };
    for i in 0..3 {
        if d[i].abs() > 1e-15 {
            push((centre[i] - a[i]) / d[i]);
        }
        for j in (i + 1)..3 {
            // half_i − s_i·(a_i + t·d_i − c_i) = half_j − s_j·(a_j + t·d_j − c_j), signs s = ±1.
            for (si, sj) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                let slope = si * d[i] - sj * d[j];
                if slope.abs() > 1e-15 {
                    let rhs = half[i] - half[j] - si * (a[i] - centre[i]) + sj * (a[j] - centre[j]);
                    push(rhs / slope);
                }
            }
        }
    }
    Some(candidates[..count].iter().copied().filter(|t| (t0..=t1).contains(t)).map(depth).fold(0.0, f64::max))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn unit_box() -> Obstacle {
        Obstacle::Box { name: String::new(), min: [-1.0; 3], max: [1.0; 3] }
    }

    #[test]
    fn box_signed_distance_is_negative_inside_and_euclidean_outside() {
        let b = unit_box();
        assert!((b.signed_distance(&Point3::origin()) + 1.0).abs() < 1e-12);
        assert!((b.signed_distance(&Point3::new(2.0, 0.0, 0.0)) - 1.0).abs() < 1e-12);
        assert!((b.signed_distance(&Point3::new(2.0, 2.0, 0.0)) - 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn a_segment_through_a_box_reaches_its_centre_depth() {
        let d = unit_box().segment_distance(&Point3::new(-3.0, 0.0, 0.0), &Point3::new(3.0, 0.0, 0.0));
        assert!((d + 1.0).abs() < 1e-9, "{d}");
        let miss = unit_box().segment_distance(&Point3::new(-3.0, 2.0, 0.0), &Point3::new(3.0, 2.0, 0.0));
        assert!((miss - 1.0).abs() < 1e-9, "{miss}");
    }

    proptest! {
        #[test]
        fn segment_distance_is_the_least_distance_of_its_points(
            a in proptest::array::uniform3(-3.0f64..3.0), b in proptest::array::uniform3(-3.0f64..3.0), sphere in any::<bool>()
        ) {
            let o = if sphere { Obstacle::Sphere { name: String::new(), center: [0.5, 0.0, -0.5], radius: 1.2 } } else { unit_box() };
            let (a, b) = (Point3::from(a), Point3::from(b));
            let sampled = (0..=2000).map(|i| o.signed_distance(&(a + (b - a) * (f64::from(i) / 2000.0)))).fold(f64::INFINITY, f64::min);
            let found = o.segment_distance(&a, &b);
            prop_assert!(found <= sampled + 1e-9, "{found} > {sampled}");
            prop_assert!(found >= sampled - 5e-3 * (b - a).norm() - 1e-9, "{found} << {sampled}");
        }
    }
}
