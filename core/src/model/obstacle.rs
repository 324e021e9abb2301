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

impl Obstacle {
    /// Checks the shape; the message says what is allowed.
    pub fn check(&self) -> Result<(), String> {
        match self {
            Obstacle::Box { min, max, .. } => {
                if min.iter().chain(max).all(|v| v.is_finite()) && min.iter().zip(max).all(|(a, b)| a < b) {
                    Ok(())
                } else {
                    Err(format!("a box needs finite corners with min < max on every axis, got min {min:?}, max {max:?}"))
                }
            }
            Obstacle::Sphere { center, radius, .. } => {
                if center.iter().all(|v| v.is_finite()) && radius.is_finite() && *radius > 0.0 {
                    Ok(())
                } else {
                    Err(format!("a sphere needs a finite centre and a radius > 0, got {center:?}, {radius}"))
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
    /// the segment reaches that deep inside). The signed distance of a convex shape is convex
    /// along a segment, so a golden-section search finds its minimum.
    pub fn segment_distance(&self, a: &Point3<f64>, b: &Point3<f64>) -> f64 {
        if let Obstacle::Sphere { center, radius, .. } = self {
            let c = Point3::from(*center);
            let ab = b - a;
            let t = if ab.norm_squared() > 0.0 { ((c - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0) } else { 0.0 };
            return (a + ab * t - c).norm() - radius;
        }
        let f = |t: f64| self.signed_distance(&(a + (b - a) * t));
        let ratio = (5f64.sqrt() - 1.0) / 2.0;
        let (mut lo, mut hi) = (0.0, 1.0);
        let (mut x1, mut x2) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
        let (mut f1, mut f2) = (f(x1), f(x2));
        for _ in 0..60 {
            if f1 <= f2 {
                hi = x2;
                (x2, f2) = (x1, f1);
                x1 = hi - ratio * (hi - lo);
                f1 = f(x1);
            } else {
                lo = x1;
                (x1, f1) = (x2, f2);
                x2 = lo + ratio * (hi - lo);
                f2 = f(x2);
            }
        }
        f(0.0).min(f(1.0)).min(f1).min(f2)
    }

    /// The obstacle's name, or its shape when it has none.
    pub fn label(&self) -> &str {
        match self {
            Obstacle::Box { name, .. } if !name.is_empty() => name,
            Obstacle::Sphere { name, .. } if !name.is_empty() => name,
            Obstacle::Box { .. } => "box",
            Obstacle::Sphere { .. } => "sphere",
        }
    }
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
            let sampled = (0..=2000).map(|i| o.signed_distance(&(a + (b - a) * (i as f64 / 2000.0)))).fold(f64::INFINITY, f64::min);
            let found = o.segment_distance(&a, &b);
            prop_assert!(found <= sampled + 1e-9, "{found} > {sampled}");
            prop_assert!(found >= sampled - 5e-3 * (b - a).norm() - 1e-9, "{found} << {sampled}");
        }
    }
}
