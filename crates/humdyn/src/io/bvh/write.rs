//! The BVH writer: the hierarchy depth first and the motion, in the file's
//! unit and degrees, every number read back to the same value.

use super::Bvh;
use nalgebra::Vector3;

/// Writes a BVH file: the hierarchy (depth first from each root, children
/// in index order, tabs for indentation) and the motion, lengths in
/// `bvh.unit`, angles in degrees, every number with the shortest decimal
/// form that reads back to the same `f64` (so that reading the text again
/// gives the same values to rounding in the unit conversions, ~1e-15
/// relative). Joints not reachable from a root (a parent index that does
/// not exist) are left out.
pub fn write_bvh(bvh: &Bvh) -> String {
    use std::fmt::Write;
    let (m, s) = (&bvh.motion, bvh.unit.metres());
    let mut out = String::from("HIERARCHY\n");
    let n = m.joints.len();
    let mut children: Vec<Vec<usize>> = vec![vec![]; n];
    let mut roots = vec![];
    for (i, j) in m.joints.iter().enumerate() {
        match j.parent {
            None => roots.push(i),
            Some(p) if p < n && p != i => children[p].push(i),
            Some(_) => {}
        }
    }
    let num = |x: f64| format!("{x}");
    let vec3 = |v: &Vector3<f64>| format!("{} {} {}", num(v.x / s), num(v.y / s), num(v.z / s));
    // explicit stack: (joint, depth, opening?)
    let mut order = vec![];
    let mut stack: Vec<(usize, usize, bool)> = roots.iter().rev().map(|&r| (r, 0, true)).collect();
    let mut visited = vec![false; n];
    while let Some((i, depth, open)) = stack.pop() {
        let ind = "\t".repeat(depth);
        if !open {
            if let Some(e) = m.joints[i].end_site {
                let _ = writeln!(out, "{ind}\tEnd Site\n{ind}\t{{\n{ind}\t\tOFFSET {}\n{ind}\t}}", vec3(&e));
            }
            let _ = writeln!(out, "{ind}}}");
            continue;
        }
        if visited[i] {
            continue;
        }
        visited[i] = true;
        order.push(i);
        let j = &m.joints[i];
        let kw = if depth == 0 { "ROOT" } else { "JOINT" };
        let _ = writeln!(out, "{ind}{kw} {}\n{ind}{{\n{ind}\tOFFSET {}", j.name, vec3(&j.offset));
        let names: Vec<&str> = j.channels.iter().map(|c| c.name()).collect();
        let _ = writeln!(
            out,
            "{ind}\tCHANNELS {}{}{}",
            names.len(),
            if names.is_empty() { "" } else { " " },
            names.join(" ")
        );
        stack.push((i, depth, false));
        for &c in children[i].iter().rev() {
            stack.push((c, depth + 1, true));
        }
    }
    let starts = m.channel_starts();
    let _ = writeln!(out, "MOTION\nFrames: {}\nFrame Time: {}", m.frames.len(), num(m.frame_time));
    for row in &m.frames {
        let mut line = String::new();
        for &i in &order {
            let j = &m.joints[i];
            for (k, c) in j.channels.iter().enumerate() {
                let v = row.get(starts[i] + k).copied().unwrap_or(0.0);
                let v = if c.is_rotation() { v.to_degrees() } else { v / s };
                if !line.is_empty() {
                    line.push(' ');
                }
                line.push_str(&num(v));
            }
        }
        out.push_str(&line);
        out.push('\n');
    }
    out
}
