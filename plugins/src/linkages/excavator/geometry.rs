//! The cylinder map x = C(θ) and ∂C/∂θ (proposal Eq. 5) of the boom, stick and bucket cylinders,
//! from their pin positions, in the plane of the arm; the bucket through its four-bar linkage.

use super::sin_cos;

/// A 2-D vector in the arm's plane (forward, up).
pub type V2 = [f64; 2];

/// `[x, y]` turned by the angle whose (sin, cos) is given.
fn rotate([x, y]: V2, (s, c): (f64, f64)) -> V2 {
    [x * c - y * s, x * s + y * c]
}

fn perp([x, y]: V2) -> V2 {
    [-y, x]
}

fn sub(a: V2, b: V2) -> V2 {
    [a[0] - b[0], a[1] - b[1]]
}

fn add(a: V2, b: V2) -> V2 {
    [a[0] + b[0], a[1] + b[1]]
}

fn dot(a: V2, b: V2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn norm(a: V2) -> f64 {
    dot(a, a).sqrt()
}

/// A cylinder between a pin on the parent body and a pin on the child body, which turns about
/// the joint at `joint` (parent coordinates) by θ.
#[derive(Debug, Clone, PartialEq)]
pub struct JointCylinder {
    /// The base pin, parent coordinates, m.
    pub base: V2,
    /// The joint, parent coordinates, m.
    pub joint: V2,
    /// The rod pin, child coordinates relative to the joint, m.
    pub rod: V2,
}

impl JointCylinder {
    /// Pin-to-pin length and its derivative with respect to θ.
    pub fn length(&self, theta: f64) -> (f64, f64) {
        self.length_turned(sin_cos(theta))
    }

    /// [`JointCylinder::length`] at the θ whose (sin, cos) is `turn`.
    pub fn length_turned(&self, turn: (f64, f64)) -> (f64, f64) {
        let arm = rotate(self.rod, turn);
        let d = sub(add(self.joint, arm), self.base);
        let l = norm(d);
        (l, dot(d, perp(arm)) / l)
    }
}

/// The bucket cylinder and four-bar: the cylinder from `base` (stick) to the middle pin P of two
/// links, one from `link_pin` on the stick (length `link1`), one to `bucket_pin` on the bucket
/// (length `link2`). All in stick coordinates, relative to the stick pivot.
#[derive(Debug, Clone, PartialEq)]
pub struct BucketLinkage {
    /// Bucket cylinder base on the stick, m.
    pub base: V2,
    /// The stick's link pin, m.
    pub link_pin: V2,
    /// The bucket pivot, m (the stick's length along its axis).
    pub pivot: V2,
    /// The bucket's link pin, bucket coordinates relative to the pivot, m.
    pub bucket_pin: V2,
    /// Length of the link from the stick's pin to P, m.
    pub link1: f64,
    /// Length of the link from the bucket's pin to P, m.
    pub link2: f64,
}

impl BucketLinkage {
    /// The middle pin P at bucket angle θ3 (the branch on the cylinder's side of the links),
    /// or `None` where the links cannot close.
    pub fn middle_pin(&self, theta: f64) -> Option<V2> {
        self.middle_pin_at(add(self.pivot, rotate(self.bucket_pin, sin_cos(theta))))
    }

    /// The middle pin P with the bucket's link pin at `b` (stick coordinates).
    fn middle_pin_at(&self, b: V2) -> Option<V2> {
        let d = sub(b, self.link_pin);
        let dist = norm(d);
        if dist > self.link1 + self.link2 || dist < (self.link1 - self.link2).abs() || dist == 0.0 {
            return None;
        }
        let along = (self.link1 * self.link1 - self.link2 * self.link2 + dist * dist) / (2.0 * dist);
        let h = (self.link1 * self.link1 - along * along).max(0.0).sqrt();
        let unit = [d[0] / dist, d[1] / dist];
        let foot = add(self.link_pin, [unit[0] * along, unit[1] * along]);
        let n = perp(unit);
        let candidates = [add(foot, [n[0] * h, n[1] * h]), sub(foot, [n[0] * h, n[1] * h])];
        // The branch on the same side of the link line as the cylinder's base.
        let side = |p: V2| dot(sub(p, self.link_pin), n).signum() == dot(sub(self.base, self.link_pin), n).signum();
        Some(if side(candidates[0]) { candidates[0] } else { candidates[1] })
    }

    /// Cylinder length and its derivative with respect to θ3, or `None` where the links
    /// cannot close or are at a dead point.
    pub fn length(&self, theta: f64) -> Option<(f64, f64)> {
        self.length_turned(sin_cos(theta))
    }

    /// [`BucketLinkage::length`] at the θ3 whose (sin, cos) is `turn`.
    pub fn length_turned(&self, turn: (f64, f64)) -> Option<(f64, f64)> {
        let arm = rotate(self.bucket_pin, turn);
        let b = add(self.pivot, arm);
        let p = self.middle_pin_at(b)?;
        let b_dot = perp(arm);
        // P stays on the circle about the link pin: Ṗ = s·perp(P − link pin), with s from the
        // second link's constraint (P − B)·(Ṗ − Ḃ) = 0.
        let (pa, pb) = (sub(p, self.link_pin), sub(p, b));
        let denom = dot(pb, perp(pa));
        if denom.abs() < 1e-12 {
            return None;
        }
        let s = dot(pb, b_dot) / denom;
        let p_dot = [s * perp(pa)[0], s * perp(pa)[1]];
        let d = sub(p, self.base);
        let l = norm(d);
        Some((l, dot(d, p_dot) / l))
    }
}

/// The joint range in [lo, hi] over which `length` runs from `a` (the cylinder closed) to `b`
/// (fully extended): of all the angles where it takes those values (found by scanning and
/// bisection), the nearest pair; `None` unless both occur.
pub fn stroke_range(length: impl Fn(f64) -> Option<f64>, lo: f64, hi: f64, a: f64, b: f64) -> Option<[f64; 2]> {
    let roots = |target: f64| -> Vec<f64> {
        let n = 3600;
        let at = |i: usize| lo + (hi - lo) * i as f64 / n as f64;
        (0..n)
            .filter_map(|i| {
                let (x0, x1) = (at(i), at(i + 1));
                let (f0, f1) = (length(x0)? - target, length(x1)? - target);
                if f0 != 0.0 && f0.signum() == f1.signum() {
                    return None;
                }
                let (mut l, mut r, mut fl) = (x0, x1, f0);
                for _ in 0..60 {
                    let m = 0.5 * (l + r);
                    let fm = length(m)? - target;
                    if fm.signum() == fl.signum() {
                        (l, fl) = (m, fm);
                    } else {
                        r = m;
                    }
                }
                Some(0.5 * (l + r))
            })
            .collect()
    };
    let (closed, open) = (roots(a), roots(b));
    closed
        .iter()
        .flat_map(|x| open.iter().map(move |y| [x.min(*y), x.max(*y)]))
        .min_by(|p, q| (p[1] - p[0]).total_cmp(&(q[1] - q[0])))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn boom() -> JointCylinder {
        JointCylinder { base: [0.819, -0.725], joint: [0.0, 0.0], rod: [2.85, 1.18] }
    }

    #[test]
    fn the_boom_and_stick_cylinders_match_the_data_sheet() {
        let (l, d) = boom().length(50f64.to_radians());
        assert!((l - 3.668).abs() < 1e-3 && (d - 0.840).abs() < 1e-3, "{l} {d}");
        let stick = JointCylinder { base: [4.22, 1.33], joint: [7.11, 0.0], rod: [-0.920, 0.217] };
        let (l, d) = stick.length((-80f64).to_radians());
        assert!((l - 2.969).abs() < 1e-3 && (d + 0.943).abs() < 1e-3, "{l} {d}");
    }

    proptest! {
        #[test]
        fn length_derivatives_match_finite_differences(theta in -2.5f64..0.5) {
            let h = 1e-6;
            let (_, d) = boom().length(theta);
            let fd = (boom().length(theta + h).0 - boom().length(theta - h).0) / (2.0 * h);
            prop_assert!((d - fd).abs() < 1e-6);
            let linkage = BucketLinkage {
                base: [0.49, 0.96], link_pin: [2.97, 0.13], pivot: [3.654, 0.0], bucket_pin: [0.52, 0.07],
                link1: 0.62f64.hypot(0.36), link2: 0.67f64.hypot(0.07),
            };
            if let (Some((_, d)), Some((a, _)), Some((b, _))) = (linkage.length(theta), linkage.length(theta + h), linkage.length(theta - h)) {
                prop_assert!((d - (a - b) / (2.0 * h)).abs() < 1e-5, "{d} vs {}", (a - b) / (2.0 * h));
            }
        }
    }
}
