//! `replay`: drives the machine open loop with a recorded spool sequence, as an operator at the
//! joysticks did in the proposal's Test #3. The command file is a CSV in hexopt's trajectory
//! columns: `t` (s) and `<joint>_spool` (mm) for every joint (other columns are ignored), so a
//! rollout's own `trajectory.csv` replays as it is. Each row's spools are held until the next
//! row's time; after the last row every spool is neutral (the levers released). An optional
//! `loaded` column (1 or 0, held the same way) says whether the bucket holds the linkage's
//! payload, so that a loading cycle's load leaves at its dump and returns at the next dig; without
//! it the task's segments say (a plain task: loaded throughout).

use hexopt_core::MachineState;
use hexopt_core::error::BuildError;
use hexopt_core::traits::{BuildContext, CommandKind, Controller, ControllerConfig};
use serde::{Deserialize, Serialize};

/// Configuration of the replay.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReplayConfig {
    /// The command file, relative to the scenario file's folder (or absolute).
    pub commands: String,
    /// Full spool stroke, mm.
    #[serde(default = "default_stroke")]
    pub stroke: f64,
}

fn default_stroke() -> f64 {
    11.0
}

hexopt_core::plugin! {
    name: "replay",
    summary: "Replays a recorded spool sequence open loop (`t` and `<joint>_spool` columns, mm; optionally `loaded`, 1 or 0)",
    example: r#"type = "replay"
commands = "commands/swing_stick.csv"   # path, relative to the scenario file; a `loaded` column (1/0) drops and picks up the payload
stroke = 11.0               # mm: recorded spools must lie within it
"#,
    impl ControllerConfig for ReplayConfig {
        fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn Controller>, BuildError> {
            BuildError::check_range("stroke", self.stroke, 0.1, 100.0)?;
            let path = ctx.scenario_dir.join(&self.commands);
            let text = std::fs::read_to_string(&path)
                .map_err(|e| BuildError::new("commands", format!("cannot read {}: {e}", path.display())))?;
            let names: Vec<&str> = ctx.linkage.joints().iter().map(|j| j.name.as_str()).collect();
            let rows = parse(&text, &names, self.stroke * 1e-3)
                .map_err(|m| BuildError::new("commands", format!("{}: {m}", path.display())))?;
            Ok(Box::new(Replay { rows, joints: names.len(), next: 0 }))
        }
    }
}

/// A command file's rows.
#[derive(Debug)]
struct Commands {
    /// Times, s.
    times: Vec<f64>,
    /// Spools, m, row-major.
    spools: Vec<f64>,
    /// Whether the bucket holds the payload, row by row, where the file has a `loaded` column.
    loaded: Option<Vec<bool>>,
}

/// The rows of a command file.
fn parse(text: &str, joints: &[&str], stroke: f64) -> Result<Commands, String> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or("the file is empty: it needs a header row")?;
    let columns: Vec<&str> = header.split(',').map(str::trim).collect();
    let find = |name: &str| {
        columns.iter().position(|c| *c == name).ok_or_else(|| {
            format!("no `{name}` column; a command file has `t` and `<joint>_spool` (mm) for {}", joints.join(", "))
        })
    };
    let t_column = find("t")?;
    let spool_columns: Vec<usize> = joints.iter().map(|j| find(&format!("{j}_spool"))).collect::<Result<_, _>>()?;
    let loaded_column = columns.iter().position(|c| *c == "loaded");
    let (mut times, mut spools, mut loaded) = (Vec::new(), Vec::new(), Vec::new());
    for (n, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let number = |c: usize| -> Result<f64, String> {
            let field = fields
                .get(c)
                .ok_or_else(|| format!("line {}: has {} fields, the header {}", n + 1, fields.len(), columns.len()))?;
            field
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("line {}: `{field}` is not a finite number", n + 1))
        };
        let t = number(t_column)?;
        if t < 0.0 || times.last().is_some_and(|&last| t <= last) {
            return Err(format!("line {}: t = {t} s: times must start at 0 or later and increase", n + 1));
        }
        times.push(t);
        for (j, &c) in spool_columns.iter().enumerate() {
            let spool = number(c)? * 1e-3;
            if spool.abs() > stroke + 1e-12 {
                return Err(format!(
                    "line {}: {}_spool = {} mm is beyond the spool stroke, ±{} mm",
                    n + 1,
                    joints[j],
                    spool * 1e3,
                    stroke * 1e3
                ));
            }
            spools.push(spool);
        }
        if let Some(c) = loaded_column {
            // Exactly 0 or 1, as a flag is written (`1`, `1.0`).
            let value = number(c)?;
            let holds = [(1.0, true), (0.0, false)].iter().find(|(flag, _)| value.total_cmp(flag).is_eq());
            let &(_, holds) = holds.ok_or_else(|| {
                format!("line {}: loaded = {value}: must be 1 (the bucket holds the payload) or 0 (empty)", n + 1)
            })?;
            loaded.push(holds);
        }
    }
    if times.is_empty() {
        return Err("no command rows after the header".into());
    }
    Ok(Commands { times, spools, loaded: loaded_column.map(|_| loaded) })
}

/// How far past a row's time a step may fall and still be at that row, s: the steps' times are
/// sums of the step length, and a row's time is a decimal.
const AT_ROW: f64 = 1e-9;

/// The replay at run time.
pub struct Replay {
    /// The command file's rows.
    rows: Commands,
    joints: usize,
    /// The row in force at the last command.
    next: usize,
}

impl Controller for Replay {
    fn command_kind(&self) -> CommandKind {
        CommandKind::Spool
    }

    fn reset(&mut self) {
        self.next = 0;
    }

    fn command(&mut self, _target: &[f64], state: &MachineState, _dt: f64, out: &mut [f64]) {
        // The last row at or before t (a small tolerance for the steps' rounding).
        while self.next + 1 < self.rows.times.len() && self.rows.times[self.next + 1] <= state.t + AT_ROW {
            self.next += 1;
        }
        let last = *self.rows.times.last().unwrap_or(&0.0);
        let row = &self.rows.spools[self.next * self.joints..(self.next + 1) * self.joints];
        if state.t > last + AT_ROW || state.t + AT_ROW < self.rows.times[0] {
            out.fill(0.0);
        } else {
            out.copy_from_slice(row);
        }
    }

    /// The `loaded` value of the row in force at `t`: the first row's before it, the last row's
    /// after the last (the levers released, the bucket keeps what it holds).
    fn carries_payload(&self, t: f64) -> Option<bool> {
        let loaded = self.rows.loaded.as_ref()?;
        let row = self.rows.times.partition_point(|&time| time <= t + AT_ROW).saturating_sub(1);
        loaded.get(row).copied()
    }

    fn empties_bucket(&self) -> bool {
        self.rows.loaded.as_ref().is_some_and(|l| l.contains(&false))
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "the held spools are the recorded values exactly")]
mod tests {
    use super::*;

    #[test]
    fn a_command_file_is_read_by_its_columns_and_checked() {
        let text = "t,a_spool,b,b_spool\n0.0,1.0,9,-2.0\n0.5,11.0,9,0.0\n";
        let Commands { times: t, spools: s, loaded } = parse(text, &["a", "b"], 0.011).unwrap();
        assert_eq!(t, [0.0, 0.5]);
        assert_eq!(loaded, None);
        assert!((s[0] - 0.001).abs() < 1e-15 && (s[1] + 0.002).abs() < 1e-15 && (s[2] - 0.011).abs() < 1e-15);
        assert!(parse("t,a_spool\n0,1\n", &["a", "b"], 0.011).unwrap_err().contains("`b_spool`"));
        assert!(parse("t,a_spool\n0,12\n", &["a"], 0.011).unwrap_err().contains("beyond the spool stroke"));
        assert!(parse("t,a_spool\n0.5,1\n0.5,1\n", &["a"], 0.011).unwrap_err().contains("increase"));
        assert!(parse("t,a_spool\n0,nan\n", &["a"], 0.011).unwrap_err().contains("finite"));
        let Commands { loaded, .. } = parse("t,a_spool,loaded\n0,1,1\n0.5,1,0\n", &["a"], 0.011).unwrap();
        assert_eq!(loaded, Some(vec![true, false]));
        let error = parse("t,a_spool,loaded\n0,1,1\n0.5,1,0.5\n", &["a"], 0.011).unwrap_err();
        assert!(error.contains("line 3") && error.contains("must be 1") && error.contains("or 0"), "{error}");
    }

    #[test]
    fn each_row_is_held_until_the_next_and_the_levers_are_released_after_the_last() {
        let rows = parse("t,a_spool\n0,1\n0.1,2\n", &["a"], 0.011).unwrap();
        let mut replay = Replay { rows, joints: 1, next: 0 };
        let at = |r: &mut Replay, t: f64| {
            let mut out = [9.0];
            r.command(&[0.0], &MachineState { t, q: vec![0.0], qd: vec![0.0] }, 0.01, &mut out);
            out[0]
        };
        assert_eq!(at(&mut replay, 0.0), 0.001);
        assert_eq!(at(&mut replay, 0.05), 0.001);
        assert_eq!(at(&mut replay, 0.1), 0.002);
        assert_eq!(at(&mut replay, 0.2), 0.0);
        assert_eq!(replay.carries_payload(0.05), None, "without a `loaded` column the task decides");
        assert!(!replay.empties_bucket());
    }

    #[test]
    fn the_loaded_column_is_held_row_by_row_and_kept_after_the_last() {
        let text = "t,a_spool,loaded\n0.1,1,1\n0.3,1,0\n0.6,0,1\n0.8,0,0\n";
        let replay = Replay { rows: parse(text, &["a"], 0.011).unwrap(), joints: 1, next: 0 };
        let at = |t: f64| replay.carries_payload(t).unwrap();
        assert!(at(0.0) && at(0.1) && at(0.29), "loaded from the first row until the dump");
        assert!(!at(0.3) && !at(0.59), "empty from the dump's row");
        assert!(at(0.6) && at(0.79) && !at(0.8) && !at(5.0), "the last row's value holds after it");
        assert!(replay.empties_bucket());
    }
}
