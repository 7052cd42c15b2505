//! `humdyn model picture MODEL [--pose NAME] -o FIGURE.svg`: the model's
//! shapes, joint centres, contact points, markers and centre of mass,
//! drawn from the front and from the side (orthographic projections).

use crate::output::write_atomic;
use anyhow::{Context, Result};
use humdyn::algorithms as alg;
use humdyn::io::load::load_model;
use humdyn::model::FrameKind;
use humdyn::model::Model;
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use std::fmt::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The model file (.toml or .urdf).
    model: PathBuf,
    /// Add a free root joint (URDF input).
    #[arg(long)]
    floating: bool,
    /// The named pose to draw (the neutral configuration if the model has
    /// no such pose).
    #[arg(long, default_value = "standing")]
    pose: String,
    /// The SVG file to write.
    #[arg(short, long)]
    output: PathBuf,
}

/// A view: the world axes that map to the picture's right and up, and the
/// one pointing away from the viewer (for the drawing order).
struct View {
    title: &'static str,
    right: Vector3<f64>,
    up: Vector3<f64>,
    away: Vector3<f64>,
}

fn colour(body: &str) -> &'static str {
    if body.contains("arm") || body.starts_with("hand") {
        "#7fb3d5"
    } else if body.contains("thigh") || body.contains("calf") || body.starts_with("foot") {
        "#82c99a"
    } else if body == "head" || body == "neck" {
        "#f5cba7"
    } else {
        "#c39bd3"
    }
}

struct Ellipse {
    depth: f64,
    centre: Vector2<f64>,
    radii: Vector2<f64>,
    angle_deg: f64,
    fill: &'static str,
}

pub fn run(args: &Args) -> Result<()> {
    let loaded = load_model(&args.model, args.floating)?;
    let model = &loaded.model;
    let q = model.pose(&args.pose).map(|q| q.to_vec()).unwrap_or_else(|| model.neutral().as_slice().to_vec());
    let svg = picture(model, &q, &args.pose)?;
    write_atomic(&args.output, svg.as_bytes())?;
    eprintln!("wrote {}", args.output.display());
    Ok(())
}

/// The SVG text of the front and side views.
pub fn picture(model: &Model, q: &[f64], pose: &str) -> Result<String> {
    let mut data = model.data();
    alg::forward_kinematics(model, &mut data, q).context("the pose")?;
    let com = alg::center_of_mass(model, &mut data, q)?;
    let views = [
        View { title: "front", right: Vector3::y(), up: Vector3::z(), away: -Vector3::x() },
        View { title: "side (from the right)", right: Vector3::x(), up: Vector3::z(), away: Vector3::y() },
    ];
    // extent of the drawing: every shape's projection and every frame
    let mut points: Vec<Vector3<f64>> =
        model.frames().iter().map(|f| (data.placement(f.body) * &f.placement).trans).collect();
    for s in model.shapes() {
        let x = data.placement(s.body) * &s.placement;
        let e = s.geometry.extents().max();
        for d in [Vector3::x(), Vector3::y(), Vector3::z()] {
            points.push(x.trans + d * e);
            points.push(x.trans - d * e);
        }
    }
    let lo = points.iter().fold(Vector3::repeat(f64::INFINITY), |m, p| m.inf(p));
    let hi = points.iter().fold(Vector3::repeat(f64::NEG_INFINITY), |m, p| m.sup(p));
    let extent = (hi - lo).max().max(0.1);
    let panel = 420.0;
    let scale = panel * 0.85 / extent;
    let (w, h) = (2.0 * panel + 40.0, panel + 110.0);
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(o, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        o,
        r#"<text x="{}" y="24" text-anchor="middle" font-size="16">{} — pose “{}”, {:.1} kg, centre of mass {:.3} m above the floor</text>"#,
        w / 2.0,
        model.name(),
        pose,
        model.total_mass(),
        com.z
    );
    for (k, v) in views.iter().enumerate() {
        let x0 = 20.0 + k as f64 * panel;
        let y0 = 50.0;
        let mid_r = (lo.dot(&v.right) + hi.dot(&v.right)) / 2.0;
        let top = hi.dot(&v.up);
        let map = |p: &Vector3<f64>| {
            Vector2::new(x0 + panel / 2.0 + (p.dot(&v.right) - mid_r) * scale, y0 + 20.0 + (top - p.dot(&v.up)) * scale)
        };
        let _ = writeln!(o, r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#, x0 + panel / 2.0, y0, v.title);
        // the floor (z = 0)
        let f = map(&Vector3::zeros()).y;
        let _ = writeln!(
            o,
            r##"<line x1="{}" y1="{f}" x2="{}" y2="{f}" stroke="#555" stroke-width="1.5"/>"##,
            x0 + 20.0,
            x0 + panel - 20.0
        );
        // ellipses, far ones first
        let mut ellipses: Vec<Ellipse> = model
            .shapes()
            .iter()
            .map(|s| {
                let x = data.placement(s.body) * &s.placement;
                let e = s.geometry.extents();
                let a = x.rot * Matrix3::from_diagonal(&e.component_mul(&e)) * x.rot.transpose();
                let p = nalgebra::Matrix2x3::from_rows(&[v.right.transpose(), v.up.transpose()]);
                let c2: Matrix2<f64> = p * a * p.transpose();
                let eig = c2.symmetric_eigen();
                let (i, j) = if eig.eigenvalues[0] >= eig.eigenvalues[1] { (0, 1) } else { (1, 0) };
                let dir = eig.eigenvectors.column(i);
                Ellipse {
                    depth: x.trans.dot(&v.away),
                    centre: map(&x.trans),
                    radii: Vector2::new(eig.eigenvalues[i].max(0.0).sqrt(), eig.eigenvalues[j].max(0.0).sqrt()) * scale,
                    // the picture's y runs down
                    angle_deg: (-dir[1]).atan2(dir[0]).to_degrees(),
                    fill: colour(&model.body_names()[s.body]),
                }
            })
            .collect();
        ellipses.sort_by(|a, b| b.depth.total_cmp(&a.depth));
        for e in &ellipses {
            let _ = writeln!(
                o,
                r##"<ellipse cx="{:.2}" cy="{:.2}" rx="{:.2}" ry="{:.2}" transform="rotate({:.2} {:.2} {:.2})" fill="{}" fill-opacity="0.85" stroke="#333" stroke-width="0.8"/>"##,
                e.centre.x, e.centre.y, e.radii.x, e.radii.y, e.angle_deg, e.centre.x, e.centre.y, e.fill
            );
        }
        // joint centres, sites
        for i in 1..model.nbodies() {
            let p = map(&data.placement(i).trans);
            let _ = writeln!(o, r##"<circle cx="{:.2}" cy="{:.2}" r="2.6" fill="#222"/>"##, p.x, p.y);
        }
        for f in model.frames().iter().filter(|f| f.kind == FrameKind::Site) {
            let p = map(&(data.placement(f.body) * &f.placement).trans);
            let contact = ["heel_", "toe_", "met1_", "met5_", "palm_"].iter().any(|c| f.name.starts_with(c));
            let (r, fill) = if contact { (3.2, "#d62728") } else { (1.8, "#1f77b4") };
            let _ = writeln!(o, r#"<circle cx="{:.2}" cy="{:.2}" r="{r}" fill="{fill}"/>"#, p.x, p.y);
        }
        // the centre of mass
        let c = map(&com);
        let _ = writeln!(
            o,
            r##"<g stroke="#000" stroke-width="1.2"><circle cx="{:.2}" cy="{:.2}" r="6" fill="white"/><line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}"/><line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}"/></g>"##,
            c.x,
            c.y,
            c.x - 6.0,
            c.y,
            c.x + 6.0,
            c.y,
            c.x,
            c.y - 6.0,
            c.x,
            c.y + 6.0
        );
        // a scale bar of 0.5 m
        let bar = 0.5 * scale;
        let by = y0 + panel - 10.0;
        let _ = writeln!(
            o,
            r##"<line x1="{}" y1="{by}" x2="{}" y2="{by}" stroke="#000" stroke-width="2"/><text x="{}" y="{}" text-anchor="middle">0.5 m</text>"##,
            x0 + 30.0,
            x0 + 30.0 + bar,
            x0 + 30.0 + bar / 2.0,
            by + 16.0
        );
    }
    // legend
    let ly = h - 22.0;
    let legend = [
        ("#c39bd3", "trunk"),
        ("#f5cba7", "head, neck"),
        ("#7fb3d5", "arms"),
        ("#82c99a", "legs"),
        ("#222", "joint centres"),
        ("#d62728", "contact points"),
        ("#1f77b4", "markers"),
    ];
    let mut lx = 30.0;
    for (fill, label) in legend {
        let _ = writeln!(
            o,
            r#"<circle cx="{lx}" cy="{}" r="6" fill="{fill}"/><text x="{}" y="{}">{label}</text>"#,
            ly - 4.0,
            lx + 10.0,
            ly
        );
        lx += 24.0 + 7.5 * label.len() as f64;
    }
    let _ = writeln!(o, r#"<text x="{lx}" y="{ly}">⊕ centre of mass</text>"#);
    let _ = writeln!(o, "</svg>");
    Ok(o)
}
