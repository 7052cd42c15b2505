//! `report.html`: one self-contained page — the scenario's title,
//! description, expected outcome and whether it was met, the animated 3D
//! view of the body, the figures, and the whole summary as a table. The
//! style sheet, the viewer (`viewer.js`, the project's own WebGL2 code) and
//! the scene (JSON in a `<script type="application/json">`) are inline; the
//! figures are `data:` URIs. The page names no other file and no address:
//! it opens from disk without a network.

use super::base64;
use super::scene::Scene;
use serde_json::Value;
use std::fmt::Write;

const CSS: &str = include_str!("viewer.css");
const VIEWER: &str = include_str!("viewer.js");

/// Keys of the summary shown above the viewer rather than in the table.
const STORY: [&str; 4] = ["title", "description", "expected", "outcome"];

/// Escapes text for HTML element content and attribute values.
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            c => o.push(c),
        }
    }
    o
}

/// JSON text that may stand inside a `<script>` element: every `<` (of
/// `</script>` or `<!--`, which would end or upset it) written as the JSON
/// escape `\u003c`, which JSON.parse reads back as it was.
fn script_json(json: &str) -> String {
    json.replace('<', "\\u003c")
}

/// Paragraphs of a free text (blank lines separate them; single line
/// breaks are the text's wrapping).
fn paragraphs(text: &str) -> String {
    text.trim()
        .split("\n\n")
        .filter(|p| !p.trim().is_empty())
        .map(|p| format!("<p>{}</p>", escape(&p.split_whitespace().collect::<Vec<_>>().join(" "))))
        .collect()
}

/// A number for the table: integers as they are, others to 6 significant
/// digits.
fn number(x: f64) -> String {
    let trim = |s: String| if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
    if x == 0.0 {
        "0".into()
    } else if x == x.trunc() && x.abs() < 1e15 {
        format!("{x:.0}")
    } else if x.abs() < 1e-3 || x.abs() >= 1e6 {
        let s = format!("{x:.4e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{exponent}", trim(mantissa.to_string()))
    } else {
        let digits = (5 - x.abs().log10().floor() as i32).clamp(0, 9) as usize;
        trim(format!("{x:.digits$}"))
    }
}

/// A key as words: `max_energy_change` → `max energy change`.
fn words(key: &str) -> String {
    key.replace('_', " ")
}

/// The most items of a list the table shows.
const SHOWN: usize = 100;

/// The keys of a list of objects that all have the same keys (at most 8,
/// none of them holding an object): a list to show as a table.
fn records(a: &[Value]) -> Option<Vec<String>> {
    let first = a.first()?.as_object()?;
    let keys: Vec<String> = first.keys().cloned().collect();
    let flat = |o: &serde_json::Map<String, Value>| {
        o.len() == keys.len() && keys.iter().all(|k| o.get(k).is_some_and(|v| !v.is_object()))
    };
    (keys.len() <= 8 && a.iter().all(|x| x.as_object().is_some_and(flat))).then_some(keys)
}

/// A value of the summary as HTML: scalars inline, short lists of scalars
/// inline, objects as nested tables, longer lists folded.
fn value_html(v: &Value, depth: usize) -> String {
    match v {
        Value::Null => "<span class=\"muted\">—</span>".into(),
        Value::Bool(b) => (if *b { "yes" } else { "no" }).into(),
        Value::Number(n) => n.as_f64().map(number).unwrap_or_else(|| n.to_string()),
        Value::String(s) => {
            if s.contains('\n') {
                paragraphs(s)
            } else {
                escape(s)
            }
        }
        Value::Array(a) if a.is_empty() => "<span class=\"muted\">none</span>".into(),
        Value::Array(a) if a.len() <= 8 && a.iter().all(|x| !x.is_array() && !x.is_object()) => {
            a.iter().map(|x| value_html(x, depth + 1)).collect::<Vec<_>>().join(", ")
        }
        Value::Array(a) if records(a).is_some() => {
            let keys = records(a).unwrap_or_default();
            let mut s = String::from("<table class=\"records\"><tr>");
            for k in &keys {
                let _ = write!(s, "<th>{}</th>", escape(&words(k)));
            }
            s += "</tr>";
            for x in a.iter().take(SHOWN) {
                s += "<tr>";
                for k in &keys {
                    let v = &x[k.as_str()];
                    let cell = match (k.as_str(), v) {
                        ("passed" | "met", Value::Bool(true)) => "<span class=\"badge met\">met</span>".into(),
                        ("passed" | "met", Value::Bool(false)) => "<span class=\"badge unmet\">not met</span>".into(),
                        _ => value_html(v, depth + 1),
                    };
                    let _ = write!(s, "<td>{cell}</td>");
                }
                s += "</tr>";
            }
            s += "</table>";
            if a.len() > SHOWN {
                let _ = write!(s, "<p class=\"muted\">… and {} more</p>", a.len() - SHOWN);
            }
            if a.len() > 12 { format!("<details><summary>{} items</summary>{s}</details>", a.len()) } else { s }
        }
        Value::Array(a) => {
            let mut s = format!("<details><summary>{} items</summary>", a.len());
            if a.iter().all(|x| !x.is_object()) {
                s += "<div class=\"list\">";
                s += &a.iter().take(SHOWN).map(|x| value_html(x, depth + 1)).collect::<Vec<_>>().join("; ");
                s += "</div>";
            } else {
                s += "<ol>";
                for x in a.iter().take(SHOWN) {
                    let _ = write!(s, "<li>{}</li>", value_html(x, depth + 1));
                }
                s += "</ol>";
            }
            if a.len() > SHOWN {
                let _ = write!(s, "<p class=\"muted\">… and {} more</p>", a.len() - SHOWN);
            }
            s + "</details>"
        }
        Value::Object(o) => table(o.iter().map(|(k, v)| (k.as_str(), v)), depth + 1),
    }
}

fn table<'a>(rows: impl Iterator<Item = (&'a str, &'a Value)>, depth: usize) -> String {
    let mut s = format!("<table class=\"kv{}\">", if depth > 0 { " nested" } else { "" });
    for (k, v) in rows {
        let _ = write!(s, "<tr><th>{}</th><td>{}</td></tr>", escape(&words(k)), value_html(v, depth));
    }
    s + "</table>"
}

/// Whether an outcome says it was met: a boolean, a string such as
/// `met`/`passed`/`not met`, or an object with a `met`, `passed` or `ok`
/// flag.
fn outcome_met(v: &Value) -> Option<bool> {
    match v {
        Value::Bool(b) => Some(*b),
        Value::String(s) => {
            let s = s.trim().to_ascii_lowercase();
            let first = s.split(|c: char| !c.is_alphanumeric() && c != ' ').next().unwrap_or("");
            if first.starts_with("not met") || first.starts_with("fail") || first.starts_with("not ") {
                Some(false)
            } else if first.starts_with("met") || first.starts_with("pass") || first == "ok" || first == "yes" {
                Some(true)
            } else {
                None
            }
        }
        Value::Object(o) => ["met", "passed", "ok"].iter().find_map(|k| o.get(*k).and_then(Value::as_bool)),
        _ => None,
    }
}

/// The page's title: the summary's `title`, else its scenario or source
/// file's stem, else the model's name.
fn title(scene: &Scene, summary: &Value) -> String {
    let stem = |p: &str| {
        std::path::Path::new(p).file_stem().map(|s| s.to_string_lossy().replace(['_', '-'], " ")).unwrap_or_default()
    };
    if let Some(t) = summary.get("title").and_then(Value::as_str) {
        return t.to_string();
    }
    for key in ["scenario", "source", "motion"] {
        if let Some(p) = summary.get(key).and_then(Value::as_str).map(stem).filter(|s| !s.is_empty()) {
            let mut c = p.chars();
            let first = c.next().map(|f| f.to_uppercase().collect::<String>()).unwrap_or_default();
            return first + c.as_str();
        }
    }
    format!("humdyn: {}", scene.model)
}

/// The report page for `scene`, with the run's `summary` (any JSON object:
/// `title`, `description`, `expected` and `outcome` are shown as the story
/// of the run, every key in the table) and `figures` (title, SVG text).
pub fn write_report(scene: &Scene, summary: &Value, figures: &[(String, String)]) -> String {
    let title = title(scene, summary);
    let mut h = String::with_capacity(64 * 1024);
    page_head(&mut h, scene, &title);
    story(&mut h, summary);
    h += VIEWER_SECTION;
    figures_section(&mut h, figures);
    summary_section(&mut h, summary);
    page_foot(&mut h, scene);
    h
}

/// The page's head and header: its title, the style sheet, and a line of
/// the scene's model, bodies, time span, frames and mass; opens `<main>`.
fn page_head(h: &mut String, scene: &Scene, title: &str) {
    let (t0, t1) = (scene.times.first().copied().unwrap_or(0.0), scene.times.last().copied().unwrap_or(0.0));
    *h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
    *h += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
    *h += "<meta name=\"generator\" content=\"humdyn ";
    *h += env!("CARGO_PKG_VERSION");
    *h += "\">\n";
    let _ = writeln!(h, "<title>{}</title>", escape(title));
    let _ = writeln!(h, "<style>\n{CSS}</style>\n</head>\n<body>");
    let _ = writeln!(h, "<header><h1>{}</h1>", escape(title));
    let _ = writeln!(
        h,
        "<p class=\"sub\">{} · {} bodies · {:.3}–{:.3} s · {} frames · {:.1} kg</p></header>\n<main>",
        escape(&scene.model),
        scene.bodies.len(),
        t0,
        t1,
        scene.len(),
        scene.total_mass
    );
}

/// The story, when the summary tells one: description, expected outcome,
/// outcome.
fn story(h: &mut String, summary: &Value) {
    let text = |k: &str| summary.get(k).filter(|v| !v.is_null());
    if text("description").is_some() || text("expected").is_some() || text("outcome").is_some() {
        *h += "<section class=\"story\">\n";
        if let Some(d) = text("description") {
            let _ = writeln!(h, "<div class=\"description\">{}</div>", value_html(d, 0));
        }
        if let Some(e) = text("expected") {
            let _ = writeln!(h, "<h2>Expected</h2>\n<div class=\"expected\">{}</div>", value_html(e, 0));
        }
        if let Some(o) = text("outcome") {
            outcome(h, o);
        }
        *h += "</section>\n";
    }
}

/// The outcome, with a badge when it says whether it was met (the flag the
/// badge shows is not repeated in the table).
fn outcome(h: &mut String, o: &Value) {
    let badge = match outcome_met(o) {
        Some(true) => "<span class=\"badge met\">met</span>",
        Some(false) => "<span class=\"badge unmet\">not met</span>",
        None => "",
    };
    let mut o = o.clone();
    if let Some(m) = o.as_object_mut().filter(|_| !badge.is_empty()) {
        for k in ["met", "passed", "ok"] {
            if m.get(k).is_some_and(Value::is_boolean) {
                m.remove(k);
                break;
            }
        }
    }
    let _ = writeln!(h, "<h2>Outcome {badge}</h2>\n<div class=\"outcome\">{}</div>", value_html(&o, 0));
}

/// The viewer: the canvas, its legend and message, and the controls.
const VIEWER_SECTION: &str = r#"<section class="viewer-section">
<h2>Motion</h2>
<div id="hd-viewer" class="viewer">
<canvas id="hd-canvas" tabindex="0" aria-label="animated 3D view of the body"></canvas>
<div id="hd-legend" class="legend"></div>
<div id="hd-message" class="message" hidden></div>
</div>
<div class="controls" id="hd-controls">
<button id="hd-play" type="button" title="play / pause (space)">▶ Play</button>
<input id="hd-scrub" type="range" min="0" max="0" step="1" value="0" aria-label="frame">
<span id="hd-time" class="time">t = 0.000 s</span>
<label>speed <select id="hd-speed">
<option value="0.1">0.1×</option><option value="0.25">0.25×</option><option value="0.5">0.5×</option>
<option value="1" selected>1×</option><option value="2">2×</option></select></label>
<label><input id="hd-loop" type="checkbox" checked> loop</label>
<label><input id="hd-forces" type="checkbox" checked> forces</label>
<label><input id="hd-com" type="checkbox" checked> CoM path</label>
<label><input id="hd-ghosts" type="checkbox"> snapshots</label>
<label><input id="hd-follow" type="checkbox"> follow</label>
<button id="hd-reset" type="button" title="reset the camera (double-click)">reset view</button>
</div>
<p class="hint">Drag to orbit, wheel or pinch to zoom, shift-drag or right-drag to pan, double-click to reset;
space plays and pauses, ← → step a frame. <code>animation.gltf</code> beside this page holds the same motion for Blender or any glTF viewer.</p>
</section>
"#;

/// The figures, each an SVG `data:` image with its caption.
fn figures_section(h: &mut String, figures: &[(String, String)]) {
    if figures.is_empty() {
        return;
    }
    *h += "<section class=\"figures\">\n<h2>Figures</h2>\n";
    for (name, svg) in figures {
        let svg = svg.trim_start_matches('\u{feff}').trim();
        let _ = writeln!(
            h,
            "<figure><img alt=\"{0}\" src=\"data:image/svg+xml;base64,{1}\"><figcaption>{0}</figcaption></figure>",
            escape(name),
            base64(svg.as_bytes())
        );
    }
    *h += "</section>\n";
}

/// The summary table: every key of the summary but the story's.
fn summary_section(h: &mut String, summary: &Value) {
    if let Some(o) = summary.as_object() {
        let rest: Vec<(&str, &Value)> =
            o.iter().filter(|(k, _)| !STORY.contains(&k.as_str())).map(|(k, v)| (k.as_str(), v)).collect();
        if !rest.is_empty() {
            *h += "<section class=\"summary\">\n<h2>Summary</h2>\n";
            *h += &table(rest.into_iter(), 0);
            *h += "\n</section>\n";
        }
    }
}

/// The footer, the scene's JSON and the viewer's code; closes the page.
fn page_foot(h: &mut String, scene: &Scene) {
    *h += "</main>\n<footer>Written by humdyn ";
    *h += env!("CARGO_PKG_VERSION");
    *h += ". Everything this page shows is inside it: it opens without a network.</footer>\n";
    let _ =
        writeln!(h, "<script type=\"application/json\" id=\"humdyn-scene\">{}</script>", script_json(&scene.to_json()));
    let _ = writeln!(h, "<script>\n{VIEWER}</script>\n</body>\n</html>");
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn numbers_read_well() {
        assert_eq!(number(3.0), "3");
        assert_eq!(number(0.123456789), "0.123457");
        assert_eq!(number(1437.5123), "1437.51");
        assert_eq!(number(2.5e-9), "2.5e-9");
        assert_eq!(number(1e-7), "1e-7");
        assert_eq!(number(-0.0), "0");
    }

    #[test]
    fn outcomes_in_words_or_flags() {
        assert_eq!(outcome_met(&json!(true)), Some(true));
        assert_eq!(outcome_met(&json!("met: within 3e-7 m")), Some(true));
        assert_eq!(outcome_met(&json!("not met")), Some(false));
        assert_eq!(outcome_met(&json!({"met": false, "detail": "x"})), Some(false));
        assert_eq!(outcome_met(&json!("the body turns")), None);
    }

    #[test]
    fn the_inline_code_cannot_close_its_element() {
        assert!(!VIEWER.to_ascii_lowercase().contains("</script"));
        assert!(!CSS.to_ascii_lowercase().contains("</style"));
    }

    #[test]
    fn json_cannot_close_its_script() {
        let s = script_json(r#"{"a":"</script><!--"}"#);
        assert!(!s.contains('<'));
        let v: Value = serde_json::from_str(&s).unwrap();
        assert_eq!(v["a"], "</script><!--");
    }
}
