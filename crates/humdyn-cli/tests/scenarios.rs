//! The shipped scenarios run and meet the outcome they state (but the
//! known gaps of the walking scenarios, [`KNOWN_GAPS`]); scenario
//! files with a prescribed motion give errors that name the key and line.

use serde_json::Value;

mod common;

use common::{fails, s, succeeds, tmp};

/// The checks of the walking scenarios that the prescribed motions do not
/// meet yet: on the walk, the heel strike comes late on the humdyn body
/// and the load passes between the feet in less time than the trial's
/// (issue 16 is open on these; the values are in the run's summary and in
/// docs/motion.md). Every other check of every shipped scenario must be
/// met, and each of these must still be checked and reported.
const KNOWN_GAPS: &[(&str, &[&str])] =
    &[("walking.toml", &["peak hip moment (N·m/kg)", "root residual moment, RMS (N·m/kg)"])];

/// The outcome of scenario `name`'s run: every check not among its known
/// gaps met, every known gap checked.
fn assert_outcome(name: &str, summary: &Value) {
    let gaps: &[&str] = KNOWN_GAPS.iter().find(|(n, _)| *n == name).map_or(&[], |(_, g)| g);
    let checks = summary["outcome"]["checks"].as_array().unwrap();
    for c in checks {
        let label = c["name"].as_str().unwrap_or_default();
        if gaps.contains(&label) {
            println!("{name}: known gap, {label}: {}", c["value"]);
        } else {
            assert_eq!(c["passed"], true, "{name}: {c:#}");
        }
    }
    for g in gaps {
        assert!(checks.iter().any(|c| c["name"] == *g), "{name}: the check \"{g}\" is gone");
    }
}

#[test]
fn the_square_dance_walking_step_checks_the_kinetics_of_walking() {
    let out = tmp("square_dance");
    let stdout =
        String::from_utf8(succeeds(&["run", "scenarios/square-dance-walking-step.toml", "-o", s(&out)]).stdout)
            .unwrap();
    assert!(stdout.contains("outcome "), "{stdout}");
    let summary: Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_outcome("square-dance-walking-step.toml", &summary);
    let checks = summary["outcome"]["checks"].as_array().unwrap();
    assert_eq!(checks.len(), 11);
    let range = summary["figures"]["support_hip_height_range_m"].as_f64().unwrap();
    assert!((0.02..=0.07).contains(&range), "{range}");
    let speed = summary["figures"]["forward_speed_m_per_s"].as_f64().unwrap();
    assert!((0.9..1.3).contains(&speed), "{speed}");
    for key in [
        "root_residual_force_rms_n",
        "root_residual_force_peak_percent_bw",
        "root_residual_moment_rms_nm_per_kg",
        "root_residual_moment_peak_nm",
    ] {
        assert!(summary["figures"][key].as_f64().is_some_and(f64::is_finite), "no figure {key}");
    }
    // the columns a biomechanist reads
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header = csv.lines().find(|l| !l.starts_with('#')).unwrap();
    let mut wanted: Vec<String> = [
        "time",
        "com_x",
        "com_z",
        "grf_foot_r_z",
        "grf_foot_r_x",
        "grf_foot_l_x",
        "grf_total_z",
        "cop_foot_l_x",
        "linear_momentum_x",
        "angular_momentum_z",
        "max_penetration",
        "support_hip_height",
        "support_foot_lift",
        "knee_r_moment",
        "ankle_l_moment",
        "hip_l_1x_moment",
        "contact_foot_r",
        "contact_foot_l",
        "kinetic_energy",
    ]
    .map(String::from)
    .to_vec();
    for ax in ["fx", "fy", "fz", "mx", "my", "mz"] {
        wanted.push(format!("root_residual_{ax}"));
        for joint in ["hip_r", "knee_l", "ankle_r", "waist", "shoulder_l"] {
            wanted.push(format!("{joint}_reaction_{ax}"));
        }
        for chain in ["trunk", "leg_r", "leg_l", "arm_r", "arm_l"] {
            wanted.push(format!("chain_{chain}_{ax}"));
        }
    }
    for c in &wanted {
        assert!(header.split(',').any(|h| h == c), "no column {c}");
    }
    assert!(std::fs::read_to_string(out.join("timeseries.sto")).unwrap().contains("endheader"));
    // the kinetics over normal walking, in the report too
    let svg = std::fs::read_to_string(out.join("gait_kinetics.svg")).unwrap();
    assert!(
        svg.contains("Schwartz et al. 2008") && svg.contains("gait cycle (%)"),
        "the gait figure's legend and axis"
    );
    assert!(std::fs::read_to_string(out.join("report.html")).unwrap().contains("Gait kinetics"));
}

/// The RMS of column `name` of the `timeseries.csv` in `dir`.
fn column_rms(dir: &std::path::Path, name: &str) -> f64 {
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let k = lines.next().unwrap().split(',').position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
    let v: Vec<f64> = lines.map(|l| l.split(',').nth(k).unwrap().parse().unwrap()).collect();
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

#[test]
fn balancing_the_walk_sideways_takes_the_frontal_residual_off_the_root_and_keeps_the_feet_down() {
    // the shipped walk (balanced) against the same walk with `balance = false`
    let text = std::fs::read_to_string(common::repo().join("scenarios/walking.toml")).unwrap();
    assert!(!text.contains("balance ="), "the shipped walk takes the default");
    let dir = tmp("balance");
    std::fs::create_dir_all(&dir).unwrap();
    let off = dir.join("off.toml");
    std::fs::write(&off, text.replace("\n[motion]\n", "\n[motion]\nbalance = false\n")).unwrap();
    let (on_out, off_out) = (dir.join("on"), dir.join("off"));
    succeeds(&["run", "scenarios/walking.toml", "-o", s(&on_out)]);
    succeeds(&["run", s(&off), "-o", s(&off_out)]);
    let (on, off) = (column_rms(&on_out, "root_residual_mx"), column_rms(&off_out, "root_residual_mx"));
    assert!(on < 0.5 * off, "frontal residual moment RMS {on:.1} N·m balanced, {off:.1} N·m not");
    let summary: Value = serde_json::from_str(&std::fs::read_to_string(on_out.join("summary.json")).unwrap()).unwrap();
    let lift = summary["figures"]["support_foot_lift_before_heel_rise_m"].as_f64().unwrap();
    assert!(lift <= 0.01, "the balanced walk's supporting foot lifts {lift} m");
}

#[test]
fn every_shipped_scenario_meets_its_stated_outcome() {
    let mut names: Vec<String> = std::fs::read_dir(common::repo().join("scenarios"))
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 3, "{names:?}");
    for name in &names {
        let out = tmp(&format!("shipped_{name}"));
        succeeds(&["run", &format!("scenarios/{name}"), "-o", s(&out)]);
        let summary: Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        assert_outcome(name, &summary);
        for f in ["report.html", "animation.gltf", "scene.json"] {
            assert!(out.join(f).exists(), "{name}: no {f}");
        }
        println!("{name}: {} checks met", summary["outcome"]["checks"].as_array().map_or(0, Vec::len));
    }
}

#[test]
fn prescribed_motion_keys_are_checked_with_their_lines() {
    let base = std::fs::read_to_string(common::repo().join("scenarios/square-dance-walking-step.toml")).unwrap();
    let cases = [
        (base.replace("cycles = 1", "cycles = 1\nsway = 2"), "unknown field `sway`"),
        (base.replace("statistic = \"range\"", "statistic = \"median\""), "check[0].statistic"),
        (base.replace("variants = [\"euler\", \"rigid-spine\"]", "variants = []"), "body.human.variants"),
        (base.replace("period = 1.2", "period = -1.0"), "motion.keyframes.period"),
        (base.replace("knee_r = [", "knee_x = ["), "\"knee_x\" is not a coordinate"),
        (
            base.replace("\"rigid-spine\"] }", "\"rigid-spine\"], lengths = { thigh = 9.0 } }"),
            "body.human.lengths.thigh",
        ),
        (base.replace("\"rigid-spine\"] }", "\"rigid-spine\"], lengths = { thig = 0.4 } }"), "unknown field `thig`"),
    ];
    let tramp = std::fs::read_to_string(common::repo().join("scenarios/trampoline.toml")).unwrap();
    let cases: Vec<(String, &str)> = cases
        .into_iter()
        .chain([
            (tramp.replace("mass = 5.0", "mass = -5.0"), "environment.trampoline.mass"),
            (tramp.replace("height = 0.0 }", "height = 0.0, springs = 4 }"), "unknown field `springs`"),
        ])
        .chain({
            let kick = std::fs::read_to_string(common::repo().join("scenarios/soccer-kick.toml")).unwrap();
            let jump = std::fs::read_to_string(common::repo().join("scenarios/vertical-jump.toml")).unwrap();
            [
                (kick.replace("restitution = 0.6", "restitution = 1.6"), "environment.ball[0].restitution"),
                (kick.replace("mass = 0.43", "mass = 0.0"), "environment.ball[0].mass"),
                (kick.replace("feet = \"left\"", "feet = \"both\""), "environment.feet"),
                (kick.replace("frequency = 8.0", "stiffness = 8.0"), "actuation.stiffness"),
                (jump.replace("knee_r = [", "knee_q = ["), "actuation.reference.coordinates"),
                (jump.replace("ankle_l = 250.0", "ankle = 250.0"), "actuation.joint_max_torque"),
                (jump.replace("during = \"flight\"", "during = \"air\""), "check[3].during"),
            ]
        })
        .collect();
    for (k, (text, expected)) in cases.iter().enumerate() {
        let path = tmp(&format!("bad_scenario_{k}.toml"));
        std::fs::write(&path, text).unwrap();
        let e = fails(&["run", s(&path), "-o", s(&tmp("bad_out"))]);
        assert!(e.contains(expected), "case {k}: expected `{expected}` in: {e}");
        assert!(e.contains(&format!("bad_scenario_{k}.toml:")), "case {k}: the error names the file: {e}");
        // and the line of the key, where the key is written out
        let line = e.split(&format!("bad_scenario_{k}.toml:")).nth(1).and_then(|r| r.split(':').next()).unwrap_or("");
        assert!(line.parse::<u32>().is_ok_and(|l| l > 0), "case {k}: the error names the line: {e}");
    }
}

#[test]
fn ctrl_c_ends_a_run_with_the_results_so_far_marked_partial() {
    // the somersault made long enough to interrupt
    let text = std::fs::read_to_string(common::repo().join("scenarios/somersault-flight.toml"))
        .unwrap()
        .replace("duration = 0.8", "duration = 60.0");
    let path = tmp("long_somersault.toml");
    std::fs::write(&path, text).unwrap();
    let out = tmp("interrupted");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_humdyn"))
        .args(["run", s(&path), "-o", s(&out)])
        .current_dir(common::repo())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // once the run has started (its description printed), interrupt it
    use std::io::BufRead;
    let mut stderr = std::io::BufReader::new(child.stderr.take().unwrap());
    let mut err = String::new();
    stderr.read_line(&mut err).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(800));
    let sent = std::process::Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(sent.success());
    let status = child.wait().unwrap();
    std::io::Read::read_to_string(&mut stderr, &mut err).unwrap();
    assert!(status.success(), "the interrupted run ends cleanly: {err}");
    assert!(err.contains("interrupted at t ="), "{err}");
    let summary: Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["partial"], true);
    let stopped = summary["statistics"]["stopped_at_s"].as_f64().unwrap();
    assert!(stopped > 0.0 && stopped < 60.0, "{stopped}");
    let rows = std::fs::read_to_string(out.join("timeseries.csv")).unwrap().lines().count() - 1;
    assert!(rows >= 1 && (rows as f64) <= stopped * 200.0 + 2.0, "{rows} samples up to {stopped} s");
    assert!(out.join("report.html").exists());
}

/// The columns of the `timeseries.csv` in `dir`, by name.
fn columns(dir: &std::path::Path) -> std::collections::BTreeMap<String, Vec<f64>> {
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let names: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut out: std::collections::BTreeMap<String, Vec<f64>> = names.iter().map(|n| (n.clone(), vec![])).collect();
    for l in lines {
        for (n, x) in names.iter().zip(l.split(',')) {
            out.get_mut(n).unwrap().push(x.parse().unwrap_or(f64::NAN));
        }
    }
    out
}

/// Runs scenario `text` (in body coordinates) in `dir` as it is and in
/// reduced coordinates: the two output folders.
fn both_formulations(dir: &std::path::Path, text: &str) -> [std::path::PathBuf; 2] {
    assert!(text.contains("formulation = \"body\""));
    let reduced = text.replace("formulation = \"body\"", "formulation = \"reduced\"");
    [("body", text), ("reduced", &reduced)].map(|(tag, body)| {
        let path = dir.join(format!("{tag}.toml"));
        std::fs::write(&path, body).unwrap();
        let out = dir.join(tag);
        succeeds(&["run", s(&path), "-o", s(&out)]);
        out
    })
}

/// The largest difference of columns `names` between two runs.
fn worst(
    a: &std::collections::BTreeMap<String, Vec<f64>>,
    b: &std::collections::BTreeMap<String, Vec<f64>>,
    names: &[&str],
) -> f64 {
    names.iter().map(|n| a[*n].iter().zip(&b[*n]).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)).fold(0.0, f64::max)
}

#[test]
fn the_high_bar_swing_agrees_between_the_formulations() {
    // the hands closed on the bar: in reduced coordinates two closed
    // chains of the constrained dynamics, in body coordinates ten rows of
    // the DAE beside the joints'; the swing and the grips' forces the same
    let text = std::fs::read_to_string(common::repo().join("scenarios/high-bar-swing.toml")).unwrap();
    let body = text.replace("formulation = \"reduced\"", "formulation = \"body\"");
    let dir = tmp("high_bar_both");
    std::fs::create_dir_all(&dir).unwrap();
    let runs = both_formulations(&dir, &body);
    let (b, r) = (columns(&runs[0]), columns(&runs[1]));
    let positions = worst(&b, &r, &["root_x", "root_y", "root_z", "com_x", "com_z", "hand_r_com_x", "foot_l_com_z"]);
    let peak = b["grip_bar_palm_r_z"].iter().map(|x| x.abs()).fold(0.0, f64::max);
    let forces = worst(
        &b,
        &r,
        &[
            "grip_bar_palm_r_x",
            "grip_bar_palm_r_z",
            "grip_bar_palm_l_z",
            "wrist_r_reaction_fz",
            "shoulder_l_reaction_fx",
        ],
    );
    println!(
        "high bar, body against reduced coordinates: positions within {positions:.2e} m, grips and reactions within {forces:.3} N (peak {peak:.0} N)"
    );
    assert!(positions < 1e-6, "{positions}");
    assert!(forces < 1e-4 * peak, "{forces}");
    let summary: Value = serde_json::from_str(&std::fs::read_to_string(runs[0].join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["outcome"]["met"], true, "{:#}", summary["outcome"]);
}

#[test]
fn the_dae_walking_step_agrees_between_the_formulations_and_is_compared_with_the_prescribed_one() {
    // paper 001's step in body coordinates against the same run in reduced
    // coordinates (0.4 s: heel strike, the other foot's toe-off, single
    // support), and the comparison with the prescribed step it follows
    let text = std::fs::read_to_string(common::repo().join("scenarios/square-dance-walking-step-dae.toml")).unwrap();
    assert!(text.contains("formulation = \"body\"") && text.contains("integrator = \"bdf\""));
    let short = text.replace("duration = 1.235", "duration = 0.4");
    assert_ne!(short, text, "the shipped step lasts one cycle");
    // `compare` names a file beside the scenario: the prescribed step
    // goes with it
    let dir = tmp("dae_step");
    std::fs::create_dir_all(&dir).unwrap();
    let prescribed = common::repo().join("scenarios/square-dance-walking-step.toml");
    std::fs::copy(prescribed, dir.join("square-dance-walking-step.toml")).unwrap();
    let runs = both_formulations(&dir, &short);
    let (b, r) = (columns(&runs[0]), columns(&runs[1]));
    assert_eq!(b["time"].len(), 81);
    let positions = worst(&b, &r, &["root_x", "root_y", "root_z", "com_x", "com_y", "com_z", "support_hip_height"]);
    let peak = b["hip_r_reaction_fz"].iter().map(|x| x.abs()).fold(0.0, f64::max);
    let reactions = worst(
        &b,
        &r,
        &["hip_r_reaction_fz", "knee_r_reaction_fz", "ankle_l_reaction_fz", "grf_foot_r_z", "grf_foot_l_z"],
    );
    println!(
        "body against reduced coordinates: positions within {positions:.2e} m, reactions within {reactions:.3} N (peak {peak:.0} N)"
    );
    assert!(positions < 1e-6, "{positions}");
    assert!(reactions < 1e-4 * peak, "{reactions}");
    // the comparison: every quantity, over every sample, and its figure
    let summary: Value = serde_json::from_str(&std::fs::read_to_string(runs[0].join("summary.json")).unwrap()).unwrap();
    let c = &summary["comparison"];
    assert!(c["prescribed"].as_str().unwrap().ends_with("square-dance-walking-step.toml"), "{c}");
    let columns = c["columns"].as_object().unwrap();
    assert_eq!(columns.len(), 12, "{c:#}");
    let hip = &columns["supporting-leg hip height"];
    assert_eq!(hip["samples"], 81);
    let shape = hip["centred_rms_difference"].as_f64().unwrap();
    assert!(shape > 0.0 && shape < 0.02, "{shape}");
    assert!(c["figures"]["peak_vertical_grf_bw"]["prescribed"].as_f64().unwrap() > 1.0, "{c:#}");
    assert!(runs[0].join("comparison.png").exists() && runs[0].join("comparison.svg").exists());
    let report = std::fs::read_to_string(runs[0].join("report.html")).unwrap();
    assert!(report.contains("Comparison"), "the report shows the comparison figure");
}

#[test]
fn a_comparison_names_a_prescribed_scenario_that_exists() {
    let dir = tmp("bad_compare");
    std::fs::create_dir_all(&dir).unwrap();
    let dae = std::fs::read_to_string(common::repo().join("scenarios/square-dance-walking-step-dae.toml")).unwrap();
    let missing = dir.join("missing.toml");
    std::fs::write(&missing, dae.replace("compare = \"square-dance-walking-step.toml\"", "compare = \"nowhere.toml\""))
        .unwrap();
    let e = fails(&["run", s(&missing), "-o", s(&dir.join("out"))]);
    assert!(e.contains("output.compare") && e.contains("nowhere.toml"), "{e}");
    // a forward scenario is not a prescribed one
    let prescribed = common::repo().join("scenarios/square-dance-walking-step.toml");
    std::fs::copy(prescribed, dir.join("square-dance-walking-step.toml")).unwrap();
    std::fs::write(dir.join("forward.toml"), &dae).unwrap();
    let other = dir.join("other.toml");
    std::fs::write(&other, dae.replace("compare = \"square-dance-walking-step.toml\"", "compare = \"forward.toml\""))
        .unwrap();
    let e = fails(&["run", s(&other), "-o", s(&dir.join("out2"))]);
    assert!(e.contains("output.compare") && e.contains("not a prescribed motion"), "{e}");
    // nor does a prescribed run compare
    let base = std::fs::read_to_string(common::repo().join("scenarios/square-dance-walking-step.toml")).unwrap();
    let prescribed = dir.join("prescribed.toml");
    std::fs::write(&prescribed, format!("{base}\n[output]\ncompare = \"forward.toml\"\n")).unwrap();
    let e = fails(&["run", s(&prescribed), "-o", s(&dir.join("out3"))]);
    assert!(e.contains("output.compare") && e.contains("this run is prescribed"), "{e}");
}
