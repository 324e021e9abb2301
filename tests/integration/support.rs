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

/// Loads a shipped scenario by file stem with `overrides` (`--set` values) applied.
pub fn shipped_with<S: AsRef<str>>(name: &str, overrides: &[S]) -> Scenario {
    let overrides: Vec<hexopt::core::scenario::Override> = overrides
        .iter()
        .map(|s| hexopt::core::scenario::Override::parse(s.as_ref()).expect("a valid override"))
        .collect();
    hexopt::load_scenario_with(&scenarios_dir().join(format!("{name}.toml")), &overrides)
        .expect("shipped scenario loads")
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

/// What a `report.html` in `dir` draws and says.
pub struct Drawn {
    /// Each motion's name.
    pub names: Vec<String>,
    /// Each motion's legend label.
    pub labels: Vec<String>,
    /// The first motion's frame times, s.
    pub t: Vec<f64>,
    /// Each motion's tip at each of its frames, m.
    pub tips: Vec<Vec<[f64; 3]>>,
    /// The summary section's HTML.
    pub summary: String,
}

/// The report in `dir`: its scene's motions and its summary.
pub fn report_in(dir: &Path) -> Drawn {
    let page = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let open = "<script type=\"application/json\" id=\"hexopt-scene\">";
    let start = page.find(open).expect("the page holds its scene") + open.len();
    let end = start + page[start..].find("</script>").unwrap();
    let scene: serde_json::Value = serde_json::from_str(&page[start..end]).unwrap();
    let motions = scene["motions"].as_array().unwrap();
    let text = |m: &serde_json::Value, key: &str| m[key].as_str().unwrap().to_string();
    let number = |v: &serde_json::Value| v.as_f64().unwrap();
    let tips = |m: &serde_json::Value| -> Vec<[f64; 3]> {
        m["tip"].as_array().unwrap().iter().map(|p| std::array::from_fn(|c| number(&p[c]))).collect()
    };
    let summary_start = page.find("<h2>Summary</h2>").unwrap();
    let summary_end = summary_start + page[summary_start..].find("</section>").unwrap();
    Drawn {
        names: motions.iter().map(|m| text(m, "name")).collect(),
        labels: motions.iter().map(|m| text(m, "label")).collect(),
        t: motions[0]["t"].as_array().unwrap().iter().map(number).collect(),
        tips: motions.iter().map(tips).collect(),
        summary: page[summary_start..summary_end].to_string(),
    }
}

/// `hexopt compare` of `excavator_swing_dump`: the command file `commands` (under
/// `scenarios/commands/`) replayed through `models` and through the dynamic mode, the reference,
/// written into `out`, on two threads.
pub fn against_the_dynamic_mode(commands: &str, models: &[&str], out: PathBuf) -> hexopt::commands::CompareCommand {
    hexopt::commands::CompareCommand {
        scenario: scenarios_dir().join("excavator_swing_dump.toml"),
        commands: vec![scenarios_dir().join("commands").join(commands)],
        models: models.iter().map(ToString::to_string).collect(),
        reference: r#"{ type = "hydraulic", mode = "dynamic" }"#.to_string(),
        out: Some(out),
        overrides: Vec::new(),
        threads: 2,
    }
}
