//! `humdyn model picture MODEL [--pose NAME] -o FIGURE.svg`: the model's
//! shapes, joint centres, contact points, markers and centre of mass,
//! drawn from the front and from the side (orthographic projections).

use crate::output::write_atomic;
use anyhow::{Context, Result};
use humdyn::Data;
use humdyn::algorithms as alg;
use humdyn::io::load::load_model;
use humdyn::model::FrameKind;
use humdyn::model::Model;
use humdyn::spatial::Transform;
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

/// The front view and the side view from the right.
fn views() -> [View; 2] {
    [
        View { title: "front", right: Vector3::y(), up: Vector3::z(), away: -Vector3::x() },
        View { title: "side (from the right)", right: Vector3::x(), up: Vector3::z(), away: Vector3::y() },
    ]
}

/// The fills of the trunk, the head and neck, the arms and the legs.
const TRUNK: &str = "#c39bd3";
const HEAD: &str = "#f5cba7";
const ARMS: &str = "#7fb3d5";
const LEGS: &str = "#82c99a";
/// The fills of the joint centres, the contact points and the markers.
const JOINT: &str = "#222";
const CONTACT: &str = "#d62728";
const MARKER: &str = "#1f77b4";

/// The fill of a body's shapes, by its name.
fn colour(body: &str) -> &'static str {
    if body.contains("arm") || body.starts_with("hand") {
        ARMS
    } else if body.contains("thigh") || body.contains("calf") || body.starts_with("foot") {
        LEGS
    } else if body == "head" || body == "neck" {
        HEAD
    } else {
        TRUNK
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

/// A view's panel size, px.
const PANEL: f64 = 420.0;

/// The SVG text of the front and side views.
pub fn picture(model: &Model, q: &[f64], pose: &str) -> Result<String> {
    let mut data = model.data();
    alg::forward_kinematics(model, &mut data, q).context("the pose")?;
    let com = alg::center_of_mass(model, &mut data, q)?;
    let (lo, hi) = bounds(model, &data);
    let scale = PANEL * 0.85 / (hi - lo).max().max(0.1);
    let (w, h) = (2.0 * PANEL + 40.0, PANEL + 110.0);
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
    for (k, v) in views().iter().enumerate() {
        let p = Projection::new(v, 20.0 + k as f64 * PANEL, (&lo, &hi), scale);
        draw_view(&mut o, model, &data, &com, v, &p);
    }
    legend(&mut o, h);
    let _ = writeln!(o, "</svg>");
    Ok(o)
}

/// `placement` in a frame of `body`, in the world.
fn in_world(data: &Data, body: usize, placement: &Transform<f64>) -> Transform<f64> {
    data.placement(body) * placement
}

/// The extent of the drawing, its lowest and highest corners: every frame
/// and every shape's reach along the world axes.
fn bounds(model: &Model, data: &Data) -> (Vector3<f64>, Vector3<f64>) {
    let mut points: Vec<Vector3<f64>> =
        model.frames().iter().map(|f| in_world(data, f.body, &f.placement).trans).collect();
    for s in model.shapes() {
        let x = in_world(data, s.body, &s.placement);
        let e = s.geometry.extents().max();
        for d in [Vector3::x(), Vector3::y(), Vector3::z()] {
            points.push(x.trans + d * e);
            points.push(x.trans - d * e);
        }
    }
    let lo = points.iter().fold(Vector3::repeat(f64::INFINITY), |m, p| m.inf(p));
    let hi = points.iter().fold(Vector3::repeat(f64::NEG_INFINITY), |m, p| m.sup(p));
    (lo, hi)
}

/// A view's panel: where world points fall in the picture (px, y down),
/// the drawing centred across and its top 20 px below the panel's title.
struct Projection {
    x0: f64,
    y0: f64,
    mid_r: f64,
    top: f64,
    scale: f64,
    right: Vector3<f64>,
    up: Vector3<f64>,
}

impl Projection {
    /// The panel of `v` from `x0`, for the drawing's extent `(lo, hi)`
    /// at `scale` px/m.
    fn new(v: &View, x0: f64, (lo, hi): (&Vector3<f64>, &Vector3<f64>), scale: f64) -> Self {
        let mid_r = (lo.dot(&v.right) + hi.dot(&v.right)) / 2.0;
        Self { x0, y0: 50.0, mid_r, top: hi.dot(&v.up), scale, right: v.right, up: v.up }
    }

    /// Where `p` (world) falls.
    fn at(&self, p: &Vector3<f64>) -> Vector2<f64> {
        Vector2::new(
            self.x0 + PANEL / 2.0 + (p.dot(&self.right) - self.mid_r) * self.scale,
            self.y0 + 20.0 + (self.top - p.dot(&self.up)) * self.scale,
        )
    }
}

/// One view: its title, the floor (z = 0), the shapes far ones first, the
/// joint centres and sites, the centre of mass and a scale bar of 0.5 m.
fn draw_view(o: &mut String, model: &Model, data: &Data, com: &Vector3<f64>, v: &View, p: &Projection) {
    let (x0, y0) = (p.x0, p.y0);
    let _ = writeln!(o, r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#, x0 + PANEL / 2.0, y0, v.title);
    let f = p.at(&Vector3::zeros()).y;
    let _ = writeln!(
        o,
        r##"<line x1="{}" y1="{f}" x2="{}" y2="{f}" stroke="#555" stroke-width="1.5"/>"##,
        x0 + 20.0,
        x0 + PANEL - 20.0
    );
    for e in &ellipses(model, data, v, p) {
        let _ = writeln!(
            o,
            r##"<ellipse cx="{:.2}" cy="{:.2}" rx="{:.2}" ry="{:.2}" transform="rotate({:.2} {:.2} {:.2})" fill="{}" fill-opacity="0.85" stroke="#333" stroke-width="0.8"/>"##,
            e.centre.x, e.centre.y, e.radii.x, e.radii.y, e.angle_deg, e.centre.x, e.centre.y, e.fill
        );
    }
    draw_points(o, model, data, p);
    let c = p.at(com);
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
    let bar = 0.5 * p.scale;
    let by = y0 + PANEL - 10.0;
    let _ = writeln!(
        o,
        r##"<line x1="{}" y1="{by}" x2="{}" y2="{by}" stroke="#000" stroke-width="2"/><text x="{}" y="{}" text-anchor="middle">0.5 m</text>"##,
        x0 + 30.0,
        x0 + 30.0 + bar,
        x0 + 30.0 + bar / 2.0,
        by + 16.0
    );
}

/// The shapes seen in `v`: each the projection of its ellipsoid of
/// semi-axes, the far ones first.
fn ellipses(model: &Model, data: &Data, v: &View, p: &Projection) -> Vec<Ellipse> {
    let mut ellipses: Vec<Ellipse> = model
        .shapes()
        .iter()
        .map(|s| {
            let x = in_world(data, s.body, &s.placement);
            let e = s.geometry.extents();
            let a = x.rot * Matrix3::from_diagonal(&e.component_mul(&e)) * x.rot.transpose();
            let pr = nalgebra::Matrix2x3::from_rows(&[v.right.transpose(), v.up.transpose()]);
            let c2: Matrix2<f64> = pr * a * pr.transpose();
            let eig = c2.symmetric_eigen();
            let (i, j) = if eig.eigenvalues[0] >= eig.eigenvalues[1] { (0, 1) } else { (1, 0) };
            let dir = eig.eigenvectors.column(i);
            Ellipse {
                depth: x.trans.dot(&v.away),
                centre: p.at(&x.trans),
                radii: Vector2::new(eig.eigenvalues[i].max(0.0).sqrt(), eig.eigenvalues[j].max(0.0).sqrt()) * p.scale,
                // the picture's y runs down
                angle_deg: (-dir[1]).atan2(dir[0]).to_degrees(),
                fill: colour(&model.body_names()[s.body]),
            }
        })
        .collect();
    ellipses.sort_by(|a, b| b.depth.total_cmp(&a.depth));
    ellipses
}

/// The joint centres (the bodies' origins) and the sites: contact points
/// larger, in red, markers in blue.
fn draw_points(o: &mut String, model: &Model, data: &Data, p: &Projection) {
    for i in 1..model.nbodies() {
        let c = p.at(&data.placement(i).trans);
        let _ = writeln!(o, r##"<circle cx="{:.2}" cy="{:.2}" r="2.6" fill="{JOINT}"/>"##, c.x, c.y);
    }
    for f in model.frames().iter().filter(|f| f.kind == FrameKind::Site) {
        let c = p.at(&in_world(data, f.body, &f.placement).trans);
        let contact = ["heel_", "toe_", "met1_", "met5_", "palm_"].iter().any(|c| f.name.starts_with(c));
        let (r, fill) = if contact { (3.2, CONTACT) } else { (1.8, MARKER) };
        let _ = writeln!(o, r#"<circle cx="{:.2}" cy="{:.2}" r="{r}" fill="{fill}"/>"#, c.x, c.y);
    }
}

/// The legend along the bottom of a picture `h` high.
fn legend(o: &mut String, h: f64) {
    let ly = h - 22.0;
    let legend = [
        (TRUNK, "trunk"),
        (HEAD, "head, neck"),
        (ARMS, "arms"),
        (LEGS, "legs"),
        (JOINT, "joint centres"),
        (CONTACT, "contact points"),
        (MARKER, "markers"),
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
}
