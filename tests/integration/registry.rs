//! The plugin registry: every plugin is registered, every example table works in a real
//! scenario, and nothing typetag knows is missing a descriptor.

use hexopt::core::registry::{self, PluginKind};

use super::support::default_text;

const EXPECTED: &[(PluginKind, &str)] = &[
    (PluginKind::Linkage, "two_joint_arm"),
    (PluginKind::Linkage, "excavator"),
    (PluginKind::Actuator, "first_order_two_joint"),
    (PluginKind::Actuator, "ideal_joints"),
    (PluginKind::Actuator, "hydraulic"),
    (PluginKind::Actuator, "lwr"),
    (PluginKind::Controller, "position_target"),
    (PluginKind::Controller, "spool_p"),
    (PluginKind::Controller, "joint_servo"),
    (PluginKind::Controller, "replay"),
    (PluginKind::SearchSpace, "joint_knots"),
    (PluginKind::SearchSpace, "spatial_knots"),
    (PluginKind::SearchSpace, "temporal"),
    (PluginKind::CostTerm, "time"),
    (PluginKind::CostTerm, "energy"),
    (PluginKind::CostTerm, "obstacle"),
    (PluginKind::CostTerm, "kinematic_limit"),
    (PluginKind::CostTerm, "peak_power"),
    (PluginKind::CostTerm, "spillage"),
    (PluginKind::Optimizer, "cmaes"),
    (PluginKind::Optimizer, "simplex"),
    (PluginKind::Optimizer, "annealing"),
    (PluginKind::Optimizer, "restarts"),
];

#[test]
fn every_expected_plugin_is_registered() {
    hexopt::plugins::link();
    for (kind, name) in EXPECTED {
        let d = registry::find(name).unwrap_or_else(|| panic!("plugin `{name}` is not registered"));
        assert_eq!(d.kind, *kind, "{name}");
        assert!(!d.summary.is_empty() && d.summary.len() < 120, "{name}: one-line summary");
    }
    assert_eq!(registry::plugins().len(), EXPECTED.len(), "a registered plugin is missing from EXPECTED");
}

/// `base` (a scenario's text) with the table of `kind` replaced by `example`.
fn with_table(base: &str, kind: PluginKind, example: &str) -> String {
    let mut root: toml::Table = base.parse().unwrap();
    let header = if kind == PluginKind::CostTerm { "[[costs]]" } else { &format!("[{}]", kind.table()) };
    let replacement: toml::Table = format!("{header}\n{example}").parse().unwrap_or_else(|e| panic!("{example}: {e}"));
    match kind.table().split_once('.') {
        Some((outer, inner)) => {
            let table = root[outer].as_table_mut().unwrap();
            table.insert(inner.into(), replacement[outer][inner].clone());
        }
        None => {
            root.insert(kind.table().into(), replacement[kind.table()].clone());
        }
    }
    toml::to_string(&root).unwrap()
}

fn scenario_with(kind: PluginKind, example: &str) -> String {
    with_table(&default_text(), kind, example)
}

#[test]
fn every_example_table_shows_every_option_at_its_default() {
    hexopt::plugins::link();
    for d in registry::plugins() {
        let text = scenario_with(d.kind, d.example);
        // Parse the schema alone (no plugin is built): typetag, defaults and unknown keys.
        let file: hexopt::core::ScenarioFile =
            toml::from_str(&text).unwrap_or_else(|e| panic!("example of `{}`: {e}", d.name));
        let resolved: toml::Table = toml::to_string(&file).unwrap().parse().unwrap();
        let given: toml::Table = text.parse().unwrap();
        let (r, g) = match d.kind.table().split_once('.') {
            Some((a, b)) => (&resolved[a][b], &given[a][b]),
            None => (&resolved[d.kind.table()], &given[d.kind.table()]),
        };
        assert_eq!(r, g, "the example of `{}` does not show every option with its default", d.name);
    }
}

#[test]
fn every_example_table_builds_in_a_shipped_scenario_it_applies_to() {
    hexopt::plugins::link();
    let bases: Vec<(std::path::PathBuf, String)> = super::support::shipped_scenarios()
        .into_iter()
        .map(|p| (p.clone(), std::fs::read_to_string(p).unwrap()))
        .collect();
    for d in registry::plugins() {
        let errors: Vec<String> = bases
            .iter()
            .map(|(path, text)| hexopt::scenario_from_toml(&with_table(text, d.kind, d.example), path))
            .filter_map(|r| r.err().map(|e| e.to_string()))
            .collect();
        assert!(errors.len() < bases.len(), "the example of `{}` builds in no shipped scenario: {errors:#?}", d.name);
    }
}

#[test]
fn typetag_knows_no_plugin_without_a_descriptor() {
    hexopt::plugins::link();
    for kind in PluginKind::ALL {
        let text = scenario_with(kind, "type = \"__no_such_plugin__\"\n");
        let error = hexopt::scenario_from_toml(&text, std::path::Path::new("x.toml")).err().unwrap().to_string();
        let listed = error.split("expected one of ").nth(1).or_else(|| error.split("expected ").nth(1)).unwrap();
        let mut names: Vec<&str> = listed.split('`').skip(1).step_by(2).collect();
        names.sort_unstable();
        assert_eq!(names, registry::names(kind), "{kind:?}: {error}");
    }
}
