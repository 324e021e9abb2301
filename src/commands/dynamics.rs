//! `hexopt dynamics`: the linkage's dynamics terms and actuator map at one state, as JSON.

use hexopt_core::{HexoptError, Scenario};
use serde::Serialize;

/// What `hexopt dynamics` prints, in SI units.
#[derive(Debug, Clone, Serialize)]
pub struct DynamicsReport {
    /// Joint names, in order.
    pub joints: Vec<String>,
    /// M(q), rows.
    pub mass_matrix: Vec<Vec<f64>>,
    /// V(q, q̇) + G(q).
    pub bias: Vec<f64>,
    /// G(q).
    pub gravity: Vec<f64>,
    /// M·q̈ + V + G.
    pub tau: Vec<f64>,
    /// x = C(θ): cylinder lengths (m); for the swing, the motor angle (rad).
    pub actuator_length: Vec<f64>,
    /// ∂C/∂θ (m/rad; for the swing, the gear ratio).
    pub actuator_dlength_dtheta: Vec<f64>,
    /// τ / ∂C/∂θ: cylinder forces (N; the boom's is the pair's total), swing motor torque (N·m).
    pub actuator_force: Vec<f64>,
    /// The tip (x, y, z), m.
    pub tip: [f64; 3],
}

/// Rates (display units per second, or per second squared) beyond any machine's: refused.
const MAX_RATE: f64 = 1.0e4;

/// Parses a comma-separated list of one number per joint, in display units, into SI; `flag`
/// names the option in errors. Positions (`--q`, `--pose`) must lie within the joint limits;
/// rates must be finite and below 10⁴ display units per second (or per second squared).
pub fn parse_joint_values(scenario: &Scenario, flag: &str, text: &str) -> Result<Vec<f64>, HexoptError> {
    let joints = scenario.joints();
    let values: Vec<f64> = text
        .split(',')
        .map(|s| {
            s.trim().parse::<f64>().map_err(|_| HexoptError::Input(format!("{flag}: `{}` is not a number", s.trim())))
        })
        .collect::<Result<_, _>>()?;
    if values.len() != joints.len() {
        let names: Vec<&str> = joints.iter().map(|j| j.name.as_str()).collect();
        return Err(HexoptError::Input(format!(
            "{flag}: expected {} values ({}), got {}",
            joints.len(),
            names.join(", "),
            values.len()
        )));
    }
    let positions = flag == "--q" || flag == "--pose";
    for (v, j) in values.iter().zip(joints) {
        let unit = j.display_unit();
        if positions {
            let (lo, hi) = (j.to_display(j.min), j.to_display(j.max));
            if !(v.is_finite() && *v >= lo - 1e-9 && *v <= hi + 1e-9) {
                return Err(HexoptError::Input(format!(
                    "{flag}: {v} {unit} for joint `{}` is outside its limits [{lo:.3}, {hi:.3}] {unit}",
                    j.name
                )));
            }
        } else if !(v.is_finite() && v.abs() <= MAX_RATE) {
            return Err(HexoptError::Input(format!(
                "{flag}: {v} for joint `{}` must be a finite number of at most {MAX_RATE} in magnitude ({unit} per second, or per second squared)",
                j.name
            )));
        }
    }
    Ok(values.iter().zip(joints).map(|(v, j)| j.from_display(*v)).collect())
}

fn joint_values(scenario: &Scenario, flag: &str, text: Option<&str>) -> Result<Vec<f64>, HexoptError> {
    match text {
        Some(text) => parse_joint_values(scenario, flag, text),
        None => Ok(vec![0.0; scenario.joints().len()]),
    }
}

/// The report at q, q̇, q̈ given in degrees (per second, per second squared).
pub fn dynamics(
    scenario: &Scenario,
    q: &str,
    qd: Option<&str>,
    qdd: Option<&str>,
) -> Result<DynamicsReport, HexoptError> {
    let (q, qd, qdd) = (
        joint_values(scenario, "--q", Some(q))?,
        joint_values(scenario, "--qd", qd)?,
        joint_values(scenario, "--qdd", qdd)?,
    );
    let linkage = scenario.linkage.as_ref();
    let no = |what: &str| {
        HexoptError::Input(format!(
            "{}: linkage `{}` has no {what}",
            scenario.path.display(),
            scenario.file.machine.linkage.name()
        ))
    };
    let d = linkage.dynamics(&q, &qd).ok_or_else(|| no("dynamics"))?;
    let n = q.len();
    let (mut length, mut dlength) = (vec![0.0; n], vec![0.0; n]);
    if !linkage.actuator_geometry(&q, &mut length, &mut dlength) {
        return Err(no("actuator map"));
    }
    let tau = &d.mass * nalgebra::DVector::from_row_slice(&qdd) + &d.bias;
    let tip = linkage.tip(&q);
    Ok(DynamicsReport {
        joints: scenario.joints().iter().map(|j| j.name.clone()).collect(),
        mass_matrix: d.mass.row_iter().map(|r| r.iter().copied().collect()).collect(),
        bias: d.bias.iter().copied().collect(),
        gravity: d.gravity.iter().copied().collect(),
        actuator_force: tau.iter().zip(&dlength).map(|(t, d)| t / d).collect(),
        tau: tau.iter().copied().collect(),
        actuator_length: length,
        actuator_dlength_dtheta: dlength,
        tip: [tip.x, tip.y, tip.z],
    })
}
