//! `animation.gltf`: the scene as glTF 2.0 (one JSON file, its buffer
//! embedded as a base64 `data:` URI) that Blender, three.js's editor or any
//! glTF viewer plays.
//!
//! Nodes: `world` (the root, turning the scene's up direction onto glTF's
//! +Y), under it one node per body (its world placement, animated), and
//! under each body one node per shape (its placement in the body and its
//! semi-axes as the scale of a shared unit sphere or cube); the ground (a
//! square); one arrow per force track (from the point of application,
//! along the force, 1 m per body weight: uniform scale, 0 when there is
//! none); the mass centre (a small ball). One animation, `motion`, with
//! LINEAR translation and rotation channels per body (and the arrows' and
//! ball's), times in seconds.

use super::base64;
use super::scene::{ForceTrack, Scene, SceneBody, SceneGeometry};
use nalgebra::{UnitQuaternion, Vector3};
use serde_json::{Value, json};

const FLOAT: u32 = 5126;
const UNSIGNED_SHORT: u32 = 5123;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

/// The buffer and the JSON arrays that describe it.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Builder {
    /// A buffer view of `bytes`, at an offset aligned to 4.
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        self.pad();
        let mut v = json!({"buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len()});
        if let Some(t) = target {
            v["target"] = json!(t);
        }
        self.bin.extend_from_slice(bytes);
        self.views.push(v);
        self.views.len() - 1
    }

    /// Zeros up to a length that is a multiple of 4.
    fn pad(&mut self) {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
    }

    /// An accessor of `n`-component float elements, with their bounds.
    fn floats(&mut self, data: &[f32], n: usize, target: Option<u32>) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.view(&bytes, target);
        let mut lo = vec![f32::INFINITY; n];
        let mut hi = vec![f32::NEG_INFINITY; n];
        for e in data.chunks(n) {
            for k in 0..n {
                lo[k] = lo[k].min(e[k]);
                hi[k] = hi[k].max(e[k]);
            }
        }
        let kind = match n {
            1 => "SCALAR",
            2 => "VEC2",
            3 => "VEC3",
            _ => "VEC4",
        };
        self.accessors.push(json!({
            "bufferView": view, "componentType": FLOAT, "count": data.len() / n, "type": kind,
            "min": lo, "max": hi,
        }));
        self.accessors.len() - 1
    }

    /// An accessor of triangle indices.
    fn indices(&mut self, data: &[u16]) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.view(&bytes, Some(ELEMENT_ARRAY_BUFFER));
        self.accessors.push(json!({
            "bufferView": view, "componentType": UNSIGNED_SHORT, "count": data.len(), "type": "SCALAR",
        }));
        self.accessors.len() - 1
    }

    /// Accessors of a mesh's positions, normals and indices.
    fn mesh(&mut self, m: &Mesh) -> (usize, usize, usize) {
        (
            self.floats(&m.positions, 3, Some(ARRAY_BUFFER)),
            self.floats(&m.normals, 3, Some(ARRAY_BUFFER)),
            self.indices(&m.indices),
        )
    }
}

/// A triangle mesh.
#[derive(Default)]
struct Mesh {
    positions: Vec<f32>,
    normals: Vec<f32>,
    indices: Vec<u16>,
}

impl Mesh {
    fn vertex(&mut self, p: [f32; 3], n: [f32; 3]) -> u16 {
        self.positions.extend(p);
        self.normals.extend(n);
        (self.positions.len() / 3 - 1) as u16
    }
}

/// The unit sphere, counter-clockwise seen from outside.
fn sphere(lat: usize, lon: usize) -> Mesh {
    let mut m = Mesh::default();
    for i in 0..=lat {
        let th = i as f32 / lat as f32 * std::f32::consts::PI;
        for j in 0..=lon {
            let ph = j as f32 / lon as f32 * std::f32::consts::TAU;
            let p = [th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()];
            m.vertex(p, p);
        }
    }
    for i in 0..lat {
        for j in 0..lon {
            let a = (i * (lon + 1) + j) as u16;
            let b = a + lon as u16 + 1;
            m.indices.extend([a, b, a + 1, a + 1, b, b + 1]);
        }
    }
    m
}

/// The cube [-1, 1]³.
fn cube() -> Mesh {
    let mut m = Mesh::default();
    let faces: [[[f32; 3]; 3]; 6] = [
        [[1., 0., 0.], [0., 1., 0.], [0., 0., 1.]],
        [[-1., 0., 0.], [0., 0., 1.], [0., 1., 0.]],
        [[0., 1., 0.], [0., 0., 1.], [1., 0., 0.]],
        [[0., -1., 0.], [1., 0., 0.], [0., 0., 1.]],
        [[0., 0., 1.], [1., 0., 0.], [0., 1., 0.]],
        [[0., 0., -1.], [0., 1., 0.], [1., 0., 0.]],
    ];
    for [f, u, v] in faces {
        let k: Vec<u16> = [(-1., -1.), (1., -1.), (1., 1.), (-1., 1.)]
            .iter()
            .map(|&(a, b): &(f32, f32)| m.vertex([0, 1, 2].map(|i| f[i] + a * u[i] + b * v[i]), f))
            .collect();
        m.indices.extend([k[0], k[1], k[2], k[0], k[2], k[3]]);
    }
    m
}

/// An arrow 1 long along +z from the origin: a shaft of radius 0.012 and
/// a head 0.08 long of radius 0.03.
fn arrow() -> Mesh {
    let mut m = Mesh::default();
    let seg = 16;
    let (r, head, rh) = (0.012f32, 0.08f32, 0.03f32);
    let ring = |m: &mut Mesh, radius: f32, z: f32, slope: f32| -> Vec<u16> {
        (0..=seg)
            .map(|j| {
                let a = j as f32 / seg as f32 * std::f32::consts::TAU;
                let n = Vector3::new(a.cos(), a.sin(), slope).normalize();
                m.vertex([radius * a.cos(), radius * a.sin(), z], [n.x, n.y, n.z])
            })
            .collect()
    };
    let band = |m: &mut Mesh, lo: &[u16], hi: &[u16]| {
        for j in 0..seg {
            m.indices.extend([lo[j], lo[j + 1], hi[j], hi[j], lo[j + 1], hi[j + 1]]);
        }
    };
    let (s0, s1) = (ring(&mut m, r, 0.0, 0.0), ring(&mut m, r, 1.0 - head, 0.0));
    band(&mut m, &s0, &s1);
    let (h0, h1) = (ring(&mut m, rh, 1.0 - head, rh / head), ring(&mut m, 0.0, 1.0, rh / head));
    band(&mut m, &h0, &h1);
    // the discs under the shaft and under the head
    for (radius, z) in [(r, 0.0), (rh, 1.0 - head)] {
        let c = m.vertex([0.0, 0.0, z], [0.0, 0.0, -1.0]);
        let rim = ring(&mut m, radius, z, 0.0);
        for j in 0..seg {
            m.indices.extend([c, rim[j + 1], rim[j]]);
        }
        // the rim's normals point down too
        for &k in &rim {
            let i = 3 * k as usize;
            m.normals[i..i + 3].copy_from_slice(&[0.0, 0.0, -1.0]);
        }
    }
    m
}

/// A rod of radius 1 along +z from 0 to 1, closed at both ends.
fn rod() -> Mesh {
    let mut m = Mesh::default();
    let seg = 16;
    let ring = |m: &mut Mesh, z: f32, normal: Option<[f32; 3]>| -> Vec<u16> {
        (0..=seg)
            .map(|j| {
                let a = j as f32 / seg as f32 * std::f32::consts::TAU;
                m.vertex([a.cos(), a.sin(), z], normal.unwrap_or([a.cos(), a.sin(), 0.0]))
            })
            .collect()
    };
    let (lo, hi) = (ring(&mut m, 0.0, None), ring(&mut m, 1.0, None));
    for j in 0..seg {
        m.indices.extend([lo[j], lo[j + 1], hi[j], hi[j], lo[j + 1], hi[j + 1]]);
    }
    for (z, n) in [(0.0f32, -1.0f32), (1.0, 1.0)] {
        let c = m.vertex([0.0, 0.0, z], [0.0, 0.0, n]);
        let rim = ring(&mut m, z, Some([0.0, 0.0, n]));
        for j in 0..seg {
            if n < 0.0 {
                m.indices.extend([c, rim[j + 1], rim[j]]);
            } else {
                m.indices.extend([c, rim[j], rim[j + 1]]);
            }
        }
    }
    m
}

/// A colour given as sRGB 0..1, linear for glTF's base colour.
fn linear(c: f64) -> f64 {
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

fn material(name: &str, rgb: [f64; 3], roughness: f64) -> Value {
    json!({
        "name": name,
        "pbrMetallicRoughness": {
            "baseColorFactor": [linear(rgb[0]), linear(rgb[1]), linear(rgb[2]), 1.0],
            "metallicFactor": 0.0,
            "roughnessFactor": roughness,
        },
    })
}

/// `[x, y, z, w]`, glTF's order, of humdyn's `[w, x, y, z]`.
fn xyzw(q: [f64; 4]) -> [f64; 4] {
    [q[1], q[2], q[3], q[0]]
}

/// The rotation taking `from` onto `to` (unit vectors), `[x, y, z, w]`.
fn rotation_between(from: &Vector3<f64>, to: &Vector3<f64>) -> [f64; 4] {
    let q = UnitQuaternion::rotation_between(from, to)
        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
    [q.i, q.j, q.k, q.w]
}

/// The position `[x, y, z]` of a frame's placement `[x, y, z, qw, qx, qy, qz]`.
fn translation(x: &[f64; 7]) -> [f64; 3] {
    [x[0], x[1], x[2]]
}

/// The orientation of a frame's placement, `[x, y, z, w]`.
fn rotation(x: &[f64; 7]) -> [f64; 4] {
    xyzw([x[3], x[4], x[5], x[6]])
}

/// The last `N` values of `v`, or `default` when it is empty.
fn last<const N: usize>(v: &[f32], default: [f32; N]) -> [f32; N] {
    if v.is_empty() { default } else { std::array::from_fn(|i| v[v.len() - N + i]) }
}

/// A mesh's accessors: its positions, normals and indices.
type Accessors = (usize, usize, usize);

/// The unit meshes that the bodies' nodes scale: the sphere (ellipsoids,
/// spheres, joint balls and the mass centre), the cube (when a shape is a
/// box) and the rod (for a skeleton).
struct Units {
    sphere: Accessors,
    cube: Option<Accessors>,
    rod: Option<Accessors>,
}

/// The glTF document under way: the buffer and its accessors, the
/// materials, meshes and nodes (the `world` first), the animation's
/// samplers and channels.
#[derive(Default)]
struct Document {
    b: Builder,
    materials: Vec<Value>,
    meshes: Vec<Value>,
    nodes: Vec<Value>,
    samplers: Vec<Value>,
    channels: Vec<Value>,
}

/// The glTF 2.0 text of `scene`.
pub fn write_gltf(scene: &Scene) -> String {
    let up = Vector3::from(scene.up).try_normalize(1e-12).unwrap_or_else(Vector3::z);
    let mut doc = Document::world(scene, &up);
    let units = doc.units(scene);
    let bodies = doc.bodies(scene, &units);
    doc.drop_empty_children();
    doc.ground(scene, &up);
    let arrows = doc.arrows(scene);
    let com = doc.com(units.sphere);
    doc.animate(scene, &bodies, &arrows, com);
    doc.finish(scene)
}

impl Document {
    /// The document with its root node, `world`, turning `up` onto glTF's +Y.
    fn world(scene: &Scene, up: &Vector3<f64>) -> Self {
        let mut doc = Self { nodes: vec![json!({"name": "world", "children": []})], ..Self::default() };
        doc.nodes[0]["rotation"] = json!(rotation_between(up, &Vector3::y()));
        doc.nodes[0]["extras"] = json!({"generator": "humdyn", "model": scene.model, "up": scene.up});
        doc
    }

    /// A node under `parent`; its index.
    fn node(&mut self, parent: usize, node: Value) -> usize {
        self.nodes.push(node);
        let k = self.nodes.len() - 1;
        if let Some(c) = self.nodes[parent]["children"].as_array_mut() {
            c.push(json!(k));
        }
        k
    }

    /// A material; its index.
    fn material(&mut self, name: &str, rgb: [f64; 3], roughness: f64) -> usize {
        self.materials.push(material(name, rgb, roughness));
        self.materials.len() - 1
    }

    /// A mesh of one primitive, `(p, n, i)` in `material`; its index.
    fn mesh(&mut self, name: String, (p, n, i): Accessors, material: usize) -> usize {
        let primitive = json!({"attributes": {"POSITION": p, "NORMAL": n}, "indices": i, "material": material});
        self.meshes.push(json!({"name": name, "primitives": [primitive]}));
        self.meshes.len() - 1
    }

    /// The unit meshes' accessors (the cube and the rod only when used).
    fn units(&mut self, scene: &Scene) -> Units {
        let sphere = self.b.mesh(&sphere(16, 24));
        let uses_box =
            scene.bodies.iter().any(|b| b.shapes.iter().any(|s| matches!(s.geometry, SceneGeometry::Box { .. })));
        let cube = uses_box.then(|| self.b.mesh(&cube()));
        // a model without shapes is drawn as a skeleton: a ball at each
        // body's origin, a rod from its parent's
        let skeleton = scene.bodies.iter().all(|b| b.shapes.is_empty());
        let rod = skeleton.then(|| self.b.mesh(&rod()));
        Units { sphere, cube, rod }
    }

    /// The bodies' nodes under `world`, with their shapes (or joint balls
    /// and rods); their indices, in the scene's order.
    fn bodies(&mut self, scene: &Scene, units: &Units) -> Vec<usize> {
        let size = size(scene);
        let mut nodes: Vec<usize> = vec![];
        for (k, body) in scene.bodies.iter().enumerate() {
            let mat = self.material(&body.name, body.color, 0.6);
            let first = &scene.frames[0][k];
            let node = self.node(
                0,
                json!({
                    "name": body.name, "children": [],
                    "translation": translation(first),
                    "rotation": rotation(first),
                }),
            );
            self.shapes(node, body, mat, units);
            if body.shapes.is_empty() {
                let r = 0.018 * size;
                let mesh = self.mesh(format!("{}_joint", body.name), units.sphere, mat);
                self.node(node, json!({"name": format!("{}_joint", body.name), "mesh": mesh, "scale": [r, r, r]}));
            }
            if let (Some(acc), Some(parent)) = (units.rod, body.parent) {
                self.rod(scene, (k, parent), nodes[parent], (acc, mat), size);
            }
            nodes.push(node);
        }
        nodes
    }

    /// A body's shapes under its `node`: the unit sphere or cube placed in
    /// the body and scaled to the semi-axes (one mesh of each per body).
    fn shapes(&mut self, node: usize, body: &SceneBody, mat: usize, units: &Units) {
        let (mut sphere_mesh, mut box_mesh) = (None, None);
        for (j, s) in body.shapes.iter().enumerate() {
            let mesh = match (s.geometry.clone(), units.cube) {
                (SceneGeometry::Box { .. }, Some(acc)) => {
                    *box_mesh.get_or_insert_with(|| self.mesh(format!("{}_box", body.name), acc, mat))
                }
                _ => {
                    *sphere_mesh.get_or_insert_with(|| self.mesh(format!("{}_ellipsoid", body.name), units.sphere, mat))
                }
            };
            self.node(
                node,
                json!({
                    "name": format!("{}_shape{j}", body.name),
                    "mesh": mesh,
                    "translation": s.position,
                    "rotation": xyzw(s.rotation),
                    "scale": s.geometry.extents(),
                }),
            );
        }
    }

    /// The skeleton's rod of body `k` (the rod's accessors `acc` in the
    /// body's material `mat`) under its `parent`'s node: in the parent's
    /// frame, from its origin to the body's (where it is at the first
    /// frame); none when they coincide.
    fn rod(
        &mut self,
        scene: &Scene,
        (k, parent): (usize, usize),
        parent_node: usize,
        (acc, mat): (Accessors, usize),
        size: f64,
    ) {
        let (x, p) = (&scene.frames[0][k], &scene.frames[0][parent]);
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(p[3], p[4], p[5], p[6]));
        let d = q.inverse() * (Vector3::from(translation(x)) - Vector3::from(translation(p)));
        if d.norm() > 1e-6 {
            let name = &scene.bodies[k].name;
            let r = 0.009 * size;
            let mesh = self.mesh(format!("{name}_rod"), acc, mat);
            self.node(
                parent_node,
                json!({
                    "name": format!("{name}_rod"),
                    "mesh": mesh,
                    "rotation": rotation_between(&Vector3::z(), &d.normalize()),
                    "scale": [r, r, d.norm()],
                }),
            );
        }
    }

    /// glTF nodes with no children carry no empty list (the root keeps its).
    fn drop_empty_children(&mut self) {
        for n in self.nodes.iter_mut().skip(1) {
            if n["children"].as_array().is_some_and(Vec::is_empty)
                && let Some(o) = n.as_object_mut()
            {
                o.remove("children");
            }
        }
    }

    /// The ground: a square around the motion's footprint.
    fn ground(&mut self, scene: &Scene, up: &Vector3<f64>) {
        let acc = self.b.mesh(&ground(scene, up));
        let mat = self.material("ground", [0.80, 0.81, 0.82], 0.9);
        let mesh = self.mesh("ground".into(), acc, mat);
        self.node(0, json!({"name": "ground", "mesh": mesh}));
    }

    /// One arrow node per force track (sharing one mesh); their indices.
    fn arrows(&mut self, scene: &Scene) -> Vec<usize> {
        if scene.forces.is_empty() {
            return vec![];
        }
        let acc = self.b.mesh(&arrow());
        let mat = self.material("force", [0.10, 0.62, 0.42], 0.5);
        let mesh = self.mesh("force_arrow".into(), acc, mat);
        scene.forces.iter().map(|f| self.node(0, json!({"name": format!("force_{}", f.name), "mesh": mesh}))).collect()
    }

    /// The mass centre's ball; its node.
    fn com(&mut self, sphere: Accessors) -> usize {
        let mat = self.material("mass centre", [0.13, 0.13, 0.15], 0.4);
        let mesh = self.mesh("com".into(), sphere, mat);
        self.node(0, json!({"name": "com", "mesh": mesh, "scale": [0.025, 0.025, 0.025]}))
    }

    /// An animation channel of `output` sampled at the times `input`,
    /// onto `path` of `node`.
    fn channel(&mut self, input: usize, output: usize, node: usize, path: &str) {
        self.samplers.push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
        self.channels.push(json!({"sampler": self.samplers.len() - 1, "target": {"node": node, "path": path}}));
    }

    /// The animation `motion`: the bodies' placements, the arrows'
    /// placements and scales, the mass centre's position, at the scene's
    /// times (from 0, or from the first when it is negative).
    fn animate(&mut self, scene: &Scene, bodies: &[usize], arrows: &[usize], com: usize) {
        let t0 = scene.times.first().copied().unwrap_or(0.0).min(0.0);
        let times: Vec<f32> = scene.times.iter().map(|t| (t - t0) as f32).collect();
        let input = self.b.floats(&times, 1, None);
        for (k, &node) in bodies.iter().enumerate() {
            let tr: Vec<f32> = scene.frames.iter().flat_map(|f| translation(&f[k])).map(|x| x as f32).collect();
            let rot: Vec<f32> = scene.frames.iter().flat_map(|f| rotation(&f[k])).map(|x| x as f32).collect();
            let (a, r) = (self.b.floats(&tr, 3, None), self.b.floats(&rot, 4, None));
            self.channel(input, a, node, "translation");
            self.channel(input, r, node, "rotation");
        }
        let weight = scene.body_weight();
        for (f, &node) in scene.forces.iter().zip(arrows) {
            let [tr, rot, sc] = arrow_track(f, weight);
            let (a, r, s) = (self.b.floats(&tr, 3, None), self.b.floats(&rot, 4, None), self.b.floats(&sc, 3, None));
            self.channel(input, a, node, "translation");
            self.channel(input, r, node, "rotation");
            self.channel(input, s, node, "scale");
        }
        let c = self.b.floats(&com_track(scene), 3, None);
        self.channel(input, c, com, "translation");
    }

    /// The glTF text: the buffer padded to 4 bytes and embedded, one scene
    /// of the `world` node, one animation.
    fn finish(mut self, scene: &Scene) -> String {
        self.b.pad();
        let b = &self.b;
        let gltf = json!({
            "asset": {"version": "2.0", "generator": concat!("humdyn ", env!("CARGO_PKG_VERSION"))},
            "scene": 0,
            "scenes": [{"name": scene.model, "nodes": [0]}],
            "nodes": self.nodes,
            "meshes": self.meshes,
            "materials": self.materials,
            "accessors": b.accessors,
            "bufferViews": b.views,
            "buffers": [{
                "byteLength": b.bin.len(),
                "uri": format!("data:application/octet-stream;base64,{}", base64(&b.bin)),
            }],
            "animations": [{"name": "motion", "samplers": self.samplers, "channels": self.channels}],
        });
        serde_json::to_string(&gltf).unwrap_or_default()
    }
}

/// The size of the motion's first frame (the diagonal of the bodies'
/// origins' box, 0.2 to 5 m), which the skeleton's balls and rods scale
/// with.
fn size(scene: &Scene) -> f64 {
    let f = &scene.frames[0];
    let (lo, hi) =
        f.iter().fold((Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY)), |(lo, hi), x| {
            let p = Vector3::from(translation(x));
            (lo.inf(&p), hi.sup(&p))
        });
    (hi - lo).norm().clamp(0.2, 5.0)
}

/// The ground's square, 6 m wide, in the ground plane (normal `up` when it
/// has none) about the mean of the finite mass-centre positions projected
/// onto it (its point when there is none).
fn ground(scene: &Scene, up: &Vector3<f64>) -> Mesh {
    let n = Vector3::from(scene.ground.normal).try_normalize(1e-12).unwrap_or(*up);
    let p = Vector3::from(scene.ground.point);
    let com_mean = scene
        .com
        .iter()
        .filter(|c| c.iter().all(|x| x.is_finite()))
        .fold((Vector3::zeros(), 0.0), |(s, k), c| (s + Vector3::from(*c), k + 1.0));
    let centre = if com_mean.1 > 0.0 { com_mean.0 / com_mean.1 } else { p };
    let centre = centre - n * (centre - p).dot(&n);
    let mut ground = Mesh::default();
    let e1 = n.cross(&if n.x.abs() < 0.8 { Vector3::x() } else { Vector3::y() }).normalize();
    let e2 = n.cross(&e1);
    let half = 3.0;
    for (a, c) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        let x = centre + (e1 * a + e2 * c) * half;
        ground.vertex([x.x as f32, x.y as f32, x.z as f32], [n.x as f32, n.y as f32, n.z as f32]);
    }
    ground.indices.extend([0, 1, 2, 0, 2, 3]);
    ground
}

/// A force arrow's track, per frame: its translation (the point), its
/// rotation (+z onto the force) and its scale (1 per body weight
/// `weight`); where there is no force it shrinks to nothing where it last
/// was.
fn arrow_track(f: &ForceTrack, weight: f64) -> [Vec<f32>; 3] {
    let (mut tr, mut rot, mut sc) = (vec![], vec![], vec![]);
    for (point, force) in f.point.iter().zip(&f.force) {
        let (pt, fv) = (Vector3::from(*point), Vector3::from(*force));
        let len = fv.norm() / weight;
        if pt.iter().all(|x| x.is_finite()) && len.is_finite() && len > 1e-4 {
            tr.extend(pt.iter().map(|&x| x as f32));
            rot.extend(rotation_between(&Vector3::z(), &(fv / fv.norm())).map(|x| x as f32));
            sc.extend([len as f32; 3]);
        } else {
            tr.extend(last(&tr, [0.0f32; 3]));
            rot.extend(last(&rot, [0.0f32, 0.0, 0.0, 1.0]));
            sc.extend([0.0f32; 3]);
        }
    }
    [tr, rot, sc]
}

/// The mass centre per frame, a frame without a finite one keeping the
/// last (the origin before the first).
fn com_track(scene: &Scene) -> Vec<f32> {
    let mut last = [0.0f32; 3];
    scene
        .com
        .iter()
        .flat_map(|c| {
            if c.iter().all(|x| x.is_finite()) {
                last = c.map(|x| x as f32);
            }
            last
        })
        .collect()
}
