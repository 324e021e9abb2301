//! The two views of the work site every drawing uses: a side view (an elevation onto the vertical
//! plane through the swing axis and the goal) and a top view (a plan), with the obstacles and the
//! ground as filled regions.

use hexopt_core::model::Obstacle;
use nalgebra::Point3;

use super::chart::Region;

/// A projection of the world frame (m; y up) onto a drawing's plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum View {
    /// Elevation: horizontal is the distance from the swing axis along `(ux, uz)` (a unit
    /// horizontal direction), vertical is the height.
    Side {
        /// x component of the direction.
        ux: f64,
        /// z component of the direction.
        uz: f64,
    },
    /// Plan seen from above: horizontal is x (forward at zero swing), vertical is −z (left).
    Top,
}

impl View {
    /// The side view looking across the horizontal direction from the swing axis to `p` (along x
    /// when `p` is on the axis).
    pub fn side_towards(p: &Point3<f64>) -> View {
        let norm = p.x.hypot(p.z);
        if norm < 1e-9 { View::Side { ux: 1.0, uz: 0.0 } } else { View::Side { ux: p.x / norm, uz: p.z / norm } }
    }

    /// The drawing coordinates of `p`.
    pub fn project(&self, p: &Point3<f64>) -> (f64, f64) {
        match *self {
            View::Side { ux, uz } => (p.x * ux + p.z * uz, p.y),
            View::Top => (p.x, -p.z),
        }
    }

    /// The axis labels.
    pub fn labels(&self) -> (&'static str, &'static str) {
        match self {
            View::Side { .. } => ("distance from the swing axis towards the goal (m)", "height (m)"),
            View::Top => ("forward, x (m)", "left, -z (m)"),
        }
    }

    /// The outline of `obstacle` in this view (`color` from 1): a box's is the rectangle its
    /// corners span, a sphere's a circle.
    pub fn obstacle(&self, obstacle: &Obstacle, color: usize) -> Region {
        let (label, outline) = match obstacle {
            Obstacle::Box { name, min, max } => {
                let corners = (0..8).map(|i| {
                    Point3::new(
                        if i & 1 == 0 { min[0] } else { max[0] },
                        if i & 2 == 0 { min[1] } else { max[1] },
                        if i & 4 == 0 { min[2] } else { max[2] },
                    )
                });
                let (mut x0, mut x1, mut y0, mut y1) =
                    (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
                for (x, y) in corners.map(|c| self.project(&c)) {
                    (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
                }
                (name, vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
            }
            Obstacle::Sphere { name, center, radius } => {
                let (cx, cy) = self.project(&Point3::from(*center));
                let outline = (0..48)
                    .map(|i| f64::from(i) * std::f64::consts::TAU / 48.0)
                    .map(|a| (cx + radius * a.cos(), cy + radius * a.sin()))
                    .collect();
                (name, outline)
            }
        };
        let label = if label.is_empty() { "obstacle".to_string() } else { label.clone() };
        Region { label, outline, color }
    }

    /// The ground below grade (y = 0) across `x0..x1` in a side view; nothing in a plan.
    pub fn ground(&self, x0: f64, x1: f64, depth: f64) -> Option<Region> {
        match self {
            View::Side { .. } => Some(Region {
                label: "ground".into(),
                outline: vec![(x0, -depth), (x1, -depth), (x1, 0.0), (x0, 0.0)],
                color: 0,
            }),
            View::Top => None,
        }
    }
}

/// The ground of a side view spanning `points`, a metre beyond.
pub fn ground_under(view: View, points: impl Iterator<Item = (f64, f64)>) -> Option<Region> {
    let (mut x0, mut x1, mut y0) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    for (x, y) in points {
        (x0, x1, y0) = (x0.min(x), x1.max(x), y0.min(y));
    }
    if !x0.is_finite() {
        return None;
    }
    view.ground(x0 - 1.0, x1 + 1.0, (0.5 - y0).max(0.5))
}

/// `region` with its outline clamped into the rectangle `(x0, y0)–(x1, y1)` (exact for the
/// rectangles of boxes and the ground, close for circles); `None` when it lies wholly outside.
pub fn clip(region: Region, (x0, y0): (f64, f64), (x1, y1): (f64, f64)) -> Option<Region> {
    let outside = region.outline.iter().all(|p| p.0 < x0)
        || region.outline.iter().all(|p| p.0 > x1)
        || region.outline.iter().all(|p| p.1 < y0)
        || region.outline.iter().all(|p| p.1 > y1);
    if outside {
        return None;
    }
    let outline = region.outline.iter().map(|&(x, y)| (x.clamp(x0, x1), y.clamp(y0, y1))).collect();
    Some(Region { outline, ..region })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// A point inside a box projects inside the box's outline in both views.
        #[test]
        fn a_box_outline_holds_its_points(
            min in prop::array::uniform3(-10.0f64..10.0), size in prop::array::uniform3(0.1f64..5.0),
            f in prop::array::uniform3(0.0f64..1.0), angle in 0.0f64..std::f64::consts::TAU,
        ) {
            let max = [min[0] + size[0], min[1] + size[1], min[2] + size[2]];
            let inside = Point3::new(min[0] + f[0] * size[0], min[1] + f[1] * size[1], min[2] + f[2] * size[2]);
            let obstacle = Obstacle::Box { name: "b".into(), min, max };
            for view in [View::Side { ux: angle.cos(), uz: angle.sin() }, View::Top] {
                let outline = view.obstacle(&obstacle, 0).outline;
                let (x, y) = view.project(&inside);
                let (lo, hi) = (outline[0], outline[2]);
                prop_assert!(x >= lo.0 - 1e-9 && x <= hi.0 + 1e-9 && y >= lo.1 - 1e-9 && y <= hi.1 + 1e-9);
            }
        }
    }

    #[test]
    fn the_side_view_measures_along_the_goal_direction() {
        let goal = Point3::new(0.0, 2.0, -7.0);
        let view = View::side_towards(&goal);
        let (x, y) = view.project(&goal);
        assert!((x - 7.0).abs() < 1e-12 && (y - 2.0).abs() < 1e-12);
        assert_eq!(View::Top.project(&goal), (0.0, 7.0));
    }
}
