//! The hydraulic components of the proposal's Fig. 6, each a small function of pressures and spool
//! positions: turbulent orifices (Eq. 1, regularized near zero pressure drop), open-centre valve
//! areas, the power-limited pump, and relief valves. SI units: Pa, m³/s, m².

use serde::{Deserialize, Serialize};

/// Oil and orifice constants.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Oil {
    /// Density, kg/m³ (Hopsan default).
    pub density: f64,
    /// Orifice discharge coefficient Cq (Hopsan).
    pub discharge: f64,
    /// Below this pressure drop (Pa) the orifice law turns smoothly linear.
    pub transition: f64,
}

impl Default for Oil {
    fn default() -> Self {
        Oil { density: 870.0, discharge: 0.67, transition: 1.0e4 }
    }
}

impl Oil {
    /// Turbulent orifice flow Q = Cq·A·sqrt(2Δp/ρ) (proposal Eq. 1), regularized as
    /// Q = Cq·A·sqrt(2/ρ)·Δp/(Δp² + p_t²)^¼: the square-root law far from zero, linear and smooth
    /// through it, so that a solver never meets an infinite derivative.
    pub fn orifice(&self, area: f64, dp: f64) -> f64 {
        self.discharge * area * (2.0 / self.density).sqrt() * dp
            / (dp * dp + self.transition * self.transition).powf(0.25)
    }

    /// The pressure drop that passes flow `q` through `area` (the square-root law inverted).
    pub fn pressure_drop(&self, area: f64, q: f64) -> f64 {
        if area <= 0.0 {
            return if q == 0.0 { 0.0 } else { f64::INFINITY };
        }
        let k = self.discharge * area * (2.0 / self.density).sqrt();
        q.signum() * (q / k).powi(2)
    }
}

/// One open-centre valve section: areas as functions of the spool position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ValveSection {
    /// Spool stroke each way, m (±11 mm).
    pub stroke: f64,
    /// Dead band each way, m.
    pub dead_band: f64,
    /// Meter-in area (pump → cylinder) at full stroke, m².
    pub meter_in: f64,
    /// Meter-out area (cylinder → tank) at full stroke, m².
    pub meter_out: f64,
    /// Centre bypass area at neutral, m²; closes linearly to zero at full stroke.
    pub bypass: f64,
}

impl Default for ValveSection {
    fn default() -> Self {
        ValveSection { stroke: 0.011, dead_band: 0.001, meter_in: 1.2e-4, meter_out: 0.8e-4, bypass: 2.5e-4 }
    }
}

impl ValveSection {
    /// How far the spool is open past the dead band, 0…1.
    pub fn opening(&self, spool: f64) -> f64 {
        ((spool.abs() - self.dead_band) / (self.stroke - self.dead_band)).clamp(0.0, 1.0)
    }

    /// Meter-in and meter-out areas at `spool` (the side follows the spool's sign).
    pub fn metering(&self, spool: f64) -> (f64, f64) {
        let o = self.opening(spool);
        (self.meter_in * o, self.meter_out * o)
    }

    /// Centre bypass area at `spool`.
    pub fn bypass_area(&self, spool: f64) -> f64 {
        self.bypass * (1.0 - (spool.abs() / self.stroke).min(1.0))
    }
}

/// The effective area of orifices in series (the open-centre passages): 1/A² = Σ 1/Aᵢ².
pub fn series_area(areas: impl IntoIterator<Item = f64>) -> f64 {
    let sum: f64 = areas.into_iter().map(|a| if a > 0.0 { 1.0 / (a * a) } else { f64::INFINITY }).sum();
    if sum.is_finite() { 1.0 / sum.sqrt() } else { 0.0 }
}

/// The engine and the two pumps with total-horsepower control.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PowerUnit {
    /// Engine net power, W (CAT 325: 125 kW).
    pub engine_power: f64,
    /// Overall pump efficiency.
    pub efficiency: f64,
    /// Largest flow of each pump, m³/s (CAT 320: 214.5 L/min).
    pub max_flow: f64,
    /// Flow with every spool in neutral, as a fraction of the largest (seed: 10–20%).
    pub idle_fraction: f64,
    /// Main relief pressure, Pa (34.3 MPa).
    pub relief: f64,
    /// Pressure rise over the cracking pressure at which the relief passes the full pump flow, Pa.
    pub relief_override: f64,
}

impl Default for PowerUnit {
    fn default() -> Self {
        PowerUnit {
            engine_power: 125.0e3,
            efficiency: 0.85,
            max_flow: 214.5e-3 / 60.0,
            idle_fraction: 0.15,
            relief: 34.3e6,
            relief_override: 1.0e6,
        }
    }
}

impl PowerUnit {
    /// The flow each pump's displacement asks for from the spool demand (0…1: the largest
    /// opening of its valves), before the power limit.
    pub fn demanded_flow(&self, demand: f64) -> f64 {
        self.max_flow * (self.idle_fraction + (1.0 - self.idle_fraction) * demand.clamp(0.0, 1.0))
    }

    /// Total-horsepower control: both pumps deliver the same flow, cut so that
    /// (p₁ + p₂)·Q ≤ η·P_engine.
    pub fn limited_flow(&self, demanded: f64, p1: f64, p2: f64) -> f64 {
        let p = (p1 + p2).max(1.0);
        demanded.min(self.efficiency * self.engine_power / p)
    }

    /// Flow through the main relief at pump pressure `p`: none below the cracking pressure,
    /// rising linearly to the full pump flow over the override.
    pub fn relief_flow(&self, p: f64) -> f64 {
        self.max_flow * ((p - self.relief) / self.relief_override).max(0.0)
    }

    /// Engine power drawn by both pumps at pressures p₁, p₂ and flow q, W.
    pub fn engine_load(&self, p1: f64, p2: f64, q: f64) -> f64 {
        (p1 + p2) * q / self.efficiency
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn the_orifice_is_odd_monotone_and_the_square_root_law_far_from_zero(dp in -3.0e7f64..3.0e7, area in 1e-6f64..1e-3) {
            let oil = Oil::default();
            let q = oil.orifice(area, dp);
            prop_assert!((q + oil.orifice(area, -dp)).abs() < 1e-15);
            prop_assert!(oil.orifice(area, dp + 1.0) > q);
            if dp.abs() > 1e6 {
                let law = 0.67 * area * (2.0 * dp.abs() / 870.0).sqrt() * dp.signum();
                prop_assert!((q - law).abs() < 1e-3 * law.abs());
                prop_assert!((oil.pressure_drop(area, law) - dp).abs() < 1e-9 * dp.abs());
            }
        }
    }

    #[test]
    fn valve_areas_follow_the_spool_with_a_dead_band_and_a_closing_bypass() {
        let v = ValveSection::default();
        assert_eq!(v.metering(0.0005), (0.0, 0.0));
        let (a, b) = v.metering(-0.011);
        assert!((a - v.meter_in).abs() < 1e-15 && (b - v.meter_out).abs() < 1e-15);
        assert!((v.bypass_area(0.0) - v.bypass).abs() < 1e-15 && v.bypass_area(0.011) == 0.0);
        assert!((v.bypass_area(0.0055) - v.bypass / 2.0).abs() < 1e-15);
        assert!((series_area([1.0, 1.0]) - 1.0 / 2f64.sqrt()).abs() < 1e-12 && series_area([1.0, 0.0]) == 0.0);
    }

    #[test]
    fn the_pumps_never_ask_for_more_than_the_engine_has() {
        let u = PowerUnit::default();
        for p1 in [1e6, 1e7, 2e7, 3.4e7] {
            for p2 in [0.0, 1e7, 3.4e7] {
                let q = u.limited_flow(u.max_flow, p1, p2);
                assert!(u.engine_load(p1, p2, q) <= u.engine_power * (1.0 + 1e-12));
            }
        }
        assert!((u.demanded_flow(0.0) - 0.15 * u.max_flow).abs() < 1e-15);
    }
}
