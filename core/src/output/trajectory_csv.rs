//! Trajectory CSV files (the book's output reference): `t`, then per joint `<joint>`, `<joint>_vel`,
//! `<joint>_cmd`, where the command is not the target its own column (`<joint>_spool`, mm) and `<joint>_force`, then
//! `tip_x`, `tip_y`, `tip_z` (m). Angles in degrees.

use std::fmt::Write as _;

use crate::model::Joint;
use crate::simulate::Rollout;
use crate::traits::CommandKind;

/// The CSV text of a rollout (its tip path must have been computed).
pub fn trajectory_csv(rollout: &Rollout, joints: &[Joint], command: CommandKind) -> String {
    let column = command.column();
    let mut header = vec!["t".to_string()];
    for j in joints {
        header.push(j.name.clone());
        header.push(format!("{}_vel", j.name));
        header.push(format!("{}_cmd", j.name));
        if let Some(c) = column {
            header.push(format!("{}_{}", j.name, c.suffix));
        }
        if rollout.channels.force {
            header.push(format!("{}_force", j.name));
        }
    }
    header.extend(["tip_x", "tip_y", "tip_z"].map(String::from));
    if rollout.channels.power {
        header.push("engine_power_kW".into());
    }
    header.extend(rollout.extra_names.iter().cloned());
    // A multi-segment task's rollout says which segment each sample is in.
    let segmented = rollout.segment.iter().any(|&s| s > 0);
    if segmented {
        header.push("segment".into());
    }
    // A rollout whose bucket empties says when it held its payload, so that replaying the file
    // drops and picks up the load where the rollout did.
    let dumps = rollout.loaded.iter().any(|&l| !l);
    if dumps {
        header.push("loaded".into());
    }
    let mut out = header.join(",");
    out.push('\n');
    let n = joints.len();
    for k in 0..rollout.len() {
        let _ = write!(out, "{:.4}", rollout.t[k]);
        for (i, j) in joints.iter().enumerate() {
            let at = k * n + i;
            let _ = write!(
                out,
                ",{:.6},{:.6},{:.6}",
                j.to_display(rollout.q[at]),
                j.to_display(rollout.qd[at]),
                j.to_display(rollout.target[at])
            );
            if let Some(c) = column {
                let _ = write!(out, ",{:.4}", rollout.command[at] * c.scale);
            }
            if rollout.channels.force {
                let _ = write!(out, ",{:.3}", rollout.force[at]);
            }
        }
        let tip = rollout.tip.get(k).map_or([f64::NAN; 3], |p| [p.x, p.y, p.z]);
        let _ = write!(out, ",{:.6},{:.6},{:.6}", tip[0], tip[1], tip[2]);
        if rollout.channels.power {
            let _ = write!(out, ",{:.3}", rollout.power[k] / 1000.0);
        }
        let m = rollout.extra_names.len();
        for v in &rollout.extras[k * m..(k + 1) * m] {
            let _ = write!(out, ",{v:.5}");
        }
        if segmented {
            let _ = write!(out, ",{}", rollout.segment[k]);
        }
        if dumps {
            let _ = write!(out, ",{}", u8::from(rollout.loaded[k]));
        }
        out.push('\n');
    }
    out
}
