//! `humdyn simulate` and `humdyn run`: the documented CSV columns and
//! statistics keys, both formulations column by column, the initial-state
//! options, torque files, scenario files, and errors that name the flag,
//! key or line and leave no output behind.

use serde_json::Value;
use std::path::Path;

mod common;

use common::{fails, s, succeeds, tmp};

fn ok(args: &[&str]) -> String {
    String::from_utf8(succeeds(args).stderr).unwrap()
}

/// A CSV file as its header and rows.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    (header, rows)
}

#[test]
fn both_formulations_write_the_same_columns_and_agree() {
    let mut runs = vec![];
    for formulation in ["reduced", "body"] {
        let out = tmp(&format!("{formulation}.csv"));
        let msg = ok(&[
            "simulate",
            "models/human.toml",
            "--duration",
            "0.2",
            "--formulation",
            formulation,
            "--rtol",
            "1e-9",
            "--atol",
            "1e-9",
            "--random-initial",
            "4",
            "-o",
            s(&out),
        ]);
        assert!(msg.contains("steps"), "{msg}");
        let (header, rows) = read_csv(&out);
        for c in
            ["time", "kinetic_energy", "potential_energy", "total_energy", "knee_r", "knee_r_speed", "root_wx_speed"]
        {
            assert!(header.iter().any(|h| h == c), "no column `{c}`");
        }
        for c in ["head_com_x", "foot_l_com_z", "com_z"] {
            assert!(header.iter().any(|h| h == c), "no column `{c}`");
        }
        let unique: std::collections::HashSet<&String> = header.iter().collect();
        assert_eq!(unique.len(), header.len(), "repeated column names");
        assert_eq!(rows.len(), 21, "0.2 s at 100 Hz");
        let stats: Value =
            serde_json::from_str(&std::fs::read_to_string(tmp(&format!("{formulation}.stats.json"))).unwrap()).unwrap();
        for k in [
            "steps",
            "rejected_steps",
            "function_evals",
            "jacobian_evals",
            "factorizations",
            "steps_per_order",
            "order_history",
            "limit_events",
            "max_constraint_drift",
            "wall_time",
        ] {
            assert!(!stats[k].is_null(), "stats has no `{k}`");
        }
        assert_eq!(stats["formulation"], formulation);
        runs.push((header, rows));
    }
    let (header, a) = &runs[0];
    assert_eq!(header, &runs[1].0);
    let mut worst = 0.0f64;
    for (c, name) in header.iter().enumerate() {
        if name.ends_with("_com_x") || name.ends_with("_com_y") || name.ends_with("_com_z") {
            for (ra, rb) in a.iter().zip(&runs[1].1) {
                worst = worst.max((ra[c] - rb[c]).abs());
            }
        }
    }
    assert!(worst < 1e-6, "the formulations differ by {worst:e} m");
}

#[test]
fn initial_states_and_torque_files_are_read() {
    let state = tmp("state.json");
    std::fs::write(&state, r#"{"states": [{"q": [0.5, -0.2], "v": [0.0, 1.0]}]}"#).unwrap();
    let torques = tmp("torques.csv");
    std::fs::write(&torques, "time, joint1, joint2\n0, 0, 0\n0.1, 1.0, -1.0\n").unwrap();
    let model = tmp("pendulum.toml");
    let mut text = String::from("format = \"humdyn-model\"\nversion = 1\nname = \"pendulum\"\n");
    for (k, parent, z) in [(1, "world", 0.0), (2, "link1", -1.0)] {
        text += &format!(
            "[[bodies]]\nname = \"link{k}\"\nparent = \"{parent}\"\nmass = 1.0\ncom = [0.0, 0.0, -0.5]\n\
             inertia = [[0.08, 0.0, 0.0], [0.0, 0.08, 0.0], [0.0, 0.0, 0.002]]\n\
             [bodies.joint]\nname = \"joint{k}\"\ntype = \"revolute\"\naxis = [1.0, 0.0, 0.0]\n\
             [bodies.joint.placement]\ntranslation = [0.0, 0.0, {z:?}]\n"
        );
    }
    std::fs::write(&model, text).unwrap();
    let out = tmp("pendulum.csv");
    ok(&[
        "simulate",
        s(&model),
        "--duration",
        "0.3",
        "--initial",
        s(&state),
        "--torques",
        s(&torques),
        "--integrator",
        "rk45",
        "-o",
        s(&out),
    ]);
    let (header, rows) = read_csv(&out);
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    assert_eq!(rows[0][col("joint1")], 0.5);
    assert_eq!(rows[0][col("joint2_speed")], 1.0);
    // the same with semi-implicit Euler runs too
    ok(&["simulate", s(&model), "--duration", "0.3", "--integrator", "semi-implicit", "--step", "1e-3", "-o", s(&out)]);
}

#[test]
fn bad_flags_and_files_are_errors_that_write_nothing() {
    let out = tmp("never.csv");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--duration", "-1"], "--duration"),
        (vec!["--duration", "1", "--rtol", "0"], "--rtol"),
        (vec!["--duration", "1", "--rate", "0"], "--rate"),
        (vec!["--duration", "1", "--formulation", "maximal"], "--formulation"),
        (vec!["--duration", "1", "--integrator", "euler"], "--integrator"),
        (vec!["--duration", "1", "--torques", "no-such-file.csv"], "no-such-file.csv"),
        (vec!["--duration", "1", "--initial", "no-such-state.json"], "no-such-state.json"),
    ];
    for (extra, what) in cases {
        let mut args = vec!["simulate", "models/human.toml"];
        args.extend(extra);
        args.extend(["-o", s(&out)]);
        let e = fails(&args);
        assert!(e.contains(what), "{args:?}: {e}");
        assert!(!out.exists(), "{args:?} left an output");
    }
    let bad_state = tmp("bad_state.json");
    std::fs::write(&bad_state, r#"{"states": [{"q": [0.0]}]}"#).unwrap();
    let e = fails(&["simulate", "models/human.toml", "--duration", "1", "--initial", s(&bad_state), "-o", s(&out)]);
    assert!(e.contains("`q` has 1 entries, expected 68"), "{e}");
}

#[test]
fn scenario_files_run_and_bad_ones_name_key_and_line() {
    let dir = tmp("somersault");
    let e = ok(&["run", "scenarios/somersault-flight.toml", "-o", s(&dir)]);
    assert!(e.contains("expected:"), "{e}");
    let (header, rows) = read_csv(&dir.join("timeseries.csv"));
    let stats: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("stats.json")).unwrap()).unwrap();
    assert!(stats["reparameterizations"].as_u64().unwrap() > 0);
    assert!(stats["max_constraint_drift"].as_f64().unwrap() < 1e-8);
    // the whole-body mass centre flies the ballistic parabola
    let (t, z) = (header.iter().position(|h| h == "time").unwrap(), header.iter().position(|h| h == "com_z").unwrap());
    let (t1, z1) = (rows[1][t], rows[1][z] - rows[0][z]);
    let vz = (z1 + 9.81 * t1 * t1 / 2.0) / t1;
    for r in &rows {
        let want = rows[0][z] + vz * r[t] - 9.81 * r[t] * r[t] / 2.0;
        assert!((r[z] - want).abs() < 1e-5, "com_z {} at {} s, parabola {want}", r[z], r[t]);
    }
    let bad = [
        (
            "[body]\nhuman = { height = 1.75, mass = 70.0, sex = \"male\" }\n[simulation]\nduraton = 1.0\n",
            "4:",
            "duraton",
        ),
        (
            "[body]\nhuman = { height = 1.75, mass = 70.0, sex = \"male\" }\n\n[simulation]\nduration = -1.0\n",
            ":5:",
            "simulation.duration",
        ),
        ("[body]\nhuman = { height = 3.5, mass = 70.0, sex = \"male\" }\n", ":2:", "body.human.height"),
        ("[body]\nmodel = \"missing.urdf\"\n", "missing.urdf", "cannot read"),
        (
            "[body]\nhuman = { height = 1.75, mass = 70.0, sex = \"male\" }\n[initial]\nvelocities = { knee_x = 1.0 }\n",
            ":4:",
            "knee_x",
        ),
    ];
    for (k, (text, at, what)) in bad.iter().enumerate() {
        let file = tmp(&format!("bad{k}.toml"));
        std::fs::write(&file, text).unwrap();
        let outdir = tmp(&format!("bad{k}-out"));
        let e = fails(&["run", s(&file), "-o", s(&outdir)]);
        assert!(e.contains(at) && e.contains(what), "{text}: {e}");
        assert!(!outdir.exists(), "{text}: left an output");
    }
}

/// Runs the human model held in its pose (`hold_pose`), with the
/// scenario lines `rest` after its `[forces]`, from `initial` (the
/// `[initial]` lines); returns the output folder and what it printed.
fn run_held_human(name: &str, initial: &str, rest: &str) -> (std::path::PathBuf, String) {
    let dir = tmp(name);
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(format!("{name}.toml"));
    let text = format!(
        "[body]\nhuman = {{ height = 1.75, mass = 70.0, sex = \"male\" }}\n[initial]\n{initial}\n[forces]\nhold_pose = {{ stiffness = 2e4, damping = 2e3 }}\n{rest}"
    );
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let printed = ok(&["run", s(&file), "-o", s(&out)]);
    (out, printed)
}

#[test]
fn a_scenario_with_ground_contact_writes_reactions_and_the_contact_timeline() {
    let (out, _) = run_held_human(
        "drop",
        "coordinates = { root_z = 1.0 }",
        "[environment]\nfeet = true\n[simulation]\nduration = 0.3\n",
    );
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    for c in ["grf_foot_r_z", "cop_foot_l_x", "free_moment_foot_r", "contact_heel_r", "max_penetration"] {
        assert!(header.iter().any(|h| h == c), "no column `{c}`");
    }
    let z = header.iter().position(|h| h == "grf_foot_r_z").unwrap();
    assert_eq!(rows[0][z], 0.0, "in the air at the start");
    assert!(rows.last().unwrap()[z] > 100.0, "standing on the right foot at the end");
    // the centre of pressure lies on the ground plane, z = 0
    let cz = header.iter().position(|h| h == "cop_foot_r_z").unwrap();
    for r in rows.iter().filter(|r| r[z] > 1.0) {
        assert!(r[cz].abs() < 1e-12, "CoP {} m off the ground", r[cz]);
    }
    let stats: Value = serde_json::from_str(&std::fs::read_to_string(out.join("stats.json")).unwrap()).unwrap();
    let events = stats["contact_events"].as_array().unwrap();
    assert!(events.iter().any(|e| e["contact"] == "heel_r" && e["from"] == "open" && e["to"] == "stick"), "{events:?}");
}

#[test]
fn a_scenario_with_rigid_feet_and_a_handhold_reports_impacts_and_the_grip_force() {
    // moving down at 1 m/s, the soles 2 cm above rigid ground: the right
    // palm's grip catches the body, then the feet land (impacts listed in
    // stats.json with their impulses — the grip's among them — and the
    // energy they took)
    let start = "coordinates = { root_z = 0.95 }\nvelocities = { root_vz = -1.0 }";
    let setup = r#"[environment]
rigid = { restitution = 0.0, friction = 0.8 }
[[environment.handhold]]
site = "palm_r"
name = "bar"
[simulation]
duration = 0.2
rate = 200.0
"#;
    let (out, printed) = run_held_human("grip", start, setup);
    assert!(printed.contains("impacts"), "{printed}");
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    let gz = header.iter().position(|h| h == "grip_bar_z").expect("grip column");
    assert!(rows[0][gz] > 100.0, "the grip holds the body up: {}", rows[0][gz]);
    let stats: Value = serde_json::from_str(&std::fs::read_to_string(out.join("stats.json")).unwrap()).unwrap();
    let impacts = stats["impacts"].as_array().unwrap();
    assert!(!impacts.is_empty(), "no impact");
    let first = &impacts[0];
    assert!(first["energy_lost"].as_f64().unwrap() > 0.0);
    let names: Vec<&str> = first["contacts"].as_array().unwrap().iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert!(names.contains(&"bar"), "the grip takes part of the impulse: {names:?}");
    assert!(stats["max_constraint_drift"].as_f64().unwrap() < 1e-6);
    // the same run in body coordinates (Gear's BDF, the default
    // tolerances): the same impacts, the same load
    let (body, _) =
        run_held_human("grip_body", start, &format!("{setup}formulation = \"body\"\nintegrator = \"bdf\"\n"));
    let bstats: Value = serde_json::from_str(&std::fs::read_to_string(body.join("stats.json")).unwrap()).unwrap();
    let times =
        |s: &Value| s["impacts"].as_array().unwrap().iter().map(|i| i["t"].as_f64().unwrap()).collect::<Vec<_>>();
    let (tr, tb) = (times(&stats), times(&bstats));
    assert_eq!(tr.len(), tb.len(), "{tr:?} vs {tb:?}");
    assert!(tr.iter().zip(&tb).all(|(a, b)| (a - b).abs() < 2e-5), "{tr:?} vs {tb:?}");
    let (bheader, brows) = read_csv(&body.join("timeseries.csv"));
    for c in ["com_z", "grf_foot_l_z"] {
        let (i, j) = (header.iter().position(|h| h == c).unwrap(), bheader.iter().position(|h| h == c).unwrap());
        let worst = rows.iter().zip(&brows).fold(0.0f64, |w, (a, b)| w.max((a[i] - b[j]).abs()));
        let bound = if c == "com_z" { 1e-5 } else { 5.0 };
        println!("{c}: body and reduced coordinates within {worst:.2e}");
        assert!(worst < bound, "{c}: body and reduced coordinates differ by {worst}");
    }
}

/// The reproducer of the body-coordinate BDF's collapse: on the 55-dof
/// human with springs undamped and no limits, from random states 1, 3 and
/// 5, Gear's method at rtol 1e-10 stopped at t = 0.087, 0.030 and 0.174 s
/// with steps of 1e-15 s (the Newton test weighed the multipliers'
/// round-off, of order ε/h², as if it were the iteration diverging). It
/// now runs through, and agrees with the reduced formulation under RK45.
#[test]
fn gears_method_in_body_coordinates_runs_through_the_states_where_its_steps_collapsed() {
    let model = tmp("collapse_human.toml");
    succeeds(&["model", "human", "--height", "1.75", "--mass", "70", "--sex", "male", "-o", s(&model)]);
    for seed in ["1", "3", "5"] {
        let mut runs = vec![];
        for (formulation, integrator) in [("body", "bdf"), ("reduced", "rk45")] {
            let out = tmp(&format!("collapse_{seed}_{formulation}.csv"));
            succeeds(&[
                "simulate",
                s(&model),
                "--formulation",
                formulation,
                "--integrator",
                integrator,
                "--rtol",
                "1e-10",
                "--atol",
                "1e-12",
                "--rate",
                "100",
                "--no-damping",
                "--no-limits",
                "--random-initial",
                seed,
                "--duration",
                "0.5",
                "-o",
                s(&out),
            ]);
            runs.push(read_csv(&out));
        }
        let (header, body) = &runs[0];
        let (_, reduced) = &runs[1];
        assert_eq!(body.len(), 51, "seed {seed}: 0.5 s at 100 Hz");
        for c in ["com_x", "com_y", "com_z"] {
            let k = header.iter().position(|h| h == c).unwrap();
            let worst = body.iter().zip(reduced).map(|(a, b)| (a[k] - b[k]).abs()).fold(0.0, f64::max);
            assert!(worst < 1e-6, "seed {seed}: {c} differs by {worst} m");
        }
        let e = header.iter().position(|h| h == "total_energy").unwrap();
        let drift = body.iter().map(|r| (r[e] - body[0][e]).abs()).fold(0.0, f64::max) / body[0][e].abs();
        assert!(drift < 1e-7, "seed {seed}: energy drifts by {drift} (relative)");
    }
}
