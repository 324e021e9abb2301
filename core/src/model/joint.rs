//! One joint of a linkage: its name, kind and limits, and the one conversion layer between SI
//! (inside) and display units (degrees for revolute joints, in scenario files and outputs).

use serde::{Deserialize, Serialize};

/// Revolute joints are shown in degrees, prismatic ones in metres.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointKind {
    /// A rotation, in rad inside and degrees outside.
    Revolute,
    /// A translation, in m everywhere.
    Prismatic,
}

/// A joint of the linkage, with limits in SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    /// Name used in scenario files and as the CSV column prefix (`swing`, `stick`).
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Lower limit (rad or m).
    pub min: f64,
    /// Upper limit (rad or m).
    pub max: f64,
}

impl Joint {
    /// A revolute joint with limits given in degrees.
    pub fn revolute_deg(name: &str, min_deg: f64, max_deg: f64) -> Self {
        Joint {
            name: name.to_string(),
            kind: JointKind::Revolute,
            min: min_deg.to_radians(),
            max: max_deg.to_radians(),
        }
    }

    /// Width of the joint range (rad or m).
    pub fn range(&self) -> f64 {
        self.max - self.min
    }

    /// `q` clamped into the joint limits.
    pub fn clamp(&self, q: f64) -> f64 {
        q.clamp(self.min, self.max)
    }

    /// The unit-box coordinate of `q`: 0 at the minimum, 1 at the maximum (proposal Sec 7.4).
    pub fn to_unit(&self, q: f64) -> f64 {
        (q - self.min) / self.range()
    }

    /// The joint value at unit-box coordinate `u`.
    pub fn from_unit(&self, u: f64) -> f64 {
        self.min + u * self.range()
    }

    /// An SI value shown in display units.
    pub fn to_display(&self, q: f64) -> f64 {
        match self.kind {
            JointKind::Revolute => q.to_degrees(),
            JointKind::Prismatic => q,
        }
    }

    /// A display-unit value (as scenario files write it) in SI.
    pub fn from_display(&self, v: f64) -> f64 {
        match self.kind {
            JointKind::Revolute => v.to_radians(),
            JointKind::Prismatic => v,
        }
    }

    /// The display unit's name, for tables and error messages.
    pub fn display_unit(&self) -> &'static str {
        match self.kind {
            JointKind::Revolute => "deg",
            JointKind::Prismatic => "m",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn unit_and_display_round_trip(u in 0.0f64..=1.0) {
            let j = Joint::revolute_deg("stick", -150.0, -30.0);
            let q = j.from_unit(u);
            prop_assert!((j.to_unit(q) - u).abs() < 1e-12);
            prop_assert!((j.from_display(j.to_display(q)) - q).abs() < 1e-12);
            prop_assert!(q >= j.min - 1e-12 && q <= j.max + 1e-12);
        }
    }
}
