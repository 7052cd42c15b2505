//! `humdyn inverse` as a biomechanist runs it: the walking trial against
//! OpenSim (when the data are at hand), a standing subject whose estimated
//! ground reactions must carry the body weight, and errors that name the
//! file, flag or value.

use serde_json::Value;

mod common;

use common::{data_dir, fails, s, succeeds, tmp};

fn read(p: &std::path::Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The column `label` of a CSV written by humdyn (`# ` header lines).
fn csv_column(text: &str, label: &str) -> Vec<f64> {
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let labels: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = labels.iter().position(|l| *l == label).unwrap_or_else(|| panic!("no column {label} in {labels:?}"));
    lines.map(|l| l.split(',').nth(k).unwrap().parse().unwrap()).collect()
}

#[test]
fn a_standing_subject_on_estimated_ground_reactions_carries_its_weight() {
    // OpenSim gait coordinates of someone standing still (degrees), 1 s at 100 Hz
    let mut mot = String::from("Coordinates\nversion=1\nnRows=101\nnColumns=11\ninDegrees=yes\nendheader\n");
    mot += "time\tpelvis_tilt\tpelvis_tx\tpelvis_ty\thip_flexion_r\tknee_angle_r\tankle_angle_r\thip_flexion_l\tknee_angle_l\tankle_angle_l\tlumbar_extension\n";
    for k in 0..=100 {
        mot += &format!("{}\t0\t0.5\t0.95\t0\t0\t0\t0\t0\t0\t0\n", k as f64 * 0.01);
    }
    let path = tmp("standing.mot");
    std::fs::write(&path, mot).unwrap();
    let out = tmp("standing_out");
    let stdout =
        String::from_utf8(succeeds(&["inverse", s(&path), "--height", "1.75", "--mass", "70", "-o", s(&out)]).stdout)
            .unwrap();
    assert!(stdout.contains("estimated"), "the summary says the ground reactions are estimated:\n{stdout}");
    let kin = read(&out.join("kinetics.csv"));
    let (r, l) = (csv_column(&kin, "right_force_z"), csv_column(&kin, "left_force_z"));
    let weight = 70.0 * 9.81;
    for (a, b) in r.iter().zip(&l) {
        assert!((a + b - weight).abs() < 1e-6 * weight, "vertical GRF {} vs weight {weight}", a + b);
        assert!((a - b).abs() < 1e-6 * weight, "a symmetric stance shares the weight evenly: {a} vs {b}");
    }
    let summary: Value = serde_json::from_str(&read(&out.join("summary.json"))).unwrap();
    assert!(summary["residual"]["force_rms_n"].as_f64().unwrap() < 1e-6, "{summary}");
    // the standard files, OpenSim-named columns
    let sto = read(&out.join("inverse_dynamics.sto"));
    for part in
        ["endheader", "hip_flexion_r_moment", "knee_angle_l_moment", "pelvis_ty_force", "humdyn_coordinate_filter="]
    {
        assert!(sto.contains(part), "no `{part}` in inverse_dynamics.sto");
    }
    for f in ["inverse_dynamics.csv", "kinematics.sto", "reactions.csv", "reactions.sto", "kinetics.sto"] {
        assert!(out.join(f).exists(), "no {f}");
    }
}

#[test]
fn the_walking_trial_matches_opensim_through_the_command() {
    let Some(d) = data_dir() else { return };
    let out = tmp("walk_out");
    let p = |f: &str| d.join(f).to_str().unwrap().to_string();
    let (mot, grf, osim, id) =
        (p("subject01_walk_IK.mot"), p("subject01_walk_grf.mot"), p("subject01.osim"), p("subject01_walk_ID.sto"));
    succeeds(&[
        "inverse",
        &mot,
        "--grf",
        &grf,
        "--model",
        &osim,
        "--filter",
        "opensim",
        "--compare",
        &id,
        "-o",
        s(&out),
    ]);
    let cmp: Value = serde_json::from_str(&read(&out.join("comparison.json"))).unwrap();
    let cols = cmp["columns"].as_object().unwrap();
    assert_eq!(cols.len(), 10);
    for (name, c) in cols {
        let worst = c["max_abs_difference"].as_f64().unwrap();
        assert!(worst < 0.05, "{name}: {worst}");
    }
    assert!(read(&out.join("comparison.svg")).starts_with("<svg"));
    assert!(read(&out.join("import_report.txt")).contains("ForceSet"));
}

#[test]
fn bad_input_gets_errors_that_name_it() {
    let out = tmp("bad_out");
    let e = fails(&["inverse", "no/such/walk.mot", "--height", "1.8", "--mass", "70", "-o", s(&out)]);
    assert!(e.contains("no/such/walk.mot") && e.contains("cannot read"), "{e}");
    let mot = tmp("tiny.mot");
    std::fs::write(&mot, "version=1\nendheader\ntime\tknee_angle_r\n0\t0\n0.1\t1\n0.2\tx\n").unwrap();
    let e = fails(&["inverse", s(&mot), "--height", "1.8", "--mass", "70", "-o", s(&out)]);
    assert!(e.contains("tiny.mot:6:2") && e.contains("\"x\" is not a number"), "{e}");
    let e = fails(&["inverse", s(&mot), "--height", "1.8", "--mass", "70", "--filter", "kalman", "-o", s(&out)]);
    assert!(e.contains("--filter") && e.contains("kalman"), "{e}");
    let e = fails(&["inverse", s(&mot), "-o", s(&out)]);
    assert!(e.contains("--model") && e.contains("--height"), "{e}");
    let e = fails(&["inverse", "walk.bvh", "--grf", s(&mot), "--height", "1.8", "--mass", "70", "-o", s(&out)]);
    assert!(e.contains("BVH"), "{e}");
    let e = fails(&["inverse", s(&mot), "--height", "1.8", "--mass", "70", "--scale-to", s(&mot), "-o", s(&out)]);
    assert!(e.contains("--scale-to") && e.contains(".trc"), "{e}");
    assert!(!out.join("summary.json").exists(), "nothing written on failure");
}
