//! The scene of a run, as the report's viewer and the glTF export draw it:
//! the model's bodies and their shapes, the ground, the bodies' world
//! placements frame by frame, force tracks (ground reactions at their
//! centres of pressure) and the whole-body mass centre. Written as
//! `OUTDIR/scene.json`; `docs/report.md` describes the format.
//!
//! Conventions: world coordinates of the model (m, N); quaternions in
//! humdyn's order `[w, x, y, z]`, kept in one hemisphere from frame to
//! frame so that linear interpolation between frames takes the short way;
//! a value that is absent (a centre of pressure while the foot is in the
//! air) is NaN in memory and `null` in the JSON.

use humdyn::algorithms::{center_of_mass, forward_kinematics};
use humdyn::model::Model;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// The most frames per second a scene keeps: faster runs are decimated
/// (every k-th sample and the last; the kept samples keep their times).
pub const MAX_FRAME_RATE: f64 = 60.0;

/// The `format` value of a scene file.
pub const FORMAT: &str = "humdyn-scene";

/// The version of the scene format.
pub const VERSION: u32 = 1;

/// What the report's viewer and the glTF export draw.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    /// Always [`FORMAT`].
    pub format: String,
    /// The format's version, [`VERSION`].
    pub version: u32,
    /// The model's name.
    pub model: String,
    /// The model's total mass, kg.
    pub total_mass: f64,
    /// Gravity, world, m/s².
    pub gravity: [f64; 3],
    /// The world's up direction (unit): against gravity, +z without
    /// gravity.
    pub up: [f64; 3],
    /// The ground plane.
    pub ground: Ground,
    /// The moving bodies (the model's bodies without the world), in the
    /// model's order.
    pub bodies: Vec<SceneBody>,
    /// The frames' times, s, increasing.
    pub times: Vec<f64>,
    /// Per frame, per body (as [`Scene::bodies`]) its world placement
    /// `[x, y, z, qw, qx, qy, qz]` (m; unit quaternion of the body's
    /// orientation).
    pub frames: Vec<Vec<[f64; 7]>>,
    /// Forces to draw as arrows.
    pub forces: Vec<ForceTrack>,
    /// The whole-body mass centre per frame, world, m.
    pub com: Vec<[f64; 3]>,
}

/// A plane: the ground.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ground {
    /// A point of the plane, world, m.
    pub point: [f64; 3],
    /// Its outward unit normal, world.
    pub normal: [f64; 3],
    /// Whether the run had this ground as a contact surface (false: the
    /// default plane drawn for orientation).
    pub contact: bool,
}

/// A moving body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SceneBody {
    /// Its name.
    pub name: String,
    /// Its parent's index in [`Scene::bodies`] (`None`: the world).
    pub parent: Option<usize>,
    /// Its colour, linear RGB in 0..1 (by kinematic chain and side).
    pub color: [f64; 3],
    /// Its shapes.
    pub shapes: Vec<SceneShape>,
}

/// A shape on a body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SceneShape {
    /// Its geometry, centred at the shape frame's origin.
    pub geometry: SceneGeometry,
    /// The shape frame's origin in the body frame, m.
    pub position: [f64; 3],
    /// The shape frame's orientation in the body frame, `[w, x, y, z]`.
    pub rotation: [f64; 4],
}

/// A shape's geometry, in its own frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum SceneGeometry {
    /// An ellipsoid with these semi-axes along x, y, z, m.
    Ellipsoid {
        /// Semi-axes, m.
        semi_axes: [f64; 3],
    },
    /// A sphere, m.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// A box with these half extents along x, y, z, m.
    Box {
        /// Half extents, m.
        half_extents: [f64; 3],
    },
}

impl SceneGeometry {
    /// The semi-axes of the ellipsoid, sphere or box, m.
    pub fn extents(&self) -> [f64; 3] {
        match *self {
            SceneGeometry::Ellipsoid { semi_axes } => semi_axes,
            SceneGeometry::Sphere { radius } => [radius; 3],
            SceneGeometry::Box { half_extents } => half_extents,
        }
    }
}

/// A force over time, drawn as an arrow from its point of application.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ForceTrack {
    /// Its name (a contact group: `foot_r`).
    pub name: String,
    /// Per frame, the point of application, world, m (NaN: no force).
    #[serde(with = "nan_as_null")]
    pub point: Vec<[f64; 3]>,
    /// Per frame, the force, world, N (NaN: none).
    #[serde(with = "nan_as_null")]
    pub force: Vec<[f64; 3]>,
}

/// NaN written as JSON `null` and read back.
mod nan_as_null {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &[[f64; 3]], s: S) -> Result<S::Ok, S::Error> {
        let o: Vec<[Option<f64>; 3]> = v.iter().map(|p| p.map(|x| x.is_finite().then_some(x))).collect();
        o.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<[f64; 3]>, D::Error> {
        let o: Vec<[Option<f64>; 3]> = Vec::deserialize(d)?;
        Ok(o.into_iter().map(|p| p.map(|x| x.unwrap_or(f64::NAN))).collect())
    }
}

/// Rounds to `digits` decimals (the scene keeps µm and 1e-7 in
/// quaternions: far below what a picture shows, and a third of the text).
fn round(x: f64, digits: i32) -> f64 {
    let s = 10f64.powi(digits);
    if x.is_finite() { (x * s).round() / s } else { x }
}

fn round3(v: &Vector3<f64>, digits: i32) -> [f64; 3] {
    [round(v.x, digits), round(v.y, digits), round(v.z, digits)]
}

/// `[w, x, y, z]` of a rotation matrix.
fn quat_of(m: &Matrix3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*m))
}

fn quat_array(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [round(q.w, 7), round(q.i, 7), round(q.j, 7), round(q.k, 7)]
}

/// The colours of the bodies: by kinematic chain, the right side warm and
/// the left cool, head and neck skin-coloured, segments along a chain
/// alternately lighter so that neighbours stand apart.
fn body_colors(model: &Model) -> Vec<[f64; 3]> {
    const TRUNK: [f64; 3] = [0.62, 0.66, 0.74];
    const SKIN: [f64; 3] = [0.93, 0.76, 0.62];
    const RIGHT_LEG: [f64; 3] = [0.89, 0.42, 0.30];
    const RIGHT_ARM: [f64; 3] = [0.95, 0.60, 0.30];
    const LEFT_LEG: [f64; 3] = [0.28, 0.52, 0.80];
    const LEFT_ARM: [f64; 3] = [0.36, 0.70, 0.78];
    const OTHER: [[f64; 3]; 6] = [
        [0.55, 0.70, 0.45],
        [0.75, 0.55, 0.80],
        [0.85, 0.75, 0.35],
        [0.45, 0.70, 0.70],
        [0.80, 0.50, 0.55],
        [0.60, 0.60, 0.85],
    ];
    let names = model.body_names();
    let side = |n: &str| {
        let n = n.to_ascii_lowercase();
        if n.ends_with("_r") || n.starts_with("r_") || n.contains("right") {
            Some(true)
        } else if n.ends_with("_l") || n.starts_with("l_") || n.contains("left") {
            Some(false)
        } else {
            None
        }
    };
    let is_arm = |n: &str| {
        let n = n.to_ascii_lowercase();
        ["arm", "hand", "humer", "ulna", "radius", "shoulder", "elbow", "wrist", "clav", "scap"]
            .iter()
            .any(|k| n.contains(k))
    };
    let is_head = |n: &str| {
        let n = n.to_ascii_lowercase();
        ["head", "neck", "skull", "cervic"].iter().any(|k| n.contains(k))
    };
    let mut colors = vec![TRUNK; names.len()];
    let mut in_chain = vec![0usize; names.len()];
    for (k, chain) in model.chains().iter().enumerate() {
        for (j, &b) in chain.bodies.iter().enumerate() {
            in_chain[b] = j;
            let n = &names[b];
            colors[b] = match side(n) {
                Some(true) if is_arm(n) => RIGHT_ARM,
                Some(true) => RIGHT_LEG,
                Some(false) if is_arm(n) => LEFT_ARM,
                Some(false) => LEFT_LEG,
                None if is_head(n) => SKIN,
                None if k == 0 || chain.name == "trunk" => TRUNK,
                None => OTHER[k % OTHER.len()],
            };
        }
    }
    (0..names.len())
        .map(|b| {
            let f = if in_chain[b] % 2 == 1 { 1.12 } else { 0.94 };
            colors[b].map(|c| round((c * f).min(1.0), 3))
        })
        .collect()
}

impl Scene {
    /// The scene of a run from its recorded table ([`humdyn::sim::Recording`]'s
    /// `columns` and rows): the configuration by [`Model::q_names`], the
    /// placements by forward kinematics, the mass centre from `com_x|y|z`
    /// (computed when absent), one force track per contact group with
    /// `grf_<group>_x|y|z` at `cop_<group>_x|y|z`; `ground` is the run's
    /// ground plane `(height, normal)` (the plane through `(0, 0, height)`,
    /// as the scenario's `[environment]`), if it had one.
    #[allow(dead_code)] // called by `humdyn run`
    pub fn from_recording(
        model: &Model,
        columns: &[String],
        rows: &[Vec<f64>],
        ground: Option<(f64, [f64; 3])>,
    ) -> Result<Scene, String> {
        let col = |name: &str| columns.iter().position(|c| c == name);
        let need = |name: &str| col(name).ok_or_else(|| format!("the recording has no `{name}` column"));
        let time = need("time")?;
        let q_cols = model.q_names().iter().map(|n| need(n)).collect::<Result<Vec<_>, _>>()?;
        for (r, row) in rows.iter().enumerate() {
            if row.len() != columns.len() {
                return Err(format!("row {r} has {} values for {} columns", row.len(), columns.len()));
            }
        }
        let times: Vec<f64> = rows.iter().map(|r| r[time]).collect();
        let qs: Vec<Vec<f64>> = rows.iter().map(|r| q_cols.iter().map(|&c| r[c]).collect()).collect();
        let com = match (col("com_x"), col("com_y"), col("com_z")) {
            (Some(x), Some(y), Some(z)) => Some(rows.iter().map(|r| [r[x], r[y], r[z]]).collect::<Vec<_>>()),
            _ => None,
        };
        let mut forces = vec![];
        for c in columns {
            let Some(group) = c.strip_prefix("grf_").and_then(|g| g.strip_suffix("_x")) else { continue };
            let axes = |q: &str| ["x", "y", "z"].map(|a| col(&format!("{q}_{group}_{a}")));
            let (Some(f), p) = (axes("grf").into_iter().collect::<Option<Vec<_>>>(), axes("cop")) else { continue };
            let p: Option<Vec<usize>> = p.into_iter().collect();
            forces.push(ForceTrack {
                name: group.to_string(),
                point: rows.iter().map(|r| p.as_ref().map_or([f64::NAN; 3], |p| [r[p[0]], r[p[1]], r[p[2]]])).collect(),
                force: rows.iter().map(|r| [r[f[0]], r[f[1]], r[f[2]]]).collect(),
            });
        }
        let mut scene = Scene::from_frames(model, &times, &qs, forces, com)?;
        if let Some((height, normal)) = ground {
            scene.set_ground([0.0, 0.0, height], normal)?;
        }
        Ok(scene)
    }

    /// The scene of configurations `qs` (nq each) at `times` (s,
    /// increasing), with force tracks (one value per time) and the mass
    /// centre per time (computed when `None`). The ground is the plane
    /// through the origin normal to `up` until [`Scene::set_ground`] says
    /// otherwise. Frames faster than [`MAX_FRAME_RATE`] are decimated.
    pub fn from_frames(
        model: &Model,
        times: &[f64],
        qs: &[Vec<f64>],
        forces: Vec<ForceTrack>,
        com: Option<Vec<[f64; 3]>>,
    ) -> Result<Scene, String> {
        let n = times.len();
        if n == 0 {
            return Err("no frames".into());
        }
        if qs.len() != n {
            return Err(format!("{} configurations for {n} times", qs.len()));
        }
        if let Some(c) = &com
            && c.len() != n
        {
            return Err(format!("{} mass-centre positions for {n} times", c.len()));
        }
        for f in &forces {
            if f.point.len() != n || f.force.len() != n {
                return Err(format!(
                    "force `{}`: {} points and {} forces for {n} times",
                    f.name,
                    f.point.len(),
                    f.force.len()
                ));
            }
        }
        if let Some(t) = times.iter().find(|t| !t.is_finite()) {
            return Err(format!("time {t} is not finite"));
        }
        for (k, w) in times.windows(2).enumerate() {
            if w[1] <= w[0] {
                return Err(format!("the times must increase: {} at frame {} then {}", w[0], k, w[1]));
            }
        }
        let keep = decimation(times, MAX_FRAME_RATE);
        let mut data = model.data();
        let nb = model.nbodies();
        let mut frames: Vec<Vec<[f64; 7]>> = Vec::with_capacity(keep.len());
        let mut out_com = Vec::with_capacity(keep.len());
        let mut last: Vec<UnitQuaternion<f64>> = vec![UnitQuaternion::identity(); nb];
        for &k in &keep {
            let q = &qs[k];
            if let Some(i) = q.iter().position(|x| !x.is_finite()) {
                return Err(format!("frame at t = {}: coordinate {i} is {}", times[k], q[i]));
            }
            forward_kinematics(model, &mut data, q).map_err(|e| format!("frame at t = {}: {e}", times[k]))?;
            let mut frame = Vec::with_capacity(nb - 1);
            for (b, prev) in last.iter_mut().enumerate().skip(1) {
                let x = data.placement(b);
                let mut r = quat_of(&x.rot);
                if r.coords.dot(&prev.coords) < 0.0 {
                    r = UnitQuaternion::new_unchecked(-r.into_inner());
                }
                *prev = r;
                let p = round3(&x.trans, 6);
                let r = quat_array(&r);
                frame.push([p[0], p[1], p[2], r[0], r[1], r[2], r[3]]);
            }
            frames.push(frame);
            let c = match &com {
                Some(c) => Vector3::from(c[k]),
                None => center_of_mass(model, &mut data, q).map_err(|e| format!("frame at t = {}: {e}", times[k]))?,
            };
            out_com.push(round3(&c, 6));
        }
        let names = model.body_names();
        let colors = body_colors(model);
        let bodies = (1..nb)
            .map(|b| SceneBody {
                name: names[b].clone(),
                parent: model.parents()[b].checked_sub(1),
                color: colors[b],
                shapes: model
                    .shapes()
                    .iter()
                    .filter(|s| s.body == b)
                    .filter(|s| s.geometry.is_valid())
                    .map(|s| SceneShape {
                        geometry: match s.geometry {
                            humdyn::model::Geometry::Ellipsoid { semi_axes } => {
                                SceneGeometry::Ellipsoid { semi_axes: round3(&semi_axes, 6) }
                            }
                            humdyn::model::Geometry::Sphere { radius } => {
                                SceneGeometry::Sphere { radius: round(radius, 6) }
                            }
                            humdyn::model::Geometry::Box { half_extents } => {
                                SceneGeometry::Box { half_extents: round3(&half_extents, 6) }
                            }
                        },
                        position: round3(&s.placement.trans, 6),
                        rotation: quat_array(&quat_of(&s.placement.rot)),
                    })
                    .collect(),
            })
            .collect();
        let g = *model.gravity();
        let up = (-g).try_normalize(1e-12).unwrap_or_else(Vector3::z);
        let forces = forces
            .into_iter()
            .map(|f| ForceTrack {
                name: f.name,
                point: keep.iter().map(|&k| round3(&Vector3::from(f.point[k]), 6)).collect(),
                force: keep.iter().map(|&k| round3(&Vector3::from(f.force[k]), 3)).collect(),
            })
            .collect();
        Ok(Scene {
            format: FORMAT.into(),
            version: VERSION,
            model: model.name().to_string(),
            total_mass: model.total_mass(),
            gravity: [g.x, g.y, g.z],
            up: round3(&up, 12),
            ground: Ground { point: [0.0; 3], normal: round3(&up, 12), contact: false },
            bodies,
            times: keep.iter().map(|&k| times[k]).collect(),
            frames,
            forces,
            com: out_com,
        })
    }

    /// Sets the ground: the plane through `point` with outward `normal`
    /// (normalised here), a contact surface of the run.
    pub fn set_ground(&mut self, point: [f64; 3], normal: [f64; 3]) -> Result<(), String> {
        let n = Vector3::from(normal);
        let n = n
            .try_normalize(1e-12)
            .filter(|n| n.iter().all(|x| x.is_finite()) && point.iter().all(|x| x.is_finite()))
            .ok_or_else(|| format!("the ground plane through {point:?} with normal {normal:?} is not a plane"))?;
        self.ground = Ground { point, normal: [n.x, n.y, n.z], contact: true };
        Ok(())
    }

    /// The scene as JSON text (`scene.json`).
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// Reads a scene from JSON text, checking that its arrays agree.
    pub fn from_json(text: &str) -> Result<Scene, String> {
        let s: Scene = serde_json::from_str(text).map_err(|e| format!("not a scene file: {e}"))?;
        if s.format != FORMAT {
            return Err(format!("not a scene file: format is \"{}\", expected \"{FORMAT}\"", s.format));
        }
        if s.version > VERSION {
            return Err(format!("scene format version {} is newer than this humdyn reads ({VERSION})", s.version));
        }
        s.check()?;
        Ok(s)
    }

    /// Checks that the per-frame arrays have one entry per time and one
    /// placement per body, and that parents come before their children.
    pub fn check(&self) -> Result<(), String> {
        let n = self.times.len();
        if n == 0 {
            return Err("the scene has no frames".into());
        }
        if self.frames.len() != n || self.com.len() != n {
            return Err(format!("{} times, {} frames, {} mass-centre positions", n, self.frames.len(), self.com.len()));
        }
        if let Some((k, f)) = self.frames.iter().enumerate().find(|(_, f)| f.len() != self.bodies.len()) {
            return Err(format!("frame {k} places {} bodies, the scene has {}", f.len(), self.bodies.len()));
        }
        for f in &self.forces {
            if f.point.len() != n || f.force.len() != n {
                return Err(format!(
                    "force `{}`: {} points, {} forces, {n} times",
                    f.name,
                    f.point.len(),
                    f.force.len()
                ));
            }
        }
        for (i, b) in self.bodies.iter().enumerate() {
            if b.parent.is_some_and(|p| p >= i) {
                return Err(format!("body `{}`: its parent must come before it", b.name));
            }
        }
        Ok(())
    }

    /// Number of frames.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// The weight of the body, N (its mass times |g|; the mass times
    /// 9.81 m/s² without gravity).
    pub fn body_weight(&self) -> f64 {
        let g = Vector3::from(self.gravity).norm();
        self.total_mass * if g > 0.0 { g } else { 9.81 }
    }
}

/// The indices of the frames to keep so that no more than `max_rate` per
/// second remain (every k-th and the last).
fn decimation(times: &[f64], max_rate: f64) -> Vec<usize> {
    let n = times.len();
    let span = times[n - 1] - times[0];
    let rate = if span > 0.0 { (n - 1) as f64 / span } else { 0.0 };
    let stride = if rate > max_rate * 1.05 { (rate / max_rate).ceil() as usize } else { 1 };
    let mut keep: Vec<usize> = (0..n).step_by(stride).collect();
    if keep.last() != Some(&(n - 1)) {
        keep.push(n - 1);
    }
    keep
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimates_to_the_frame_rate() {
        let t: Vec<f64> = (0..=200).map(|k| k as f64 / 200.0).collect();
        let keep = decimation(&t, 60.0);
        assert_eq!(keep[1], 4);
        assert_eq!(*keep.last().unwrap(), 200);
        let t: Vec<f64> = (0..=50).map(|k| k as f64 / 50.0).collect();
        assert_eq!(decimation(&t, 60.0).len(), 51);
    }
}
