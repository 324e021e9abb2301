//! The page itself: the scene data, the inlined three.js and viewer script, the summary and the
//! inlined plots.

use std::fmt::Write;

use hexopt_core::Scenario;
use serde_json::Value;

/// three.js, bundled by `scripts/vendor_three.sh`.
const THREE: &str = include_str!("assets/three.min.js");
/// The viewer: scene, controls, animation.
const VIEWER: &str = include_str!("assets/viewer.js");
/// The page's style.
const STYLE: &str = include_str!("assets/report.css");

/// `text` safe inside HTML elements and attribute values.
pub fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// `json` safe inside a `<script>` element: `</` cannot close it.
fn script_json(json: &Value) -> String {
    json.to_string().replace("</", "<\\/")
}

/// An SVG file's text without its XML declaration, to sit inside the page.
fn inline_svg(svg: &str) -> &str {
    let svg = svg.trim_start();
    if svg.starts_with("<?xml") { svg.find("?>").map_or(svg, |end| svg[end + 2..].trim_start()) } else { svg }
}

/// The whole page: its `title`, the scenario's description, the 3-D `scene`, the `summary` (HTML)
/// and the `plots` (SVG) with their captions.
pub fn render(scenario: &Scenario, title: &str, summary: &str, scene: &Value, plots: &[(&str, String)]) -> String {
    let mut html = String::with_capacity(THREE.len() + (1 << 20));
    let name = escape(title);
    let _ = write!(
        html,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>hexopt: {name}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n\
         <header><h1>{name}</h1><p>{}</p></header>\n",
        escape(&scenario.file.description)
    );
    html.push_str(
        "<section id=\"viewer\">\n<div id=\"stage\"><canvas id=\"scene\" width=\"960\" height=\"540\"></canvas>\
         <p id=\"no-webgl\" hidden>This browser cannot draw WebGL, so the machine is not shown; the tables and \
         plots below are complete.</p></div>\n<div id=\"controls\">\
         <button id=\"play\" type=\"button\">Play</button>\
         <input id=\"scrub\" type=\"range\" min=\"0\" max=\"1\" step=\"0.01\" value=\"0\" aria-label=\"time\">\
         <output id=\"clock\">0.00 s</output>\
         <label>speed <select id=\"speed\"><option value=\"0.25\">0.25×</option><option value=\"0.5\">0.5×</option>\
         <option value=\"1\" selected>1×</option><option value=\"2\">2×</option><option value=\"4\">4×</option>\
         </select></label><span id=\"motions\"></span></div>\n\
         <p class=\"hint\">Drag to turn the view, scroll to zoom, right-drag to pan; Space plays or pauses, the arrow keys step, Home and End jump to the ends.</p>\n</section>\n",
    );
    html.push_str("<section><h2>Summary</h2>\n");
    html.push_str(summary);
    html.push_str("\n</section>\n");
    for (caption, svg) in plots {
        let _ = writeln!(html, "<figure class=\"plot\">{}<figcaption>{caption}</figcaption></figure>", inline_svg(svg));
    }
    let _ = write!(
        html,
        "<script type=\"application/json\" id=\"hexopt-scene\">{}</script>\n<script>\n{THREE}\n</script>\n\
         <script>\n{VIEWER}\n</script>\n</body>\n</html>\n",
        script_json(scene)
    );
    html
}
