//! The standard figure set on a synthetic 2 s walk: every figure is SVG
//! with its title, axis labels with units and legend labels; its PNG has
//! the requested width and something drawn on it; figures whose columns
//! are missing are left out. The PNGs are written to
//! `target/figures-test/` to be looked at.

#![allow(dead_code)]

#[path = "../src/plot.rs"]
mod plot;

#[path = "../src/figures.rs"]
mod figures;

use figures::{Figure, Options, figures, standard_joints, table_figures};
use std::f64::consts::PI;
use std::path::PathBuf;

const MASS: f64 = 70.0;
const BW: f64 = MASS * 9.81;
/// Stride period (s) and the stance fraction of one foot.
const STRIDE: f64 = 1.1;
const STANCE: f64 = 0.62;

/// The phase in [0, 1) of a foot whose heel strikes at `t = offset`.
fn phase(t: f64, offset: f64) -> f64 {
    ((t - offset) / STRIDE).rem_euclid(1.0)
}

/// The vertical reaction of one foot: a double hump over stance (peaks of
/// 1.15 BW, a valley of 0.87 BW).
fn grf_z(p: f64) -> f64 {
    if p >= STANCE {
        return 0.0;
    }
    let s = p / STANCE;
    1.25 * BW * ((PI * s).sin() + 0.3 * (3.0 * PI * s).sin())
}

/// A walking-like table at 200 Hz over 2 s, with the human model's
/// coordinate names, inverse-dynamics moments, two feet's reactions,
/// contacts, CoM, support-leg height and energies.
fn walk() -> (Vec<String>, Vec<Vec<f64>>) {
    let mut labels: Vec<String> =
        ["time", "kinetic_energy", "potential_energy", "total_energy"].map(String::from).into();
    for s in ["r", "l"] {
        labels.extend([format!("hip_{s}_1x"), format!("hip_{s}_2y"), format!("knee_{s}"), format!("ankle_{s}")]);
        labels.extend([format!("hip_{s}_1x_moment"), format!("knee_{s}_moment"), format!("ankle_{s}_moment")]);
    }
    labels.extend(["com_x", "com_y", "com_z", "support_hip_height"].map(String::from));
    for g in ["foot_r", "foot_l"] {
        labels.extend(["x", "y", "z"].map(|a| format!("grf_{g}_{a}")));
    }
    for s in ["r", "l"] {
        labels.extend(["heel", "met1", "toe"].map(|p| format!("contact_{p}_{s}")));
    }
    labels.push("max_penetration".into());
    let mut rows = vec![];
    for i in 0..=400 {
        let t = i as f64 * 0.005;
        let mut row = vec![t];
        let (pr, pl) = (phase(t, 0.0), phase(t, STRIDE / 2.0));
        let com_z = 0.95 + 0.022 * (4.0 * PI * (t - 0.34) / STRIDE).cos();
        let speed = 1.3 - 0.08 * (4.0 * PI * (t - 0.34) / STRIDE).cos();
        let ke = 0.5 * MASS * speed * speed;
        let pe = MASS * 9.81 * com_z;
        row.extend([ke, pe, ke + pe - 0.4 * t]);
        let mut feet = vec![];
        for p in [pr, pl] {
            let w = 2.0 * PI * p;
            // the model's hip flexion is negative, its ankle dorsiflexion too
            let hip = -(0.35 * w.cos() + 0.1);
            // loading response 17 deg, mid-stance 5 deg, swing 62 deg
            let bump = |c: f64, w: f64| (-((p - c) / w).powi(2)).exp();
            let knee = (5.0 + 12.0 * bump(0.14, 0.07) + 57.0 * bump(0.72, 0.11)).to_radians();
            let ankle = -(0.17 * (w + 0.6).sin() - 0.05);
            row.extend([hip, 0.03 * w.sin(), knee, ankle]);
            row.extend([
                -60.0 * (w + 0.3).sin(),
                30.0 * (2.0 * w).sin() + 15.0 * w.cos(),
                90.0 * (PI * p / STANCE).sin().max(0.0),
            ]);
            feet.push(p);
        }
        let x = 1.3 * t;
        row.extend([x, 0.02 * (2.0 * PI * t / STRIDE).sin(), com_z, com_z + 0.05]);
        for &p in &feet {
            let z = grf_z(p);
            let s = (p / STANCE).min(1.0);
            row.extend([if z > 0.0 { -0.22 * z * (2.0 * PI * s).sin() } else { 0.0 }, 0.04 * z, z]);
        }
        for &p in &feet {
            let s = p / STANCE;
            let heel = if s < 0.03 {
                2.0
            } else if s < 0.65 {
                1.0
            } else {
                0.0
            };
            let met = if (0.12..0.95).contains(&s) { 1.0 } else { 0.0 };
            let toe = if (0.55..0.97).contains(&s) {
                1.0
            } else if (0.97..1.0).contains(&s) {
                2.0
            } else {
                0.0
            };
            row.extend([heel, met, toe]);
        }
        row.push(0.001);
        rows.push(row);
    }
    (labels, rows)
}

fn out_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target"));
    let dir = target.join("figures-test");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn standard_figures() -> Vec<Figure> {
    let (labels, rows) = walk();
    let options = Options { title: "synthetic walk".into(), ..Options::standard(&labels, Some(BW)) };
    figures(&labels, &rows, &options).unwrap()
}

/// The width, height and RGBA pixels of a PNG.
fn decode(png: &[u8]) -> (u32, u32, Vec<u8>) {
    let p = resvg::tiny_skia::Pixmap::decode_png(png).unwrap();
    (p.width(), p.height(), p.data().to_vec())
}

fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|s| s.split_once('>').and_then(|(_, r)| r.split_once("</text>")))
        .map(|(t, _)| t.trim().to_string())
        .collect()
}

#[test]
fn the_standard_set_has_titles_units_and_legends() {
    let figs = standard_figures();
    let names: Vec<&str> = figs.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "joint_angles",
            "joint_torques",
            "ground_reaction_forces",
            "com_height",
            "support_leg_height",
            "energies",
            "contact_timeline"
        ]
    );
    let phases = ["right single support", "left single support", "double support"];
    let expect: [(&str, &[&str]); 7] = [
        (
            "joint_angles",
            &["angle (deg)", "right", "left", "hip (+ flexion)", "knee (+ flexion)", "ankle (+ dorsiflexion)"],
        ),
        ("joint_torques", &["moment (N·m)", "right", "left"]),
        (
            "ground_reaction_forces",
            &["force (N)", "right", "left", "total", "1 BW", "vertical", "horizontal x", "horizontal y"],
        ),
        ("com_height", &["height (m)"]),
        ("support_leg_height", &["hip height (m)"]),
        ("energies", &["energy (J)", "energy change (J)", "kinetic", "potential", "total"]),
        ("contact_timeline", &["right foot", "left foot", "heel_r", "toe_l", "stick", "slip"]),
    ];
    for (f, (name, labels)) in figs.iter().zip(expect) {
        assert_eq!(f.name, name);
        assert!(f.svg.trim_start().starts_with("<svg"), "{name}: not SVG");
        assert!(f.svg.trim_end().ends_with("</svg>"), "{name}: not closed");
        let t = texts(&f.svg);
        assert!(f.title.starts_with("synthetic walk: "), "{name}: title {}", f.title);
        assert!(t.contains(&f.title), "{name}: no title text {:?}", f.title);
        assert!(t.iter().any(|s| s == "time (s)"), "{name}: no time axis label");
        for l in labels {
            assert!(t.iter().any(|s| s == l), "{name}: no text {l:?} in {t:?}");
        }
        if name != "contact_timeline" {
            for p in phases {
                assert!(t.iter().any(|s| s == p), "{name}: no phase legend {p:?}");
            }
        }
    }
    // walking peaks at 1.34 BW: a 1 BW line only; at half that weight,
    // 2.7 BW: lines at 1 and 2 BW
    let grf = texts(&figs[2].svg);
    assert!(!grf.iter().any(|s| s == "2 BW"), "{grf:?}");
    let (labels, rows) = walk();
    let half = figures(&labels, &rows, &Options::standard(&labels, Some(BW / 2.0))).unwrap();
    let grf = texts(&half[2].svg);
    assert!(grf.iter().any(|s| s == "2 BW") && !grf.iter().any(|s| s == "3 BW"), "{grf:?}");
    // the phase shading is drawn in its light colours
    let light_right = plot::palette::light(plot::palette::RIGHT, 0.86);
    let hex = format!("#{:02X}{:02X}{:02X}", light_right.0, light_right.1, light_right.2);
    assert!(figs[0].svg.to_uppercase().contains(&hex), "no right-stance shading {hex}");
}

#[test]
fn pngs_have_the_requested_width_and_content() {
    let dir = out_dir();
    for f in standard_figures() {
        let png = f.png(1600).unwrap();
        std::fs::write(dir.join(format!("{}.png", f.name)), &png).unwrap();
        std::fs::write(dir.join(format!("{}.svg", f.name)), &f.svg).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{}", f.name);
        let (w, h, px) = decode(&png);
        assert_eq!(w, 1600, "{}", f.name);
        assert!(h > 200, "{}: {h} px high", f.name);
        let ink = px.chunks(4).filter(|p| p[0] < 200 || p[1] < 200 || p[2] < 200).count();
        // the shading and the sides' colours: pixels that are not grey
        let colour = px.chunks(4).filter(|p| p[..3].iter().max().unwrap() - p[..3].iter().min().unwrap() > 15).count();
        let n = (w * h) as usize;
        assert!(ink > n / 200, "{}: {ink} of {n} pixels drawn", f.name);
        assert!(colour > n / 500, "{}: {colour} of {n} coloured pixels", f.name);
    }
}

#[test]
fn text_is_rendered_with_system_fonts() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="60"><rect width="200" height="60" fill="white"/><text x="10" y="40" font-family="sans-serif" font-size="30">time (s)</text></svg>"#;
    let (w, h, px) = decode(&plot::to_png(svg, 400).unwrap());
    assert_eq!((w, h), (400, 120));
    let dark = px.chunks(4).filter(|p| p[0] < 100).count();
    assert!(dark > 500, "no glyphs drawn ({dark} dark pixels): are fonts installed?");
    assert!(plot::to_png(svg, 0).is_err());
    assert!(plot::to_png("not svg", 100).is_err());
}

#[test]
fn figures_without_their_columns_are_left_out() {
    let (labels, rows) = walk();
    let keep = |names: &[&str]| -> (Vec<String>, Vec<Vec<f64>>) {
        let idx: Vec<usize> =
            labels.iter().enumerate().filter(|(_, l)| names.contains(&l.as_str())).map(|(k, _)| k).collect();
        (
            idx.iter().map(|&k| labels[k].clone()).collect(),
            rows.iter().map(|r| idx.iter().map(|&k| r[k]).collect()).collect(),
        )
    };
    let names = |l: &[String], r: &[Vec<f64>]| -> Vec<String> {
        figures(l, r, &Options::standard(l, Some(BW))).unwrap().into_iter().map(|f| f.name).collect()
    };
    // only the CoM: one figure, no phase shading
    let (l, r) = keep(&["time", "com_z"]);
    assert_eq!(names(&l, &r), ["com_height"]);
    let f = &figures(&l, &r, &Options::default()).unwrap()[0];
    assert!(!texts(&f.svg).iter().any(|t| t.contains("support")), "shading without feet");
    // angles of one side, no torques, feet from contacts alone
    let (l, r) = keep(&["time", "knee_r", "contact_heel_r", "contact_toe_r", "kinetic_energy"]);
    assert_eq!(names(&l, &r), ["joint_angles", "energies", "contact_timeline"]);
    let figs = figures(&l, &r, &Options::standard(&l, None)).unwrap();
    let t = texts(&figs[0].svg);
    assert!(t.iter().any(|s| s == "right") && !t.iter().any(|s| s == "left"));
    assert!(t.iter().any(|s| s == "right single support"));
    assert!(texts(&figs[2].svg).iter().any(|s| s == "stance: a contact closed"));
    // GRF without body weight: no BW lines
    let (l, r) = keep(&["time", "grf_foot_r_z", "grf_foot_l_z"]);
    let figs = figures(&l, &r, &Options::default()).unwrap();
    let names: Vec<&str> = figs.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["ground_reaction_forces", "contact_timeline"]);
    assert!(!texts(&figs[0].svg).iter().any(|s| s.ends_with(" BW")));
    // no time column, or no rows: nothing
    let (l, r) = keep(&["com_z", "knee_r"]);
    assert!(figures(&l, &r, &Options::standard(&l, None)).unwrap().is_empty());
    assert!(figures(&labels, &[], &Options::standard(&labels, None)).unwrap().is_empty());
}

#[test]
fn a_storage_table_gives_the_same_figures() {
    let (labels, rows) = walk();
    let table = humdyn::Table::new("walk", labels.clone(), rows.clone());
    let options = Options::standard(&labels, Some(BW));
    assert_eq!(table_figures(&table, &options).unwrap(), figures(&labels, &rows, &options).unwrap());
}

#[test]
fn standard_joints_by_name() {
    let human: Vec<String> =
        ["time", "hip_r_1x", "hip_l_1x", "knee_r", "knee_l", "ankle_l", "knee_r_moment"].map(String::from).into();
    let j = standard_joints(&human, "", "");
    assert_eq!(j.len(), 3);
    assert_eq!((j[0].right.as_deref(), j[0].left.as_deref(), j[0].negate), (Some("hip_r_1x"), Some("hip_l_1x"), true));
    assert_eq!((j[1].right.as_deref(), j[1].negate), (Some("knee_r"), false));
    assert_eq!((j[2].right.as_deref(), j[2].left.as_deref(), j[2].negate), (None, Some("ankle_l"), true));
    let o = Options::standard(&human, None);
    assert_eq!(o.torques.len(), 1);
    assert_eq!(o.torques[0].right.as_deref(), Some("knee_r_moment"));
    let opensim: Vec<String> =
        ["time", "hip_flexion_r", "knee_angle_r", "ankle_angle_r", "hip_flexion_r_moment"].map(String::from).into();
    let j = standard_joints(&opensim, "", "");
    assert_eq!(
        j.iter().map(|j| j.right.as_deref().unwrap()).collect::<Vec<_>>(),
        ["hip_flexion_r", "knee_angle_r", "ankle_angle_r"]
    );
    assert!(j.iter().all(|j| !j.negate));
    let tau: Vec<String> = ["time", "tau_knee_r", "tau_knee_l"].map(String::from).into();
    assert_eq!(Options::standard(&tau, None).torques[0].left.as_deref(), Some("tau_knee_l"));
}

#[test]
fn the_inverse_comparison_grid_still_draws() {
    let x: Vec<f64> = (0..50).map(|i| i as f64 * 0.02).collect();
    let y: Vec<f64> = x.iter().map(|t| t.sin()).collect();
    let panels = vec![plot::Panel {
        title: "knee_r_moment".into(),
        y_label: "moment (N·m)".into(),
        series: vec![
            plot::Series { label: "reference", x: &x, y: &y, color: (150, 170, 200), width: 5, ..Default::default() },
            plot::Series { label: "humdyn", x: &x, y: &y, color: (200, 60, 40), width: 2, ..Default::default() },
        ],
        ..Default::default()
    }];
    let svg = plot::grid("generalized forces", "time (s)", &panels, 3).unwrap();
    let t = texts(&svg);
    for s in ["generalized forces", "time (s)", "moment (N·m)", "reference", "humdyn", "knee_r_moment"] {
        assert!(t.iter().any(|x| x == s), "no {s:?}");
    }
    std::fs::write(out_dir().join("comparison_grid.png"), plot::to_png(&svg, 1000).unwrap()).unwrap();
}

/// The figures of a storage file or CSV (`.csv`) named by `HUMDYN_FIGURES_FROM`
/// (body weight `HUMDYN_FIGURES_BW`, N), written beside the test PNGs as
/// `file-<name>.png`: `HUMDYN_FIGURES_FROM=run/timeseries.sto cargo test
/// --release -p humdyn-cli --test figures -- --ignored`.
#[test]
#[ignore = "needs HUMDYN_FIGURES_FROM"]
fn figures_of_a_file() {
    let Some(path) = std::env::var_os("HUMDYN_FIGURES_FROM") else { return };
    let path = std::path::Path::new(&path);
    let (labels, rows) = if path.extension().is_some_and(|e| e == "csv") {
        // `#` comment lines, a header, values (NaN allowed)
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines().filter(|l| !l.starts_with('#') && !l.trim().is_empty());
        let labels: Vec<String> = lines.next().unwrap().split(',').map(|s| s.trim().to_string()).collect();
        let rows = lines.map(|l| l.split(',').map(|v| v.trim().parse().unwrap_or(f64::NAN)).collect()).collect();
        (labels, rows)
    } else {
        let t = humdyn::io::sto::parse_file(path).unwrap();
        (t.labels, t.rows)
    };
    let bw = std::env::var("HUMDYN_FIGURES_BW").ok().and_then(|s| s.parse().ok());
    let figs = figures(&labels, &rows, &Options::standard(&labels, bw)).unwrap();
    for f in &figs {
        std::fs::write(out_dir().join(format!("file-{}.png", f.name)), f.png(1600).unwrap()).unwrap();
    }
    println!("{} figures", figs.len());
}

#[test]
fn a_one_sample_flicker_does_not_split_the_shading() {
    let (labels, mut rows) = walk();
    let light = plot::palette::light(plot::palette::RIGHT, 0.86);
    let fill = format!("fill=\"#{:02X}{:02X}{:02X}\"", light.0, light.1, light.2);
    let count = |rows: &[Vec<f64>], min_phase: f64| {
        let options = Options { min_phase, ..Options::standard(&labels, Some(BW)) };
        let figs = figures(&labels, rows, &options).unwrap();
        let com = figs.iter().find(|f| f.name == "com_height").unwrap();
        com.svg.to_uppercase().matches(&fill.to_uppercase()).count()
    };
    let clean = count(&rows, 0.02);
    assert!(clean >= 2, "{clean} right-stance shades");
    // the right foot's reaction drops out for one sample in mid-stance
    let k = labels.iter().position(|l| l == "grf_foot_r_z").unwrap();
    let i = rows.iter().position(|r| r[0] >= 0.35).unwrap();
    rows[i][k] = 0.0;
    assert_eq!(count(&rows, 0.02), clean);
    assert_eq!(count(&rows, 0.0), clean + 1, "without debouncing the flicker splits a phase");
}
