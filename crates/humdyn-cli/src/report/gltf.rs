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
use super::scene::{Scene, SceneGeometry};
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
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let mut v = json!({"buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len()});
        if let Some(t) = target {
            v["target"] = json!(t);
        }
        self.bin.extend_from_slice(bytes);
        self.views.push(v);
        self.views.len() - 1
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

/// The glTF 2.0 text of `scene`.
pub fn write_gltf(scene: &Scene) -> String {
    let mut b = Builder::default();
    let mut materials = vec![];
    let mut meshes = vec![];
    let mut nodes: Vec<Value> = vec![json!({"name": "world", "children": []})];
    let add_node = |nodes: &mut Vec<Value>, parent: usize, node: Value| -> usize {
        nodes.push(node);
        let k = nodes.len() - 1;
        if let Some(c) = nodes[parent]["children"].as_array_mut() {
            c.push(json!(k));
        }
        k
    };
    let up = Vector3::from(scene.up).try_normalize(1e-12).unwrap_or_else(Vector3::z);
    nodes[0]["rotation"] = json!(rotation_between(&up, &Vector3::y()));
    nodes[0]["extras"] = json!({"generator": "humdyn", "model": scene.model, "up": scene.up});

    let (sp, sn, si) = b.mesh(&sphere(16, 24));
    let uses_box =
        scene.bodies.iter().any(|b| b.shapes.iter().any(|s| matches!(s.geometry, SceneGeometry::Box { .. })));
    let cube_acc = uses_box.then(|| b.mesh(&cube()));
    // a model without shapes is drawn as a skeleton: a ball at each body's
    // origin, a rod from its parent's
    let skeleton = scene.bodies.iter().all(|b| b.shapes.is_empty());
    let rod_acc = skeleton.then(|| b.mesh(&rod()));
    let primitive = |(p, n, i): (usize, usize, usize), material: usize| json!({"attributes": {"POSITION": p, "NORMAL": n}, "indices": i, "material": material});
    let mesh_of = |name: String, acc: (usize, usize, usize), material: usize, meshes: &mut Vec<Value>| -> usize {
        meshes.push(json!({"name": name, "primitives": [primitive(acc, material)]}));
        meshes.len() - 1
    };
    let mut material_of = |m: Value| -> usize {
        materials.push(m);
        materials.len() - 1
    };
    let size = {
        let f = &scene.frames[0];
        let (lo, hi) =
            f.iter().fold((Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY)), |(lo, hi), x| {
                let p = Vector3::new(x[0], x[1], x[2]);
                (lo.inf(&p), hi.sup(&p))
            });
        (hi - lo).norm().clamp(0.2, 5.0)
    };

    // the bodies and their shapes
    let mut body_nodes: Vec<usize> = vec![];
    for (k, body) in scene.bodies.iter().enumerate() {
        let mat = material_of(material(&body.name, body.color, 0.6));
        let first = &scene.frames[0][k];
        let node = add_node(
            &mut nodes,
            0,
            json!({
                "name": body.name, "children": [],
                "translation": [first[0], first[1], first[2]],
                "rotation": xyzw([first[3], first[4], first[5], first[6]]),
            }),
        );
        let (mut sphere_mesh, mut box_mesh) = (None, None);
        for (j, s) in body.shapes.iter().enumerate() {
            let mesh = match (s.geometry.clone(), cube_acc) {
                (SceneGeometry::Box { .. }, Some(acc)) => {
                    *box_mesh.get_or_insert_with(|| mesh_of(format!("{}_box", body.name), acc, mat, &mut meshes))
                }
                _ => *sphere_mesh
                    .get_or_insert_with(|| mesh_of(format!("{}_ellipsoid", body.name), (sp, sn, si), mat, &mut meshes)),
            };
            add_node(
                &mut nodes,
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
        if body.shapes.is_empty() {
            let r = 0.018 * size;
            let mesh = mesh_of(format!("{}_joint", body.name), (sp, sn, si), mat, &mut meshes);
            add_node(
                &mut nodes,
                node,
                json!({"name": format!("{}_joint", body.name), "mesh": mesh, "scale": [r, r, r]}),
            );
        }
        if let (Some(acc), Some(parent)) = (rod_acc, body.parent) {
            // the rod lies in the parent's frame, from its origin to this
            // body's (where it is at the first frame)
            let (x, p) = (&scene.frames[0][k], &scene.frames[0][parent]);
            let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(p[3], p[4], p[5], p[6]));
            let d = q.inverse() * (Vector3::new(x[0], x[1], x[2]) - Vector3::new(p[0], p[1], p[2]));
            if d.norm() > 1e-6 {
                let r = 0.009 * size;
                let mesh = mesh_of(format!("{}_rod", body.name), acc, mat, &mut meshes);
                add_node(
                    &mut nodes,
                    body_nodes[parent],
                    json!({
                        "name": format!("{}_rod", body.name),
                        "mesh": mesh,
                        "rotation": rotation_between(&Vector3::z(), &d.normalize()),
                        "scale": [r, r, d.norm()],
                    }),
                );
            }
        }
        body_nodes.push(node);
    }
    // glTF nodes with no children carry no empty list
    for n in nodes.iter_mut().skip(1) {
        if n["children"].as_array().is_some_and(Vec::is_empty)
            && let Some(o) = n.as_object_mut()
        {
            o.remove("children");
        }
    }

    // the ground: a square around the motion's footprint
    let n = Vector3::from(scene.ground.normal).try_normalize(1e-12).unwrap_or(up);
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
    let gacc = b.mesh(&ground);
    let gmat = material_of(material("ground", [0.80, 0.81, 0.82], 0.9));
    let gmesh = mesh_of("ground".into(), gacc, gmat, &mut meshes);
    add_node(&mut nodes, 0, json!({"name": "ground", "mesh": gmesh}));

    // the forces and the mass centre
    let weight = scene.body_weight();
    let mut arrow_nodes = vec![];
    if !scene.forces.is_empty() {
        let aacc = b.mesh(&arrow());
        let amat = material_of(material("force", [0.10, 0.62, 0.42], 0.5));
        let amesh = mesh_of("force_arrow".into(), aacc, amat, &mut meshes);
        for f in &scene.forces {
            arrow_nodes.push(add_node(&mut nodes, 0, json!({"name": format!("force_{}", f.name), "mesh": amesh})));
        }
    }
    let bmat = material_of(material("mass centre", [0.13, 0.13, 0.15], 0.4));
    let ball_mesh = mesh_of("com".into(), (sp, sn, si), bmat, &mut meshes);
    let com_node = add_node(&mut nodes, 0, json!({"name": "com", "mesh": ball_mesh, "scale": [0.025, 0.025, 0.025]}));

    // the animation
    let t0 = scene.times.first().copied().unwrap_or(0.0).min(0.0);
    let times: Vec<f32> = scene.times.iter().map(|t| (t - t0) as f32).collect();
    let input = b.floats(&times, 1, None);
    let mut samplers = vec![];
    let mut channels = vec![];
    let mut channel = |samplers: &mut Vec<Value>, output: usize, node: usize, path: &str| {
        samplers.push(json!({"input": input, "output": output, "interpolation": "LINEAR"}));
        channels.push(json!({"sampler": samplers.len() - 1, "target": {"node": node, "path": path}}));
    };
    for (k, &node) in body_nodes.iter().enumerate() {
        let tr: Vec<f32> = scene.frames.iter().flat_map(|f| [f[k][0], f[k][1], f[k][2]]).map(|x| x as f32).collect();
        let rot: Vec<f32> =
            scene.frames.iter().flat_map(|f| xyzw([f[k][3], f[k][4], f[k][5], f[k][6]])).map(|x| x as f32).collect();
        let (a, r) = (b.floats(&tr, 3, None), b.floats(&rot, 4, None));
        channel(&mut samplers, a, node, "translation");
        channel(&mut samplers, r, node, "rotation");
    }
    for (f, &node) in scene.forces.iter().zip(&arrow_nodes) {
        let (mut tr, mut rot, mut sc) = (vec![], vec![], vec![]);
        for (point, force) in f.point.iter().zip(&f.force) {
            let (pt, fv) = (Vector3::from(*point), Vector3::from(*force));
            let len = fv.norm() / weight;
            if pt.iter().all(|x| x.is_finite()) && len.is_finite() && len > 1e-4 {
                tr.extend(pt.iter().map(|&x| x as f32));
                rot.extend(rotation_between(&Vector3::z(), &(fv / fv.norm())).map(|x| x as f32));
                sc.extend([len as f32; 3]);
            } else {
                // none: the arrow shrinks to nothing where it last was
                let prev =
                    if tr.is_empty() { [0.0f32; 3] } else { [tr[tr.len() - 3], tr[tr.len() - 2], tr[tr.len() - 1]] };
                tr.extend(prev);
                let prev = if rot.is_empty() {
                    [0.0f32, 0.0, 0.0, 1.0]
                } else {
                    [rot[rot.len() - 4], rot[rot.len() - 3], rot[rot.len() - 2], rot[rot.len() - 1]]
                };
                rot.extend(prev);
                sc.extend([0.0f32; 3]);
            }
        }
        let (a, r, s) = (b.floats(&tr, 3, None), b.floats(&rot, 4, None), b.floats(&sc, 3, None));
        channel(&mut samplers, a, node, "translation");
        channel(&mut samplers, r, node, "rotation");
        channel(&mut samplers, s, node, "scale");
    }
    let mut last = [0.0f32; 3];
    let com: Vec<f32> = scene
        .com
        .iter()
        .flat_map(|c| {
            if c.iter().all(|x| x.is_finite()) {
                last = c.map(|x| x as f32);
            }
            last
        })
        .collect();
    let c = b.floats(&com, 3, None);
    channel(&mut samplers, c, com_node, "translation");

    while !b.bin.len().is_multiple_of(4) {
        b.bin.push(0);
    }
    let gltf = json!({
        "asset": {"version": "2.0", "generator": concat!("humdyn ", env!("CARGO_PKG_VERSION"))},
        "scene": 0,
        "scenes": [{"name": scene.model, "nodes": [0]}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "accessors": b.accessors,
        "bufferViews": b.views,
        "buffers": [{
            "byteLength": b.bin.len(),
            "uri": format!("data:application/octet-stream;base64,{}", base64(&b.bin)),
        }],
        "animations": [{"name": "motion", "samplers": samplers, "channels": channels}],
    });
    serde_json::to_string(&gltf).unwrap_or_default()
}
