//! The fuzzer that stays: every shipped scenario, mutated as a hostile user would (lines deleted
//! and duplicated, numbers replaced by huge, tiny, negative, NaN and infinite values, plugin names
//! swapped, the file cut short), either gives a clear error that names the file, or loads and
//! runs a short optimization to a finite, physically plausible result. Never a panic, never a
//! hang: every accepted value has a range, and each rollout a bounded number of steps.

use std::path::Path;

use hexopt::core::optimize::History;
use hexopt::core::run::{RunOptions, optimize};
use proptest::prelude::*;

use super::support::shipped_scenarios;

/// Values a number may be replaced by.
const NUMBERS: &[&str] = &["1e308", "-1e308", "1e-300", "-5", "0", "nan", "inf", "-inf", "1e9", "0.5", "-0.0", "3"];

/// Plugin names a `type` may be swapped for (some of another trait).
const TYPES: &[&str] = &[
    "simplex",
    "annealing",
    "restarts",
    "hydraulic",
    "ideal_joints",
    "first_order_two_joint",
    "joint_knots",
    "spatial_knots",
    "temporal",
    "time",
    "energy",
    "obstacle",
    "kinematic_limit",
    "excavator",
    "two_joint_arm",
    "spool_p",
    "position_target",
    "nosuch",
];

/// The text with one mutation, chosen by `kind` at a place chosen by `at`.
fn mutate(text: &str, kind: usize, at: usize, choice: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let line = at % lines.len().max(1);
    match kind {
        0 => lines.iter().enumerate().filter(|(i, _)| *i != line).map(|(_, l)| *l).collect::<Vec<_>>().join("\n"),
        1 => {
            let mut out = lines.clone();
            out.insert(line, lines[line]);
            out.join("\n")
        }
        2 => {
            // Replace the `at`-th number of the file.
            let spans: Vec<(usize, usize)> = number_spans(text);
            if spans.is_empty() {
                return text.to_string();
            }
            let (a, b) = spans[at % spans.len()];
            format!("{}{}{}", &text[..a], NUMBERS[choice % NUMBERS.len()], &text[b..])
        }
        3 => {
            let types: Vec<usize> = text.match_indices("type = \"").map(|(i, _)| i + 8).collect();
            if types.is_empty() {
                return text.to_string();
            }
            let a = types[at % types.len()];
            let b = a + text[a..].find('"').unwrap_or(0);
            format!("{}{}{}", &text[..a], TYPES[choice % TYPES.len()], &text[b..])
        }
        _ => {
            let mut cut = at % text.len().max(1);
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            text[..cut].to_string()
        }
    }
}

/// Byte spans of the numbers in values (after `=` or inside arrays), not in keys or comments.
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let code = line.split('#').next().unwrap_or("");
        if let Some(eq) = code.find('=') {
            let bytes = code.as_bytes();
            let mut i = eq + 1;
            while i < code.len() {
                let c = bytes[i] as char;
                let starts = c.is_ascii_digit() || (c == '-' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit));
                let inside_word = i > 0 && (bytes[i - 1] as char).is_ascii_alphanumeric();
                if starts && !inside_word && !code[eq..i].ends_with('"') {
                    let end = (i + 1..code.len())
                        .find(|&j| !matches!(bytes[j] as char, '0'..='9' | '.' | 'e' | 'E' | '-' | '+' | '_'))
                        .unwrap_or(code.len());
                    spans.push((offset + i, offset + end));
                    i = end;
                } else {
                    i += 1;
                }
            }
        }
        offset += line.len();
    }
    spans
}

/// Loads the mutated text and, when it loads, runs a short optimization; checks what it gives.
fn check(path: &Path, text: &str) -> Result<(), TestCaseError> {
    let fake = path.with_file_name("mutated.toml");
    let scenario = match hexopt::scenario_from_toml(text, &fake) {
        Err(e) => {
            let message = e.to_string();
            prop_assert!(message.starts_with(&fake.display().to_string()), "the error names the file: {message}");
            prop_assert!(message.len() > fake.display().to_string().len() + 10, "and says something: {message}");
            return Ok(());
        }
        Ok(s) => s,
    };
    // Every accepted scenario's rollouts are bounded; a short run keeps the test quick.
    let steps = scenario.task.horizon / scenario.file.machine.time_step;
    prop_assert!(steps <= 1e7, "{steps} steps per rollout");
    let budget = if steps > 2e5 { 0 } else { 3 };
    let r =
        optimize(&scenario, RunOptions { seed: Some(1), budget: Some(budget), threads: 1 }, &mut History::default());
    let r = match r {
        Ok(output) => output.result,
        Err(e) => {
            prop_assert!(e.to_string().contains("mutated.toml"), "{e}");
            return Ok(());
        }
    };
    prop_assert!(r.evaluations <= budget);
    for e in [&r.initial, &r.best, &r.direct] {
        // A finite cost; a time to goal inside the horizon; a failure said, not hidden.
        prop_assert!(e.cost.is_finite(), "{e:?}");
        prop_assert!(e.time_s.is_finite() && e.time_s >= 0.0 && e.time_s <= scenario.task.horizon + 1e-9, "{e:?}");
        prop_assert!(!e.reached || (e.failure.is_none() && e.collision.is_none()), "{e:?}");
        for value in e.terms.values() {
            prop_assert!(value.is_finite(), "{e:?}");
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, max_shrink_iters: 50, ..ProptestConfig::default() })]

    #[test]
    fn a_mutated_scenario_gives_a_clear_error_or_a_plausible_result(
        scenario in 0usize..32, kind in 0usize..5, at in 0usize..100_000, choice in 0usize..1000,
    ) {
        let files = shipped_scenarios();
        let path = &files[scenario % files.len()];
        let text = std::fs::read_to_string(path).unwrap();
        check(path, &mutate(&text, kind, at, choice))?;
    }
}

#[test]
fn the_mutations_reach_the_numbers_and_the_plugin_names() {
    let text = "a = 1.5\nb = [-2, 3e4]\ntype = \"simplex\"  # 7 in a comment\nname = \"x9\"\n";
    let spans = number_spans(text);
    let numbers: Vec<&str> = spans.iter().map(|&(a, b)| &text[a..b]).collect();
    assert_eq!(numbers, ["1.5", "-2", "3e4"]);
    assert!(mutate(text, 3, 0, 1).contains("type = \"annealing\""));
    assert!(mutate(text, 2, 1, 5).contains("[nan, 3e4]"));
}
