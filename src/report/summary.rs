//! The report's summary: the run's figures and a table of the motions it compares.

use std::collections::BTreeSet;
use std::fmt::Write;

use hexopt_core::Evaluation;
use hexopt_core::run::RunResult;

use super::page::escape;
use super::scene::{evaluation_of, title};

/// The motions of `result` in the report's order, by name.
fn motions(result: &RunResult) -> Vec<(&'static str, &Evaluation)> {
    ["best", "initial", "direct", "operator"]
        .into_iter()
        .filter_map(|name| Some((name, evaluation_of(result, name)?)))
        .collect()
}

fn cell(value: Option<f64>, decimals: usize) -> String {
    value.map_or_else(|| "–".to_string(), |v| format!("{v:.decimals$}"))
}

/// The run line, the motions table and how much sooner the optimized motion reaches the goal than
/// each other, as HTML.
pub fn summary_html(result: &RunResult) -> String {
    let mut html = String::new();
    let _ = write!(
        html,
        "<p class=\"run\">{} with seed {}: {} evaluations of {} in {:.2} s ({}), {} failed.</p>",
        escape(&result.optimizer),
        result.seed,
        result.evaluations,
        result.budget,
        result.wall_s,
        escape(&result.termination.to_string()),
        result.failed_evaluations
    );
    let motions = motions(result);
    html.push_str(&motions_table(&motions));
    for (name, other) in motions.iter().skip(1) {
        if other.reached && result.best.reached {
            let gain = 100.0 * (1.0 - result.best.time_s / other.time_s);
            let word = if gain >= 0.0 { "sooner" } else { "later" };
            let _ = write!(
                html,
                "<p class=\"gain\">The optimized motion reaches the goal {:.1}% {word} than the {} motion.</p>",
                gain.abs(),
                title(name)
            );
        }
    }
    html
}

/// The table of `motions` (each a name and its evaluation): time to goal, cost, engine energy,
/// fuel, peak pressures, every cost term and the first contact, as HTML (`#summary`, a row a
/// motion).
pub fn motions_table(motions: &[(&str, &Evaluation)]) -> String {
    let mut html = String::new();
    let pressures: BTreeSet<&String> =
        motions.iter().flat_map(|(_, e)| e.machine.keys()).filter(|k| k.starts_with("peak_")).collect();
    let terms: BTreeSet<&String> = motions.iter().flat_map(|(_, e)| e.terms.keys()).collect();
    html.push_str("<table id=\"summary\"><thead><tr><th>motion</th><th>time to goal (s)</th><th>cost</th>");
    html.push_str("<th>engine energy (kJ)</th><th>fuel (g)</th>");
    for name in &pressures {
        let _ = write!(html, "<th>{}</th>", escape(&name.replace('_', " ")));
    }
    for name in &terms {
        let _ = write!(html, "<th>term: {}</th>", escape(name));
    }
    html.push_str("<th>contact</th></tr></thead><tbody>");
    for (name, e) in motions {
        let time = if e.reached { format!("{:.3}", e.time_s) } else { "not reached".to_string() };
        let _ = write!(
            html,
            "<tr data-motion=\"{name}\"><td>{}</td><td class=\"time\">{time}</td><td>{:.4}</td><td>{}</td><td>{}</td>",
            title(name),
            e.cost,
            cell(e.machine.get("engine_energy_kJ").copied(), 0),
            cell(e.machine.get("fuel_g").copied(), 0),
        );
        for key in &pressures {
            let _ = write!(html, "<td>{}</td>", cell(e.machine.get(*key).copied(), 1));
        }
        for key in &terms {
            let _ = write!(html, "<td>{}</td>", cell(e.terms.get(*key).copied(), 4));
        }
        let contact = e.collision.as_ref().map_or_else(
            || "none".to_string(),
            |c| format!("{} at {:.2} s, {:.2} m deep", escape(&c.obstacle), c.t, c.depth),
        );
        let _ = write!(html, "<td>{contact}</td></tr>");
    }
    html.push_str("</tbody></table>");
    html
}
