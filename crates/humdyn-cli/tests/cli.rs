//! The `humdyn` command as scripts use it: JSON keys, layouts, errors that
//! name what is wrong, outputs written whole or not at all.

use serde_json::{Value, json};

mod common;

use common::{fails, repo, s, succeeds, tmp};

fn ok(args: &[&str]) -> String {
    String::from_utf8(succeeds(args).stdout).unwrap()
}

#[test]
fn model_info_json_has_the_documented_keys() {
    let v: Value =
        serde_json::from_str(&ok(&["model", "info", "models/simple_humanoid.urdf", "--floating", "--json"])).unwrap();
    assert_eq!(v["nq"], 36);
    assert_eq!(v["nv"], 35);
    assert!((v["total_mass"].as_f64().unwrap() - 130.8).abs() < 1e-9);
    let b = &v["bodies"][0];
    for k in ["name", "mass", "com", "inertia", "parent_joint"] {
        assert!(!b[k].is_null(), "bodies[0] has no `{k}`");
    }
    assert_eq!(b["inertia"].as_array().unwrap().len(), 3);
    let j = &v["joints"][0];
    assert_eq!(j["name"], "root_joint");
    assert_eq!(j["type"], "free");
    for k in ["name", "type", "parent", "idx_q", "nq", "idx_v", "nv"] {
        assert!(!j[k].is_null(), "joints[0] has no `{k}`");
    }
    // names are the file's
    let names: Vec<&str> = v["joints"].as_array().unwrap().iter().map(|j| j["name"].as_str().unwrap()).collect();
    assert!(names.contains(&"LLEG_HIP_R") && names.contains(&"WAIST_P"), "{names:?}");
    // text form
    let text = ok(&["model", "info", "models/romeo_small.urdf", "--floating"]);
    for part in ["nq 38, nv 37", "tree:", "chains (paper 000):", "import notes"] {
        assert!(text.contains(part), "no `{part}` in:\n{text}");
    }
}

#[test]
fn export_writes_a_urdf_that_loads_the_same() {
    let out = tmp("romeo_export.urdf");
    let _ = ok(&["model", "export", "models/romeo_small.urdf", "--floating", "-o", s(&out)]);
    let a: Value =
        serde_json::from_str(&ok(&["model", "info", "models/romeo_small.urdf", "--floating", "--json"])).unwrap();
    let b: Value = serde_json::from_str(&ok(&["model", "info", s(&out), "--floating", "--json"])).unwrap();
    assert_eq!(a["nv"], b["nv"]);
    assert_eq!(a["joints"], b["joints"]);
    assert!((a["total_mass"].as_f64().unwrap() - b["total_mass"].as_f64().unwrap()).abs() < 1e-12);
}

/// A fixture sample's Pinocchio vectors, reordered into humdyn's joint
/// order (each joint's block kept in Pinocchio's layout).
fn reorder(pin_joints: &[Value], humdyn_joints: &[Value], x: &[Value], q: bool) -> Vec<f64> {
    let (idx, n) = if q { ("idx_q", "nq") } else { ("idx_v", "nv") };
    let mut out = vec![];
    for hj in humdyn_joints {
        let pj = pin_joints.iter().find(|p| p["name"] == hj["name"]).expect("joint in fixture");
        let (i, k) = (pj[idx].as_u64().unwrap() as usize, pj[n].as_u64().unwrap() as usize);
        out.extend(x[i..i + k].iter().map(|v| v.as_f64().unwrap()));
    }
    out
}

fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

#[test]
fn eval_in_pinocchio_layout_matches_pinocchio() {
    let fixture: Value = serde_json::from_str(
        &std::fs::read_to_string(repo().join("crates/humdyn/tests/fixtures/pinocchio/romeo_small_floating.json"))
            .unwrap(),
    )
    .unwrap();
    let info: Value =
        serde_json::from_str(&ok(&["model", "info", "models/romeo_small.urdf", "--floating", "--json"])).unwrap();
    let hj = info["joints"].as_array().unwrap();
    let pj = fixture["joints"].as_array().unwrap();
    let samples = fixture["samples"].as_array().unwrap();
    let states: Vec<Value> = samples
        .iter()
        .map(|smp| {
            let r = |key: &str, q: bool| reorder(pj, hj, smp[key].as_array().unwrap(), q);
            json!({"q": r("q", true), "v": r("v", false), "a": r("a", false), "tau": r("tau", false)})
        })
        .collect();
    let input = tmp("pin_states.json");
    std::fs::write(&input, json!({ "states": states }).to_string()).unwrap();
    let output = tmp("pin_out.json");
    let _ = ok(&[
        "eval",
        "models/romeo_small.urdf",
        "--floating",
        "--layout",
        "pinocchio",
        "--states",
        s(&input),
        "-o",
        s(&output),
    ]);
    let out: Value = serde_json::from_str(&std::fs::read_to_string(&output).unwrap()).unwrap();
    assert_eq!(out["nq"], 38);
    assert_eq!(out["joints"].as_array().unwrap().len(), hj.len());
    let results = out["results"].as_array().unwrap();
    assert_eq!(results.len(), samples.len());
    let mut worst = 0.0f64;
    for (smp, res) in samples.iter().zip(results) {
        for (ours, theirs) in [("rnea", "rnea"), ("nle", "nle"), ("gravity", "gravity"), ("aba", "aba")] {
            let expected = reorder(pj, hj, smp[theirs].as_array().unwrap(), false);
            let got: Vec<f64> = res[ours].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
            let e = max_rel(&got, &expected);
            worst = worst.max(e);
            assert!(e < 1e-9, "{ours}: {e:e}");
        }
        // the mass matrix, rows and columns in humdyn's joint order
        let m = smp["M"].as_array().unwrap();
        let perm: Vec<usize> = hj
            .iter()
            .flat_map(|h| {
                let p = pj.iter().find(|p| p["name"] == h["name"]).unwrap();
                let i = p["idx_v"].as_u64().unwrap() as usize;
                i..i + p["nv"].as_u64().unwrap() as usize
            })
            .collect();
        let got = res["mass_matrix"].as_array().unwrap();
        for (r, &pr) in perm.iter().enumerate() {
            let row: Vec<f64> = got[r].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
            let expected: Vec<f64> = perm.iter().map(|&pc| m[pr][pc].as_f64().unwrap()).collect();
            assert!(max_rel(&row, &expected) < 1e-9, "mass matrix row {r}");
        }
        let com: Vec<f64> = res["com"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        let expected: Vec<f64> = smp["com_all"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        assert!(max_rel(&com, &expected) < 1e-9);
        assert!(res["frames"]["body"]["rotation"].as_array().is_some());
    }
    assert!(worst > 0.0, "something was compared");
}

#[test]
fn eval_reports_bad_states_precisely_and_writes_nothing() {
    let output = tmp("bad_out.json");
    let _ = std::fs::remove_file(&output);
    let cases = [
        (
            json!({"states": [{"q": vec![0.0; 36], "v": [1.0, 2.0, 3.0]}]}),
            "state 0: field `v` has 3 entries, expected 35 (nv)",
        ),
        (json!({"states": [{"q": vec![0.0; 30]}]}), "state 0: field `q` has 30 entries, expected 36 (nq)"),
        (json!({"states": [{"q": vec![0.0; 36]}]}), "quaternion of joint `root_joint`"),
        (json!({"states": [{"q": vec![0.0; 36], "w": [1]}]}), "unknown field `w`"),
        (json!({"states": [{"q": [0.0, null]}]}), "not a states file"),
        (json!({"state": []}), "not a states file"),
    ];
    for (k, (input, expected)) in cases.iter().enumerate() {
        let path = tmp(&format!("bad{k}.json"));
        std::fs::write(&path, input.to_string()).unwrap();
        let err = fails(&["eval", "models/simple_humanoid.urdf", "--floating", "--states", s(&path), "-o", s(&output)]);
        assert!(err.contains(expected), "case {k}: expected \"{expected}\" in: {err}");
        assert!(!output.exists(), "case {k}: an output was written");
    }
    let path = tmp("malformed.json");
    std::fs::write(&path, "{\"states\": [\n {\"q\": [1, 2,]}\n]}").unwrap();
    let err = fails(&["eval", "models/simple_humanoid.urdf", "--states", s(&path), "-o", s(&output)]);
    assert!(err.contains("line 2"), "{err}");
    let err = fails(&["eval", "models/nope.urdf", "--states", s(&path), "-o", s(&output)]);
    assert!(err.contains("nope.urdf") && err.contains("cannot read"), "{err}");
}

#[test]
fn bench_json_has_the_documented_keys() {
    let v: Value = serde_json::from_str(&ok(&[
        "bench",
        "models/simple_humanoid.urdf",
        "--floating",
        "--json",
        "--samples",
        "3",
        "--states",
        "4",
    ]))
    .unwrap();
    assert_eq!(v["nv"], 35);
    for k in ["forward_kinematics", "rnea", "nle", "crba", "aba", "jacobians", "com"] {
        for stat in ["median_ns", "p10_ns", "p90_ns"] {
            assert!(v["results"][k][stat].as_f64().unwrap() > 0.0, "results.{k}.{stat}");
        }
    }
    let err = fails(&["bench", "models/simple_humanoid.urdf", "--only", "fft"]);
    assert!(err.contains("unknown algorithm `fft`"), "{err}");
}

#[test]
fn model_human_info_export_eval_and_picture() {
    let toml = tmp("human.toml");
    let _ = ok(&["model", "human", "--height", "1.75", "--mass", "70", "--sex", "male", "-o", s(&toml)]);
    let v: Value = serde_json::from_str(&ok(&["model", "info", s(&toml), "--json"])).unwrap();
    assert_eq!(v["nv"], 55);
    assert!((v["total_mass"].as_f64().unwrap() - 70.0).abs() < 1e-12);
    let h = v["standing_com_height"].as_f64().unwrap() / 1.75;
    assert!((0.54..0.58).contains(&h), "standing CoM at {h} of stature");
    let chains: Vec<(&str, u64)> = v["chains"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c["name"].as_str().unwrap(), c["dof"].as_u64().unwrap()))
        .collect();
    assert_eq!(chains, [("trunk", 27), ("leg_r", 5), ("leg_l", 5), ("arm_r", 9), ("arm_l", 9)]);
    let hip = v["joints"].as_array().unwrap().iter().find(|j| j["name"] == "hip_r").unwrap();
    let flexion = hip["limits"].as_array().unwrap().iter().find(|l| l["axis"] == "x").unwrap();
    assert!((flexion["min"].as_f64().unwrap() + 120f64.to_radians()).abs() < 1e-12);
    assert!(v["bodies"][0]["length"].as_f64().unwrap() > 0.1);
    let text = ok(&["model", "info", s(&toml)]);
    assert!(text.contains("standing centre of mass height") && text.contains("x [-120°, 15°]"), "{text}");
    // the URDF export loads in eval like any URDF
    let urdf = tmp("human.urdf");
    let _ = ok(&["model", "export", s(&toml), "-o", s(&urdf)]);
    assert!(urdf.with_file_name("unit_sphere.stl").exists(), "the ellipsoid mesh is written beside the URDF");
    let info: Value = serde_json::from_str(&ok(&["model", "info", s(&urdf), "--floating", "--json"])).unwrap();
    let nq = info["nq"].as_u64().unwrap() as usize;
    let mut q = vec![0.0; nq];
    q[3] = 1.0;
    let states = tmp("human_states.json");
    std::fs::write(&states, json!({"states": [{"q": q}]}).to_string()).unwrap();
    let out = tmp("human_eval.json");
    let _ = ok(&["eval", s(&urdf), "--floating", "--states", s(&states), "-o", s(&out)]);
    let r: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(r["results"][0]["rnea"].as_array().unwrap().len(), 55);
    // a picture
    let svg = tmp("human.svg");
    let _ = ok(&["model", "picture", s(&toml), "-o", s(&svg)]);
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    // variants and bad options
    let rigid = tmp("rigid.toml");
    let _ = ok(&[
        "model",
        "human",
        "--height",
        "1.6",
        "--mass",
        "55",
        "--sex",
        "female",
        "--variant",
        "rigid-spine,euler",
        "-o",
        s(&rigid),
    ]);
    let v: Value = serde_json::from_str(&ok(&["model", "info", s(&rigid), "--json"])).unwrap();
    assert_eq!(v["nv"], 37);
    let err = fails(&["model", "human", "--height", "1.6", "--mass", "55", "--sex", "x", "-o", s(&rigid)]);
    assert!(err.contains("--sex"), "{err}");
    let err = fails(&[
        "model",
        "human",
        "--height",
        "1.6",
        "--mass",
        "55",
        "--sex",
        "f",
        "--variant",
        "wings",
        "-o",
        s(&rigid),
    ]);
    assert!(err.contains("--variant") && err.contains("\"wings\", expected rigid-spine"), "{err}");
    let err = fails(&["model", "human", "--height", "16", "--mass", "55", "--sex", "f", "-o", s(&rigid)]);
    assert!(err.contains("height must be between"), "{err}");
    let err = fails(&["model", "info", s(&toml), "--floating"]);
    assert!(err.contains("(--floating) applies to URDF"), "{err}");
}
