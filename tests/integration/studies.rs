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
