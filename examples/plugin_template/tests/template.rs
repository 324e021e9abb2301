//! The template crate, built against hexopt's public API: its six plugins register, run together
//! in a scenario, and mix with the shipped ones.

use std::path::Path;

use hexopt::core::optimize::History;
use hexopt::core::registry::{self, PluginKind};
use hexopt::core::run::{RunOptions, optimize};

fn template_scenario() -> hexopt::core::Scenario {
    hexopt_plugin_template::link();
    hexopt::load_scenario(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/template.toml")).unwrap()
}

#[test]
fn the_six_templates_register_one_per_trait() {
    hexopt_plugin_template::link();
    for (name, kind) in [
        ("xy_gantry", PluginKind::Linkage),
        ("speed_limited", PluginKind::Actuator),
        ("target_passthrough", PluginKind::Controller),
        ("via_point", PluginKind::SearchSpace),
        ("joint_travel", PluginKind::CostTerm),
        ("random_search", PluginKind::Optimizer),
    ] {
        let descriptor = registry::find(name).unwrap_or_else(|| panic!("`{name}` is not registered"));
        assert_eq!(descriptor.kind, kind, "{name}");
        // The example table is a complete, valid table of the plugin.
        let table: toml::Table = descriptor.example.parse().unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(table["type"].as_str(), Some(name));
    }
}

#[test]
fn the_template_scenario_optimizes_around_the_obstacle_deterministically() {
    let scenario = template_scenario();
    let run = optimize(&scenario, RunOptions::default(), &mut History::default()).unwrap().result;
    assert!(run.direct.collision.is_some(), "the straight line runs into the box: {:?}", run.direct);
    assert!(run.best.reached && run.best.collision.is_none(), "{:?}", run.best);
    assert!(run.best.cost < run.initial.cost, "best {} vs initial {}", run.best.cost, run.initial.cost);
    assert_eq!(run.evaluations, 400);
    assert_eq!(run.best.terms.keys().collect::<Vec<_>>(), ["joint_travel", "time"]);
    let again = optimize(&scenario, RunOptions::default(), &mut History::default()).unwrap().result;
    assert_eq!(again.best.vector, run.best.vector, "the same seed gives the same run");
}

#[test]
fn a_template_cost_term_joins_a_shipped_scenario() {
    hexopt_plugin_template::link();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let base = std::fs::read_to_string(root.join("scenarios/two_joint_swing.toml")).unwrap();
    let text = base.replacen(
        "[optimizer]",
        "[[costs]]\ntype = \"joint_travel\"\nweight = 0.01\njoint = \"stick\"\n\n[optimizer]",
        1,
    );
    let scenario = hexopt::scenario_from_toml(&text, Path::new("joint_travel.toml")).unwrap();
    let mut evaluator = scenario.evaluator().unwrap();
    // The stick pulled fully in (knot at its inner limit) travels; kept at −90° it does not.
    let pulled_in = evaluator.evaluate(&[0.13, 0.0]);
    let kept = evaluator.evaluate(&[0.13, 0.5]);
    assert!(pulled_in.terms["joint_travel"] > 100.0, "{:?}", pulled_in.terms);
    assert!(kept.terms["joint_travel"] < 1.0, "{:?}", kept.terms);
    let weighted = pulled_in.terms["time"] + 0.01 * pulled_in.terms["joint_travel"];
    assert!((pulled_in.cost - weighted).abs() < 1e-9, "the core applies the weight");

    let bad = text.replace("joint = \"stick\"", "joint = \"boom\"");
    let e = hexopt::scenario_from_toml(&bad, Path::new("joint_travel.toml")).err().unwrap().to_string();
    assert!(e.contains("costs[2].joint") && e.contains("swing, stick"), "{e}");
}
