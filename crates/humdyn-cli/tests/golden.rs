//! Behaviour pinned byte for byte: every shipped scenario (`humdyn run
//! scenarios/*.toml`) and `humdyn inverse` on the shared walking trial
//! (OpenSim's model with its plates, the human scaled to the subject's
//! model and to its static markers, the human of height and mass with
//! plates and with estimated ground reactions, and a BVH motion
//! retargeted onto the human) write exactly the files whose SHA-256 sums
//! `tests/golden/outputs.sha256` records.
//!
//! Before hashing, each text output has the run's own folders replaced by
//! `<out>`, `<data>` and `<repo>`, and its wall-time figures (`wall_time`,
//! `realtime_factor`, the report's "wall time" and "realtime factor" rows
//! and the "in X s (Y× real time)" of standard output) replaced by
//! `<wall>`: those are the only parts that may change from run to run.
//! PNG figures are not hashed: each is its SVG beside it (hashed) rendered
//! with the machine's fonts.
//!
//! A change of behaviour that is meant updates the record:
//! `HUMDYN_GOLDEN_UPDATE=1 cargo test --release -p humdyn-cli --test golden`,
//! and the commit says why the outputs changed.

mod common;

use common::{data_dir, repo};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

const RECORD: &str = "tests/golden/outputs.sha256";

/// One run of the command: a name (its output folder) and its arguments;
/// `<out>` and `<data>` stand for the run's folder and the trial's folder.
struct Case {
    name: String,
    args: Vec<String>,
}

fn cases(data: Option<&Path>, bvh: &Path) -> Vec<Case> {
    let mut scenarios: Vec<String> = std::fs::read_dir(repo().join("scenarios"))
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    scenarios.sort();
    let mut out: Vec<Case> = scenarios
        .iter()
        .map(|n| Case {
            name: format!("run-{}", n.trim_end_matches(".toml")),
            args: ["run", &format!("scenarios/{n}"), "-o", "<out>"].map(String::from).to_vec(),
        })
        .collect();
    out.push(Case {
        name: "inverse-bvh".into(),
        args: [
            "inverse",
            bvh.to_str().unwrap(),
            "--height",
            "1.75",
            "--mass",
            "70",
            "--filter",
            "butterworth",
            "--cutoff",
            "8",
            "-o",
            "<out>",
        ]
        .map(String::from)
        .to_vec(),
    });
    if data.is_none() {
        return out;
    }
    let trial = |name: &str, parts: &[&[&str]]| Case {
        name: format!("inverse-{name}"),
        args: std::iter::once("inverse")
            .chain(std::iter::once("<data>/subject01_walk_IK.mot"))
            .chain(parts.iter().flat_map(|p| p.iter().copied()))
            .chain(["-o", "<out>"])
            .map(String::from)
            .collect(),
    };
    let plates: &[&str] = &["--grf", "<data>/subject01_walk_grf.mot"];
    let generic: &[&str] = &["--height", "1.80", "--mass", "72.6"];
    let compare: &[&str] = &["--filter", "opensim", "--compare", "<data>/subject01_walk_ID.sto"];
    out.push(trial("subject", &[plates, &["--model", "<data>/subject01.osim"], compare]));
    out.push(trial("scaled", &[plates, generic, &["--scale-to", "<data>/subject01.osim"], compare]));
    out.push(trial("markers", &[plates, generic, &["--scale-to", "<data>/subject01_static.trc", "--grf-cutoff", "6"]]));
    out.push(trial("height", &[plates, generic]));
    out.push(trial("estimated", &[generic, &["--filter", "none", "--sex", "female"]]));
    out
}

/// A BVH walk-like motion on the usual joint names (2 s at 60 Hz,
/// centimetres), for the retargeting path.
fn bvh_motion() -> String {
    let limbs: [(&str, [f64; 3], &[&str]); 5] = [
        ("LeftUpLeg", [9.0, 0.0, 0.0], &["LeftLeg", "LeftFoot"]),
        ("RightUpLeg", [-9.0, 0.0, 0.0], &["RightLeg", "RightFoot"]),
        ("Spine", [0.0, 10.0, 0.0], &["Spine1", "Neck", "Head"]),
        ("LeftArm", [18.0, 0.0, 0.0], &["LeftForeArm", "LeftHand"]),
        ("RightArm", [-18.0, 0.0, 0.0], &["RightForeArm", "RightHand"]),
    ];
    let mut text = String::from(
        "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n",
    );
    let mut channels = 6;
    let mut chain_names = vec![];
    for (name, offset, children) in &limbs {
        let mut depth = 1;
        let down = if name.contains("Arm") || name.contains("Spine") { 25.0 } else { -42.0 };
        let mut names = vec![*name];
        names.extend(children.iter());
        for (k, n) in names.iter().enumerate() {
            let o = if k == 0 { *offset } else { [0.0, down, 0.0] };
            let pad = "  ".repeat(depth);
            text += &format!(
                "{pad}JOINT {n}\n{pad}{{\n{pad}  OFFSET {} {} {}\n{pad}  CHANNELS 3 Zrotation Xrotation Yrotation\n",
                o[0], o[1], o[2]
            );
            channels += 3;
            chain_names.push(*n);
            depth += 1;
        }
        let pad = "  ".repeat(depth);
        text += &format!("{pad}End Site\n{pad}{{\n{pad}  OFFSET 0 {} 5\n{pad}}}\n", down / 4.0);
        for d in (1..depth).rev() {
            text += &format!("{}}}\n", "  ".repeat(d));
        }
    }
    text += "}\nMOTION\nFrames: 121\nFrame Time: 0.0166667\n";
    for f in 0..121 {
        let t = f as f64 / 60.0;
        let w = 2.0 * std::f64::consts::PI * t;
        let mut row = vec![0.0, 95.0 + 2.0 * (2.0 * w).cos(), 100.0 * t, 0.0, 0.0, 0.0];
        for n in &chain_names {
            let side = if n.starts_with("Left") { 1.0 } else { -1.0 };
            let x = if n.ends_with("UpLeg") {
                25.0 * side * w.sin()
            } else if n.ends_with("Leg") {
                -30.0 * (1.0 - (w + side).cos())
            } else if n.ends_with("Arm") {
                -20.0 * side * w.sin()
            } else if n.ends_with("ForeArm") {
                -15.0
            } else {
                0.0
            };
            row.extend([0.0, x, 0.0]);
        }
        assert_eq!(row.len(), channels);
        text += &row.iter().map(|x| format!("{x:.4}")).collect::<Vec<_>>().join(" ");
        text.push('\n');
    }
    text
}

/// `text` with the number after each `prefix` replaced by `<wall>`.
fn mask_number_after(text: &str, prefix: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(k) = rest.find(prefix) {
        out.push_str(&rest[..k + prefix.len()]);
        rest = &rest[k + prefix.len()..];
        let end = rest.find(|c: char| !(c.is_ascii_digit() || "+-.eE".contains(c))).unwrap_or(rest.len());
        if end > 0 {
            out.push_str("<wall>");
        }
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

/// A text output with its folders and wall-time figures masked.
fn normalized(text: &str, folders: &[(&str, &str)]) -> String {
    let mut t = text.to_string();
    for (path, mark) in folders {
        t = t.replace(path, mark);
    }
    for prefix in ["\"wall_time\": ", "\"realtime_factor\": ", "<th>wall time</th><td>", "<th>realtime factor</th><td>"]
    {
        t = mask_number_after(&t, prefix);
    }
    // standard output: "3.0 s in 0.862 s (3.48× real time)"
    t.lines()
        .map(|l| match (l.find(" s in "), l.find("× real time)")) {
            (Some(a), Some(b)) if a < b => format!("{} s in <wall>{}", &l[..a], &l[b + "× real time)".len()..]),
            _ => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn sha256(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// Runs every case into `root`; returns each output's hash by
/// `case/file` (standard output as `case/stdout`).
fn run_all(root: &Path, data: Option<&Path>, bvh: &Path) -> BTreeMap<String, String> {
    let repo_dir = repo().canonicalize().unwrap();
    let mut hashes = BTreeMap::new();
    for case in cases(data, bvh) {
        let out = root.join(&case.name);
        let out_s = out.to_str().unwrap().to_string();
        let data_s = data.map(|d| d.to_str().unwrap().to_string()).unwrap_or_default();
        let args: Vec<String> =
            case.args.iter().map(|a| a.replace("<out>", &out_s).replace("<data>", &data_s)).collect();
        let run = Command::new(env!("CARGO_BIN_EXE_humdyn")).args(&args).current_dir(repo()).output().unwrap();
        assert!(run.status.success(), "humdyn {args:?} failed: {}", String::from_utf8_lossy(&run.stderr));
        let root_s = root.to_str().unwrap();
        let repo_s = repo_dir.to_str().unwrap();
        let mut folders = vec![(out_s.as_str(), "<out>"), (root_s, "<root>")];
        if !data_s.is_empty() {
            folders.push((data_s.as_str(), "<data>"));
        }
        folders.push((repo_s, "<repo>"));
        let stdout = normalized(&String::from_utf8_lossy(&run.stdout), &folders);
        hashes.insert(format!("{}/stdout", case.name), sha256(stdout.as_bytes()));
        let mut files: Vec<PathBuf> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().path()).collect();
        files.sort();
        for f in files {
            let name = f.file_name().unwrap().to_str().unwrap().to_string();
            if name.ends_with(".png") {
                continue;
            }
            let bytes = std::fs::read(&f).unwrap();
            let hash = match String::from_utf8(bytes) {
                Ok(text) => sha256(normalized(&text, &folders).as_bytes()),
                Err(e) => sha256(e.as_bytes()),
            };
            hashes.insert(format!("{}/{name}", case.name), hash);
        }
    }
    hashes
}

#[test]
fn every_scenario_and_trial_writes_the_recorded_outputs() {
    let data = data_dir();
    let root = std::env::temp_dir().join(format!("humdyn-golden-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).unwrap();
    let bvh = root.join("walk.bvh");
    std::fs::write(&bvh, bvh_motion()).unwrap();
    let got = run_all(&root, data.as_deref(), &bvh);
    let record = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(RECORD);
    let text: String = got.iter().map(|(k, h)| format!("{h}  {k}\n")).collect();
    if std::env::var_os("HUMDYN_GOLDEN_UPDATE").is_some() {
        std::fs::create_dir_all(record.parent().unwrap()).unwrap();
        std::fs::write(&record, text).unwrap();
        eprintln!("wrote {} ({} outputs)", record.display(), got.len());
        return;
    }
    let expected: BTreeMap<String, String> = std::fs::read_to_string(&record)
        .unwrap_or_else(|e| panic!("{}: {e}", record.display()))
        .lines()
        .filter_map(|l| l.split_once("  ").map(|(h, k)| (k.to_string(), h.to_string())))
        .filter(|(k, _)| data.is_some() || !k.starts_with("inverse-"))
        .collect();
    let mut differ = vec![];
    for (k, h) in &expected {
        match got.get(k) {
            Some(g) if g == h => {}
            Some(_) => differ.push(format!("changed: {k}")),
            None => differ.push(format!("missing: {k}")),
        }
    }
    for k in got.keys().filter(|k| !expected.contains_key(*k)) {
        differ.push(format!("new: {k}"));
    }
    assert!(
        differ.is_empty(),
        "{} of {} outputs differ from {RECORD} (the outputs are in {}):\n{}",
        differ.len(),
        expected.len(),
        root.display(),
        differ.join("\n")
    );
    std::fs::remove_dir_all(&root).unwrap();
}
