//! Helpers shared by the integration tests.

use std::path::{Path, PathBuf};

use hexopt::core::Scenario;

/// The repository's `scenarios/` folder.
pub fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

/// Every shipped scenario file, sorted.
pub fn shipped_scenarios() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(scenarios_dir())
        .expect("scenarios/ exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

/// The default scenario's text.
pub fn default_text() -> String {
    std::fs::read_to_string(scenarios_dir().join("two_joint_swing.toml")).expect("default scenario")
}

/// The text of the default task with the proposal's optimizer (nested `restarts` and `annealing`
/// tables).
pub fn annealing_text() -> String {
    std::fs::read_to_string(scenarios_dir().join("two_joint_swing_annealing.toml")).expect("annealing scenario")
}

/// Loads a shipped scenario by file stem.
pub fn shipped(name: &str) -> Scenario {
    hexopt::load_scenario(&scenarios_dir().join(format!("{name}.toml"))).expect("shipped scenario loads")
}

/// A fresh, empty temporary directory for one test.
pub fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hexopt-test-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// The values of column `name` of a CSV file's text (a header line, then numbers).
pub fn csv_column(text: &str, name: &str) -> Vec<f64> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let column = header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column `{name}`"));
    lines.map(|l| l.split(',').nth(column).expect("a value in every row").parse().expect("a number")).collect()
}
