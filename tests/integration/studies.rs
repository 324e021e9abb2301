//! Studies split into shards, as a Slurm job array or a Kubernetes indexed job runs them, merge
//! into the files the unsharded study writes.

use hexopt::commands::{DesignStudy, KnotStudy, Shard, design_study, knot_study, merge_studies, parse_values};

use super::support::{scenarios_dir, temp_dir};

fn design(out: std::path::PathBuf, shard: Option<Shard>) -> DesignStudy {
    DesignStudy {
        scenario: scenarios_dir().join("two_joint_swing.toml"),
        overrides: Vec::new(),
        param: "task.goal_tolerance".into(),
        values: parse_values("1.0, 2.0, 3.0").unwrap(),
        seed: Some(2),
        budget: Some(150),
        out: Some(out),
        shard,
        threads: 1,
    }
}

#[test]
fn a_sharded_design_study_merges_into_the_unsharded_files() {
    let (whole, parts) = (temp_dir("design-whole"), temp_dir("design-parts"));
    design_study(&design(whole.clone(), None), |_| {}).unwrap();
    for index in [2, 1] {
        design_study(&design(parts.clone(), Some(Shard { index, count: 2 })), |_| {}).unwrap();
    }
    // One shard alone does not merge.
    std::fs::rename(parts.join("design_study.shard-2-of-2.json"), whole.join("spare.json")).unwrap();
    let e = merge_studies(&parts).unwrap_err().to_string();
    assert!(e.contains("2/2") && e.contains("missing"), "{e}");
    std::fs::rename(whole.join("spare.json"), parts.join("design_study.shard-2-of-2.json")).unwrap();
    assert_eq!(merge_studies(&parts).unwrap(), vec!["design_study".to_string()]);
    for file in ["design_study.csv", "design_study.json", "design_time.svg"] {
        let (a, b) = (std::fs::read(whole.join(file)).unwrap(), std::fs::read(parts.join(file)).unwrap());
        assert!(a == b, "{file} differs between the sharded and the unsharded study");
    }
}

#[test]
fn every_value_of_a_design_study_gets_the_least_cost_motion_the_study_found() {
    let (rows, _) = design_study(&design(temp_dir("design-share"), None), |_| {}).unwrap();
    for row in &rows {
        assert!(row.cost <= row.optimized_cost, "{row:?}");
        let set = hexopt::core::scenario::Override::parse(&format!("task.goal_tolerance={}", row.value)).unwrap();
        let scenario = hexopt::load_scenario_with(&scenarios_dir().join("two_joint_swing.toml"), &[set]).unwrap();
        let mut evaluator = scenario.evaluator().unwrap();
        let least = rows.iter().map(|r| evaluator.evaluate(&r.vector).cost).fold(f64::INFINITY, f64::min);
        assert_eq!(row.cost, least, "{}: not the least cost of the study's motions", row.value);
        assert_eq!(evaluator.evaluate(&row.vector).cost, row.cost);
        match &row.motion_from {
            Some(from) => {
                let source = rows.iter().find(|r| &r.value == from).expect("the source is a value of the study");
                assert!(from != &row.value && row.cost < row.optimized_cost);
                // The source keeps its own motion, or one it got from elsewhere that is better there.
                assert!(source.cost <= source.optimized_cost);
            }
            None => assert_eq!(row.cost, row.optimized_cost),
        }
    }

    // A study over the seed is one design optimized three times: every value ends with the best
    // of the three runs.
    let seeds = DesignStudy {
        param: "seed".into(),
        values: parse_values("1, 2, 3").unwrap(),
        seed: None,
        ..design(temp_dir("design-seeds"), None)
    };
    let (rows, _) = design_study(&seeds, |_| {}).unwrap();
    let best = rows.iter().map(|r| r.optimized_cost).fold(f64::INFINITY, f64::min);
    assert!(rows.iter().any(|r| r.optimized_cost > best), "the three runs found the same optimum: {rows:?}");
    for row in &rows {
        assert_eq!(row.cost, best, "seed {}: {row:?}", row.value);
        assert_eq!(row.motion_from.is_some(), row.optimized_cost > best);
    }
}

#[test]
fn a_sharded_knot_study_merges_into_the_unsharded_rows() {
    let study = |out: std::path::PathBuf, shard| KnotStudy {
        scenario: scenarios_dir().join("two_joint_swing.toml"),
        overrides: Vec::new(),
        from: 1,
        to: 3,
        seed: Some(2),
        budget: Some(150),
        out: Some(out),
        resume: false,
        shard,
        threads: 1,
    };
    let (whole, parts) = (temp_dir("knots-whole"), temp_dir("knots-parts"));
    knot_study(&study(whole.clone(), None), |_| {}).unwrap();
    for index in 1..=3 {
        knot_study(&study(parts.clone(), Some(Shard { index, count: 3 })), |_| {}).unwrap();
    }
    merge_studies(&parts).unwrap();
    // The same rows but for the computation time, which is the clock's.
    let rows = |dir: &std::path::Path| -> Vec<String> {
        let text = std::fs::read_to_string(dir.join("knot_study.csv")).unwrap();
        text.lines()
            .map(|l| {
                let mut cells: Vec<&str> = l.split(',').collect();
                cells.remove(6);
                cells.join(",")
            })
            .collect()
    };
    assert_eq!(rows(&whole), rows(&parts));
    assert_eq!(rows(&whole).len(), 4);
}
