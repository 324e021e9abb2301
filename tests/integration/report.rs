//! `report.html` in a real browser: it loads offline with no console error and no request, its
//! animation scrubs to the end with the arm above the truck at the dump pose, its canvas shows the
//! machine, and its summary shows the run's figures. And `hexopt report DIR` rebuilds it.

use hexopt::commands::{RunCommand, report, run};
use hexopt::core::model::Obstacle;
use serde_json::Value;

use super::browser::Browser;
use super::support::{shipped, temp_dir};

/// The truck scenario, run with a small budget (the report, not the optimum, is under test).
fn truck_run(test: &str) -> (hexopt::core::run::RunResult, std::path::PathBuf) {
    let scenario = shipped("excavator_truck_loading");
    let out = temp_dir(test);
    let command =
        RunCommand { out: Some(out.clone()), budget: Some(300), quiet: true, threads: 1, ..Default::default() };
    let (result, dir) = run(&scenario, &command).expect("the run completes");
    assert_eq!(dir, out);
    (result, dir)
}

fn truck_box() -> ([f64; 3], [f64; 3]) {
    let scenario = shipped("excavator_truck_loading");
    match &scenario.task.obstacles[0] {
        Obstacle::Box { min, max, .. } => (*min, *max),
        Obstacle::Sphere { .. } => panic!("the truck is a box"),
    }
}

fn number(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is a number"))
}

#[test]
fn the_report_plays_offline_in_chromium_and_shows_the_arm_over_the_truck() {
    let (result, dir) = truck_run("report-browser");
    assert!(result.best.reached, "the best motion reaches the dump pose");
    let page = dir.join("report.html");

    // At this width Chromium's software renderer once drew the ground over the turntable and the
    // foot of the arm (the ground's two large triangles crossed the camera's plane).
    let mut browser = Browser::launch(&dir, 1100, 1000);
    let url = format!("file://{}", page.canonicalize().unwrap().display());
    browser.open(&url);
    assert_eq!(browser.eval("!!(window.hexoptReport && window.hexoptReport.ready)"), Value::Bool(true));
    assert_eq!(browser.eval("hexoptReport.webgl"), Value::Bool(true), "the page draws with WebGL");

    // The canvas at the start, then scrubbed to the end.
    let rect = browser.eval(
        "(() => { const r = document.getElementById('scene').getBoundingClientRect(); \
         return [r.left, r.top, r.width, r.height]; })()",
    );
    let rect: Vec<f64> = rect.as_array().unwrap().iter().map(number).collect();
    let clip = (rect[0], rect[1], rect[2].floor(), rect[3].floor());
    let start = browser.screenshot(clip);
    let duration = number(&browser.eval("hexoptReport.duration"));
    assert!((duration - result.best.time_s.max(result.initial.time_s)).abs() < 30.0);
    let end = browser.eval(
        "hexoptReport.seek(hexoptReport.duration); (() => { const s = hexoptReport.state(); \
         const best = s.motions.best; \
         return { t: s.t, tip: best.tip, links: best.links, \
                  tip_px: hexoptReport.project(best.tip), \
                  mids_px: best.links.slice(1).map((p, i) => hexoptReport.project( \
                      [0, 1, 2].map(c => 0.5 * (p[c] + best.links[i][c])))) }; })()",
    );
    let shot = browser.screenshot(clip);

    // The arm is above the truck at the dump pose: the bucket's tip over the body, above its top,
    // where the run's own best motion ends.
    let tip: Vec<f64> = end["tip"].as_array().unwrap().iter().map(number).collect();
    let (min, max) = truck_box();
    assert!(tip[1] > max[1], "the tip ({tip:?}) is above the truck's top ({} m)", max[1]);
    assert!(
        tip[0] > min[0] && tip[0] < max[0] && tip[2] > min[2] && tip[2] < max[2],
        "the tip {tip:?} is over the body"
    );
    let best_csv = std::fs::read_to_string(dir.join("best.csv")).unwrap();
    let header: Vec<&str> = best_csv.lines().next().unwrap().split(',').collect();
    let last: Vec<f64> = best_csv.lines().last().unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    for (axis, value) in ["tip_x", "tip_y", "tip_z"].iter().zip(&tip) {
        let column = header.iter().position(|h| h == axis).unwrap();
        assert!((last[column] - value).abs() < 2e-3, "{axis}: page {value}, best.csv {}", last[column]);
    }

    // The screenshot: not blank, changed by the scrub, and the optimized arm drawn (in its blue)
    // where the page projects its links.
    let background = shot.rgb(2, 2);
    let drawn = shot.colors().filter(|c| c.iter().zip(&background).any(|(a, b)| a.abs_diff(*b) > 24)).count();
    assert!(drawn * 10 > shot.width * shot.height, "under a tenth of the canvas is drawn on");
    let distinct: std::collections::HashSet<[u8; 3]> = shot.colors().collect();
    assert!(distinct.len() > 50, "the canvas holds {} colours", distinct.len());
    assert_ne!(start.pixels, shot.pixels, "scrubbing to the end moved nothing");
    let blue = |c: [u8; 3]| i32::from(c[2]) > i32::from(c[0]) + 40 && c[2] > 120;
    let mids = end["mids_px"].as_array().unwrap();
    let on_arm = mids
        .iter()
        .filter(|p| {
            let (x, y) = (number(&p[0]) - clip.0, number(&p[1]) - clip.1);
            (-2..=2).flat_map(|dx| (-2..=2).map(move |dy| (dx, dy))).any(|(dx, dy)| {
                let (x, y) = ((x + f64::from(dx)) as usize, (y + f64::from(dy)) as usize);
                x < shot.width && y < shot.height && blue(shot.rgb(x, y))
            })
        })
        .count();
    assert_eq!(on_arm, mids.len(), "only {on_arm} of {} links are drawn in the arm's colour", mids.len());

    // The keys: Home goes to the start, Space plays (the clock runs), End goes to the end.
    let key = |k: &str| format!("document.dispatchEvent(new KeyboardEvent('keydown', {{ key: '{k}' }}))");
    browser.eval(&key("Home"));
    assert_eq!(number(&browser.eval("hexoptReport.state().t")), 0.0);
    browser.eval(&key(" "));
    // Frames come slower in a headless browser on a loaded machine: wait up to five seconds.
    let played = browser.eval(
        "new Promise(r => { const t0 = performance.now(); (function poll() { \
         const t = hexoptReport.state().t; \
         if (t > 0.05 || performance.now() - t0 > 5000) { r(t); } else { setTimeout(poll, 50); } })(); })",
    );
    assert!(number(&played) > 0.05, "five seconds of play moved the clock to {played}");
    browser.eval(&key(" "));
    browser.eval(&key("End"));
    assert_eq!(number(&browser.eval("hexoptReport.state().t")), duration);

    // The summary shows the run's best time; the page asked for nothing and logged no error.
    let shown = browser.eval("document.querySelector('#summary tr[data-motion=best] .time').textContent");
    assert_eq!(shown, Value::String(format!("{:.3}", result.best.time_s)));
    let requests = browser.requests();
    assert!(requests.iter().all(|r| *r == url), "the page made requests: {requests:?}");
    assert_eq!(browser.errors(), Vec::<String>::new(), "console errors");
}

#[test]
fn hexopt_report_rebuilds_the_same_page_and_refuses_a_changed_scenario() {
    let (_, dir) = truck_run("report-rebuild");
    let page = dir.join("report.html");
    let written = std::fs::read(&page).unwrap();
    std::fs::remove_file(&page).unwrap();
    std::fs::remove_file(dir.join("tip_paths.svg")).unwrap();
    report(&dir).expect("the report is rebuilt");
    assert_eq!(std::fs::read(&page).unwrap(), written, "the rebuilt report is the run's, byte for byte");

    // A scenario edited after the run no longer gives the recorded motions: an error, not a
    // quietly different report.
    let resolved = dir.join("scenario.resolved.toml");
    let text = std::fs::read_to_string(&resolved).unwrap();
    std::fs::write(&resolved, text.replace("horizon = 30.0", "horizon = 9.5")).unwrap();
    let error = report(&dir).expect_err("a changed scenario is refused").to_string();
    assert!(error.contains("result.json") && error.contains("no longer evaluates"), "{error}");

    let empty = temp_dir("report-empty");
    let error = report(&empty).expect_err("no run, no report").to_string();
    assert!(error.starts_with(&format!("{}: holds no result.json", empty.display())), "{error}");

    // A result.json that is not a run's is named as such, not as a failure to write.
    std::fs::write(empty.join("result.json"), "{ \"best\": 1 }").unwrap();
    let error = report(&empty).expect_err("not a result, no report").to_string();
    assert!(error.starts_with(&format!("{}: not a run's result", empty.join("result.json").display())), "{error}");
}

#[test]
fn a_run_on_the_learned_model_is_reported_again_from_its_folder_which_finds_the_scenarios_tables() {
    // The learned model's tables are named relative to the scenario; the resolved copy in the
    // result's folder names the scenario's own folder as where its files are found, so that the
    // report (and `--resume`) read the same tables from there.
    let learned = r#"machine.actuator={ type = "lwr", tables = "tables/excavator_25t" }"#;
    let scenario = super::support::shipped_with("excavator_swing_dump", &[learned]);
    let out = temp_dir("report-learned");
    let command =
        RunCommand { out: Some(out.clone()), budget: Some(60), quiet: true, threads: 1, ..Default::default() };
    run(&scenario, &command).expect("the run completes");
    let resolved: toml::Table = std::fs::read_to_string(out.join("scenario.resolved.toml")).unwrap().parse().unwrap();
    let from = resolved["files_relative_to"].as_str().expect("the scenario's folder");
    assert_eq!(std::fs::canonicalize(from).unwrap(), std::fs::canonicalize(super::support::scenarios_dir()).unwrap());
    let page = out.join("report.html");
    let written = std::fs::read(&page).unwrap();
    std::fs::remove_file(&page).unwrap();
    report(&out).expect("the report is rebuilt from the result's folder");
    assert_eq!(std::fs::read(&page).unwrap(), written, "the rebuilt report is the run's, byte for byte");
}
