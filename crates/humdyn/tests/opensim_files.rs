//! OpenSim files: a corpus of broken `.osim`, storage and external-loads
//! files, each of which must give a precise error (file, line, what was
//! expected and what was found) and never a panic; storage round trips.

mod common;

use common::repo_root;
use humdyn::io::{loads, osim, sto};

const OSIM: &[(&str, &str)] = &[
    ("truncated.osim", "malformed XML"),
    ("unknown_joint_type.osim", "unsupported OpenSim joint type <ScapulothoracicJoint>"),
    ("bad_mass.osim", "\"heavy\" is not a number"),
    ("body_without_joint.osim", "body \"b\" is not the child of any joint"),
    ("two_parents.osim", "is the child of two joints"),
    ("unknown_frame.osim", "frame \"nowhere_offset\" is neither a body"),
    ("several_coordinates_axis.osim", "functions of several coordinates"),
    ("unknown_function.osim", "unsupported function type <StepFunction>"),
    ("spline_not_increasing.osim", "spline knots must increase strictly"),
    ("old_version.osim", "OpenSim document version 30000"),
    ("wrong_coordinate_count.osim", "PinJoint \"j\": expected 1 coordinates, got 2"),
    ("inertia_count.osim", "<inertia>: expected 6 numbers, got 3"),
    ("axis_coordinate_unknown.osim", "\"r\" is not one of the joint's coordinates"),
    ("negative_mass.osim", "the model cannot be built"),
    (
        "singular_mass_matrix.osim",
        "the model cannot be built: the mass matrix is not positive definite (degree of freedom `q` moves no inertia)",
    ),
];

const STO: &[(&str, &str, u32)] = &[
    ("no_endheader.sto", "no `endheader` line", 0),
    ("wrong_count.sto", "expected 3 values (one per column label), got 2", 9),
    ("not_a_number.sto", "column 2 (`a`): \"x1\" is not a number", 9),
    ("truncated.sto", "nRows=5, but the file has 2 data rows", 3),
    ("time_backwards.sto", "time 0.05 does not increase", 9),
    ("no_time.sto", "expected the first column label to be `time`", 7),
    ("columns_mismatch.sto", "nColumns=4, but the label line (line 7) has 3 labels", 4),
    ("nan.sto", "column 2 (`a`): NaN is not a finite number", 8),
    ("duplicate_label.sto", "column label \"a\" appears twice", 7),
    ("ends_after_header.sto", "the file ends after `endheader`", 0),
    ("bad_in_degrees.sto", "inDegrees: expected yes or no, got \"maybe\"", 5),
    ("no_rows.sto", "no data rows after the column labels", 7),
];

const LOADS: &[(&str, &str, u32)] = &[
    ("no_objects.xml", "<ExternalLoads> has no <objects>", 3),
    ("missing_body.xml", "ExternalForce \"right\" has no <applied_to_body>", 5),
    ("wrong_element.xml", "holds a <PrescribedForce>, expected <ExternalForce>", 5),
    ("not_xml.xml", "malformed XML", 1),
];

fn corpus(folder: &str, count: usize) -> std::path::PathBuf {
    let dir = repo_root().join("crates/humdyn/tests/corpus").join(folder);
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), count, "every {folder} corpus file has an expectation");
    dir
}

#[test]
fn broken_osim_files_give_precise_errors() {
    let dir = corpus("osim", OSIM.len());
    for &(file, expected) in OSIM {
        let err = osim::parse_file(&dir.join(file)).map(|_| ()).expect_err(file);
        let msg = err.to_string();
        assert!(msg.contains(file) && msg.contains(expected), "{file}: expected \"{expected}\" in: {msg}");
        assert!(err.line > 0, "{file}: no line in {msg}");
    }
}

#[test]
fn broken_storage_files_give_precise_errors() {
    let dir = corpus("sto", STO.len());
    for &(file, expected, line) in STO {
        let err = sto::parse_file(&dir.join(file)).map(|_| ()).expect_err(file);
        let msg = err.to_string();
        assert!(msg.contains(file) && msg.contains(expected), "{file}: expected \"{expected}\" in: {msg}");
        assert_eq!(err.line, line, "{file}: wrong line in {msg}");
    }
}

#[test]
fn broken_external_loads_give_precise_errors() {
    let dir = corpus("loads", LOADS.len());
    for &(file, expected, line) in LOADS {
        let err = loads::parse_file(&dir.join(file)).map(|_| ()).expect_err(file);
        let msg = err.to_string();
        assert!(msg.contains(file) && msg.contains(expected), "{file}: expected \"{expected}\" in: {msg}");
        assert_eq!(err.line, line, "{file}: wrong line in {msg}");
    }
}

#[test]
fn storage_tables_round_trip_and_read_header_variants() {
    let t = humdyn::Table::new(
        "t",
        vec!["time".into(), "a".into(), "b".into()],
        vec![vec![0.0, 1.0 / 3.0, -2e-300], vec![0.1, 5.0, 6.0]],
    );
    let back = sto::parse_str(&sto::to_sto(&t)).unwrap();
    assert_eq!(back.rows, t.rows, "17 significant digits read back exactly");
    assert_eq!(back.labels, t.labels);
    assert_eq!(back.in_degrees, Some(false));
    // CRLF, trailing tabs, spaces between values, no name line, extra header keys
    let text = "version=1\r\nnRows=2\t\r\nDataType=double\r\ninDegrees=yes\r\nendheader\r\ntime\tx \t\r\n0  1\t\r\n0.5 2\r\n\r\n";
    let v = sto::parse_str(text).unwrap();
    assert_eq!(v.rows, vec![vec![0.0, 1.0], vec![0.5, 2.0]]);
    assert_eq!(v.in_degrees, Some(true));
    assert_eq!(v.header, vec!["DataType=double".to_string()]);
    // every prefix of a valid file: an error or a table, never a panic
    let full = sto::to_sto(&t);
    for k in 0..full.len() {
        if full.is_char_boundary(k) {
            let _ = sto::parse_str(&full[..k]);
        }
    }
}

#[test]
fn osim_prefixes_and_mutations_never_panic() {
    let text =
        std::fs::read_to_string(repo_root().join("crates/humdyn/tests/corpus/osim/axis_coordinate_unknown.osim"))
            .unwrap()
            .replace("<coordinates>r</coordinates>", "<coordinates>q</coordinates>");
    let ok = osim::parse_str(&text).expect("the repaired file imports");
    assert_eq!(ok.model.nq(), 1);
    for k in (0..text.len()).step_by(7) {
        let _ = osim::parse_str(&text[..k]);
    }
    let bytes = text.as_bytes();
    let mut state = 12345u64;
    for _ in 0..2000 {
        let mut b = bytes.to_vec();
        for _ in 0..3 {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let i = (state >> 33) as usize % b.len();
            b[i] = b"<>/\"= 0123456789.-eabcxyz"[(state >> 20) as usize % 25];
        }
        if let Ok(s) = std::str::from_utf8(&b) {
            let _ = osim::parse_str(s);
        }
    }
}

#[test]
fn coordinates_find_their_place_whatever_the_joints_order() {
    let text = std::fs::read_to_string(repo_root().join("models/osim_legs.osim")).unwrap();
    // the same model with the joints listed leaves first
    let start = text.find("<JointSet>").unwrap();
    let end = text.find("</JointSet>").unwrap();
    let joints: Vec<&str> = {
        let body = &text[start..end];
        let mut out = vec![];
        let mut rest = body;
        while let Some(i) = rest.find("      <") {
            let tail = &rest[i + 7..];
            let tag: String = tail.chars().take_while(|c| c.is_alphanumeric()).collect();
            if tag == "objects" || tag.is_empty() {
                rest = &rest[i + 7..];
                continue;
            }
            let close = format!("</{tag}>");
            let j = rest[i..].find(&close).unwrap() + i + close.len();
            out.push(&rest[i..j]);
            rest = &rest[j..];
        }
        out
    };
    assert_eq!(joints.len(), 12, "the joints of osim_legs");
    let reversed: String = joints.iter().rev().map(|j| format!("{j}\n")).collect();
    let reordered =
        format!("{}<JointSet>\n      <objects>\n{reversed}      </objects>\n    {}", &text[..start], &text[end..]);
    for t in [&text, &reordered] {
        let imp = osim::parse_str(t).expect("imports");
        let q_names = imp.model.q_names();
        let default = imp.model.pose("default").unwrap();
        for c in &imp.coordinates {
            assert_eq!(q_names[c.index], c.name, "coordinate {} at q[{}]", c.name, c.index);
            assert_eq!(default[c.index], c.default, "default of {}", c.name);
        }
    }
    // the same coordinates (siblings come in the file's order)
    let (a, b) = (osim::parse_str(&text).unwrap(), osim::parse_str(&reordered).unwrap());
    let sorted = |m: &humdyn::model::Model| {
        let mut v = m.q_names();
        v.sort();
        v
    };
    assert_eq!(sorted(&a.model), sorted(&b.model));
    assert_ne!(a.model.q_names(), b.model.q_names(), "the reordering does move coordinates");
}
