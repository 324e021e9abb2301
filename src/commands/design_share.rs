//! Every value of a design study gets the best of all the study's optimized motions: each value's
//! motion is replayed at every other value, and a value keeps another's motion where that costs
//! less there. An optimizer that happened to do worse at one value than at its neighbours no
//! longer shows as a bump in the study: each row is the best motion known for its value, and the
//! rows compare designs, not optimizer runs.

use hexopt_core::HexoptError;
use hexopt_core::scenario::Override;

use super::design_study::{DesignRow, DesignSettings};

/// The scenario of the study at its value `value` (TOML text).
fn scenario_at(settings: &DesignSettings, value: &str) -> Result<hexopt_core::Scenario, HexoptError> {
    let mut overrides =
        settings.overrides.iter().map(|text| Override::parse(text)).collect::<Result<Vec<Override>, HexoptError>>()?;
    overrides.push(Override::parse(&format!("{}={value}", settings.param))?);
    crate::load_scenario_with(std::path::Path::new(&settings.scenario_path), &overrides)
}

/// Replays each row's motion at every other row's value (in row order) and keeps, for each row,
/// the motion of least cost: its figures become that motion's and `motion_from` names the value
/// it was optimized at. Motions of another dimension (a study over the knot count) are not
/// replayed. Deterministic: the sharded and unsharded studies share the same way.
pub fn share_motions(settings: &DesignSettings, rows: &mut [DesignRow]) -> Result<(), HexoptError> {
    let motions: Vec<(String, Vec<f64>)> = rows.iter().map(|r| (r.value.clone(), r.vector.clone())).collect();
    for row in rows.iter_mut() {
        let scenario = scenario_at(settings, &row.value)?;
        let mut evaluator = scenario.evaluator()?;
        let dimension = evaluator.search().dimension();
        for (value, vector) in &motions {
            if *value == row.value || vector.len() != dimension {
                continue;
            }
            let e = evaluator.evaluate(vector);
            if e.cost < row.cost {
                row.cost = e.cost;
                row.time_s = e.time_s;
                row.reached = e.reached;
                row.engine_energy_kj = e.machine.get("engine_energy_kJ").copied();
                row.fuel_g = e.machine.get("fuel_g").copied();
                row.vector.clone_from(vector);
                row.motion_from = Some(value.clone());
            }
        }
    }
    Ok(())
}
