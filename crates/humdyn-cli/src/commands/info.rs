//! `humdyn model info FILE [--floating] [--json]`: bodies, joints, sizes,
//! total mass, the tree and the chains.

use crate::output::print_stdout;
use anyhow::Result;
use humdyn::algorithms as alg;
use humdyn::io::load::load_model;
use humdyn::model::Layout;
use humdyn::model::Model;
use humdyn::spatial::rotation::Axis;
use nalgebra::Vector3;
use serde_json::{Value, json};
use std::fmt::Write;
use std::path::PathBuf;

/// `writeln!` into a String (which cannot fail).
macro_rules! outln {
    ($o:expr, $($t:tt)*) => {{
        let _ = writeln!($o, $($t)*);
    }};
}

#[derive(clap::Args)]
pub struct Args {
    /// The model file (.urdf).
    file: PathBuf,
    /// Add a free root joint (URDF input).
    #[arg(long)]
    floating: bool,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

/// The joint list of `model info --json` and `eval`, with the
/// configuration indices of `layout`.
pub fn joints_json(model: &Model, layout: Layout) -> Vec<Value> {
    let idx_q = model.layout_idx_q(layout);
    (1..model.nbodies())
        .map(|i| {
            let j = model.joint(i);
            let nq = if i + 1 < model.nbodies() { idx_q[i + 1] - idx_q[i] } else { model.layout_nq(layout) - idx_q[i] };
            json!({
                "name": j.name(),
                "type": j.kind().type_name(),
                "parent": model.body_names()[model.parents()[i]],
                "child": model.body_names()[i],
                "idx_q": idx_q[i],
                "nq": nq,
                "idx_v": model.idx_v(i),
                "nv": j.kind().nv(),
            })
        })
        .collect()
}

fn finite_or_null(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

/// A segment's length along its own z axis: to its farthest child joint,
/// or, for an end segment, its ellipsoid's extent (0 when it has neither).
fn segment_length(model: &Model, body: usize) -> f64 {
    let children = (body + 1..model.nbodies()).filter(|&c| model.parents()[c] == body);
    let to_child = children.map(|c| model.joint_placements()[c].trans.z.abs()).fold(0.0, f64::max);
    if to_child > 0.0 {
        return to_child;
    }
    model
        .shapes()
        .iter()
        .filter(|s| s.body == body)
        .map(|s| 2.0 * (s.placement.rot * s.geometry.extents()).z.abs())
        .fold(0.0, f64::max)
}

/// An axis as a letter when it is a frame axis, else as a vector.
fn axis_json(a: &Vector3<f64>) -> Value {
    match Axis::aligned_with(a) {
        Some(ax) => json!(ax.letter().to_string()),
        None => json!(a.as_slice()),
    }
}

/// The mass centre's height in the model's "standing" pose, if it has one.
fn standing_com_height(model: &Model) -> Option<f64> {
    let q = model.pose("standing")?;
    let mut data = model.data();
    alg::center_of_mass(model, &mut data, q).ok().map(|c| c.z)
}

fn info_json(model: &Model) -> Value {
    let bodies: Vec<Value> = (1..model.nbodies())
        .map(|i| {
            let inertia = &model.inertias()[i];
            let ic = inertia.inertia_about_com();
            json!({
                "name": model.body_names()[i],
                "mass": inertia.mass(),
                "com": inertia.com().as_slice(),
                "inertia": (0..3).map(|r| (0..3).map(|c| ic[(r, c)]).collect::<Vec<_>>()).collect::<Vec<_>>(),
                "parent_joint": model.joint(i).name(),
                "length": segment_length(model, i),
            })
        })
        .collect();
    let mut joints = joints_json(model, Layout::Native);
    for (k, j) in joints.iter_mut().enumerate() {
        let joint = model.joint(k + 1);
        j["lower"] = json!(joint.lower_limits().iter().map(|&x| finite_or_null(x)).collect::<Vec<_>>());
        j["upper"] = json!(joint.upper_limits().iter().map(|&x| finite_or_null(x)).collect::<Vec<_>>());
        j["limits"] = json!(
            joint
                .axis_limits()
                .iter()
                .map(|l| json!({
                    "axis": axis_json(&l.axis),
                    "kind": if l.rotation { "rotation" } else { "translation" },
                    "min": finite_or_null(l.min),
                    "max": finite_or_null(l.max),
                }))
                .collect::<Vec<_>>()
        );
    }
    let chains: Vec<Value> = model
        .chains()
        .iter()
        .map(|c| {
            json!({
                "name": c.name,
                "joints": c.bodies.iter().map(|&b| model.joint(b).name()).collect::<Vec<_>>(),
                "dof": c.ndof(),
            })
        })
        .collect();
    let frames: Vec<Value> = model
        .frames()
        .iter()
        .map(|f| json!({"name": f.name, "body": model.body_names()[f.body], "kind": format!("{:?}", f.kind).to_lowercase()}))
        .collect();
    json!({
        "name": model.name(),
        "nq": model.nq(),
        "nv": model.nv(),
        "total_mass": model.total_mass(),
        "world_mass": model.inertias()[0].mass(),
        "standing_com_height": standing_com_height(model),
        "bodies": bodies,
        "joints": joints,
        "chains": chains,
        "frames": frames,
    })
}

fn tree_lines(model: &Model, body: usize, prefix: &str, out: &mut Vec<String>) {
    let children: Vec<usize> = (body + 1..model.nbodies()).filter(|&c| model.parents()[c] == body).collect();
    for (k, &c) in children.iter().enumerate() {
        let last = k + 1 == children.len();
        let j = model.joint(c);
        out.push(format!(
            "{prefix}{}{} ({}, {} dof) → {}",
            if last { "└─ " } else { "├─ " },
            j.name(),
            j.kind().type_name(),
            j.kind().nv(),
            model.body_names()[c]
        ));
        let p = format!("{prefix}{}", if last { "   " } else { "│  " });
        tree_lines(model, c, &p, out);
    }
}

/// Limits as `axis [min, max]` in degrees for rotations, m for translations.
fn fmt_limits(joint: &humdyn::model::Joint) -> String {
    let parts: Vec<String> = joint
        .axis_limits()
        .iter()
        .map(|l| {
            let axis = match Axis::aligned_with(&l.axis) {
                Some(a) => a.letter().to_string(),
                None => format!("({:.2},{:.2},{:.2})", l.axis.x, l.axis.y, l.axis.z),
            };
            if l.rotation {
                format!("{axis} [{:.0}°, {:.0}°]", l.min.to_degrees(), l.max.to_degrees())
            } else {
                format!("{axis} [{:.3}, {:.3}] m", l.min, l.max)
            }
        })
        .collect();
    parts.join("  ")
}

pub fn run(args: &Args) -> Result<()> {
    let loaded = load_model(&args.file, args.floating)?;
    let model = &loaded.model;
    let mut o = String::new();
    if args.json {
        print_stdout(&format!("{}\n", serde_json::to_string_pretty(&info_json(model))?))?;
        return Ok(());
    }
    outln!(o, "model {} ({})", model.name(), args.file.display());
    outln!(
        o,
        "nq {}, nv {}, {} bodies, total mass {:.3} kg{}",
        model.nq(),
        model.nv(),
        model.nbodies() - 1,
        model.total_mass(),
        if model.inertias()[0].mass() > 0.0 {
            format!(" ({:.3} kg welded to the world)", model.inertias()[0].mass())
        } else {
            String::new()
        }
    );
    if let Some(h) = standing_com_height(model) {
        outln!(o, "standing centre of mass height {h:.4} m (pose \"standing\")");
    }
    outln!(o, "\nsegments:");
    outln!(
        o,
        "  {:<16} {:>9} {:>9}  {:<28} {:<32} {}",
        "name",
        "mass (kg)",
        "length(m)",
        "mass centre (m, body frame)",
        "inertia about it (kg·m², xx yy zz)",
        "joint"
    );
    for i in 1..model.nbodies() {
        let inertia = &model.inertias()[i];
        let c = inertia.com();
        let ic = inertia.inertia_about_com();
        outln!(
            o,
            "  {:<16} {:>9.4} {:>9.4}  [{:>7.4}, {:>7.4}, {:>7.4}]  {:>9.5} {:>9.5} {:>9.5}     {}",
            model.body_names()[i],
            inertia.mass(),
            segment_length(model, i),
            c.x,
            c.y,
            c.z,
            ic[(0, 0)],
            ic[(1, 1)],
            ic[(2, 2)],
            model.joint(i).name()
        );
    }
    outln!(o, "\njoints:");
    outln!(o, "  {:<20} {:<10} {:>3} {:>6} {:>6}  limits (axis [min, max])", "name", "type", "dof", "idx_q", "idx_v");
    for i in 1..model.nbodies() {
        let j = model.joint(i);
        outln!(
            o,
            "  {:<20} {:<10} {:>3} {:>6} {:>6}  {}",
            j.name(),
            j.kind().type_name(),
            j.kind().nv(),
            model.idx_q(i),
            model.idx_v(i),
            fmt_limits(j)
        );
    }
    outln!(o, "\ntree:\nworld");
    let mut lines = vec![];
    tree_lines(model, 0, "", &mut lines);
    for l in lines {
        outln!(o, "{l}");
    }
    outln!(o, "\nchains (paper 000):");
    for c in model.chains() {
        let names: Vec<&str> = c.bodies.iter().map(|&b| model.body_names()[b].as_str()).collect();
        outln!(o, "  {:<20} N = {:>2}  from {}: {}", c.name, c.ndof(), model.body_names()[c.base], names.join(" → "));
    }
    if !loaded.notes.is_empty() {
        outln!(o, "\nimport notes ({}):", loaded.notes.len());
        for n in &loaded.notes {
            outln!(o, "  {n}");
        }
    }
    print_stdout(&o)
}
