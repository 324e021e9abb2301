//! `hexopt compare`: recorded spool sequences replayed open loop through a model and through a
//! reference model of the same machine (by default the dynamic hydraulics, the stand-in for a
//! testbed), and how far the model's tip strays from the reference's (the proposal's Test #3,
//! Fig. 14–19), sequence by sequence and over all of them.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use hexopt_core::output::write_text;
use hexopt_core::run::thread_pool;
use hexopt_core::scenario::Override;
use hexopt_core::{HexoptError, Rollout, Scenario};

use crate::plot::{plot_comparison, plot_joint_responses};
use crate::report::{ComparisonSummary, JointShare, write_comparison_report};

/// Options of `hexopt compare`.
#[derive(Debug, Clone)]
pub struct CompareCommand {
    /// The scenario (its machine; the actuator is replaced by each model and the reference).
    pub scenario: PathBuf,
    /// The spool sequences, each as `hexopt simulate --commands` reads it: files, or folders whose
    /// `.csv` files are taken in their names' order ([`sequences`]).
    pub commands: Vec<PathBuf>,
    /// The models' `[machine.actuator]` tables, inline TOML; none: the scenario's own. Each is
    /// measured against one replay of the reference.
    pub models: Vec<String>,
    /// The reference's `[machine.actuator]` table, inline TOML.
    pub reference: String,
    /// Output directory (default `results/<scenario name>/compare`); with several sequences, each
    /// sequence's files go into a folder of its own in it, named for its file (`loading_cycles`
    /// for `loading_cycles.csv`); with several models, each model's into its own folder in that,
    /// `model_1`, `model_2`, … in the models' order.
    pub out: Option<PathBuf>,
    /// `--set` overrides of the scenario.
    pub overrides: Vec<Override>,
    /// Threads: with two or more, the replays run side by side (the same result with any
    /// number).
    pub threads: usize,
}

/// What `hexopt compare` measured for one model over one sequence, and where it wrote it.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The tip error against the tip's distance from the boom foot, and each joint's share, as
    /// the report shows them.
    pub summary: ComparisonSummary,
    /// The directory written.
    pub dir: PathBuf,
}

/// The command files `paths` name: each file as given, each folder's `.csv` files in their names'
/// order. Fails on a folder without one, and on two files of one name (their comparisons would
/// share a folder).
pub fn sequences(paths: &[PathBuf]) -> Result<Vec<PathBuf>, HexoptError> {
    let mut files = Vec::new();
    for path in paths {
        if path.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(path)
                .map_err(|e| HexoptError::io(path, e))?
                .filter_map(|entry| entry.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && p.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv")))
                .collect();
            if found.is_empty() {
                return Err(HexoptError::Input(format!(
                    "--commands {}: the folder holds no .csv command file",
                    path.display()
                )));
            }
            found.sort();
            files.extend(found);
        } else {
            files.push(path.clone());
        }
    }
    if files.is_empty() {
        return Err(HexoptError::Input("--commands: no command file given".into()));
    }
    for (k, file) in files.iter().enumerate() {
        if let Some(other) = files[..k].iter().find(|f| f.file_stem() == file.file_stem()) {
            return Err(HexoptError::Input(format!(
                "--commands: {} and {} have the same name, and each sequence's comparison is written into a \
                 folder named for its file: rename one",
                other.display(),
                file.display()
            )));
        }
    }
    Ok(files)
}

/// Replays each of `command.commands`' sequences through the reference once and through each
/// model, and writes for each model and sequence `comparison.csv`, `joint_responses.svg`,
/// `joint_tip_errors.svg`, `tip_error.svg` and `report.html` (the two replays side by side in
/// 3-D, the figures and the plots), and `summary.csv` in the output directory (a row a sequence
/// and model). Returns one comparison a sequence and model, the sequences in their order and each
/// sequence's models in theirs.
pub fn compare(command: &CompareCommand) -> Result<Vec<Comparison>, HexoptError> {
    let files = sequences(&command.commands)?;
    // One sequence: its replays side by side. Several: the sequences side by side, each written
    // as soon as its replays are done (so that only a few are held at once, and an interrupted
    // comparison keeps the sequences it finished). Each replay is its own, so running them side
    // by side changes nothing.
    let several = files.len() > 1;
    let per_sequence: Vec<Result<(PathBuf, Vec<Comparison>), HexoptError>> = if command.threads > 1 && several {
        use rayon::prelude::*;
        thread_pool(command.threads.min(files.len()))?
            .install(|| files.par_iter().map(|f| compare_sequence(command, f, several, 1)).collect())
    } else {
        files.iter().map(|f| compare_sequence(command, f, several, command.threads)).collect()
    };
    let mut comparisons = Vec::new();
    let mut root = None;
    for sequence in per_sequence {
        let (dir, of_sequence) = sequence?;
        root.get_or_insert(dir);
        comparisons.extend(of_sequence);
    }
    if let Some(root) = &root {
        write_text(&root.join("summary.csv"), &summary_csv(&comparisons))?;
    }
    Ok(comparisons)
}

/// Replays the sequence `file` through the reference and each model of `command` (side by side on
/// `threads`) and writes each model's comparison: into the output directory, or with `several`
/// sequences into a folder in it named for the file. Returns the output directory and the
/// comparisons, in the models' order.
fn compare_sequence(
    command: &CompareCommand,
    file: &Path,
    several: bool,
    threads: usize,
) -> Result<(PathBuf, Vec<Comparison>), HexoptError> {
    let replay = |actuator: Option<&str>| -> Result<(Scenario, Rollout), HexoptError> {
        let mut overrides = super::replay_overrides(file, &command.overrides, 0.0)?;
        let parse = |s: &str| Override::parse(s).map_err(|e| HexoptError::Input(e.to_string()));
        if let Some(table) = actuator {
            overrides.push(parse(&format!("machine.actuator={table}"))?);
        }
        let scenario = crate::load_scenario_with(&command.scenario, &overrides)?;
        let mut evaluator = scenario.evaluator()?;
        let rollout = evaluator
            .rollout(None)
            .map_err(|e| {
                HexoptError::Input(format!(
                    "{}: the replay of {} failed: {e}",
                    command.scenario.display(),
                    file.display()
                ))
            })?
            .clone();
        Ok((scenario, rollout))
    };
    // The reference first, then the models (the scenario's own when none is given).
    let mut actuators: Vec<Option<&str>> = vec![Some(&command.reference)];
    if command.models.is_empty() {
        actuators.push(None);
    } else {
        actuators.extend(command.models.iter().map(|m| Some(m.as_str())));
    }
    let replays: Vec<Result<(Scenario, Rollout), HexoptError>> = if threads > 1 {
        use rayon::prelude::*;
        thread_pool(threads.min(actuators.len()))?.install(|| actuators.par_iter().map(|a| replay(*a)).collect())
    } else {
        actuators.iter().map(|a| replay(*a)).collect()
    };
    let mut replays = replays.into_iter();
    let (_, reference) = replays.next().expect("the reference's replay")?;
    let models: Vec<(Scenario, Rollout)> = replays.collect::<Result<_, _>>()?;
    // Every model's scenario is the same file, so they share its name and the default folder.
    let root = command.out.clone().unwrap_or_else(|| Path::new("results").join(models[0].0.name()).join("compare"));
    let sequence_dir = if several { root.join(file.file_stem().unwrap_or_default()) } else { root.clone() };
    let name = file.file_name().map_or_else(|| file.display().to_string(), |n| n.to_string_lossy().into_owned());
    let mut comparisons = Vec::with_capacity(models.len());
    for (k, (scenario, model)) in models.iter().enumerate() {
        let dir = if models.len() > 1 { sequence_dir.join(format!("model_{}", k + 1)) } else { sequence_dir.clone() };
        let dir = super::output_dir(Some(&dir), scenario)?;
        let labels = Labels {
            commands: &name,
            reference: &command.reference,
            model: command.models.get(k).map_or("the scenario's own actuator", String::as_str),
        };
        comparisons.push(write_comparison(&dir, scenario, model, &reference, &labels)?);
    }
    Ok((root, comparisons))
}

/// One model's figures over every sequence it replayed.
#[derive(Debug, Clone, PartialEq)]
pub struct OverSequences {
    /// The model, as its comparisons name it.
    pub model: String,
    /// The sequences replayed.
    pub sequences: usize,
    /// The mean over the sequences of each one's mean tip error over its mean distance from the
    /// boom foot.
    pub mean_relative: f64,
    /// The median of those figures (the mean of the middle two for an even count): a few
    /// sequences whose open-loop replays part early move the mean, not the median.
    pub median_relative: f64,
    /// The sequence with the least of those, and that figure.
    pub least: (String, f64),
    /// The sequence with the greatest of those, and that figure.
    pub greatest: (String, f64),
    /// The sequence with the worst sample (tip error over that sample's distance), and that figure.
    pub worst: (String, f64),
}

/// Each model's figures over the sequences of `comparisons` (as [`compare`] returns them: each
/// sequence's models in their order), in the models' order. A model is known by its place among
/// a sequence's comparisons, so that one given twice is counted as two.
pub fn over_sequences(comparisons: &[Comparison]) -> Vec<OverSequences> {
    let per_sequence = comparisons.iter().take_while(|c| c.summary.commands == comparisons[0].summary.commands).count();
    (0..per_sequence)
        .map(|k| {
            let of: Vec<&ComparisonSummary> =
                comparisons.iter().skip(k).step_by(per_sequence).map(|c| &c.summary).collect();
            // The first sequence with the least (or the greatest) figure.
            let pick = |figure: fn(&ComparisonSummary) -> f64, greatest: bool| {
                let order = |a: &&ComparisonSummary, b: &&ComparisonSummary| figure(a).total_cmp(&figure(b));
                let best =
                    if greatest { of.iter().copied().rev().max_by(order) } else { of.iter().copied().min_by(order) };
                let best = best.expect("a model has a comparison");
                (best.commands.clone(), figure(best))
            };
            OverSequences {
                model: of[0].model.clone(),
                sequences: of.len(),
                mean_relative: of.iter().map(|s| s.mean_relative).sum::<f64>() / of.len() as f64,
                median_relative: median(of.iter().map(|s| s.mean_relative).collect()),
                least: pick(|s| s.mean_relative, false),
                greatest: pick(|s| s.mean_relative, true),
                worst: pick(|s| s.worst_relative, true),
            }
        })
        .collect()
}

/// The median of `values` (not empty): the middle value, or the mean of the middle two.
fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 { values[n / 2] } else { 0.5 * (values[n / 2 - 1] + values[n / 2]) }
}

/// `summary.csv`: a row a sequence and model, with its figures and each joint's mean share.
fn summary_csv(comparisons: &[Comparison]) -> String {
    let mut csv = String::from("commands,model,mean_error_m,mean_relative,worst_error_m,worst_relative");
    if let Some(first) = comparisons.first() {
        for share in &first.summary.joints {
            let _ = write!(csv, ",{}_mean_m", share.joint);
        }
    }
    csv.push('\n');
    let quoted = |s: &str| format!("\"{}\"", s.replace('"', "\"\""));
    for c in comparisons {
        let s = &c.summary;
        let _ = write!(
            csv,
            "{},{},{:.6},{:.6},{:.6},{:.6}",
            quoted(&s.commands),
            quoted(&s.model),
            s.mean_error,
            s.mean_relative,
            s.worst_error,
            s.worst_relative
        );
        for share in &s.joints {
            let _ = write!(csv, ",{:.6}", share.mean);
        }
        csv.push('\n');
    }
    csv
}

/// What a comparison's report names: the command file and the two actuators.
struct Labels<'a> {
    commands: &'a str,
    reference: &'a str,
    model: &'a str,
}

/// Writes one model's comparison with the reference into `dir` and measures it.
fn write_comparison(
    dir: &Path,
    scenario: &Scenario,
    model: &Rollout,
    reference: &Rollout,
    labels: &Labels<'_>,
) -> Result<Comparison, HexoptError> {
    let joints = scenario.joints();
    let samples = model.len().min(reference.len());
    let mut points = Vec::new();
    let (mut total, mut reach) = (Vec::with_capacity(samples), Vec::with_capacity(samples));
    let mut contributions: Vec<(String, Vec<f64>)> = joints.iter().map(|j| (j.name.clone(), Vec::new())).collect();
    let mut csv = String::from("t");
    for j in joints {
        let _ = write!(csv, ",{0}_reference,{0}_model,{0}_tip_error", j.name);
    }
    csv.push_str(",tip_error,reach\n");
    for k in 0..samples {
        let (qm, qr) = (model.q_at(k), reference.q_at(k));
        let (tip_m, tip_r) = (scenario.linkage.tip(qm), scenario.linkage.tip(qr));
        scenario.linkage.link_points(qr, &mut points);
        // The boom foot: the second joint's pivot, the third link point.
        let foot = points.get(2).copied().unwrap_or(points[0]);
        let _ = write!(csv, "{:.4}", reference.t[k]);
        for (j, joint) in joints.iter().enumerate() {
            // The joint's error mapped to the tip through the reference's Jacobian column.
            let h = 1e-6;
            let mut ahead = qr.to_vec();
            ahead[j] += h;
            let column = (scenario.linkage.tip(&ahead) - tip_r) / h;
            let contribution = (column * (qm[j] - qr[j])).norm();
            contributions[j].1.push(contribution);
            let _ = write!(csv, ",{:.6},{:.6},{contribution:.6}", joint.to_display(qr[j]), joint.to_display(qm[j]));
        }
        let error = (tip_m - tip_r).norm();
        let distance = (tip_r - foot).norm();
        let _ = writeln!(csv, ",{error:.6},{distance:.6}");
        total.push(error);
        reach.push(distance);
    }
    write_text(&dir.join("comparison.csv"), &csv)?;
    plot_comparison(dir, &reference.t[..samples], &contributions, &total, &reach)?;
    plot_joint_responses(dir, joints, reference, model, samples)?;
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let worst = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    let summary = ComparisonSummary {
        commands: labels.commands.to_string(),
        reference: labels.reference.to_string(),
        model: labels.model.to_string(),
        mean_error: mean(&total),
        worst_error: worst(&total),
        mean_relative: mean(&total) / mean(&reach).max(1e-9),
        worst_relative: total.iter().zip(&reach).map(|(e, r)| e / r.max(1e-9)).fold(0.0, f64::max),
        joints: contributions
            .iter()
            .map(|(joint, c)| JointShare { joint: joint.clone(), mean: mean(c), worst: worst(c) })
            .collect(),
    };
    write_comparison_report(dir, scenario, reference, model, &summary)?;
    Ok(Comparison { summary, dir: dir.to_path_buf() })
}

#[cfg(test)]
mod tests {
    use super::median;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn the_median_has_as_many_values_above_it_as_below_and_ignores_their_order(
            values in proptest::collection::vec(-1.0e3f64..1.0e3, 1..40),
            rotation in 0usize..40,
        ) {
            let m = median(values.clone());
            let below = values.iter().filter(|v| **v < m).count();
            let above = values.iter().filter(|v| **v > m).count();
            prop_assert!(below <= values.len() / 2 && above <= values.len() / 2, "{m} of {values:?}");
            let mut turned = values.clone();
            turned.rotate_left(rotation % values.len());
            prop_assert_eq!(median(turned).to_bits(), m.to_bits());
            if values.len() % 2 == 1 {
                prop_assert!(values.contains(&m), "an odd count's median is one of them");
            }
        }
    }

    #[test]
    fn an_outlier_moves_the_mean_and_not_the_median() {
        for (values, expected) in
            [(vec![3.0, 1.0, 2.0], 2.0), (vec![4.0, 1.0, 3.0, 2.0], 2.5), (vec![1.0, 2.0, 3.0, 100.0, 2.5], 2.5)]
        {
            assert!((median(values.clone()) - expected).abs() < 1e-12, "{values:?}");
        }
    }
}
