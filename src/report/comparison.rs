//! A comparison report's summary: what was replayed through what, how far the model's tip strayed
//! from the reference's, and each joint's share of it.

use std::fmt::Write;

use super::page::escape;

/// What `hexopt compare` measured for one model, as its report shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct ComparisonSummary {
    /// The command file replayed (its file name).
    pub commands: String,
    /// The reference's actuator, as given (inline TOML).
    pub reference: String,
    /// The model's actuator, as given (inline TOML), or the scenario's own.
    pub model: String,
    /// Mean tip error, m.
    pub mean_error: f64,
    /// Worst tip error, m.
    pub worst_error: f64,
    /// Mean tip error over the mean distance from the boom foot.
    pub mean_relative: f64,
    /// The worst over the samples of the tip error over that sample's distance from the boom foot.
    pub worst_relative: f64,
    /// Each joint's share of the tip error, in the joints' order.
    pub joints: Vec<JointShare>,
}

/// One joint's share of the tip error: its own error mapped to the tip through the reference's
/// Jacobian.
#[derive(Debug, Clone, PartialEq)]
pub struct JointShare {
    /// The joint's name.
    pub joint: String,
    /// Its mean share, m.
    pub mean: f64,
    /// Its worst share, m.
    pub worst: f64,
}

impl ComparisonSummary {
    /// Joint `joint`'s mean share of the tip error, m, if the comparison has that joint.
    pub fn mean_share(&self, joint: &str) -> Option<f64> {
        self.joints.iter().find(|s| s.joint == joint).map(|s| s.mean)
    }

    /// The summary as HTML: a line naming the replay and its figures, and a table of the tip
    /// error and each joint's share (`#comparison`, a row a quantity).
    pub fn html(&self) -> String {
        let mut html = String::new();
        let _ = write!(
            html,
            "<p class=\"run\"><code>{}</code> replayed open loop through the reference (<code>{}</code>) and the \
             model (<code>{}</code>): the model's tip strays {:.3} m on average, {:.1}% of the mean distance from the \
             boom foot, and {:.3} m at worst.</p>",
            escape(&self.commands),
            escape(&self.reference),
            escape(&self.model),
            self.mean_error,
            100.0 * self.mean_relative,
            self.worst_error,
        );
        html.push_str("<table id=\"comparison\"><thead><tr><th>tip error</th><th>mean (m)</th><th>worst (m)</th></tr></thead><tbody>");
        let _ = write!(
            html,
            "<tr data-share=\"tip\"><td>total</td><td class=\"mean\">{:.3}</td><td class=\"worst\">{:.3}</td></tr>",
            self.mean_error, self.worst_error
        );
        for share in &self.joints {
            let _ = write!(
                html,
                "<tr data-share=\"{0}\"><td>the {0}'s share</td><td class=\"mean\">{1:.3}</td><td class=\"worst\">{2:.3}</td></tr>",
                escape(&share.joint),
                share.mean,
                share.worst
            );
        }
        let _ = write!(
            html,
            "</tbody></table><p class=\"gain\">Relative to the tip's distance from the boom foot: {:.1}% on average, \
             {:.1}% at worst (the worst sample's error over its own distance).</p>",
            100.0 * self.mean_relative,
            100.0 * self.worst_relative
        );
        html
    }
}
