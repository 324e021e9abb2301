//! What the machine's power goes through over one motion: pump pressures, pump flows and engine
//! power, from the actuator model's channels (the hydraulic model reports all three).

use std::path::Path;

use hexopt_core::{HexoptError, Rollout};

use super::chart::{Panel, Series, Style, draw_panel, write_svg};

/// A panel of every extra channel whose name ends in `suffix`.
struct Group {
    suffix: &'static str,
    title: &'static str,
    y_label: &'static str,
}

const GROUPS: [Group; 3] = [
    Group { suffix: "_MPa", title: "pressures", y_label: "pressure (MPa)" },
    Group { suffix: "_Lmin", title: "flows", y_label: "flow (L/min)" },
    Group { suffix: "_kW", title: "power", y_label: "power (kW)" },
];

/// Writes `path` for `rollout` (titled with `label`) when the actuator model reports engine power
/// or channels in MPa, L/min or kW; returns whether it wrote it.
pub fn plot_machine(path: &Path, rollout: &Rollout, label: &str) -> Result<bool, HexoptError> {
    let channels = rollout.extra_names.len();
    let column = |c: usize| -> Vec<(f64, f64)> {
        rollout.t.iter().enumerate().map(|(k, &t)| (t, rollout.extras[k * channels + c])).collect()
    };
    let mut panels: Vec<(String, &str, Vec<Series>)> = Vec::new();
    for group in &GROUPS {
        let mut series: Vec<Series> = rollout
            .extra_names
            .iter()
            .enumerate()
            .filter(|(_, name)| name.ends_with(group.suffix))
            .map(|(c, name)| Series {
                label: name.trim_end_matches(group.suffix).replace('_', " "),
                points: column(c),
                color: c,
                style: Style::Solid,
            })
            .collect();
        if group.suffix == "_kW" && rollout.channels.power {
            series.insert(
                0,
                Series {
                    label: "engine power".into(),
                    points: rollout.t.iter().copied().zip(rollout.power.iter().map(|w| w / 1000.0)).collect(),
                    color: 4,
                    style: Style::Solid,
                },
            );
        }
        if !series.is_empty() {
            panels.push((format!("{label}: {}", group.title), group.y_label, series));
        }
    }
    if panels.is_empty() {
        return Ok(false);
    }
    write_svg(path, (600 * panels.len() as u32, 460), |root| {
        let areas = root.split_evenly((1, panels.len()));
        for (area, (title, y_label, series)) in areas.iter().zip(&panels) {
            draw_panel(area, &Panel::new(title, "time (s)", y_label), series, path)?;
        }
        Ok(())
    })?;
    Ok(true)
}
