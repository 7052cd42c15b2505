//! URDF import and export: notes and strict mode, a corpus of broken files
//! that must each give a precise error (never a panic), and export round
//! trips that must give back the same dynamics.

mod common;

use common::{random_state, rel_err, repo_root, rng, shipped};
use humdyn::algorithms::{aba, crba, gravity_torques, rnea};
use humdyn::io::NoteKind;
use humdyn::io::urdf::{UrdfOptions, export_string, parse_file, parse_str};
use humdyn::model::JointType;
use humdyn::model::Model;
use humdyn::model::random::{random_tree, random_unit};
use humdyn::spatial::rotation::EulerSequence;
use nalgebra::Vector3;

/// Every broken file, with what its error must say and on which line.
const CORPUS: &[(&str, &str, u32)] = &[
    ("truncated.urdf", "malformed XML: unexpected end of stream", 4),
    ("not_robot.urdf", "expected a <robot> root element, found <model>", 2),
    ("no_links.urdf", "has no <link>", 1),
    ("duplicate_link.urdf", "two links are named `a`", 3),
    ("unknown_child_link.urdf", "refers to link `ghost`, which does not exist", 3),
    ("two_parents.urdf", "link `b` is the child of two joints, `j1` and `j2`", 6),
    ("cycle.urdf", "every link has a parent joint: the joints form a cycle", 1),
    ("two_roots.urdf", "have no parent joint", 1),
    ("bad_number.urdf", "attribute `xyz`: \"a\" is not a number", 5),
    ("wrong_count.urdf", "attribute `xyz`: expected 3 numbers, got 2", 5),
    ("negative_mass.urdf", "mass must be non-negative, got -2", 4),
    ("not_positive_definite.urdf", "body `b`: the inertia tensor is not positive definite", 3),
    ("unknown_joint_type.urdf", "has type \"screw\"", 4),
    ("zero_axis.urdf", "the axis is the zero vector", 6),
    ("nan_mass.urdf", "nan is not a finite number", 4),
    ("limits_reversed.urdf", "lower limit 1 exceeds upper limit -1", 6),
    ("missing_child.urdf", "joint `j` has no <child>", 4),
    ("massless_leaf.urdf", "joint `j` moves only massless bodies", 4),
    (
        "singular_mass_matrix.urdf",
        "the mass matrix is not positive definite (degree of freedom `j` moves no inertia)",
        0,
    ),
    ("empty.urdf", "malformed XML", 1),
    ("garbage.urdf", "cannot read the file", 0),
    ("missing_inertia_entry.urdf", "has no `iyz` attribute", 5),
];

#[test]
fn broken_files_give_precise_errors() {
    let dir = repo_root().join("crates/humdyn/tests/corpus/urdf");
    let on_disk = std::fs::read_dir(&dir).unwrap().count();
    assert_eq!(on_disk, CORPUS.len(), "every corpus file has an expectation");
    for &(file, expected, line) in CORPUS {
        for floating in [false, true] {
            let path = dir.join(file);
            let err = parse_file(&path, &UrdfOptions { floating, ..Default::default() }).map(|_| ()).expect_err(file);
            let msg = err.to_string();
            assert!(msg.contains(file), "{file}: the error does not name the file: {msg}");
            assert!(msg.contains(expected), "{file}: expected \"{expected}\" in: {msg}");
            assert_eq!(err.line, line, "{file}: wrong line in: {msg}");
        }
    }
}

#[test]
fn notes_report_ignored_and_converted_elements_and_strict_refuses_them() {
    let path = repo_root().join("models/romeo_small.urdf");
    let imp = parse_file(&path, &UrdfOptions::default()).unwrap();
    let merged = imp.notes.iter().filter(|n| n.kind == NoteKind::Converted && n.message.contains("merged")).count();
    assert_eq!(merged, 26, "romeo_small has 26 fixed joints");
    assert!(imp.notes.iter().any(|n| n.kind == NoteKind::Ignored && n.element.contains("<visual>")));
    assert!(imp.notes.iter().all(|n| n.line > 0), "every note has a line");
    // romeo's two inertias that break the triangle inequality are reported
    let w: Vec<_> = imp.notes.iter().filter(|n| n.kind == NoteKind::Warning).collect();
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(w[0].element.contains("RShoulderYawLink") && w[1].element.contains("RElbowYawLink"), "{w:?}");
    let strict = parse_file(&path, &UrdfOptions { strict: true, ..Default::default() }).map(|_| ()).unwrap_err();
    assert!(strict.line > 0 && strict.to_string().contains("--strict"), "{strict}");
    // a clean file passes strict mode
    let clean = r#"<robot name="p">
        <link name="a"><inertial><mass value="2"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
        <link name="b"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
        <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint></robot>"#;
    let r = parse_str(clean, &UrdfOptions { strict: true, floating: true, ..Default::default() });
    assert!(r.is_ok(), "{:?}", r.err());
}

#[test]
fn names_and_order_are_kept() {
    let m = shipped("simple_humanoid.urdf", true);
    assert_eq!(m.joint(1).name(), "root_joint");
    assert_eq!(m.joint(1).kind().type_name(), "free");
    assert_eq!((m.nq(), m.nv()), (36, 35));
    // bodies in depth-first order from the root link, children in file
    // order, fixed joints merged away
    let text = std::fs::read_to_string(repo_root().join("models/simple_humanoid.urdf")).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let joints: Vec<(&str, &str, &str, &str)> = doc
        .root_element()
        .children()
        .filter(|c| c.has_tag_name("joint"))
        .map(|j| {
            let link = |tag: &str| j.children().find(|c| c.has_tag_name(tag)).unwrap().attribute("link").unwrap();
            (j.attribute("name").unwrap(), j.attribute("type").unwrap(), link("parent"), link("child"))
        })
        .collect();
    fn visit<'a>(link: &str, joints: &[(&'a str, &str, &str, &'a str)], out: &mut Vec<&'a str>) {
        for &(name, ty, parent, child) in joints {
            if parent == link {
                if ty != "fixed" {
                    out.push(name);
                }
                visit(child, joints, out);
            }
        }
    }
    let mut expected = vec!["root_joint"];
    visit("base_link", &joints, &mut expected);
    let got: Vec<&str> = m.joints()[1..].iter().map(|j| j.name()).collect();
    assert_eq!(got, expected);
}

fn same_dynamics(a: &Model, b: &Model, what: &str) {
    assert_eq!((a.nq(), a.nv()), (b.nq(), b.nv()), "{what}: sizes");
    assert!((a.total_mass() - b.total_mass()).abs() < 1e-12, "{what}: mass");
    let (mut da, mut db) = (a.data(), b.data());
    let mut r = rng(31);
    for _ in 0..5 {
        let (q, v, t) = random_state(a, &mut r);
        let (q, v, t) = (q.as_slice(), v.as_slice(), t.as_slice());
        let e = rel_err(rnea(a, &mut da, q, v, t).unwrap().as_slice(), rnea(b, &mut db, q, v, t).unwrap().as_slice());
        assert!(e < 1e-12, "{what}: rnea differs by {e:e}");
        let e = rel_err(crba(a, &mut da, q).unwrap().as_slice(), crba(b, &mut db, q).unwrap().as_slice());
        assert!(e < 1e-12, "{what}: crba differs by {e:e}");
        let e = rel_err(aba(a, &mut da, q, v, t).unwrap().as_slice(), aba(b, &mut db, q, v, t).unwrap().as_slice());
        assert!(e < 1e-9, "{what}: aba differs by {e:e}");
    }
}

#[test]
fn export_round_trips_give_the_same_dynamics() {
    for (name, floating) in [("simple_humanoid.urdf", true), ("romeo_small.urdf", true), ("romeo_small.urdf", false)] {
        let m = shipped(name, floating);
        let (text, _) = export_string(&m);
        let back = parse_str(&text, &UrdfOptions { floating, ..Default::default() }).unwrap().model;
        same_dynamics(&m, &back, name);
        // every frame is kept, under the same name
        for f in m.frames() {
            assert!(back.frame_index(&f.name).is_some(), "{name}: frame {} lost", f.name);
        }
    }
    // random trees whose joints URDF spells with single-axis joints in the
    // same coordinates: revolute, prismatic, universal, every Euler sequence
    let mut r = rng(32);
    let mut types = vec![
        JointType::Revolute { axis: random_unit(&mut r) },
        JointType::Prismatic { axis: Vector3::z() },
        JointType::Universal { axes: [Vector3::x(), random_unit(&mut r)] },
    ];
    types.extend(EulerSequence::ALL.iter().map(|&sequence| JointType::Euler { sequence }));
    for floating in [true, false] {
        let m = random_tree(&mut r, 20, floating, &types).unwrap();
        let (text, notes) = export_string(&m);
        assert!(notes.iter().any(|n| n.message.contains("single-axis joints")));
        assert!(notes.iter().any(|n| n.message.contains("springs")), "springs are reported as not written");
        let back = parse_str(&text, &UrdfOptions { floating, ..Default::default() }).unwrap().model;
        same_dynamics(&m, &back, "random tree");
    }
}

#[test]
fn spherical_and_free_joints_export_as_equivalent_chains() {
    // at the neutral configuration the x-y-z revolute chain has the same
    // motion subspace as the quaternion joint, so H and g agree there
    let mut r = rng(33);
    let types = vec![JointType::Spherical, JointType::Spring6, JointType::Revolute { axis: Vector3::y() }];
    let m = random_tree(&mut r, 12, true, &types).unwrap();
    let (text, _) = export_string(&m);
    let back = parse_str(&text, &UrdfOptions { floating: true, ..Default::default() }).unwrap().model;
    assert_eq!(back.nv(), m.nv());
    let (mut da, mut db) = (m.data(), back.data());
    let (qa, qb) = (m.neutral(), back.neutral());
    let ha = crba(&m, &mut da, qa.as_slice()).unwrap().clone();
    let hb = crba(&back, &mut db, qb.as_slice()).unwrap().clone();
    // the chains order a free joint's dofs translation first
    let perm = dof_permutation(&m);
    let hb_perm = nalgebra::DMatrix::from_fn(m.nv(), m.nv(), |i, j| hb[(perm[i], perm[j])]);
    assert!(rel_err(ha.as_slice(), hb_perm.as_slice()) < 1e-12);
    let ga = gravity_torques(&m, &mut da, qa.as_slice()).unwrap().clone();
    let gb = gravity_torques(&back, &mut db, qb.as_slice()).unwrap().clone();
    let gb_perm: Vec<f64> = (0..m.nv()).map(|i| gb[perm[i]]).collect();
    assert!(rel_err(ga.as_slice(), &gb_perm) < 1e-12);
}

/// For each native dof, the index of the matching dof of the exported
/// model (free and spring6 joints inside the tree are written translation
/// first, rotation second).
fn dof_permutation(m: &Model) -> Vec<usize> {
    let mut perm = vec![];
    for i in 1..m.nbodies() {
        let iv = m.idx_v(i);
        match m.joint(i).kind() {
            JointType::Spring6 | JointType::Free if i > 1 => {
                perm.extend([iv + 3, iv + 4, iv + 5, iv, iv + 1, iv + 2]);
            }
            k => perm.extend(iv..iv + k.nv()),
        }
    }
    perm
}
