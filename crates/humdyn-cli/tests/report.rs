//! The report of a run as a person gets it: `humdyn run` a scenario, the
//! scene made from its recording (`report::scene::Scene::from_recording`),
//! `humdyn view OUTDIR`, then `report.html` checked for self-containment and
//! its embedded scene, `animation.gltf` checked against its own buffer, and
//! the page opened in headless Chromium (`tools/report-check/check.mjs`):
//! no console errors, the 3D view drawn, play advancing the frames; the
//! screenshots stay in `target/` (`report-screenshot*.png`). Without node,
//! Chromium or the tool's `npm install`, the browser part says SKIPPED (in
//! CI, where `.ci/run` installs them, it must run).

// the report modules, as the command has them (they use only the engine)
#[allow(dead_code)]
#[path = "../src/report/mod.rs"]
mod report;

use humdyn::algorithms::{center_of_mass, forward_kinematics};
use humdyn::human::{HumanOptions, Sex, human};
use humdyn::model::Model;
use humdyn::scenario::Scenario;
use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use report::scene::Scene;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

/// A fresh folder under target/tmp.
fn fresh(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("report").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn humdyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_humdyn")).args(args).current_dir(repo()).output().unwrap()
}

fn succeeds(args: &[&str]) -> String {
    let o = humdyn(args);
    assert!(o.status.success(), "humdyn {args:?} failed:\n{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap()
}

fn fails(args: &[&str]) -> String {
    let o = humdyn(args);
    assert!(!o.status.success(), "humdyn {args:?} should fail");
    String::from_utf8(o.stderr).unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The recording's table from its CSV.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let columns: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    (columns, rows)
}

fn the_human() -> Model {
    human(&HumanOptions::new(1.75, 70.0, Sex::Male)).unwrap()
}

/// A small figure: one line of `y` over `t`.
fn svg_line(title: &str, t: &[f64], y: &[f64]) -> String {
    let (w, h, m) = (640.0, 300.0, 48.0);
    let (t0, t1) = (t[0], *t.last().unwrap());
    let (y0, y1) = y.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let pts: Vec<String> = t
        .iter()
        .zip(y)
        .map(|(&a, &b)| {
            format!(
                "{:.1},{:.1}",
                m + (a - t0) / (t1 - t0) * (w - 2.0 * m),
                h - m - (b - y0) / (y1 - y0) * (h - 2.0 * m)
            )
        })
        .collect();
    format!(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}"><rect width="100%" height="100%" fill="#fff"/><text x="{x}" y="24" font-family="sans-serif" font-size="16" text-anchor="middle">{title}</text><polyline fill="none" stroke="#6a3d9a" stroke-width="2" points="{}"/><text x="{m}" y="{b}" font-family="sans-serif" font-size="12">{t0:.2} s</text><text x="{r}" y="{b}" font-family="sans-serif" font-size="12" text-anchor="end">{t1:.2} s</text><text x="4" y="{m}" font-family="sans-serif" font-size="12">{y1:.3} m</text><text x="4" y="{lb}" font-family="sans-serif" font-size="12">{y0:.3} m</text></svg>"##,
        pts.join(" "),
        x = w / 2.0,
        b = h - 16.0,
        r = w - m,
        lb = h - m
    )
}

/// The report names nothing outside itself: no address but the SVG
/// namespaces, no external script, style sheet or image.
fn check_self_contained(html: &str) {
    for scheme in ["http://", "https://"] {
        for (i, _) in html.match_indices(scheme) {
            let before = &html[i.saturating_sub(16)..i];
            assert!(
                before.ends_with("xmlns=\"") || before.ends_with("xmlns:xlink=\"") || before.ends_with("xmlns:svg=\""),
                "an address in the report: …{}…",
                &html[i.saturating_sub(60)..(i + 60).min(html.len())]
            );
        }
    }
    let lower = html.to_ascii_lowercase();
    for bad in ["<script src", "<link", "@import", "<iframe", "<object", "<embed", "url(", "fetch(", "xmlhttprequest"] {
        assert!(!lower.contains(bad), "the report holds `{bad}`");
    }
    for (i, _) in lower.match_indices(" src=\"") {
        assert!(
            lower[i + 6..].starts_with("data:"),
            "a source that is not inline: {}",
            &html[i..(i + 60).min(html.len())]
        );
    }
    assert!(lower.starts_with("<!doctype html>") && lower.trim_end().ends_with("</html>"));
}

/// The scene embedded in the report.
fn embedded_scene(html: &str) -> Scene {
    let open = "<script type=\"application/json\" id=\"humdyn-scene\">";
    assert_eq!(html.matches(open).count(), 1, "one embedded scene");
    let start = html.find(open).unwrap() + open.len();
    let end = start + html[start..].find("</script>").unwrap();
    Scene::from_json(&html[start..end]).unwrap()
}

/// RFC 4648 base64, decoded.
fn unbase64(s: &str) -> Vec<u8> {
    let val = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        b'/' => 63,
        _ => panic!("not base64: {c}"),
    };
    let s = s.trim_end_matches('=').as_bytes();
    let mut out = vec![];
    for chunk in s.chunks(4) {
        let n = chunk.iter().enumerate().fold(0u32, |n, (k, &c)| n | (u32::from(val(c)) << (18 - 6 * k)));
        for k in 0..chunk.len() - 1 {
            out.push((n >> (16 - 8 * k)) as u8);
        }
    }
    out
}

/// The floats of an accessor.
fn floats(g: &Value, bin: &[u8], accessor: usize) -> Vec<f32> {
    let a = &g["accessors"][accessor];
    let v = &g["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
    let off = v["byteOffset"].as_u64().unwrap_or(0) as usize + a["byteOffset"].as_u64().unwrap_or(0) as usize;
    let n = a["count"].as_u64().unwrap() as usize * components(a["type"].as_str().unwrap());
    (0..n).map(|k| f32::from_le_bytes(bin[off + 4 * k..off + 4 * k + 4].try_into().unwrap())).collect()
}

fn components(t: &str) -> usize {
    match t {
        "SCALAR" => 1,
        "VEC2" => 2,
        "VEC3" => 3,
        "VEC4" => 4,
        "MAT4" => 16,
        t => panic!("accessor type {t}"),
    }
}

/// The glTF is whole and right: its buffer decodes to its byteLength,
/// views are aligned and inside it, accessors fill their views, POSITION
/// and animation inputs have bounds that hold, one node per body, shape,
/// force, the ground and the mass centre, two channels per body, and the
/// bodies' animated placements are the scene's. Returns its size, bytes.
fn check_gltf(text: &str, scene: &Scene) -> usize {
    let g: Value = serde_json::from_str(text).unwrap();
    assert_eq!(g["asset"]["version"], "2.0");
    let buffer = &g["buffers"][0];
    let uri = buffer["uri"].as_str().unwrap();
    let bin = unbase64(uri.strip_prefix("data:application/octet-stream;base64,").expect("an embedded buffer"));
    assert_eq!(bin.len() as u64, buffer["byteLength"].as_u64().unwrap());
    assert_eq!(bin.len() % 4, 0);
    for v in g["bufferViews"].as_array().unwrap() {
        let (off, len) = (v["byteOffset"].as_u64().unwrap(), v["byteLength"].as_u64().unwrap());
        assert_eq!(off % 4, 0, "aligned view {v}");
        assert!(off + len <= bin.len() as u64);
    }
    for (k, a) in g["accessors"].as_array().unwrap().iter().enumerate() {
        let v = &g["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
        let size = match a["componentType"].as_u64().unwrap() {
            5126 | 5125 => 4,
            5123 | 5122 => 2,
            _ => 1,
        };
        let bytes = a["count"].as_u64().unwrap() as usize * components(a["type"].as_str().unwrap()) * size;
        assert_eq!(bytes as u64, v["byteLength"].as_u64().unwrap(), "accessor {k} fills its view");
        if a["componentType"] == 5126 {
            let x = floats(&g, &bin, k);
            let n = components(a["type"].as_str().unwrap());
            for c in 0..n {
                let lo = x.iter().skip(c).step_by(n).cloned().fold(f32::INFINITY, f32::min);
                let hi = x.iter().skip(c).step_by(n).cloned().fold(f32::NEG_INFINITY, f32::max);
                assert_eq!(a["min"][c].as_f64().unwrap() as f32, lo, "accessor {k} min");
                assert_eq!(a["max"][c].as_f64().unwrap() as f32, hi, "accessor {k} max");
            }
        }
    }
    // a shapeless body gets a ball; a model without shapes a rod per joint too
    let shapes: usize = scene.bodies.iter().map(|b| b.shapes.len().max(1)).sum();
    let skeleton = scene.bodies.iter().all(|b| b.shapes.is_empty());
    let rods = if skeleton { scene.bodies.iter().filter(|b| b.parent.is_some()).count() } else { 0 };
    let nodes = g["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), 1 + scene.bodies.len() + shapes + rods + 1 + scene.forces.len() + 1);
    for p in g["meshes"].as_array().unwrap().iter().flat_map(|m| m["primitives"].as_array().unwrap()) {
        let a = &g["accessors"][p["attributes"]["POSITION"].as_u64().unwrap() as usize];
        assert!(a["min"].is_array() && a["max"].is_array(), "POSITION bounds");
    }
    let anim = &g["animations"][0];
    let channels = anim["channels"].as_array().unwrap();
    assert_eq!(channels.len(), 2 * scene.bodies.len() + 3 * scene.forces.len() + 1);
    let samplers = anim["samplers"].as_array().unwrap();
    assert!(samplers.iter().all(|s| s["interpolation"] == "LINEAR"));
    let input = samplers[0]["input"].as_u64().unwrap() as usize;
    let t = floats(&g, &bin, input);
    assert_eq!(t.len(), scene.len());
    assert!(t.windows(2).all(|w| w[1] > w[0]) && t[0] >= 0.0, "times increase from 0");
    assert!(g["accessors"][input]["min"].is_array());
    // body k's translation channel is channel 2k, on node "<body>"
    for (k, body) in scene.bodies.iter().enumerate() {
        let c = &channels[2 * k];
        assert_eq!(c["target"]["path"], "translation");
        assert_eq!(nodes[c["target"]["node"].as_u64().unwrap() as usize]["name"], body.name.as_str());
        let out =
            floats(&g, &bin, samplers[c["sampler"].as_u64().unwrap() as usize]["output"].as_u64().unwrap() as usize);
        for (f, frame) in scene.frames.iter().enumerate() {
            for i in 0..3 {
                assert!((f64::from(out[3 * f + i]) - frame[k][i]).abs() < 1e-5);
            }
        }
    }
    text.len()
}

/// Each body's placement in the scene is the model's forward kinematics of
/// the recorded row, and the mass centre the recorded one.
fn check_placements(model: &Model, scene: &Scene, columns: &[String], rows: &[Vec<f64>]) {
    let q_cols: Vec<usize> = model.q_names().iter().map(|n| columns.iter().position(|c| c == n).unwrap()).collect();
    let mut data = model.data();
    let mut worst = 0.0f64;
    for (f, &t) in scene.times.iter().enumerate() {
        let row = rows.iter().find(|r| r[0] == t).expect("the frame's time is a recorded time");
        let q: Vec<f64> = q_cols.iter().map(|&c| row[c]).collect();
        forward_kinematics(model, &mut data, &q).unwrap();
        for b in 1..model.nbodies() {
            let x = data.placement(b);
            let p = &scene.frames[f][b - 1];
            worst = worst.max((Vector3::new(p[0], p[1], p[2]) - x.trans).norm());
            let r = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(p[3], p[4], p[5], p[6]));
            let want = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(x.rot));
            worst = worst.max(r.angle_to(&want));
        }
        let com = center_of_mass(model, &mut data, &q).unwrap();
        assert!((Vector3::from(scene.com[f]) - com).norm() < 1e-5, "the mass centre at frame {f}");
    }
    assert!(worst < 1e-5, "placements differ from forward kinematics by {worst}");
    for k in 1..scene.len() {
        for b in 0..scene.bodies.len() {
            let (a, c) = (&scene.frames[k - 1][b], &scene.frames[k][b]);
            assert!(a[3] * c[3] + a[4] * c[4] + a[5] * c[5] + a[6] * c[6] > 0.0, "one hemisphere");
        }
    }
}

/// What the browser check measured.
struct Browser {
    result: Value,
}

/// Opens the report in headless Chromium; `None` (after printing SKIPPED)
/// when node, Chromium or playwright-core is not here, outside CI.
fn browser_check(html: &Path, gltf: &Path, shot: &Path) -> Option<Browser> {
    // one browser at a time: the frame rate of software GL on two cores
    static ONE: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _one = ONE.lock().unwrap_or_else(|e| e.into_inner());
    let tool = repo().join("tools/report-check");
    let chromium = std::env::var_os("CHROMIUM").map(PathBuf::from).unwrap_or_else(|| "/usr/bin/chromium".into());
    let node = Command::new("node").arg("--version").output().is_ok_and(|o| o.status.success());
    let mut missing = vec![];
    if !node {
        missing.push("node is not on the PATH".to_string());
    }
    if !chromium.is_file() {
        missing.push(format!("no Chromium at {} (apt-get install chromium, or set CHROMIUM)", chromium.display()));
    }
    if !tool.join("node_modules/playwright-core").is_dir() {
        missing.push(format!("playwright-core is not installed (cd {} && npm ci)", tool.display()));
    }
    if !missing.is_empty() {
        let ci = std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "false" && v != "0");
        assert!(!ci, "the browser check must run in CI: {}", missing.join("; "));
        println!("SKIPPED browser check: {}", missing.join("; "));
        return None;
    }
    let out = Command::new("node")
        .arg(tool.join("check.mjs"))
        .args([html, shot, gltf])
        .env("CHROMIUM", &chromium)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    print!("{stdout}");
    assert!(out.status.success(), "the browser check failed:\n{stdout}\n{stderr}");
    let line = stdout.lines().find_map(|l| l.strip_prefix("REPORT-CHECK ")).expect("the check's result line");
    let result: Value = serde_json::from_str(line).unwrap();
    println!("screenshots: {} and {}", shot.display(), result["page_screenshot"].as_str().unwrap_or(""));
    Some(Browser { result })
}

/// target/ (the screenshots stay there).
fn target_dir() -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).parent().unwrap().to_path_buf()
}

#[test]
fn a_somersault_in_flight_as_a_report_in_a_browser() {
    let out = fresh("somersault");
    let scenario_path = repo().join("scenarios/somersault-flight.toml");
    succeeds(&["run", s(&scenario_path), "-o", s(&out)]);
    let (columns, rows) = read_csv(&out.join("timeseries.csv"));
    let model = the_human();
    let scene = Scene::from_recording(&model, &columns, &rows, None).unwrap();

    // 161 samples at 200 Hz, every 4th kept: 50 frames per second
    assert_eq!(rows.len(), 161);
    assert_eq!(scene.len(), 41);
    assert_eq!(scene.times[1], rows[4][0]);
    assert_eq!(scene.bodies.len(), 17);
    assert_eq!(scene.bodies.iter().filter(|b| b.shapes.len() == 1).count(), 17, "one ellipsoid per segment");
    assert!(scene.forces.is_empty(), "no contacts in flight");
    assert_eq!((scene.up, scene.ground.normal, scene.ground.contact), ([0.0, 0.0, 1.0], [0.0, 0.0, 1.0], false));
    check_placements(&model, &scene, &columns, &rows);
    assert_eq!(Scene::from_json(&scene.to_json()).unwrap(), scene);

    // the run's story: the scenario's words and one check of its outcome,
    // the mass centre's apex on the ballistic parabola (v²/2g above the start)
    let scenario = Scenario::from_file(&scenario_path).unwrap();
    let com_z: Vec<f64> = rows.iter().map(|r| r[columns.iter().position(|c| c == "com_z").unwrap()]).collect();
    let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let apex = com_z.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let com_vz0 = 3.99; // the expected text's (0.34, 0, 3.99) m/s
    let want = com_z[0] + com_vz0 * com_vz0 / (2.0 * 9.81);
    let passed = (apex - want).abs() < 5e-3;
    assert!(passed, "apex {apex} m, ballistic {want} m");
    let mut summary: Value = serde_json::from_str(&std::fs::read_to_string(out.join("stats.json")).unwrap()).unwrap();
    summary["description"] = json!(scenario.description);
    summary["expected"] = json!(scenario.expected);
    summary["outcome"] = json!({"met": passed, "checks": [{
        "name": "ballistic apex", "column": "com_z", "statistic": "max",
        "min": want - 5e-3, "max": want + 5e-3, "value": apex, "passed": passed,
    }]});
    std::fs::write(out.join("summary.json"), serde_json::to_string_pretty(&summary).unwrap()).unwrap();
    std::fs::write(out.join("scene.json"), scene.to_json()).unwrap();
    std::fs::write(out.join("com_height.svg"), svg_line("Mass-centre height", &t, &com_z)).unwrap();

    let printed = succeeds(&["view", s(&out)]);
    assert_eq!(printed.trim(), s(&out.join("report.html")), "view prints the report's path");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    check_self_contained(&html);
    assert_eq!(embedded_scene(&html), scene);
    assert!(html.contains("A 1.75 m, 70 kg man leaves the ground at 4 m/s upwards"), "the description");
    assert!(html.contains("<h2>Expected</h2>") && html.contains("ballistic parabola"), "the expected outcome");
    assert!(html.contains("<span class=\"badge met\">met</span>"), "the outcome, met");
    assert!(html.contains("data:image/svg+xml;base64,") && html.contains("<figcaption>Com height</figcaption>"));
    assert!(html.contains("<th>max constraint drift</th>"), "the statistics as a table");
    assert!(html.contains("<canvas id=\"hd-canvas\""));
    let gltf = std::fs::read_to_string(out.join("animation.gltf")).unwrap();
    let gltf_size = check_gltf(&gltf, &scene);
    println!(
        "report.html {} bytes (scene.json {} bytes), animation.gltf {gltf_size} bytes, {} frames",
        html.len(),
        scene.to_json().len(),
        scene.len()
    );

    // a second view refreshes the files in place
    std::fs::remove_file(out.join("com_height.svg")).unwrap();
    succeeds(&["view", s(&out)]);
    let again = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(!again.contains("<figcaption>Com height</figcaption>"), "the report follows the folder");

    // the page in a browser: let it show the figure again
    std::fs::write(out.join("com_height.svg"), svg_line("Mass-centre height", &t, &com_z)).unwrap();
    succeeds(&["view", s(&out)]);
    let shot = target_dir().join("report-screenshot.png");
    if let Some(b) = browser_check(&out.join("report.html"), &out.join("animation.gltf"), &shot) {
        let r = &b.result;
        assert_eq!(r["frames"], 41);
        assert!(r["frame_after_500ms"].as_u64().unwrap() >= 2, "half a second is up to 25 frames: {r}");
        assert_eq!(r["gltf"]["errors"], 0);
        assert!(shot.is_file());
    }
}

#[test]
fn a_landing_on_the_ground_shows_its_ground_reactions() {
    let out = fresh("landing");
    let scenario = out.join("landing.toml");
    std::fs::write(
        &scenario,
        r#"description = "A 1.75 m, 70 kg man lands on his feet at 1.2 m/s, holding his standing posture."
expected = "The feet take the landing; the ground reactions rise to carry the body weight."
[body]
human = { height = 1.75, mass = 70.0, sex = "male" }
[initial]
pose = "standing"
velocities = { root_vz = -1.2, root_vx = 0.3 }
[forces]
damping = true
limits = true
hold_pose = { stiffness = 2e3, damping = 60 }
[environment]
feet = true
[simulation]
duration = 0.6
rate = 100.0
formulation = "reduced"
integrator = "bdf"
"#,
    )
    .unwrap();
    succeeds(&["run", s(&scenario), "-o", s(&out)]);
    let (columns, rows) = read_csv(&out.join("timeseries.csv"));
    let model = the_human();
    let scene = Scene::from_recording(&model, &columns, &rows, Some((0.0, [0.0, 0.0, 1.0]))).unwrap();
    assert_eq!((rows.len(), scene.len()), (61, 31), "100 Hz becomes 50 frames a second");
    assert!(scene.ground.contact);
    let names: Vec<&str> = scene.forces.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["foot_r", "foot_l"]);
    check_placements(&model, &scene, &columns, &rows);
    // no force before the touch: the centre of pressure is absent (null
    // in the JSON, NaN again when read)
    assert!(scene.forces.iter().all(|f| f.point[0][0].is_nan()));
    assert!(scene.to_json().contains("[null,null,null]"));
    let back = Scene::from_json(&scene.to_json()).unwrap();
    assert!(back.forces[0].point[0][0].is_nan() && back.forces[0].force == scene.forces[0].force);
    // at the end the feet carry the body (still settling: within 10 %)
    let last = scene.len() - 1;
    let vertical: f64 = scene.forces.iter().map(|f| f.force[last][2]).sum();
    let weight = scene.body_weight();
    assert!((vertical / weight - 1.0).abs() < 0.1, "ground reactions {vertical} N, weight {weight} N");
    for f in &scene.forces {
        let p = f.point[last];
        assert!(p[2].abs() < 1e-6, "{}'s centre of pressure on the ground: {p:?}", f.name);
    }

    std::fs::write(out.join("scene.json"), scene.to_json()).unwrap();
    // no summary.json: the statistics stand in
    let printed = succeeds(&["view", s(&out)]);
    assert_eq!(printed.trim(), s(&out.join("report.html")));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    check_self_contained(&html);
    assert!(html.contains("<th>contact events</th>"), "stats.json's keys");
    let gltf = std::fs::read_to_string(out.join("animation.gltf")).unwrap();
    check_gltf(&gltf, &scene);
    let g: Value = serde_json::from_str(&gltf).unwrap();
    let arrows =
        g["nodes"].as_array().unwrap().iter().filter(|n| n["name"].as_str().unwrap().starts_with("force_")).count();
    assert_eq!(arrows, 2);

    let shot = target_dir().join("report-screenshot-landing.png");
    if let Some(b) = browser_check(&out.join("report.html"), &out.join("animation.gltf"), &shot) {
        assert!(b.result["frame_after_500ms"].as_u64().unwrap() >= 2, "{}", b.result);
    }
}

#[test]
fn view_names_what_is_missing() {
    let out = fresh("missing");
    let e = fails(&["view", s(&out)]);
    assert!(e.contains("scene.json"), "{e}");
    let model = the_human();
    let q = model.pose("standing").unwrap().to_vec();
    let scene = Scene::from_frames(&model, &[0.0, 0.1], &[q.clone(), q], vec![], None).unwrap();
    std::fs::write(out.join("scene.json"), scene.to_json()).unwrap();
    let e = fails(&["view", s(&out)]);
    assert!(e.contains("summary.json") && e.contains("stats.json"), "{e}");
    std::fs::write(out.join("summary.json"), "{\"title\": 1,").unwrap();
    let e = fails(&["view", s(&out)]);
    assert!(e.contains("summary.json") && e.contains("not a JSON file"), "{e}");
    std::fs::write(out.join("summary.json"), "{\"title\": \"Standing\"}").unwrap();
    std::fs::write(out.join("scene.json"), "{\"format\": \"something else\"}").unwrap();
    let e = fails(&["view", s(&out)]);
    assert!(e.contains("scene.json") && e.contains("not a scene file"), "{e}");
    std::fs::write(out.join("scene.json"), scene.to_json()).unwrap();
    succeeds(&["view", s(&out)]);
    let e = fails(&["view", s(&out.join("nowhere"))]);
    assert!(e.contains("nowhere") && e.contains("no such folder"), "{e}");
}

#[test]
fn scenes_from_frames_check_their_inputs() {
    let model = the_human();
    let q = model.pose("standing").unwrap().to_vec();
    assert!(Scene::from_frames(&model, &[], &[], vec![], None).unwrap_err().contains("no frames"));
    let e = Scene::from_frames(&model, &[0.0, 0.0], &[q.clone(), q.clone()], vec![], None).unwrap_err();
    assert!(e.contains("increase"), "{e}");
    let e = Scene::from_frames(&model, &[0.0], &[q[..5].to_vec()], vec![], None).unwrap_err();
    assert!(e.contains("q"), "{e}");
    let mut bad = q.clone();
    bad[9] = f64::NAN;
    let e = Scene::from_frames(&model, &[0.0], &[bad], vec![], None).unwrap_err();
    assert!(e.contains("coordinate 9"), "{e}");
    let e = Scene::from_recording(&model, &["time".into()], &[vec![0.0]], None).unwrap_err();
    assert!(e.contains("root_x") || e.contains("column"), "{e}");
    // a 1 kHz run keeps 60 frames a second at most, and its last frame
    let times: Vec<f64> = (0..=1000).map(|k| k as f64 * 1e-3).collect();
    let qs = vec![q; times.len()];
    let scene = Scene::from_frames(&model, &times, &qs, vec![], None).unwrap();
    assert!(scene.len() <= 62 && scene.len() >= 50, "{} frames", scene.len());
    assert_eq!(*scene.times.last().unwrap(), 1.0);
}

#[test]
fn a_y_up_model_without_shapes_is_drawn_as_a_skeleton() {
    // OpenSim's legs: +y up (gravity along -y), no segment shapes, the
    // pelvis sliding up and the hips swinging
    let model = humdyn::io::load::load_model(&repo().join("models/osim_legs.osim"), false).unwrap().model;
    assert!(model.shapes().is_empty());
    let names = model.q_names();
    let at = |n: &str| names.iter().position(|x| x == n).unwrap();
    let times: Vec<f64> = (0..=30).map(|k| k as f64 / 30.0).collect();
    let qs: Vec<Vec<f64>> = times
        .iter()
        .map(|&t| {
            let mut q = model.neutral().as_slice().to_vec();
            q[at("pelvis_ty")] = 0.95 + 0.05 * (std::f64::consts::TAU * t).sin();
            q[at("hip_flexion_r")] = 0.5 * (std::f64::consts::TAU * t).sin();
            q[at("hip_flexion_l")] = -0.5 * (std::f64::consts::TAU * t).sin();
            q[at("knee_angle_r")] = -0.4 * (1.0 - (std::f64::consts::TAU * t).cos());
            q
        })
        .collect();
    let scene = Scene::from_frames(&model, &times, &qs, vec![], None).unwrap();
    assert_eq!(scene.up, [0.0, 1.0, 0.0]);
    assert_eq!(scene.ground.normal, [0.0, 1.0, 0.0]);
    assert!(scene.bodies.iter().all(|b| b.shapes.is_empty()));
    let out = fresh("osim-legs");
    std::fs::write(out.join("scene.json"), scene.to_json()).unwrap();
    std::fs::write(out.join("summary.json"), r#"{"title": "OpenSim legs", "model": "osim_legs"}"#).unwrap();
    succeeds(&["view", s(&out)]);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    check_self_contained(&html);
    assert!(html.contains("<title>OpenSim legs</title>"));
    let gltf = std::fs::read_to_string(out.join("animation.gltf")).unwrap();
    check_gltf(&gltf, &scene);
    let g: Value = serde_json::from_str(&gltf).unwrap();
    let r: Vec<f64> = g["nodes"][0]["rotation"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!((r[3].abs() - 1.0).abs() < 1e-12, "y up needs no turn: {r:?}");
    let shot = target_dir().join("report-screenshot-yup.png");
    if let Some(b) = browser_check(&out.join("report.html"), &out.join("animation.gltf"), &shot) {
        assert!(b.result["frame_after_500ms"].as_u64().unwrap() >= 2, "{}", b.result);
    }
}
