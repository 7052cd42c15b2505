//! Cross-check against Pinocchio: the fixtures in `tests/fixtures/pinocchio`
//! (written by `tools/pin_fixtures.py`, whose header states Pinocchio's
//! conventions) hold random states of the shipped URDFs and of random trees
//! with every joint type both libraries have, and Pinocchio's RNEA,
//! nonlinear effects, gravity torques, mass matrix, ABA, centre of mass and
//! world placements at each state. humdyn must reproduce every one of them to
//! 1e-9 relative (`|x − y| ≤ 1e-9 · max(1, |y|)` elementwise).
//!
//! Each state is mapped from Pinocchio to humdyn in two steps: joint blocks
//! are permuted by joint name into humdyn's joint order (still in
//! Pinocchio's per-joint layout), then converted with
//! [`Model::q_from_layout`] / [`Model::vector_from_layout`]; humdyn's outputs
//! go back through [`Model::vector_to_layout`] / [`Model::matrix_to_layout`].
//!
//! Run with `--nocapture` to see the worst error per fixture and quantity.

mod common;

use humdyn::algorithms::{aba, center_of_mass, crba, forward_kinematics, gravity_torques, nle, rnea};
use humdyn::io::urdf::{UrdfOptions, parse_file};
use humdyn::model::Model;
use humdyn::model::{BodySpec, JointType, Layout, ModelBuilder, Quantity};
use humdyn::spatial::Transform;
use humdyn::spatial::rotation::EulerSequence;
use nalgebra::{DMatrix, Matrix3, Vector3};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::PathBuf;

const TOL: f64 = 1e-9;

/// The fixtures the generator writes; every one must be present and checked.
const FIXTURES: [&str; 10] = [
    "simple_humanoid_floating",
    "romeo_small_floating",
    "romeo_small_fixed",
    "human_floating",
    "human_euler_rigid_floating",
    "osim_legs_fixed",
    "tree_0",
    "tree_1",
    "tree_2",
    "tree_3",
];

fn fixture_dir() -> PathBuf {
    common::repo_root().join("crates/humdyn/tests/fixtures/pinocchio")
}

// ------------------------------------------------------------- JSON helpers

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("expected a number, got {v}"))
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array().unwrap_or_else(|| panic!("expected an array, got {v}")).iter().map(num).collect()
}

fn vec3(v: &Value) -> Vector3<f64> {
    let x = nums(v);
    assert_eq!(x.len(), 3, "expected 3 numbers, got {v}");
    Vector3::new(x[0], x[1], x[2])
}

fn rows(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap_or_else(|| panic!("expected a matrix, got {v}")).iter().map(nums).collect()
}

fn mat3(v: &Value) -> Matrix3<f64> {
    let r = rows(v);
    assert!(r.len() == 3 && r.iter().all(|x| x.len() == 3), "expected 3x3, got {v}");
    Matrix3::from_fn(|i, j| r[i][j])
}

/// `{R (row-major), t}` → the placement.
fn placement(v: &Value) -> Transform<f64> {
    Transform::new(mat3(&v["R"]), vec3(&v["t"]))
}

/// The 12 numbers of a placement (R row-major, then t).
fn placement_numbers(x: &Transform<f64>) -> Vec<f64> {
    let mut out: Vec<f64> = (0..3).flat_map(|i| (0..3).map(move |j| (i, j))).map(|(i, j)| x.rot[(i, j)]).collect();
    out.extend(x.trans.iter());
    out
}

// ----------------------------------------------------------------- errors

/// max_k |x_k − y_k| / max(1, |y_k|), y the reference.
fn elementwise_rel_err(x: &[f64], y: &[f64]) -> f64 {
    assert_eq!(x.len(), y.len(), "lengths differ");
    x.iter()
        .zip(y)
        .map(|(a, b)| {
            let e = (a - b).abs() / b.abs().max(1.0);
            if e.is_nan() { f64::INFINITY } else { e }
        })
        .fold(0.0, f64::max)
}

/// Worst errors per quantity, and the failures, of one fixture.
struct Report {
    fixture: String,
    worst: BTreeMap<&'static str, f64>,
    counts: BTreeMap<&'static str, usize>,
    failures: Vec<String>,
}

impl Report {
    fn new(fixture: &str) -> Self {
        Self { fixture: fixture.to_string(), worst: BTreeMap::new(), counts: BTreeMap::new(), failures: vec![] }
    }

    /// Records the error of `quantity` at `sample` (`what` names the
    /// element: a joint or a body).
    fn check(&mut self, sample: usize, quantity: &'static str, what: &str, got: &[f64], expected: &[f64]) {
        let e = elementwise_rel_err(got, expected);
        let w = self.worst.entry(quantity).or_insert(0.0);
        *w = w.max(e);
        *self.counts.entry(quantity).or_insert(0) += 1;
        if e > TOL {
            self.failures.push(format!(
                "{}: sample {sample}: {quantity}{}: relative error {e:.3e} > {TOL:e}\n  humdyn    {got:?}\n  pinocchio {expected:?}",
                self.fixture,
                if what.is_empty() { String::new() } else { format!(" of `{what}`") },
            ));
        }
    }

    fn finish(self) {
        let mut s = format!("pinocchio cross-check, fixture {}:\n", self.fixture);
        for (q, e) in &self.worst {
            s += &format!("  {q:<22} worst rel. error {e:.2e}  ({} comparisons)\n", self.counts[q]);
        }
        println!("{s}");
        assert!(!self.worst.is_empty(), "{}: nothing was compared", self.fixture);
        assert!(
            self.failures.is_empty(),
            "{} comparison(s) failed:\n{}",
            self.failures.len(),
            self.failures.join("\n")
        );
    }
}

// ------------------------------------------------------------ the models

fn joint_type(j: &Value, body: &str) -> JointType<f64> {
    match j["type"].as_str() {
        Some("revolute") => JointType::Revolute { axis: vec3(&j["axis"]) },
        Some("prismatic") => JointType::Prismatic { axis: vec3(&j["axis"]) },
        Some("universal") => {
            let a = j["axes"].as_array().expect("universal axes");
            JointType::Universal { axes: [vec3(&a[0]), vec3(&a[1])] }
        }
        Some("euler") => JointType::Euler {
            sequence: EulerSequence::from_name(j["sequence"].as_str().expect("euler sequence"))
                .unwrap_or_else(|| panic!("body {body}: unknown Euler sequence {}", j["sequence"])),
        },
        Some("spherical") => JointType::Spherical,
        Some("free") => JointType::Free,
        other => panic!("body {body}: unknown joint type {other:?}"),
    }
}

/// A random tree from its description.
fn tree_model(fx: &Value) -> Model {
    let name = fx["name"].as_str().unwrap();
    let mut b = ModelBuilder::new(name);
    b.gravity(vec3(&fx["gravity"]));
    let bodies = fx["bodies"].as_array().expect("bodies");
    assert!(!bodies.is_empty(), "{name}: no bodies");
    for body in bodies {
        let bname = body["name"].as_str().unwrap();
        let mut spec = BodySpec::new(
            bname,
            body["parent"].as_str().unwrap(),
            body["joint_name"].as_str().unwrap(),
            joint_type(&body["joint"], bname),
            placement(&body["placement"]),
            num(&body["mass"]),
            vec3(&body["com"]),
            mat3(&body["inertia"]),
        );
        spec.unbounded = body["joint"]["unbounded"].as_bool().unwrap_or(false);
        b.add_body(spec);
    }
    b.build().unwrap_or_else(|e| panic!("{name}: the tree does not build: {e}"))
}

fn fixture_model(fx: &Value) -> Model {
    let src = &fx["source"];
    if let Some(osim) = src["osim"].as_str() {
        // the model humdyn imports from the OpenSim file (Pinocchio read its
        // URDF export); OpenSim's gravity is 9.80665 along −y, Pinocchio's
        // the URDF default: compare with the fixture's
        let imp =
            humdyn::io::osim::parse_file(&common::repo_root().join(osim)).unwrap_or_else(|e| panic!("{osim}: {e}"));
        let mut spec = imp.model.spec().clone();
        spec.gravity = vec3(&fx["gravity"]);
        humdyn::model::ModelBuilder::from_spec(spec).build().expect("the imported model with the fixture's gravity")
    } else if let Some(urdf) = src["urdf"].as_str() {
        let floating = src["floating"].as_bool().expect("source.floating");
        let model = parse_file(&common::repo_root().join(urdf), &UrdfOptions { floating, ..Default::default() })
            .unwrap_or_else(|e| panic!("{urdf}: {e}"))
            .model;
        assert_eq!(model.gravity(), &vec3(&fx["gravity"]), "{urdf}: gravity");
        model
    } else {
        tree_model(fx)
    }
}

// ---------------------------------------------------- the state mapping

/// Pinocchio's joint blocks, in humdyn's joint order.
struct Mapping {
    /// For each humdyn joint (body 1..): (Pinocchio idx_q, nq, idx_v, nv).
    blocks: Vec<(usize, usize, usize, usize)>,
    /// Pinocchio velocity index of each humdyn-ordered Pinocchio-layout dof.
    v_perm: Vec<usize>,
}

impl Mapping {
    fn new(model: &Model, fx: &Value) -> Self {
        let name = fx["name"].as_str().unwrap();
        let joints = fx["joints"].as_array().expect("joints");
        assert!(!joints.is_empty(), "{name}: no joints");
        assert_eq!(joints.len(), model.nbodies() - 1, "{name}: number of joints");
        let mut by_name = BTreeMap::new();
        for j in joints {
            let idx = |k: &str| j[k].as_u64().unwrap() as usize;
            by_name.insert(
                j["name"].as_str().unwrap().to_string(),
                (idx("idx_q"), idx("nq"), idx("idx_v"), idx("nv"), j["type"].as_str().unwrap().to_string()),
            );
        }
        let mut blocks = vec![];
        let mut v_perm = vec![];
        for i in 1..model.nbodies() {
            let j = model.joint(i);
            let &(iq, nq, iv, nv, ref ty) = by_name
                .get(j.name())
                .unwrap_or_else(|| panic!("{name}: humdyn joint `{}` is not in Pinocchio's model", j.name()));
            let layout_nq = j.kind().nq() + usize::from(j.is_unbounded() && j.kind().nq() == 1);
            assert_eq!(
                (nq, nv),
                (layout_nq, j.kind().nv()),
                "{name}: joint `{}`: Pinocchio {ty} has nq, nv = {nq}, {nv}; humdyn {} in Pinocchio layout",
                j.name(),
                j.kind().type_name()
            );
            blocks.push((iq, nq, iv, nv));
            v_perm.extend(iv..iv + nv);
        }
        assert_eq!(model.layout_nq(Layout::Pinocchio), num(&fx["nq"]) as usize, "{name}: nq");
        assert_eq!(model.nv(), num(&fx["nv"]) as usize, "{name}: nv");
        Self { blocks, v_perm }
    }

    /// A Pinocchio configuration, permuted into humdyn's joint order.
    fn q(&self, x: &[f64]) -> Vec<f64> {
        self.blocks.iter().flat_map(|&(iq, nq, _, _)| x[iq..iq + nq].iter().copied()).collect()
    }

    /// A Pinocchio nv-vector, permuted into humdyn's joint order.
    fn v(&self, x: &[f64]) -> Vec<f64> {
        self.v_perm.iter().map(|&k| x[k]).collect()
    }

    /// A Pinocchio nv × nv matrix, rows and columns permuted.
    fn m(&self, x: &[Vec<f64>]) -> DMatrix<f64> {
        let n = self.v_perm.len();
        DMatrix::from_fn(n, n, |r, c| x[self.v_perm[r]][self.v_perm[c]])
    }
}

// ------------------------------------------------------------ the check

fn check_fixture(name: &str) {
    let path = fixture_dir().join(format!("{name}.json"));
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e} (generate it with tools/pin_fixtures.py)", path.display()));
    let fx: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{name}: bad JSON: {e}"));
    assert_eq!(fx["name"].as_str(), Some(name), "{name}: fixture name");
    let model = fixture_model(&fx);
    let map = Mapping::new(&model, &fx);
    let samples = fx["samples"].as_array().expect("samples");
    assert!(!samples.is_empty(), "{name}: the fixture has no samples");
    let mut data = model.data();
    let mut rep = Report::new(name);

    rep.check(0, "total mass", "", &[model.total_mass()], &[num(&fx["total_mass"])]);
    let world = &model.inertias()[0];
    assert!(
        (world.mass() - num(&fx["universe_mass"])).abs() <= TOL * world.mass().max(1.0),
        "{name}: mass welded to the world: humdyn {}, Pinocchio {}",
        world.mass(),
        fx["universe_mass"]
    );

    for (k, s) in samples.iter().enumerate() {
        let pin = |key: &str| nums(&s[key]);
        let (qp, vp, ap, taup) = (map.q(&pin("q")), map.v(&pin("v")), map.v(&pin("a")), map.v(&pin("tau")));
        let q = model.q_from_layout(Layout::Pinocchio, &qp).unwrap();
        let q = q.as_slice();
        let from = |quantity, x: &[f64]| model.vector_from_layout(Layout::Pinocchio, quantity, q, None, x).unwrap();
        let v = from(Quantity::Velocity, &vp);
        let a = from(Quantity::Acceleration, &ap);
        let tau = from(Quantity::Force, &taup);
        let to = |quantity, x: &[f64]| -> Vec<f64> {
            model.vector_to_layout(Layout::Pinocchio, quantity, q, None, x).unwrap().as_slice().to_vec()
        };

        // the conversion round trip (quaternions come back as they were)
        rep.check(k, "q round trip", "", model.q_to_layout(Layout::Pinocchio, q).unwrap().as_slice(), &qp);

        let r = rnea(&model, &mut data, q, v.as_slice(), a.as_slice()).unwrap().clone();
        rep.check(k, "rnea", "", &to(Quantity::Force, r.as_slice()), &map.v(&pin("rnea")));
        let h = nle(&model, &mut data, q, v.as_slice()).unwrap().clone();
        rep.check(k, "nle", "", &to(Quantity::Force, h.as_slice()), &map.v(&pin("nle")));
        let g = gravity_torques(&model, &mut data, q).unwrap().clone();
        rep.check(k, "gravity", "", &to(Quantity::Force, g.as_slice()), &map.v(&pin("gravity")));
        let hm = crba(&model, &mut data, q).unwrap().clone();
        let hp = model.matrix_to_layout(Layout::Pinocchio, q, &hm).unwrap();
        let mp = map.m(&rows(&s["M"]));
        rep.check(k, "mass matrix", "", hp.as_slice(), mp.as_slice());
        let dd = aba(&model, &mut data, q, v.as_slice(), tau.as_slice()).unwrap().clone();
        rep.check(k, "aba", "", &to(Quantity::Acceleration, dd.as_slice()), &map.v(&pin("aba")));

        // centre of mass: humdyn's includes what is welded to the world,
        // Pinocchio's centerOfMass leaves it out
        let c = center_of_mass(&model, &mut data, q).unwrap();
        rep.check(k, "com (all)", "", c.as_slice(), &pin("com_all"));
        let m_all = model.total_mass();
        let moving = (c * m_all - world.first_moment()) / (m_all - world.mass());
        rep.check(k, "com (moving bodies)", "", moving.as_slice(), &pin("com"));

        forward_kinematics(&model, &mut data, q).unwrap();
        let jp = s["joint_placements"].as_object().expect("joint_placements");
        assert_eq!(jp.len(), model.nbodies() - 1, "{name}: sample {k}: joint placements");
        for (jname, x) in jp {
            let body = model.joint_index(jname).unwrap_or_else(|| panic!("{name}: no humdyn joint `{jname}`"));
            rep.check(
                k,
                "joint placement",
                jname,
                &placement_numbers(data.placement(body)),
                &placement_numbers(&placement(x)),
            );
        }
        if let Some(bp) = s.get("body_placements") {
            let bp = bp.as_object().expect("body_placements");
            assert!(!bp.is_empty(), "{name}: sample {k}: no body placements");
            for (link, x) in bp {
                let f = model.frame_index(link).unwrap_or_else(|| panic!("{name}: no humdyn frame `{link}`"));
                let fr = &model.frames()[f];
                let world_placement = *data.placement(fr.body) * fr.placement;
                rep.check(
                    k,
                    "body placement",
                    link,
                    &placement_numbers(&world_placement),
                    &placement_numbers(&placement(x)),
                );
            }
        }
    }
    rep.finish();
}

#[test]
fn fixture_folder_holds_every_fixture() {
    let mut found: Vec<String> = std::fs::read_dir(fixture_dir())
        .expect("the Pinocchio fixture folder exists")
        .filter_map(|e| {
            let p = e.ok()?.path();
            if p.extension()? != "json" {
                return None;
            }
            Some(p.file_stem()?.to_string_lossy().into_owned())
        })
        .collect();
    found.sort();
    let mut expected: Vec<String> = FIXTURES.iter().map(|s| s.to_string()).collect();
    expected.sort();
    assert_eq!(found, expected, "fixtures on disk vs fixtures checked");
}

#[test]
fn simple_humanoid_floating() {
    check_fixture("simple_humanoid_floating");
}

#[test]
fn romeo_small_floating() {
    check_fixture("romeo_small_floating");
}

#[test]
fn romeo_small_fixed() {
    check_fixture("romeo_small_fixed");
}

#[test]
fn human_floating() {
    check_fixture("human_floating");
}

#[test]
fn human_euler_rigid_floating() {
    check_fixture("human_euler_rigid_floating");
}

#[test]
fn osim_legs_fixed() {
    check_fixture("osim_legs_fixed");
}

#[test]
fn tree_0() {
    check_fixture("tree_0");
}

#[test]
fn tree_1() {
    check_fixture("tree_1");
}

#[test]
fn tree_2() {
    check_fixture("tree_2");
}

#[test]
fn tree_3() {
    check_fixture("tree_3");
}
