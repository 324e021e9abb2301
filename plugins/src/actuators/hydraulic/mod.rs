//! The analytic hydraulic model (seed Sec 6.1, Fig. 6–8, Eq. 1–3): an engine driving two
//! power-limited pumps, open-centre valve sections, cylinders and the swing motor. This session
//! builds its components and its steady-state mode (the quantities the seed's learned tables
//! map); the dynamic mode with pressures as states, and the actuator plugin around both, are the
//! next step.

pub mod circuit;
pub mod components;

pub use circuit::{Circuits, Drive, Function, FunctionInput, FunctionOutput, SteadyState};
pub use components::{Oil, PowerUnit, ValveSection};

/// Piston area of a bore, m².
fn area(diameter: f64) -> f64 {
    std::f64::consts::PI / 4.0 * diameter * diameter
}

/// The 25 t machine's circuits from `shared/data/excavator-25t.md`: pump 1 feeds the boom (two
/// cylinders, bore 135 mm, rod 50 mm) and the bucket (95/50 mm); pump 2 the stick (145/50 mm) and
/// the swing motor. The motor's displacement gives the CAT 320's 74 kN·m swing torque at the
/// 29.4 MPa swing relief through the assumed 106:1 gear. Valve areas are assumptions sized so
/// that a full spool passes a pump's full flow at about 1 MPa.
pub fn excavator_circuits() -> Circuits {
    let cylinder = |bore: f64, rod: f64, count: f64| Drive::Cylinder {
        cap: count * area(bore),
        annulus: count * (area(bore) - area(rod)),
    };
    let valve = ValveSection::default();
    Circuits {
        oil: Oil::default(),
        power: PowerUnit::default(),
        pumps: [
            vec![
                Function { valve, drive: cylinder(0.135, 0.05, 2.0) },
                Function { valve, drive: cylinder(0.095, 0.05, 1.0) },
            ],
            vec![
                Function { valve, drive: cylinder(0.145, 0.05, 1.0) },
                Function { valve, drive: Drive::Motor { displacement: 74.0e3 / 106.0 / 29.4e6, relief: 29.4e6 } },
            ],
        ],
    }
}

#[cfg(test)]
mod tests;
