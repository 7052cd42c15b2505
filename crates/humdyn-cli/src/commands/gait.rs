//! The walking figures of the human body, one set for a prescribed run
//! (inverse dynamics, [`super::prescribed`]) and a forward one
//! ([`super::simulate`]), so that the two are judged by the same numbers:
//! the supporting leg's height (paper 001 Fig. 3: the stance hip joint's
//! height over the ground), the ground reactions in body weights and the
//! sagittal joint moments per kg.
//!
//! In a forward run the supporting foot is the one carrying the larger
//! vertical reaction (`grf_foot_r_z`, `grf_foot_l_z`); none carries
//! anything in flight. A foot is in stance while its vertical reaction
//! exceeds [`STANCE`] (20 N, the figures' threshold), and both feet in
//! stance make a double support.

use anyhow::{Context, Result};
use humdyn::Table;
use humdyn::algorithms::forward_kinematics;
use humdyn::contact::{Environment, SurfaceShape};
use humdyn::model::Model;
use nalgebra::Vector3;
use serde_json::{Map, Value, json};

/// Named columns of samples.
pub type Columns = Vec<(String, Vec<f64>)>;

/// A foot is in stance while its vertical reaction exceeds this, N.
pub const STANCE: f64 = 20.0;

/// The feet's contact groups and hip joints, right then left.
const LEGS: [(&str, &str); 2] = [("foot_r", "hip_r"), ("foot_l", "hip_l")];

/// The supporting-leg columns of a forward run of the human body on the
/// ground: `support_foot` (0 right, 1 left, NaN in flight) and
/// `support_hip_height`, the supporting leg's hip joint centre (its thigh
/// frame's origin) over the ground plane, m (NaN in flight). `None` when
/// the model has no `hip_r`/`hip_l` joints, the run no `grf_foot_r_z`/
/// `grf_foot_l_z` columns, or the feet stand on something else than the
/// ground plane of `env` (a trampoline's bed).
pub fn support_columns(model: &Model, table: &Table, env: &Environment) -> Result<Option<Columns>> {
    let hips: Option<Vec<usize>> = LEGS.iter().map(|(_, hip)| model.joint_index(hip)).collect();
    let grf: Option<Vec<Vec<f64>>> = LEGS.iter().map(|(foot, _)| table.column(&format!("grf_{foot}_z"))).collect();
    // the ground: the world's plane, which every foot contact touches
    let ground = env.surfaces.iter().position(|s| s.body == 0 && matches!(s.shape, SurfaceShape::Plane));
    let feet: Vec<_> =
        env.contacts.iter().filter(|c| LEGS.iter().any(|(g, _)| c.group.as_deref() == Some(*g))).collect();
    let ground = ground.filter(|&g| !feet.is_empty() && feet.iter().all(|c| c.surface == g)).map(|g| &env.surfaces[g]);
    let (Some(hips), Some(grf), Some(ground)) = (hips, grf, ground) else { return Ok(None) };
    let origin = ground.placement.trans;
    let normal = ground.placement.rot * Vector3::z();
    let q_names = model.q_names();
    let columns: Vec<usize> = q_names
        .iter()
        .map(|n| table.index(n).with_context(|| format!("the run's samples have no `{n}`")))
        .collect::<Result<_>>()?;
    let mut data = model.data();
    let (mut foot, mut height) = (vec![], vec![]);
    let mut q = vec![0.0; model.nq()];
    for (r, row) in table.rows.iter().enumerate() {
        let support = match (grf[0][r] > STANCE, grf[1][r] > STANCE) {
            (false, false) => None,
            _ => Some(usize::from(grf[1][r] > grf[0][r])),
        };
        for (x, &c) in q.iter_mut().zip(&columns) {
            *x = row[c];
        }
        let h = match support {
            Some(s) => {
                forward_kinematics(model, &mut data, &q).context("the supporting leg's height")?;
                (data.placement(hips[s]).trans - origin).dot(&normal)
            }
            None => f64::NAN,
        };
        foot.push(support.map_or(f64::NAN, |s| s as f64));
        height.push(h);
    }
    Ok(Some(vec![("support_foot".into(), foot), ("support_hip_height".into(), height)]))
}

/// Whether each sample of a forward run is a double support (both feet's
/// vertical reactions above [`STANCE`]) and whether it is a single one.
pub fn support_phases(table: &Table) -> Option<(Vec<bool>, Vec<bool>)> {
    let r = table.column("grf_foot_r_z")?;
    let l = table.column("grf_foot_l_z")?;
    let double = r.iter().zip(&l).map(|(a, b)| *a > STANCE && *b > STANCE).collect();
    let single = r.iter().zip(&l).map(|(a, b)| (*a > STANCE) != (*b > STANCE)).collect();
    Some((double, single))
}

/// The walking figures of `ts`: the supporting hip's lowest and highest
/// height and its range (m) where `ts` has `support_hip_height`; the
/// ground reactions in body weights (`weight`, N) — the total vertical's
/// peak and its least over the samples marked `single` (single support),
/// the largest horizontal force of a foot; the sagittal moments per kg of
/// `mass` — each joint's peak over both sides, from the columns
/// `ankle_<s>_<suffix>`, `knee_<s>_<suffix>`, `hip_<s>_1x_<suffix>`
/// (`suffix`: `moment` for inverse dynamics, `torque` for a forward run),
/// and the largest jump between two samples, scaled to 5 ms.
pub fn walking_figures(ts: &Table, single: &[bool], suffix: &str, mass: f64, weight: f64) -> Map<String, Value> {
    let column = |n: &str| ts.column(n).unwrap_or_default();
    let peak = |v: &[f64]| v.iter().map(|x| x.abs()).filter(|x| x.is_finite()).fold(0.0, f64::max);
    let (r, l) = (column("grf_foot_r_z"), column("grf_foot_l_z"));
    let fz: Vec<f64> = r.iter().zip(&l).map(|(a, b)| a + b).collect();
    let single_min = fz.iter().zip(single).filter(|(_, s)| **s).map(|(f, _)| *f).fold(f64::INFINITY, f64::min);
    let fx = peak(&column("grf_foot_r_x")).max(peak(&column("grf_foot_l_x")));
    let dt = ts.rows.get(1).zip(ts.rows.first()).map_or(f64::NAN, |(b, a)| b[0] - a[0]);
    let mut f = Map::new();
    let h: Vec<f64> = column("support_hip_height").into_iter().filter(|x| x.is_finite()).collect();
    if !h.is_empty() {
        let (lo, hi) = h.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
        f.insert("support_hip_height_min_m".into(), json!(lo));
        f.insert("support_hip_height_max_m".into(), json!(hi));
        f.insert("support_hip_height_range_m".into(), json!(hi - lo));
    }
    f.insert("peak_vertical_grf_bw".into(), json!(peak(&fz) / weight));
    f.insert("single_support_min_vertical_grf_bw".into(), json!(single_min / weight));
    f.insert("foot_horizontal_grf_peak_bw".into(), json!(fx / weight));
    let mut jump = 0.0f64;
    for (joint, name) in [("ankle", "ankle_{s}"), ("knee", "knee_{s}"), ("hip", "hip_{s}_1x")] {
        let mut top = 0.0f64;
        for side in ["r", "l"] {
            let v = column(&format!("{}_{suffix}", name.replace("{s}", side)));
            top = top.max(peak(&v) / mass);
            let step = v.windows(2).map(|w| (w[1] - w[0]).abs()).fold(0.0, f64::max);
            jump = jump.max(step / mass * 0.005 / dt);
        }
        f.insert(format!("{joint}_moment_peak_nm_per_kg"), json!(top));
    }
    f.insert("sagittal_moment_jump_nm_per_kg_per_5ms".into(), json!(jump));
    f
}
