//! Every way a scenario file can be wrong gets an error that names the file, the key and what
//! is allowed; none panics.

use std::path::Path;

use super::support::annealing_text;

/// The error for the default scenario with `from` replaced by `to`.
fn error_for(from: &str, to: &str) -> String {
    let text = annealing_text();
    assert!(text.contains(from), "test setup: `{from}` not in the annealing scenario");
    let text = text.replacen(from, to, 1);
    match hexopt::scenario_from_toml(&text, Path::new("scenarios/broken.toml")) {
        Ok(_) => panic!("`{to}` was accepted"),
        Err(e) => e.to_string(),
    }
}

fn assert_mentions(error: &str, parts: &[&str]) {
    assert!(error.starts_with("scenarios/broken.toml: "), "names the file: {error}");
    for part in parts {
        assert!(error.contains(part), "`{part}` missing from: {error}");
    }
}

#[test]
fn unknown_keys_are_errors_at_every_level() {
    assert_mentions(&error_for("seed = 1", "seed = 1\nseeed = 2"), &["`seeed`", "unknown field", "`budget`"]);
    assert_mentions(&error_for("horizon = 20.0", "horizon = 20.0\nhorizont = 3"), &["at `task.horizont`", "`horizon`"]);
    assert_mentions(
        &error_for("knots = 1", "knotz = 1"),
        &["at `search.knotz`", "unknown field `knotz`", "`knots`", "`knot_tolerance`"],
    );
    assert_mentions(
        &error_for("polish = true", "polish = true\npolsh = 3"),
        &["at `optimizer.inner.polsh`", "`polish`"],
    );
    assert_mentions(
        &error_for(
            "[machine.actuator]\ntype = \"first_order_two_joint\"",
            "[machine.actuator]\ntype = \"first_order_two_joint\"\ntau = 3",
        ),
        &["at `machine.actuator.tau`", "`stick_tau`"],
    );
}

#[test]
fn an_unknown_plugin_type_lists_the_registered_names() {
    let e = error_for("type = \"annealing\"", "type = \"aneal\"");
    assert_mentions(
        &e,
        &["at `optimizer.inner.type`", "unknown variant `aneal`", "`annealing`", "`restarts`", "`simplex`"],
    );
    let e = error_for("type = \"joint_knots\"", "type = \"joint_knot\"");
    assert_mentions(&e, &["at `search.type`", "`joint_knots`"]);
    // A choice among names inside a plugin's table names its own key.
    let e = error_for("polish = true", "polish = true\nmoves = \"lokal\"");
    assert_mentions(&e, &["at `optimizer.inner.moves`", "unknown variant `lokal`", "`uniform`", "`local`"]);
}

#[test]
fn a_missing_plugin_type_says_which_trait_and_lists_the_names() {
    let e = error_for("type = \"joint_knots\"", "");
    assert_mentions(&e, &["at `search`", "missing field `type`", "SearchSpace", "joint_knots"]);
}

#[test]
fn a_value_of_the_wrong_type_names_its_key() {
    let e = error_for("polish = true", "polish = \"yes\"");
    assert_mentions(&e, &["at `optimizer.inner.polish`", "expected a boolean"]);
    assert_mentions(&error_for("seed = 1", "seed = -1"), &["at `seed`"]);
    assert_mentions(&error_for("knots = 1", "knots = 1.5"), &["at `search.knots`"]);
    assert_mentions(
        &error_for("knots = 1", "knots = -1"),
        &["at `search.knots`", "expected a whole number, 0 or more"],
    );
}

#[test]
fn out_of_range_values_name_the_key_and_the_allowed_range() {
    assert_mentions(&error_for("knots = 1", "knots = 0"), &["at `search.knots`", ">= 1", "got 0"]);
    assert_mentions(
        &error_for("time_step = 0.01", "time_step = -0.01"),
        &["at `machine.time_step`", "[0.00001, 0.1]", "-0.01"],
    );
    assert_mentions(
        &error_for(
            "[machine.actuator]\ntype = \"first_order_two_joint\"",
            "[machine.actuator]\ntype = \"first_order_two_joint\"\nstick_tau = -1.0",
        ),
        &["at `machine.actuator.stick_tau`", "[0.001, 100]", "-1"],
    );
    assert_mentions(
        &error_for("type = \"annealing\"", "type = \"annealing\"\naccept = 1.5"),
        &["at `optimizer.inner.accept`", "[0.000001, 0.999999]"],
    );
    assert_mentions(&error_for("weight = 10.0", "weight = -10.0"), &["at `costs[1].weight`", "[0, 1000000]", "-10"]);
    assert_mentions(
        &error_for("horizon = 20.0", "horizon = 20.0\nvelocity_tolerance = 0.0"),
        &["at `task.velocity_tolerance`", "> 0"],
    );
    assert_mentions(&error_for("horizon = 20.0", "horizon = 20.0\nsettle_time = -0.5"), &["at `task.settle_time`"]);
}

#[test]
fn task_values_are_checked_against_the_joint_table() {
    let e = error_for("goal = [180.0, -90.0]", "goal = [180.0, -190.0]");
    assert_mentions(&e, &["at `task.goal[1]`", "-190 deg", "joint `stick`", "[-150, -30] deg"]);
    let e = error_for("start = [0.0, -90.0]", "start = [0.0]");
    assert_mentions(&e, &["at `task.start`", "has 1 values", "2 joints (swing, stick)"]);
    assert_mentions(&error_for("goal_tolerance = 2.0", "goal_tolerance = 0.0"), &["at `task.goal_tolerance`"]);
}

#[test]
fn missing_sections_and_broken_syntax_are_reported() {
    assert_mentions(
        &error_for("[search]\ntype = \"joint_knots\"\nknots = 1\nknot_tolerance = 2.0", ""),
        &["missing field `search`"],
    );
    let e = error_for("[machine]", "[machine");
    assert_mentions(&e, &["not valid TOML", "line"]);
    let text = annealing_text();
    let no_costs = text[..text.find("[[costs]]").unwrap()].to_string() + &text[text.find("[optimizer]").unwrap()..];
    let e = hexopt::scenario_from_toml(&format!("costs = []\n{no_costs}"), Path::new("scenarios/broken.toml"))
        .err()
        .unwrap()
        .to_string();
    assert_mentions(&e, &["at `costs`", "at least one"]);
}

#[test]
fn a_missing_file_names_the_file() {
    let e = hexopt::load_scenario(Path::new("scenarios/does_not_exist.toml")).err().unwrap().to_string();
    assert!(e.contains("scenarios/does_not_exist.toml"), "{e}");
    // Values that passed the old checks but make no sense.
    assert_mentions(
        &error_for("time_step = 0.01 ", "time_step = 100.0 "),
        &["at `machine.time_step`", "[0.00001, 0.1]"],
    );
    assert_mentions(&error_for("weight = 10.0", "weight = 1e308"), &["at `costs[1].weight`"]);
    assert_mentions(&error_for("runs = 4", "runs = 1000000000"), &["at `optimizer.runs`", "10000"]);
}

#[test]
fn physically_meaningless_values_are_refused_naming_the_key() {
    let scenarios = super::support::scenarios_dir();
    let cases = [
        ("excavator_swing_dump", "machine.linkage.payload_mass=1e9", "machine.linkage.payload_mass"),
        (
            "excavator_swing_dump",
            "costs=[{ type = \"time\" }, { type = \"kinematic_limit\", ground_height = 1.8e19 }]",
            "costs[1].ground_height",
        ),
        (
            "two_joint_obstacle",
            "costs=[{ type = \"time\" }, { type = \"obstacle\", margin = 1.8e19 }]",
            "costs[1].margin",
        ),
        ("coupling_swing_stick", "machine.actuator.power.engine_power=1e30", "machine.actuator.power.engine_power"),
        // A servo that releases its integral outside the goal tolerance could stop short of it.
        (
            "excavator_swing_dump",
            "machine.controller.hold_band=[0.5, 2.0, 0.5, 0.5]",
            "machine.controller.hold_band[1]",
        ),
        ("excavator_swing_dump", "machine.controller.hold_release=-0.1", "machine.controller.hold_release"),
    ];
    for (name, set, key) in cases {
        let overrides = [hexopt::core::scenario::Override::parse(set).unwrap()];
        let e = hexopt::load_scenario_with(&scenarios.join(format!("{name}.toml")), &overrides)
            .err()
            .map(|e| e.to_string());
        let e = e.unwrap_or_else(|| panic!("{name} with {set} was accepted"));
        assert!(e.contains(&format!("at `{key}`")), "{set}: {e}");
    }
}
